"""What the demo runs: the torques, the backbone's levels, the specs and the training settings."""
from __future__ import annotations

from ..resources import data_file

#: the clamps of the rig-protocol stage and of the sample recordings, N m
TORQUES = (1.0, 5.0, 10.0)
#: base levels of the backbone's sweeps, g
BACKBONE_LEVELS_G = (0.5, 1.0, 1.5, 2.0, 2.5)
DEMO_SPEC = data_file("specs/demo.toml")
#: What the demo trains: enough to show family comparison, calibration and the report, in about a minute.
DEMO_TRAINING = dict(families=["logistic"], n_splits=3)
PAIRS_SPEC = data_file("specs/pairs_small.toml")
#: the demo's paired set: pairs_small.toml with more pairs, half unchanged (>= 49 unchanged pairs give the
#: 2 % false-alarm threshold a finite value)
DEMO_PAIRS = {"samples = 8": "samples = 120", "unchanged_share = 0.3": "unchanged_share = 0.5"}
#: the clamp of the baseline stage: installed at 10 N m, re-measured unchanged and after a loss to 4 N m, N m
BASELINE_CLAMP = {"installation": 10.0, "unchanged": 10.0, "after a loss": 4.0}
