"""The ceiling: the best any model can do given a simulated assembly's true drawn parameters.

Under base excitation only the per-unit-mass parameters k/m, c/m, b/m, F_c/m are observable. Given them,
the Bayes posterior over torque under the generator's own model (:mod:`classifier.physics.torque_posterior`)
gives the best possible answers:

- 3-class severity: the rule that maximises *balanced* accuracy is argmax_c p(c | x) / prior(c);
- "torque below T" (the loosened / tight decision at T): p(below | x) / prior(below) vs the same for above;
- the torque: the posterior median minimises the mean absolute error; its equal-tailed interval is the
  calibrated one.

:func:`ceiling_from_parameters` returns these figures on a frame of assemblies (a held-out set), beside the
trivial baselines on the same frame. The dict's keys are documented in :data:`CEILING_KEYS` (T is written
with ``:g``, e.g. ``below_7.5_balanced_accuracy``).

Example
-------
>>> from classifier.model.ceiling import ceiling_from_parameters            # doctest: +SKIP
>>> c = ceiling_from_parameters(heldout_frame)                             # doctest: +SKIP
>>> c["balanced_accuracy"], c["below_7.5_balanced_accuracy"], c["torque_mae_nm"]   # doctest: +SKIP
(0.53..., 0.77..., 1.9...)
"""
from __future__ import annotations

import math

import numpy as np
from scipy.stats import rankdata

from ..severity import SEVERITIES, severity_index
from ..physics.torque_posterior import TorquePosterior, observation
from .errors import DatasetError

__all__ = ["CEILING_KEYS", "DECISION_THRESHOLDS_NM", "ceiling_from_parameters", "ceiling_from_posterior",
           "balanced_accuracy", "frame_observation"]

#: N m, thresholds of the "torque below T" decisions reported (the 3-class boundaries 3 and 7.5 included).
DECISION_THRESHOLDS_NM = (3.0, 5.0, 7.5, 9.0, 11.0)

#: key -> meaning (``{T}`` for each of DECISION_THRESHOLDS_NM).
CEILING_KEYS = {
    "n": "rows used",
    "label": "1.0 = installation torque, 2.0 = remaining preload as the torque at the nominal nut factor",
    "balanced_accuracy": "3-class balanced accuracy of the Bayes rule argmax p(c|x)/prior(c)",
    "balanced_accuracy_se": "its standard error (binomial, per class)",
    "accuracy": "plain 3-class accuracy of the same rule",
    "recall_severe": "recall of severe (same rule); also recall_loose, recall_tight",
    "below_{T}_balanced_accuracy": "balanced accuracy of the Bayes rule for 'torque < T N m'",
    "below_{T}_balanced_accuracy_se": "its standard error",
    "below_{T}_auc": "ROC AUC of p(torque < T | x)",
    "torque_mae_nm": "mean absolute error of the posterior median, N m",
    "torque_mae_se_nm": "its standard error, N m",
    "interval_level": "level of the equal-tailed interval",
    "interval_coverage": "fraction of rows whose label lies in the interval",
    "interval_mean_width_nm": "mean width of the interval, N m",
    "baseline_majority_accuracy": "plain accuracy of always answering the frame's most frequent class",
    "baseline_majority_balanced_accuracy": "its balanced accuracy (1/3 when all three classes occur)",
    "baseline_median_mae_nm": "MAE of always answering the frame's median label, N m",
    "baseline_below_{T}_balanced_accuracy": "0.5: a constant answer to 'torque < T'",
}


def balanced_accuracy(truth: np.ndarray, pred: np.ndarray, n_classes: int) -> tuple[float, float, np.ndarray]:
    """(balanced accuracy, its standard error, per-class recalls) over the classes present in ``truth``."""
    rec, var = [], []
    for c in range(n_classes):
        sel = truth == c
        if sel.any():
            r = float(np.mean(pred[sel] == c))
            rec.append(r)
            var.append(r * (1 - r) / sel.sum())
    rec_a = np.array(rec)
    return float(rec_a.mean()), float(math.sqrt(sum(var)) / len(rec)), rec_a


def _auc(score: np.ndarray, positive: np.ndarray) -> float:

    n1, n0 = int(positive.sum()), int((~positive).sum())
    if n1 == 0 or n0 == 0:
        return math.nan
    r = rankdata(score)
    return float((r[positive].sum() - n1 * (n1 + 1) / 2) / (n1 * n0))


def frame_observation(frame) -> np.ndarray:
    """Log per-unit-mass observation (n, 4) of a frame's true parameters (columns m, k, c, b, F_c)."""

    missing = [c for c in ("m", "k", "c", "b", "F_c") if c not in frame]
    if missing:
        raise DatasetError(f"ceiling: the frame lacks the drawn-parameter column(s) {', '.join(missing)} "
                         "(the generator writes m, k, c, b, F_c)")
    return observation(*(np.asarray(frame[c], dtype=float) for c in ("m", "k", "c", "b", "F_c")))


def _labels(frame, label: str, k_nominal) -> np.ndarray:
    tcol = "torque" if "torque" in frame else ("torque_nm" if "torque_nm" in frame else None)
    if tcol is None:
        raise DatasetError("ceiling: the frame has no torque column (torque or torque_nm, N m)")
    tau = np.asarray(frame[tcol], dtype=float)
    if label == "torque":
        return tau
    if "nut_factor" not in frame or k_nominal is None:
        raise DatasetError("ceiling: label 'preload' needs the frame's nut_factor column and a law with a nut factor")
    return tau * k_nominal / np.asarray(frame["nut_factor"], dtype=float)


def ceiling_from_posterior(result, truth: np.ndarray, prior_classes: np.ndarray, prior_cdf,
                           level: float = 0.9, thresholds=DECISION_THRESHOLDS_NM) -> dict:
    """The figures of :data:`CEILING_KEYS` from a :class:`PosteriorResult` and the true labels (N m).

    prior_classes : (3,) prior class probabilities; prior_cdf : T -> prior P(label < T)."""

    truth = np.asarray(truth, dtype=float)
    out: dict = {"n": float(truth.size)}
    cls = severity_index(truth)
    P = result.class_probabilities()
    pred = np.argmax(P / np.asarray(prior_classes)[None], axis=1)
    ba, se, rec = balanced_accuracy(cls, pred, 3)
    out.update(balanced_accuracy=ba, balanced_accuracy_se=se, accuracy=float(np.mean(pred == cls)))
    for name, c in zip(SEVERITIES, range(len(SEVERITIES))):
        sel = cls == c
        out[f"recall_{name}"] = float(np.mean(pred[sel] == c)) if sel.any() else math.nan
    for T in thresholds:
        p_below = result.cdf(T)
        q = prior_cdf(T)
        below_pred = p_below / max(q, 1e-300) > (1 - p_below) / max(1 - q, 1e-300)
        below = truth < T
        b, bse, _ = balanced_accuracy(below.astype(int), below_pred.astype(int), 2)
        out[f"below_{T:g}_balanced_accuracy"] = b
        out[f"below_{T:g}_balanced_accuracy_se"] = bse
        out[f"below_{T:g}_auc"] = _auc(p_below, below)
        out[f"baseline_below_{T:g}_balanced_accuracy"] = 0.5
    med = result.median()
    err = np.abs(med - truth)
    out["torque_mae_nm"] = float(err.mean())
    out["torque_mae_se_nm"] = float(err.std(ddof=1) / math.sqrt(err.size)) if err.size > 1 else math.nan
    iv = result.interval(level)
    out["interval_level"] = float(level)
    out["interval_coverage"] = float(np.mean((iv[:, 0] <= truth) & (truth <= iv[:, 1])))
    out["interval_mean_width_nm"] = float(np.mean(iv[:, 1] - iv[:, 0]))
    counts = np.bincount(cls, minlength=3)
    out["baseline_majority_accuracy"] = float(counts.max() / counts.sum())
    out["baseline_majority_balanced_accuracy"] = float(1.0 / np.count_nonzero(counts))
    out["baseline_median_mae_nm"] = float(np.mean(np.abs(truth - np.median(truth))))
    return out


def ceiling_from_parameters(frame, posterior=None, spec=None, law=None, label: str = "torque",
                            level: float = 0.9, thresholds=DECISION_THRESHOLDS_NM) -> dict:
    """Bayes-optimal figures on a frame of simulated assemblies with their true drawn parameters.

    Parameters
    ----------
    frame : rows with columns m (kg), k (N/m), c (N s/m), b (N/m^3), F_c (N) and torque (or torque_nm, N m);
        nut_factor (-) for ``label="preload"``. Rows whose parameters cannot be logged are dropped (counted
        in ``n``).
    posterior : a :class:`classifier.physics.torque_posterior.TorquePosterior` (its prior, scatter, law and
        label are used); else one is made from ``spec`` (a generator Spec) or, without one, the default
        model (log-uniform 0.5-12 N m, the law's scatter), with ``law`` and ``label``.
    level : level of the torque interval. thresholds : N m of the "torque below T" decisions.

    Returns
    -------
    dict of floats, keys :data:`CEILING_KEYS`.
    """

    if posterior is None:
        posterior = TorquePosterior.from_spec(spec, law=law, label=label) if spec is not None \
            else TorquePosterior(law=law, label=label)
    y = frame_observation(frame)
    truth = _labels(frame, posterior.label, posterior.k_nominal)
    ok = np.isfinite(y).all(axis=1) & np.isfinite(truth)
    if not ok.any():
        raise DatasetError("ceiling: no row with finite, loggable parameters (b < 0, F_c > 0, k, c, m > 0)")
    res = posterior.posterior(y[ok], misfit=False)
    out = ceiling_from_posterior(res, truth[ok], posterior.prior_class_probabilities(), posterior.prior_cdf,
                                 level, thresholds)
    out["label"] = 1.0 if posterior.label == "torque" else 2.0
    return out
