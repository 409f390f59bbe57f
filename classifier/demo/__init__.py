"""The demo (``clamp demo``): the main job end to end, as library functions the command line calls.

1. builds (or finds) the ClampPipe FMU;
2. runs the paper's rig protocol through it (base sine up-sweep 110-150 Hz at 1 Hz/s, 1 g and
   2 g, g = :data:`classifier.units.G_PAPER`) with the calibrated clamp law at 1, 5 and 10 N m, beside
   Tables 3-5 (:mod:`.rig_stage`);
3. the backbone: resonance against response amplitude from sweeps at five levels, beside HB1's
   (:mod:`.backbone`);
4. generates a small dataset (``datasets/specs/demo.toml``) and trains a model on it (:mod:`.training`);
5. writes sample rig recordings (CSV, 5 kHz, with sensor noise and offsets) of three clamps at
   1 g and 2 g, and predicts their severity from the files, as ``clamp predict`` does (:mod:`.recordings`);
6. the baseline mode: a small paired set, the baseline model trained on it, and one clamp measured at
   installation and again unchanged and after a loss, predicted against its own baseline;
7. leaves the pictures and a summary (``summary.md``, ``summary.json``) in the output folder
   (:mod:`.summary`).

:func:`run_demo` runs them all (:mod:`.run`); what the demo uses is in :mod:`.settings`.

Example
-------
>>> from classifier.demo import run_demo
>>> result = run_demo(Path("out/demo"))                         # doctest: +SKIP
>>> result.all_runs_finished                                    # doctest: +SKIP
True
"""
from __future__ import annotations

from ..lazy import lazy_exports

_EXPORTS = {"run_demo": "run", "DemoResult": "run"}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
