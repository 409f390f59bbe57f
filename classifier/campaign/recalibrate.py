"""The rig model's conformal levels set again on the campaign's own recordings, so that its stated coverage is a
statement about the rig's real clamps, not only about its simulated world.

For each feature set of the rig model (:class:`~classifier.model.trained.TrainedModel`), every labelled clamp of
the campaign (its first session; the features of its recordings, :mod:`.identified`) gives a torque distribution
and a true torque; split-conformal levels (:class:`~classifier.model.predictive.PredictiveCalibration`: the
interval's over all clamps, the severity set's per class) are fitted on them and replace the simulated ones.

Finite samples: with n calibration clamps the interval covers a new clamp of the rig with probability at least
``coverage`` (exchangeable clamps), and at most ``coverage + 1/(n + 1)``. The set's levels are per class (each
class covered at ``coverage``) when every class has at least ``ceil(1 / (1 - coverage)) - 1`` clamps (9 at 90 %);
with fewer, a per-class level would be the widest there is, so the set's level is marginal instead (covering
``coverage`` of the rig's clamps, not of each class), which the result says. A clamp labelled at or beyond an end of
the law's range (0.5 or 12 N m) is left out of the interval's calibration: an interval inside the range holds it
only at level 1, whatever the model knows.
The model was not trained on the campaign's clamps, but the rig law it was generated from was fitted to them,
so their scores are smaller than a new clamp's: measured on a rig of 24 labelled clamps, levels set from them
alone covered 0.53 of the rig's new clamps at a stated 0.90 (``docs/rig-calibration.md``). So the campaign can
only widen a level, never narrow it: each new level is the larger of the simulated one and the campaign's.
Leaving each clamp out of the law fit (cross-conformal) would need one dataset and model per fold: not done.

Example
-------
>>> finite_sample_bounds(24, 0.9)
(0.9, 0.94)
"""
from __future__ import annotations

import math

import numpy as np

from ..model.predictive import TORQUE_RANGE_NM, PredictiveCalibration, conformal_level
from ..severity import SEVERITIES, severity_index
from .identified import IdentifiedSession
from .scatter import first_sessions

__all__ = ["recalibrate_model", "finite_sample_bounds"]


def finite_sample_bounds(n: int, coverage: float) -> tuple[float, float]:
    """Coverage of a split-conformal interval from ``n`` exchangeable calibration clamps: at least ``coverage``,
    at most ``coverage + 1/(n + 1)`` (rounded to 2 digits)."""
    return round(coverage, 2), round(min(1.0, coverage + 1.0 / (n + 1)), 2)


def recalibrate_model(model, rows: list[IdentifiedSession], coverage: float | None = None) -> dict:
    """Refit ``model``'s conformal levels (in place) on the labelled clamps of ``rows``; returns what was done per
    feature set: clamps used, old and new levels, classes too thin for their own level, the finite-sample bounds."""
    coverage = float(model.coverage if coverage is None else coverage)
    clamps = first_sessions(rows)
    out = {"coverage": coverage, "clamps": len(clamps), "sets": {}}
    min_per_class = math.ceil(1 / (1 - coverage)) - 1
    for sm in model.set_models:
        use = [r for r in clamps if all(np.isfinite(r.features.get(f, np.nan)) for f in sm.features)]
        entry = {"clamps": len(use), "old": sm.manifest_entry()}
        if len(use) < min_per_class:
            entry["note"] = (f"{len(use)} clamps with this feature set's features: fewer than {min_per_class}, "
                             "kept the simulated levels")
            out["sets"][sm.name] = entry
            continue
        X = np.array([[r.features[f] for f in sm.features] for r in use], float)
        torque = np.array([r.torque_nm for r in use], float)
        dist = sm.distribution.predict_distribution(X)
        inside = (torque > TORQUE_RANGE_NM[0]) & (torque < TORQUE_RANGE_NM[1])
        ranks = severity_index(torque)
        thin = [SEVERITIES[c] for c in range(len(SEVERITIES)) if np.sum(ranks == c) < min_per_class]
        interval_level = conformal_level(dist.torque_score(torque)[inside], coverage) if inside.any() else 1.0
        if thin:          # marginal: the true class's score of every clamp
            set_level = conformal_level(dist.class_scores()[np.arange(len(use)), ranks], coverage)
            set_levels = [min(set_level, interval_level)] * len(SEVERITIES)
        else:
            per_class = PredictiveCalibration(coverage).fit(dist, torque)
            set_levels = [min(v, interval_level) for v in per_class.set_levels_]
        old_interval, old_sets = sm.calibration.interval_level_, list(sm.calibration.set_levels_)
        interval_level = max(interval_level, old_interval)                     # widen only (module docstring)
        set_levels = [min(max(v, o), interval_level) for v, o in zip(set_levels, old_sets)]
        sm.calibration = PredictiveCalibration.from_levels(coverage, interval_level, set_levels)
        entry.update(new=sm.manifest_entry(), thin_classes=thin, set_coverage="marginal" if thin else "per class",
                     interval_clamps=int(inside.sum()), bounds=finite_sample_bounds(int(inside.sum()), coverage))
        out["sets"][sm.name] = entry
    return out
