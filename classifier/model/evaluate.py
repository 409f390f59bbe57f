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

from .dataset import SEVERITIES


def severity_metrics(true_rank: np.ndarray, proba: np.ndarray) -> dict:
    """Balanced accuracy, accuracy, per-class precision/recall, ordinal MAE (ranks), log loss, confusion.

    true_rank : (n,) ranks 0..2; proba : (n, 3) class probabilities (SEVERITIES order).
    """
    true_rank = np.asarray(true_rank, dtype=int)
    proba = np.asarray(proba, dtype=float)
    pred = np.argmax(proba, axis=1)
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


def evaluate_model(model, dataset) -> tuple[dict, pd.DataFrame]:
    """Metrics of ``model`` (a TrainedModel) on a :class:`~classifier.model.dataset.Dataset` (held out).

    Returns (metrics, per-row frame with true and predicted values). Out-of-domain rows count against the
    model in the severity metrics (their best guess is scored) and are also reported separately.
    """
    frame = model.predict_frame(dataset.frame)
    proba = frame[[f"p_{s}" for s in SEVERITIES]].to_numpy()
    ranks = dataset.rank
    metrics = severity_metrics(ranks, proba)
    metrics.update(torque_metrics(dataset.torque, frame["torque_nm"], frame["torque_low_nm"],
                                  frame["torque_high_nm"]))
    metrics["ood_fraction"] = float(frame["ood"].mean())
    metrics["feature_sets_used"] = frame["feature_set"].value_counts().to_dict()
    frame.insert(0, "true_torque_nm", dataset.torque)
    frame.insert(1, "true_severity", dataset.frame["severity"].to_numpy())
    return metrics, frame
