"""Metrics of severity probabilities and torque intervals, and evaluation of a model on held-out files.

Example
-------
>>> import numpy as np
>>> m = severity_metrics(np.array([0, 1, 2, 2]), np.eye(3)[[0, 1, 2, 1]])
>>> m["balanced_accuracy"], m["ordinal_mae"]
(0.8333333333333334, 0.25)
"""
from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.metrics import balanced_accuracy_score, confusion_matrix, log_loss, precision_recall_fscore_support

from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_index


def severity_metrics(true_rank: np.ndarray, proba: np.ndarray, pred: np.ndarray | None = None) -> dict:
    """Balanced accuracy, accuracy, per-class precision/recall, ordinal MAE (ranks), log loss, confusion.

    true_rank : (n,) ranks 0..2; proba : (n, 3) class probabilities (SEVERITIES order); pred : the decided
    ranks (default: the most probable class).
    """
    true_rank = np.asarray(true_rank, dtype=int)
    proba = np.asarray(proba, dtype=float)
    pred = np.argmax(proba, axis=1) if pred is None else np.asarray(pred, dtype=int)
    labels = list(range(len(SEVERITIES)))
    prec, rec, _, support = precision_recall_fscore_support(true_rank, pred, labels=labels, zero_division=0)
    return {
        "n": int(len(true_rank)),
        "balanced_accuracy": float(balanced_accuracy_score(true_rank, pred)),
        "accuracy": float(np.mean(pred == true_rank)),
        "precision": {s: float(p) for s, p in zip(SEVERITIES, prec)},
        "recall": {s: float(r) for s, r in zip(SEVERITIES, rec)},
        "support": {s: int(n) for s, n in zip(SEVERITIES, support)},
        "ordinal_mae": float(np.mean(np.abs(pred - true_rank))),
        "log_loss": float(log_loss(true_rank, np.clip(proba, 1e-12, 1), labels=labels)),
        "confusion": confusion_matrix(true_rank, pred, labels=labels).tolist(),
    }


def torque_metrics(true_nm, pred_nm, low_nm, high_nm) -> dict:
    """Torque MAE (N m), RMSE, interval coverage and mean width (N m)."""
    t, p, lo, hi = (np.asarray(a, dtype=float) for a in (true_nm, pred_nm, low_nm, high_nm))
    return {
        "torque_mae_nm": float(np.mean(np.abs(p - t))),
        "torque_rmse_nm": float(np.sqrt(np.mean((p - t) ** 2))),
        "interval_coverage": float(np.mean((t >= lo) & (t <= hi))),
        "interval_mean_width_nm": float(np.mean(hi - lo)),
    }


def set_metrics(true_rank, in_set) -> dict:
    """Conformal severity sets: coverage (overall and per true class), mean size, the share of single-class
    sets, and the share of single-class sets that are wrong ("confidently wrong", of all rows).

    true_rank : (n,) ranks 0..2; in_set : (n, 3) booleans, the classes in each row's set.
    """
    r = np.asarray(true_rank, dtype=int)
    m = np.asarray(in_set, dtype=bool)
    hit = m[np.arange(len(r)), r]
    size = m.sum(axis=1)
    single = size == 1
    return {"set_coverage": float(hit.mean()),
            "set_coverage_by_class": {s: float(hit[r == k].mean()) if np.any(r == k) else None
                                      for k, s in enumerate(SEVERITIES)},
            "set_mean_size": float(size.mean()),
            "set_size_fraction": {str(k): float(np.mean(size == k)) for k in (1, 2, 3)},
            "confident_wrong_fraction": float(np.mean(single & ~hit))}


def interval_width_by_class(true_nm, low_nm, high_nm) -> dict:
    """Mean torque-interval width (N m) and coverage per true severity class."""
    t, lo, hi = (np.asarray(a, dtype=float) for a in (true_nm, low_nm, high_nm))
    cls = severity_index(t)
    return {s: {"width_nm": float(np.mean(hi[cls == k] - lo[cls == k])),
                "coverage": float(np.mean((t[cls == k] >= lo[cls == k]) & (t[cls == k] <= hi[cls == k])))}
            for k, s in enumerate(SEVERITIES) if np.any(cls == k)}


def below_decision(p_below, prior_below: float) -> np.ndarray:
    """The balanced decision "below the threshold" from P(below): p / prior > (1 - p) / (1 - prior)
    (the rule that maximises balanced accuracy when the probabilities are calibrated)."""
    p = np.asarray(p_below, dtype=float)
    return p / max(prior_below, 1e-12) > (1 - p) / max(1 - prior_below, 1e-12)


def binary_metrics(true_nm, p_below, prior_below: float, threshold_nm: float) -> dict:
    """The loosened / tight decision (torque below ``threshold_nm`` or not) from P(below): balanced accuracy
    of the rule p / prior (the rule that maximises it), recall of each side."""
    t = np.asarray(true_nm, dtype=float)
    y = t < threshold_nm
    pred = below_decision(p_below, prior_below)
    rec_pos = float(np.mean(pred[y])) if y.any() else float("nan")
    rec_neg = float(np.mean(~pred[~y])) if (~y).any() else float("nan")
    return {"threshold_nm": threshold_nm, "balanced_accuracy": float(np.nanmean([rec_pos, rec_neg])),
            "recall_loosened": rec_pos, "recall_tight": rec_neg}


def trivial_baselines(true_rank, true_nm, train_rank=None, train_nm=None) -> dict:
    """What no model at all reaches: always the majority class (accuracy, balanced accuracy 1/3), and the
    constant median torque (MAE). Majority and median come from the training rows when given."""
    r = np.asarray(true_rank, dtype=int)
    t = np.asarray(true_nm, dtype=float)
    ref_r = r if train_rank is None else np.asarray(train_rank, dtype=int)
    ref_t = t if train_nm is None else np.asarray(train_nm, dtype=float)
    major = int(np.argmax(np.bincount(ref_r, minlength=len(SEVERITIES))))
    med = float(np.median(ref_t))
    return {"majority_class": SEVERITIES[major], "majority_accuracy": float(np.mean(r == major)),
            "majority_balanced_accuracy": 1.0 / len(SEVERITIES), "median_torque_nm": med,
            "median_torque_mae_nm": float(np.mean(np.abs(t - med)))}


def prediction_metrics(true_rank, true_nm, frame, prior_loosened: float) -> dict:
    """Every held-out figure of a prediction frame (:meth:`TrainedModel.predict_frame` columns)."""
    proba = frame[[f"p_{s}" for s in SEVERITIES]].to_numpy(dtype=float)
    best = frame["best_guess"].map({s: i for i, s in enumerate(SEVERITIES)}).fillna(0).to_numpy(dtype=int)
    m = severity_metrics(true_rank, np.nan_to_num(proba, nan=1 / 3), best)
    m.update(torque_metrics(true_nm, frame["torque_nm"], frame["torque_low_nm"], frame["torque_high_nm"]))
    m["interval_by_class"] = interval_width_by_class(true_nm, frame["torque_low_nm"], frame["torque_high_nm"])
    m.update(set_metrics(true_rank, frame[[f"in_set_{s}" for s in SEVERITIES]].to_numpy(dtype=bool)))
    m["loosened"] = binary_metrics(true_nm, frame["p_loosened"], prior_loosened, SEVERITY_THRESHOLDS_NM[1])
    return m


def evaluate_model(model, dataset) -> tuple[dict, pd.DataFrame]:
    """Metrics of ``model`` (a TrainedModel) on a :class:`~classifier.model.dataset.Dataset` (held out).

    Returns (metrics, per-row frame with true and predicted values). Out-of-domain rows count against the
    model in the severity metrics (their best guess is scored) and are also reported separately.
    """
    frame = model.predict_frame(dataset.frame)
    prior = float(model.set_models[0].class_prior[:2].sum())
    metrics = prediction_metrics(dataset.rank, dataset.torque, frame, prior)
    metrics["baselines"] = trivial_baselines(dataset.rank, dataset.torque)
    metrics["ood_fraction"] = float(frame["ood"].mean())
    metrics["feature_sets_used"] = frame["feature_set"].value_counts().to_dict()
    frame.insert(0, "true_torque_nm", dataset.torque)
    frame.insert(1, "true_severity", dataset.frame["severity"].to_numpy())
    return metrics, frame
