"""The protocol study's figures of one candidate: the single-session model and the baseline model, each
beside its ceilings, with the per-row answers kept for the bootstrap.

Nothing is re-implemented here: the single-session model is :func:`classifier.model.train.train` (every
feature set the data support, the default families), its figures and ceilings are
:func:`classifier.model.against_ceiling.compare` (noise-free features, Bayes on the true parameters); the
baseline model is :class:`classifier.model.baseline.BaselineModel` (families :data:`PAIR_FAMILIES`) per view
(``measured``; the ceilings ``noise_free`` and ``true_parameters``) with :func:`classifier.model.baseline.baseline_metrics`.

The per-row answers (:class:`SingleRows`, :class:`PairRows`) carry each row's assembly id (the same across
candidates: the study's files of every candidate share their seeds), so :mod:`.protocol_study_stats` can
bootstrap a figure and the paired difference between two candidates on the same clamps.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import pandas as pd

from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM
from ..model.against_ceiling import compare
from ..model.baseline import BaselineModel
from ..model.baseline_data import view_matrix
from ..model.baseline_figures import baseline_metrics
from ..model.dataset import load_dataset
from ..model.evaluate import binary_metrics, evaluate_model
from ..model.train import train

#: the baseline views evaluated: the usable model and its two ceilings
PAIR_VIEWS = ("measured", "noise_free", "true_parameters")
#: torque-distribution families the baseline model compares in the study (the single-session model's
#: defaults; hist_gb, ~10x slower, is left out to keep the study within half an hour on two cores)
PAIR_FAMILIES = ("logistic", "knn")
#: N m, the loosened / tight threshold: the tight class's lower edge, as the severity vocabulary defines it
LOOSENED_NM = SEVERITY_THRESHOLDS_NM[1]


@dataclass
class SingleRows:
    """Per test row of the single-session model: assembly id, true rank and torque (N m), decided rank,
    P(torque < 7.5 N m), median torque (N m); ``prior`` is the training P(loosened) of the decision rule."""

    ids: np.ndarray
    rank: np.ndarray
    torque: np.ndarray
    best: np.ndarray
    p_loosened: np.ndarray
    torque_pred: np.ndarray
    prior: float

    def figures(self, idx: np.ndarray | None = None) -> dict:
        """3-class balanced accuracy, loosened BA, torque MAE (N m) on rows ``idx`` (default all)."""
        i = slice(None) if idx is None else idx
        r, b = self.rank[i], self.best[i]
        recalls = [np.mean(b[r == k] == k) for k in range(len(SEVERITIES)) if np.any(r == k)]
        loose = binary_metrics(self.torque[i], self.p_loosened[i], self.prior, LOOSENED_NM)["balanced_accuracy"]
        return {"balanced_accuracy": float(np.mean(recalls)), "loosened_balanced_accuracy": float(loose),
                "torque_mae_nm": float(np.mean(np.abs(self.torque_pred[i] - self.torque[i])))}


@dataclass
class PairRows:
    """Per test pair of the baseline model (rows with every input): pair id, torque now (N m), preload lost
    (N m), unchanged, P(loosened), predicted loss (N m), flagged as changed; ``prior`` as in SingleRows."""

    ids: np.ndarray
    torque_now: np.ndarray
    loss: np.ndarray
    unchanged: np.ndarray
    p_loosened: np.ndarray
    loss_pred: np.ndarray
    change: np.ndarray
    prior: float

    def figures(self, idx: np.ndarray | None = None) -> dict:
        """Loosened BA, preload-loss MAE (N m), false-alarm rate (unchanged pairs flagged) on rows ``idx``."""
        i = slice(None) if idx is None else idx
        loose = binary_metrics(self.torque_now[i], self.p_loosened[i], self.prior, LOOSENED_NM)
        u = self.unchanged[i]
        fa = float(np.mean(self.change[i][u])) if np.any(u) else float("nan")
        return {"loosened_balanced_accuracy": float(loose["balanced_accuracy"]),
                "loss_mae_nm": float(np.mean(np.abs(self.loss_pred[i] - self.loss[i]))), "false_alarm_rate": fa}


def _figures_of_compare(rows: dict) -> dict:
    out = {}
    for key in ("balanced_accuracy", "loosened_balanced_accuracy", "torque_mae_nm"):
        out[key] = {k: rows[key][k] for k in ("model", "noise_free", "parameters", "baseline")}
    return out


def evaluate_single(train_path, test_path, log: Callable[[str], None] | None = None) -> tuple[dict, SingleRows]:
    """Train the single-session model on ``train_path``, test it on ``test_path``: (figures, rows).

    figures : {figure: {model, noise_free, parameters, baseline}} for balanced_accuracy,
    loosened_balanced_accuracy, torque_mae_nm, plus n_test, dropped (rows not ok, by status) and
    feature_sets_used (test rows per feature set)."""
    tr, te = load_dataset(train_path), load_dataset(test_path)
    model = train(data=tr, keep_oof=False, log=log)
    held, frame = evaluate_model(model, te)
    fig = _figures_of_compare(compare(model, tr, te, held_out=held))
    fig["n_test"] = int(len(te.frame))
    fig["dropped"] = {"train": tr.dropped, "test": te.dropped}
    fig["feature_sets_used"] = held["feature_sets_used"]
    rank_of = {s: i for i, s in enumerate(SEVERITIES)}
    rows = SingleRows(ids=te.frame["group"].to_numpy(str), rank=np.asarray(te.rank, int),
                      torque=np.asarray(te.torque, float),
                      best=frame["best_guess"].map(rank_of).fillna(0).to_numpy(int),
                      p_loosened=frame["p_loosened"].to_numpy(float), torque_pred=frame["torque_nm"].to_numpy(float),
                      prior=float(model.set_models[0].class_prior[:2].sum()))
    return fig, rows


def _ok(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["status"].eq("ok").to_numpy()].reset_index(drop=True)


def _pair_view(train: pd.DataFrame, test: pd.DataFrame, view: str, log) -> tuple[dict, PairRows]:
    m = BaselineModel(view=view, families=PAIR_FAMILIES).fit(train, log=log)
    tr = train[np.all(np.isfinite(view_matrix(train, view)), axis=1)]
    answer = m.answer(test)
    met = baseline_metrics(test, answer, m.prior_loosened_, tr["preload_loss"].to_numpy(float))
    keep = answer["complete"]
    t = test[keep]
    rows = PairRows(ids=t["sample"].to_numpy(int), torque_now=t["torque_now"].to_numpy(float),
                    loss=t["preload_loss"].to_numpy(float), unchanged=t["unchanged"].to_numpy(int).astype(bool),
                    p_loosened=answer["p_loosened"][keep], loss_pred=answer["loss_nm"][keep],
                    change=answer["change"][keep].astype(bool), prior=m.prior_loosened_)
    return met, rows


def evaluate_pairs(train_path, test_path, views=PAIR_VIEWS,
                   log: Callable[[str], None] | None = None) -> tuple[dict, dict[str, PairRows]]:
    """The baseline model of every view trained on ``train_path`` (paired), tested on ``test_path``.

    Returns (figures, rows per view); figures: {view: {loosened_balanced_accuracy, loss_mae_nm,
    false_alarm_rate, detection_rate_loosened, n}} and ``dropped`` (pairs not ok in train / test) and the
    trivial baseline's loss MAE (``loss_mae_constant_median_nm``)."""
    tr_all, te_all = pd.read_parquet(train_path), pd.read_parquet(test_path)
    tr, te = _ok(tr_all), _ok(te_all)
    fig: dict = {"dropped": {"train": int(len(tr_all) - len(tr)), "test": int(len(te_all) - len(te))}}
    rows = {}
    for v in views:
        met, rows[v] = _pair_view(tr, te, v, log)
        fig[v] = {"loosened_balanced_accuracy": met["loosened"]["balanced_accuracy"],
                  "loss_mae_nm": met["loss_mae_nm"], "false_alarm_rate": met["false_alarm_rate"],
                  "detection_rate_loosened": met["detection_rate_loosened"], "n": met["n"]}
        fig["loss_mae_constant_median_nm"] = met["baselines"]["loss_mae_constant_median_nm"]
    return fig, rows
