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
so their scores under the final model are smaller than a new clamp's: measured on a rig of 24 labelled clamps,
levels set from them alone covered 0.53 of the rig's new clamps at a stated 0.90 (``docs/rig-calibration.md``).
So without cross-conformal scores the campaign can only widen a level, never narrow it: each new level is the
larger of the simulated one and the campaign's.

Cross-conformal (:mod:`.cross_conformal`): each fold of torques is left out of the law fit, its world (the law
fitted without it, the full campaign's scatter) generated and a model trained on it, and the left-out clamps
scored by that model; the pooled scores are those of clamps new to the law that scored them. They test the final
model's simulated levels (:func:`refuted`: the count of the campaign's clamps each covers, a binomial test) and
SET a refuted level, up or down: the rig's own recordings, not its simulated world, decide what a stated 0.90
means on that rig; a level they do not refute stays, since thousands of simulated clamps fix it more precisely
than 24 real ones (measured on the default world, levels always set from the campaign covered 0.970 where the
shipped model covers 0.897, ``docs/rig-calibration-no-harm.md``).
Finite samples: a level set from n scores of exchangeable clamps covers the rig at least ``coverage`` in
expectation over campaigns (to the extent a fold's scores stand for a new clamp's under the final model;
:mod:`.cross_conformal` says why they are at worst larger), and for ONE campaign its coverage lies in the spread
:func:`coverage_spread` states (24 clamps at 90 %: 0.82-0.98 for 90 % of campaigns); a level kept is one those
scores could not tell from ``coverage``. The answer's recalibration record carries both.

Example
-------
>>> finite_sample_bounds(24, 0.9), coverage_spread(24, 0.9)
((0.9, 0.94), (0.82, 0.98))
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import beta, binomtest

from ..model.predictive import TORQUE_RANGE_NM, PredictiveCalibration, conformal_level
from ..severity import SEVERITIES, severity_index
from .identified import IdentifiedSession
from .scatter import first_sessions

__all__ = ["recalibrate_model", "finite_sample_bounds", "coverage_spread", "CampaignScores", "levels_from_scores"]


def coverage_spread(n: int, coverage: float, level: float = 0.9) -> tuple[float, float]:
    """Where the coverage of levels set from ``n`` exchangeable clamps lies for one campaign (``level`` of
    campaigns): it is Beta(k, n + 1 - k) with k = ceil((n + 1) coverage) (Vovk 2012); rounded to 2 digits."""
    k = math.ceil((n + 1) * coverage)
    if k > n:
        return 1.0, 1.0
    a = (1 - level) / 2
    return round(float(beta.ppf(a, k, n + 1 - k)), 2), round(float(beta.ppf(1 - a, k, n + 1 - k)), 2)


def finite_sample_bounds(n: int, coverage: float) -> tuple[float, float]:
    """Coverage of a split-conformal interval from ``n`` exchangeable calibration clamps: at least ``coverage``,
    at most ``coverage + 1/(n + 1)`` (rounded to 2 digits)."""
    return round(coverage, 2), round(min(1.0, coverage + 1.0 / (n + 1)), 2)


@dataclass
class CampaignScores:
    """The conformal scores of labelled clamps under one feature set's distributions: their torques (N m), the
    torque score (:meth:`~classifier.model.predictive.TorqueDistribution.torque_score`) and the true class's
    set score (:meth:`~classifier.model.predictive.TorqueDistribution.class_scores`); pooled over the folds
    of a cross-conformal calibration (:mod:`.cross_conformal`) or from the final model itself."""

    torque: np.ndarray
    torque_score: np.ndarray
    class_score: np.ndarray

    @classmethod
    def of(cls, set_model, clamps: list[IdentifiedSession]) -> "CampaignScores":
        """The scores of the ``clamps`` that have every feature of ``set_model`` under its distribution."""
        use = [r for r in clamps if all(np.isfinite(r.features.get(f, np.nan)) for f in set_model.features)]
        if not use:
            return cls(np.zeros(0), np.zeros(0), np.zeros(0))
        X = np.array([[r.features[f] for f in set_model.features] for r in use], float)
        torque = np.array([r.torque_nm for r in use], float)
        dist = set_model.distribution.predict_distribution(X)
        return cls(torque, dist.torque_score(torque), dist.class_scores()[np.arange(len(use)), severity_index(torque)])

    def __add__(self, other: "CampaignScores") -> "CampaignScores":
        return CampaignScores(*(np.concatenate([a, b]) for a, b in
                                zip((self.torque, self.torque_score, self.class_score),
                                    (other.torque, other.torque_score, other.class_score))))


def levels_from_scores(sc: CampaignScores, coverage: float) -> tuple[float, list[float], list[str]]:
    """The interval level (clamps inside the law's range only), the set levels (per class, or marginal when a
    class is too thin: module docstring; each capped at the interval's) and the thin classes."""
    min_per_class = math.ceil(1 / (1 - coverage)) - 1
    inside = (sc.torque > TORQUE_RANGE_NM[0]) & (sc.torque < TORQUE_RANGE_NM[1])
    interval = conformal_level(sc.torque_score[inside], coverage) if inside.any() else 1.0
    ranks = severity_index(sc.torque)
    thin = [SEVERITIES[c] for c in range(len(SEVERITIES)) if np.sum(ranks == c) < min_per_class]
    if thin:
        sets = [min(conformal_level(sc.class_score, coverage), interval)] * len(SEVERITIES)
    else:
        sets = [min(conformal_level(sc.class_score[ranks == c], coverage), interval) for c in range(len(SEVERITIES))]
    return interval, sets, thin


#: two-sided binomial p-value below which the campaign's clamps refute a simulated level
REFUTE_P = 0.10


def refuted(sc: CampaignScores, interval_level: float, set_levels, coverage: float) -> dict:
    """Whether the campaign's scores refute the simulated levels: of the n clamps (inside the law's range for the
    interval), k are covered at the simulated level; refuted when the two-sided binomial test of k against
    ``coverage`` gives p < :data:`REFUTE_P`. Returns ``{"interval": bool, "sets": bool, "k_n": ...}``."""
    inside = (sc.torque > TORQUE_RANGE_NM[0]) & (sc.torque < TORQUE_RANGE_NM[1])
    ki, ni = int(np.sum(sc.torque_score[inside] <= interval_level + 1e-12)), int(inside.sum())
    own = np.asarray(set_levels, float)[severity_index(sc.torque)]
    ks, ns = int(np.sum(sc.class_score <= own + 1e-12)), int(len(sc.torque))
    p_i = binomtest(ki, ni, coverage).pvalue if ni else 1.0
    p_s = binomtest(ks, ns, coverage).pvalue if ns else 1.0
    return {"interval": bool(p_i < REFUTE_P), "sets": bool(p_s < REFUTE_P),
            "interval_covered": [ki, ni], "sets_covered": [ks, ns], "p": [float(p_i), float(p_s)]}


def recalibrate_model(model, rows: list[IdentifiedSession], coverage: float | None = None,
                      scores: dict[str, CampaignScores] | None = None) -> dict:
    """Refit ``model``'s conformal levels (in place) on the labelled clamps of ``rows``; returns what was done per
    feature set: clamps used, old and new levels, classes too thin for their own level, the finite-sample bounds.

    scores : per feature set, the cross-conformal scores of the campaign's clamps, each scored by a model whose
        law never saw its torque (:func:`.cross_conformal.cross_conformal_scores`): they set a level they refute
        (:func:`refuted`), up or down. Without them the final model scores the clamps its law was fitted to, and a
        level can only widen (module docstring).
    """
    coverage = float(model.coverage if coverage is None else coverage)
    clamps = first_sessions(rows)
    min_per_class = math.ceil(1 / (1 - coverage)) - 1
    out = {"coverage": coverage, "clamps": len(clamps), "sets": {},
           "method": "cross-conformal, torques left out of the law fit (a level refuted is set on the campaign)"
           if scores is not None else "split conformal on the clamps of the law fit (widen only)"}
    for sm in model.set_models:
        sc = scores[sm.name] if scores is not None and sm.name in scores else CampaignScores.of(sm, clamps)
        entry = {"clamps": int(len(sc.torque)), "old": sm.manifest_entry()}
        if len(sc.torque) < min_per_class:
            entry["note"] = (f"{len(sc.torque)} clamps with this feature set's features: fewer than {min_per_class}, "
                             "kept the simulated levels")
            out["sets"][sm.name] = entry
            continue
        interval_level, set_levels, thin = levels_from_scores(sc, coverage)
        old_i, old_s = sm.calibration.interval_level_, list(sm.calibration.set_levels_)
        if scores is None or sm.name not in scores:                                # widen only (module docstring)
            interval_level = max(interval_level, old_i)
            set_levels = [min(max(v, o), interval_level) for v, o in zip(set_levels, old_s)]
        else:                                 # set by the campaign only where its clamps refute the simulated level
            entry["refuted"] = refuted(sc, old_i, old_s, coverage)
            if not entry["refuted"]["interval"]:
                interval_level = old_i
            if not entry["refuted"]["sets"]:
                set_levels = old_s
            set_levels = [min(v, interval_level) for v in set_levels]
        sm.calibration = PredictiveCalibration.from_levels(coverage, interval_level, set_levels)
        n_inside = int(np.sum((sc.torque > TORQUE_RANGE_NM[0]) & (sc.torque < TORQUE_RANGE_NM[1])))
        entry.update(new=sm.manifest_entry(), thin_classes=thin, set_coverage="marginal" if thin else "per class",
                     interval_clamps=n_inside, bounds=finite_sample_bounds(n_inside, coverage),
                     spread=coverage_spread(n_inside, coverage))
        out["sets"][sm.name] = entry
    return out
