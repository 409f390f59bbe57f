"""The reproduction of the paper's Table 2 and Eq. 30-35 (``docs/paper-reproduction.md``): numbers
(:mod:`.computations`), figures (:mod:`.figures`) and the document (:mod:`.report`), all computed from
classifier.physics. ``python -m classifier.paper.report --out docs`` or ``clamp paper``."""
