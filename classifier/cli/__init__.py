"""The ``clamp`` command line, at the edge of the package: nothing in the library imports it.

One module per command (:mod:`.fmu_build`, :mod:`.simulate`, :mod:`.generate`, :mod:`.train`,
:mod:`.predict`, :mod:`.identify`, :mod:`.paper`, :mod:`.demo`), the parser (:mod:`.parser`),
the exit statuses and error reporting (:mod:`.errors`) and :func:`main` (:mod:`.main`).
The console script is ``clamp = "classifier.cli:main"``.
"""
from .errors import UserError
from .main import build_parser, main

__all__ = ["UserError", "build_parser", "main"]
