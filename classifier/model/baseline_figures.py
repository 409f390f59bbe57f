"""Figures of the baseline model's answers on paired rows: the loosened decision, the preload lost, false
alarms and detections, the torque now and its severity sets, the trivial baselines, and issue 17's targets.

:func:`baseline_metrics` computes them from the answers of
:meth:`classifier.model.baseline.BaselineModel.predict` (or :meth:`~classifier.model.baseline.BaselineModel.
oof_answer`); :func:`headline` picks the figures a report compares; :func:`summary_line` and
:func:`markdown_table` write them.

Example
-------
>>> TARGETS["loss_mae_nm"], TARGETS["false_alarm_rate"]
(1.0, 0.02)
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..generate.pairs import LOOSENED_BELOW_NM
from ..severity import severity_index
from .evaluate import binary_metrics, set_metrics, severity_metrics, torque_metrics

#: issue 17's targets: loosened (tight -> below 7.5 N m) balanced accuracy >= 0.97, preload-loss MAE
#: <= 1 N m, false alarms on unchanged clamps re-measured <= 2 %
TARGETS = {"loosened_balanced_accuracy": 0.97, "loss_mae_nm": 1.0, "false_alarm_rate": 0.02}


def _loss_by_size(loss: np.ndarray, pred: np.ndarray) -> dict:
    """Preload-loss MAE (N m) by the true loss: none, < 2, 2-5, >= 5 N m (the law is nearly flat below
    ~5 N m: large losses look alike)."""
    return {name: float(np.mean(np.abs(pred[sel] - loss[sel]))) if sel.any() else None
            for name, sel in (("0", loss == 0), ("0-2", (loss > 0) & (loss < 2)),
                              ("2-5", (loss >= 2) & (loss < 5)), (">=5", loss >= 5))}


def _detection(change: np.ndarray, tau: np.ndarray, frac: np.ndarray, unchanged: np.ndarray) -> dict:
    """False alarms, detection by loss fraction, and the detector as a test of loosened against unchanged."""
    detect = {f">{int(100 * lo)}%": float(np.mean(change[(frac > lo) & ~unchanged]))
              if np.any((frac > lo) & ~unchanged) else None for lo in (0.0, 0.1, 0.2, 0.3, 0.5)}
    loosened = tau < LOOSENED_BELOW_NM
    both = unchanged.any() and loosened.any()
    return {"false_alarm_rate": float(np.mean(change[unchanged])) if unchanged.any() else None,
            "detection_rate_by_loss": detect,
            "detection_rate_loosened": float(np.mean(change[loosened])) if loosened.any() else None,
            "change_balanced_accuracy_loosened_vs_unchanged":
                float((np.mean(change[loosened]) + np.mean(~change[unchanged])) / 2) if both else None}


def baseline_metrics(frame: pd.DataFrame, answer: dict, prior_loosened: float, train_loss=None) -> dict:
    """Every figure of answers ``answer`` (from :meth:`BaselineModel.predict`) on paired rows ``frame``:
    the loosened decision, the preload lost (N m), false alarms and detections, the torque now, the sets,
    and the trivial baselines (the constant median loss of ``train_loss``, default the rows' own)."""
    keep = answer["complete"] if "complete" in answer else np.ones(len(frame), bool)
    f = frame[keep]
    a = {k: v[keep] for k, v in answer.items() if k != "complete"}
    tau = f["torque_now"].to_numpy(float)
    loss = f["preload_loss"].to_numpy(float)
    unchanged = f["unchanged"].to_numpy(int).astype(bool)
    rank = severity_index(tau)
    lm = torque_metrics(loss, a["loss_nm"], a["loss_low_nm"], a["loss_high_nm"])
    med = float(np.median(loss if train_loss is None else np.asarray(train_loss, float)))
    out = {"n": int(len(f)), "n_incomplete": int((~keep).sum()), "n_unchanged": int(unchanged.sum()),
           "loosened": binary_metrics(tau, a["p_loosened"], prior_loosened, LOOSENED_BELOW_NM),
           "loss_mae_nm": lm["torque_mae_nm"], "loss_interval_coverage": lm["interval_coverage"],
           "loss_mae_by_loss_nm": _loss_by_size(loss, a["loss_nm"]),
           "loss_interval_mean_width_nm": lm["interval_mean_width_nm"]}
    out.update(_detection(a["change"], tau, f["loss_fraction"].to_numpy(float), unchanged))
    out.update({
        "torque_now": torque_metrics(tau, a["torque_now_nm"], a["torque_now_low_nm"], a["torque_now_high_nm"]),
        "severity_now": severity_metrics(rank, a["proba"], a["best"]),
        "sets": set_metrics(rank, a["sets"]),
        "baselines": {"loosened_balanced_accuracy_constant": 0.5,
                      "loss_median_nm": med, "loss_mae_constant_median_nm": float(np.mean(np.abs(loss - med))),
                      "never_flag": {"false_alarm_rate": 0.0, "detection_rate": 0.0}},
    })
    return out


#: (key, label, higher is better, target key) of the figures a report compares
HEADLINE = (
    ("loosened_balanced_accuracy", "loosened (now < 7.5 N m) balanced accuracy", True, "loosened_balanced_accuracy"),
    ("loss_mae_nm", "preload-loss MAE (N m)", False, "loss_mae_nm"),
    ("false_alarm_rate", "false alarms, unchanged clamps re-measured", False, "false_alarm_rate"),
    ("detected_changed", "changed clamps flagged", True, None),
    ("detected_over_20", "clamps that lost > 20 % flagged", True, None),
    ("loss_interval_coverage", "90 % preload-loss interval coverage", None, None),
    ("loss_interval_mean_width_nm", "90 % preload-loss interval mean width (N m)", False, None),
    ("torque_now_mae_nm", "torque-now MAE (N m)", False, None),
    ("set_coverage", "90 % severity-now set coverage", None, None),
    ("set_mean_size", "severity-now set mean size (classes)", False, None),
)


def headline(m: dict) -> dict:
    """The :data:`HEADLINE` figures of one :func:`baseline_metrics` result (None where not defined)."""
    d = m.get("detection_rate_by_loss", {})
    return {"loosened_balanced_accuracy": m["loosened"]["balanced_accuracy"], "loss_mae_nm": m.get("loss_mae_nm"),
            "false_alarm_rate": m.get("false_alarm_rate"), "detected_changed": d.get(">0%"),
            "detected_over_20": d.get(">20%"), "loss_interval_coverage": m.get("loss_interval_coverage"),
            "loss_interval_mean_width_nm": m.get("loss_interval_mean_width_nm"),
            "torque_now_mae_nm": m.get("torque_now", {}).get("torque_mae_nm"),
            "set_coverage": m.get("sets", {}).get("set_coverage"),
            "set_mean_size": m.get("sets", {}).get("set_mean_size")}


def meets_targets(h: dict) -> dict:
    """Per target of :data:`TARGETS`: whether the headline figures ``h`` reach it."""
    return {"loosened_balanced_accuracy": h["loosened_balanced_accuracy"] >= TARGETS["loosened_balanced_accuracy"],
            "loss_mae_nm": h["loss_mae_nm"] <= TARGETS["loss_mae_nm"],
            "false_alarm_rate": h["false_alarm_rate"] <= TARGETS["false_alarm_rate"]}


def summary_line(m: dict) -> str:
    """One line of the headline figures of :func:`baseline_metrics`."""
    return (f"loosened BA {m['loosened']['balanced_accuracy']:.3f}, loss MAE {m['loss_mae_nm']:.2f} N m "
            f"(90 % interval covers {m['loss_interval_coverage']:.3f}, {m['loss_interval_mean_width_nm']:.2f} N m), "
            f"false alarms {m['false_alarm_rate']:.3f}, detected {m['detection_rate_by_loss']['>0%']:.3f} of "
            f"changed ({m['detection_rate_by_loss']['>20%']:.3f} of > 20 %), torque-now MAE "
            f"{m['torque_now']['torque_mae_nm']:.2f} N m, set coverage {m['sets']['set_coverage']:.3f}")


def markdown_table(results: dict) -> str:
    """The held-out figures of :func:`classifier.studies.baseline_study.evaluate_views` as a Markdown table,
    targets and baselines beside."""
    rows = ["| view | loosened BA (>= 0.97) | loss MAE N m (<= 1) | loss 90 % int. cover / width | "
            "false alarms (<= 0.02) | detected: changed / >20 % / loosened | detector BA loosened vs unchanged | "
            "torque-now MAE | set cover / size |",
            "|---|---|---|---|---|---|---|---|---|"]
    for v, r in results.items():
        m = r["test"]
        d = m["detection_rate_by_loss"]
        rows.append(f"| {v} | {m['loosened']['balanced_accuracy']:.3f} | {m['loss_mae_nm']:.2f} | "
                    f"{m['loss_interval_coverage']:.3f} / {m['loss_interval_mean_width_nm']:.2f} | "
                    f"{m['false_alarm_rate']:.3f} | {d['>0%']:.3f} / {d['>20%']:.3f} / "
                    f"{m['detection_rate_loosened']:.3f} | {m['change_balanced_accuracy_loosened_vs_unchanged']:.3f} | "
                    f"{m['torque_now']['torque_mae_nm']:.2f} | "
                    f"{m['sets']['set_coverage']:.3f} / {m['sets']['set_mean_size']:.2f} |")
    b = next(iter(results.values()))["test"]["baselines"]
    rows.append(f"| trivial | 0.500 (constant) | {b['loss_mae_constant_median_nm']:.2f} (median "
                f"{b['loss_median_nm']:.2f}) | - | 0.000 (never flag) | 0 / 0 / 0 | 0.500 | - | - |")
    return "\n".join(rows)
