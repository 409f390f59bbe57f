"""``python -m classifier.cli``: the same as the ``clamp`` console script."""
import sys

from .main import main

sys.exit(main())
