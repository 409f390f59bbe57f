"""The baseline-referenced model: today's torque from a clamp measured against its own installation session.

Trained on paired rows (``clamp generate`` with a ``[pairs]`` spec, :mod:`classifier.generate.pairs`). From
the pair's inputs (the changes between the sessions, :data:`~classifier.generate.pairs.PAIR_FEATURES`, and
the baseline session's own features) it gives

* the torque now as ONE distribution (:class:`~classifier.model.torque_model.TorqueBinClassifier`, the
  family chosen by grouped-CV ranked probability score as in :mod:`classifier.model.train`), hence the
  severity now as a conformal set, P(loosened) = P(torque now < 7.5 N m), the median and a conformal
  interval (:class:`~classifier.model.predictive.PredictiveCalibration`);
* the preload lost (N m of torque at the installation's nut factor) with a conformalised quantile
  regression interval (Romano, Patterson & Candes 2019: quantile gradient boosting at (1 -+ coverage) / 2,
  widened by the conformal quantile of the out-of-fold scores);
* a change detector: the statistic is the predicted median loss (``detector="loss"``, default) or the
  log-odds of a gradient-boosting classifier of changed / unchanged pairs (``"classifier"``); its threshold
  is the split-conformal ``1 - false_alarm`` quantile of the out-of-fold statistic of the UNCHANGED training
  pairs, so that an unchanged clamp re-measured is flagged with probability <= ``false_alarm`` (2 %, in
  expectation over training sets; the refitted model is assumed to behave like the fold models).

Views (:data:`VIEWS`) are the same pipeline on other inputs: ``measured`` (the model), ``noise_free``
(features of the curves before sensor gain and noise: the ceiling of the measurement), ``true_parameters``
(the drawn parameters of both sessions: the ceiling of the physics), ``current_only`` (today's session
alone, no baseline: what the baseline adds). Each view with the suffix ``+install`` also knows the
installation torque (the torque-wrench setting, recorded when the clamp was fitted).

Example
-------
>>> model = BaselineModel().fit(pd.read_parquet("out/pairs.parquet"))            # doctest: +SKIP
>>> out = model.predict(pd.read_parquet("out/pairs_heldout.parquet"))             # doctest: +SKIP
>>> out["torque_now_nm"][:3], out["loss_low_nm"][:3], out["change"][:3]           # doctest: +SKIP
"""
from __future__ import annotations

import math
import time
from typing import Callable, Sequence

import numpy as np
import pandas as pd
from sklearn.ensemble import HistGradientBoostingRegressor
from sklearn.model_selection import GroupKFold

from ..features import FEATURE_SETS
from ..generate.pairs import LOOSENED_BELOW_NM, PAIR_FEATURE_NAMES
from ..severity import SEVERITY_THRESHOLDS_NM
from .ood import DomainGuard
from .evaluate import binary_metrics, set_metrics, severity_metrics, torque_metrics
from .predictive import PredictiveCalibration, TorqueDistribution
from .torque_model import N_BINS, TorqueBinClassifier, choose_family, distribution_families

#: the baseline session's own features the model sees beside the changes (its two-level curve set)
BASELINE_SESSION_FEATURES: list[str] = next(fs for fs in FEATURE_SETS if fs.name == "two_level_curve").features
_PARAMS = ("k", "c", "b", "F_c", "m")


#: suffix of a view that also knows the installation torque (the torque-wrench setting, recorded at
#: installation): its input ``log_torque_install`` = ln(torque_install / 1 N m)
KNOWN_INSTALL = "+install"


def _split(view: str) -> tuple[str, bool]:
    return (view[:-len(KNOWN_INSTALL)], True) if view.endswith(KNOWN_INSTALL) else (view, False)


def view_columns(view: str) -> list[str]:
    """Input columns of a view (see the module docstring); ``true_parameters`` columns are derived by
    :func:`view_matrix`. A view ending in ``+install`` also has ``log_torque_install``."""
    base, known = _split(view)
    if known:
        return view_columns(base) + ["log_torque_install"]
    if view == "measured":
        return PAIR_FEATURE_NAMES + [f"a_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "noise_free":
        return [f"clean_{n}" for n in PAIR_FEATURE_NAMES] + [f"a_clean_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "current_only":
        return [f"b_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "true_parameters":
        return [f"log_ratio_{p}" for p in _PARAMS] + [f"a_log_{p}" for p in _PARAMS]
    raise ValueError(f"unknown view {view!r}; known: {', '.join(VIEWS)}")


VIEWS = ("measured", "noise_free", "true_parameters", "current_only")


def view_matrix(frame: pd.DataFrame, view: str) -> np.ndarray:
    """(n, p) inputs of ``view`` from a paired frame; NaN where a feature is missing."""
    base, known = _split(view)
    if known:
        if "torque_install" not in frame:
            raise ValueError(f"view {view}: the installation torque (torque_install, N m) is needed")
        return np.column_stack([view_matrix(frame, base), np.log(frame["torque_install"].to_numpy(float))])
    if view == "true_parameters":
        cols = []
        for p in _PARAMS:
            cols.append(np.log(np.abs(frame[f"b_{p}"].to_numpy(float)) / np.abs(frame[f"a_{p}"].to_numpy(float))))
        for p in _PARAMS:
            cols.append(np.log(np.abs(frame[f"a_{p}"].to_numpy(float))))
        return np.column_stack(cols)
    names = view_columns(view)
    missing = [n for n in names if n not in frame]
    if missing:
        raise ValueError(f"the paired data lack column(s) {', '.join(missing[:4])}"
                         f"{'...' if len(missing) > 4 else ''} (made by a [pairs] spec?)")
    return frame[names].to_numpy(dtype=float)


def conformal_quantile(scores, level: float) -> float:
    """The ceil((n + 1) level)-th smallest of ``scores`` (split conformal); +inf when n is too small."""
    s = np.sort(np.asarray(scores, dtype=float))
    k = int(math.ceil((len(s) + 1) * level)) - 1
    return float("inf") if k >= len(s) else float(s[max(k, 0)])


def _change_classifier(random_state: int):
    from sklearn.ensemble import HistGradientBoostingClassifier

    return HistGradientBoostingClassifier(max_iter=100, learning_rate=0.1, max_leaf_nodes=15, min_samples_leaf=30,
                                          random_state=random_state)


#: change detectors: "loss" (statistic: the predicted median preload loss, N m) or "classifier" (the
#: log-odds of a gradient-boosting classifier of changed / unchanged pairs)
DETECTORS = ("loss", "classifier")


def _quantile_regressor(q: float, random_state: int):
    return HistGradientBoostingRegressor(loss="quantile", quantile=q, max_iter=100, learning_rate=0.1,
                                         max_leaf_nodes=15, min_samples_leaf=30, random_state=random_state)


class BaselineModel:
    """Torque now, preload lost and a change detector from paired sessions (see the module docstring).

    Parameters
    ----------
    view : which inputs (:data:`VIEWS`); ``measured`` for a usable model, the others for ceilings.
    coverage : stated coverage of the torque interval, the severity set and the loss interval (0.9).
    false_alarm : the largest share of unchanged clamps the change detector may flag (0.02).
    families : torque-distribution families to compare (default: all of ``distribution_families``).
    n_splits : GroupKFold folds (grouped by pair) for the family choice and every calibration.
    columns : explicit input columns instead of the view's (then ``view`` is only a name).
    detector : the change detector's statistic (:data:`DETECTORS`); its threshold is calibrated either way.
    """

    def __init__(self, view: str = "measured", coverage: float = 0.9, false_alarm: float = 0.02,
                 families: Sequence[str] | None = None, n_splits: int = 5, random_state: int = 0,
                 columns: Sequence[str] | None = None, detector: str = "loss"):
        if _split(view)[0] not in VIEWS and columns is None:
            raise ValueError(f"unknown view {view!r}; known: {', '.join(VIEWS)}")
        if not 0 < coverage < 1 or not 0 < false_alarm < 1:
            raise ValueError(f"coverage {coverage!r} and false_alarm {false_alarm!r} must be in (0, 1)")
        self.view, self.coverage, self.false_alarm = view, coverage, false_alarm
        self.families, self.n_splits, self.random_state = families, n_splits, random_state
        self.columns = list(columns) if columns is not None else None
        if detector not in DETECTORS:
            raise ValueError(f"unknown detector {detector!r}; known: {', '.join(DETECTORS)}")
        self.detector = detector

    def inputs(self, frame: pd.DataFrame) -> np.ndarray:
        """(n, p) inputs of this model from a paired frame."""
        if self.columns is None:
            return view_matrix(frame, self.view)
        missing = [c for c in self.columns if c not in frame]
        if missing:
            raise ValueError(f"the paired data lack column(s) {', '.join(missing[:4])}")
        return frame[self.columns].to_numpy(dtype=float)

    @property
    def input_names(self) -> list[str]:
        return self.columns if self.columns is not None else view_columns(self.view)

    # ------------------------------------------------------------------ fit
    def fit(self, frame: pd.DataFrame, log: Callable[[str], None] | None = None,
            n_jobs: int = 1) -> "BaselineModel":
        """Fit on a paired frame (rows with status ok and complete inputs; the rest are counted in
        ``dropped_``). ``n_jobs`` caps the estimators' threads (many small fits: threads only cost)."""
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=max(1, n_jobs)):
            return self._fit(frame, log or (lambda s: None))

    def _fit(self, frame: pd.DataFrame, log: Callable[[str], None]) -> "BaselineModel":
        ok = frame["status"].eq("ok").to_numpy() if "status" in frame else np.ones(len(frame), bool)
        X = self.inputs(frame)
        keep = ok & np.all(np.isfinite(X), axis=1)
        self.dropped_ = int(len(frame) - keep.sum())
        X = X[keep]
        f = frame[keep]
        tau = f["torque_now"].to_numpy(float)
        loss = f["preload_loss"].to_numpy(float)
        unchanged = f["unchanged"].to_numpy(int).astype(bool)
        groups = f["sample"].to_numpy()
        if len(X) < 5 * self.n_splits or unchanged.sum() < 2 or (~unchanged).sum() < 2:
            raise ValueError(f"{len(X)} complete pairs ({int(unchanged.sum())} unchanged): the baseline model needs "
                             f"at least {5 * self.n_splits} with both unchanged and changed clamps")
        folds = list(GroupKFold(n_splits=self.n_splits).split(X, tau, groups))
        fams = distribution_families(self.random_state)
        names = list(self.families or fams)
        scores, oof = {}, {}
        for name in names:
            t0 = time.perf_counter()
            proba = np.zeros((len(X), N_BINS))
            for tr, te in folds:
                proba[te] = TorqueBinClassifier(fams[name]).fit(X[tr], tau[tr]).predict_bin_proba(X[te])
            oof[name] = proba
            scores[name] = float(np.mean(TorqueDistribution(proba).crps_log(tau)))
            log(f"  {self.view}: {name}: ranked probability score {scores[name]:.4f} ({time.perf_counter() - t0:.1f} s)")
        self.family_ = choose_family(scores)
        self.family_scores_ = scores
        dist_oof = TorqueDistribution(oof[self.family_])
        self.calibration_ = PredictiveCalibration(self.coverage).fit(dist_oof, tau)
        self.distribution_ = TorqueBinClassifier(fams[self.family_]).fit(X, tau)
        counts = np.bincount(np.searchsorted(SEVERITY_THRESHOLDS_NM, tau, side="right"), minlength=3) + 1.0
        self.class_prior_ = counts / counts.sum()
        self.prior_loosened_ = float(np.mean(tau < LOOSENED_BELOW_NM))
        # the preload lost: conformalised quantile regression
        qs = ((1 - self.coverage) / 2, 0.5, (1 + self.coverage) / 2)
        loss_oof = np.zeros((len(X), 3))
        for tr, te in folds:
            for j, q in enumerate(qs):
                loss_oof[te, j] = _quantile_regressor(q, self.random_state).fit(X[tr], loss[tr]).predict(X[te])
        cqr = np.maximum(loss_oof[:, 0] - loss, loss - loss_oof[:, 2])
        self.loss_widen_nm_ = conformal_quantile(cqr, self.coverage)
        self.loss_models_ = [_quantile_regressor(q, self.random_state).fit(X, loss) for q in qs]
        # the change detector: predicted median loss against the unchanged pairs' out-of-fold values
        if self.detector == "loss":
            stat = loss_oof[:, 1]
            self.change_model_ = None
        else:  # a classifier of changed / unchanged; statistic: its log-odds
            stat = np.zeros(len(X))
            for tr, te in folds:
                stat[te] = _change_classifier(self.random_state).fit(X[tr], ~unchanged[tr]).decision_function(X[te])
            self.change_model_ = _change_classifier(self.random_state).fit(X, ~unchanged)
        self.change_threshold_ = conformal_quantile(stat[unchanged], 1 - self.false_alarm)
        self.oof_change_ = stat
        self.n_ = int(len(X))
        self.n_unchanged_ = int(unchanged.sum())
        self.oof_ = {"torque_bin_proba": oof[self.family_], "loss": loss_oof, "index": f.index.to_numpy()}
        self.guard_ = DomainGuard().fit(X, self.input_names)
        self.cv_ = baseline_metrics(f, self.oof_answer(), self.prior_loosened_)
        log(f"  {self.view}: chose {self.family_}; loss interval widened by {self.loss_widen_nm_:.3f} N m; change "
            f"threshold ({self.detector}) {self.change_threshold_:.3f} from {self.n_unchanged_} unchanged pairs")
        return self

    # ------------------------------------------------------------------ predict
    def _answer(self, dist: TorqueDistribution, loss_q: np.ndarray, stat: np.ndarray) -> dict:
        lo, hi = self.calibration_.interval(dist)
        sets = self.calibration_.sets(dist)
        proba = dist.class_probabilities()
        best = np.argmax(np.where(sets, proba / self.class_prior_, -np.inf), axis=1)
        loss_med = np.maximum(loss_q[:, 1], 0.0)
        loss_lo = np.maximum(loss_q[:, 0] - self.loss_widen_nm_, 0.0)
        loss_hi = np.maximum(loss_q[:, 2] + self.loss_widen_nm_, loss_med)
        return {"torque_now_nm": dist.median(), "torque_now_low_nm": lo, "torque_now_high_nm": hi,
                "proba": proba, "sets": sets, "best": best, "p_loosened": dist.cdf(LOOSENED_BELOW_NM),
                "loss_nm": loss_med, "loss_low_nm": np.minimum(loss_lo, loss_med), "loss_high_nm": loss_hi,
                "change_statistic": stat, "change": stat > self.change_threshold_}

    def predict_matrix(self, X: np.ndarray) -> dict:
        """Answers for inputs X (n, p) of this model's view (all finite): arrays keyed as in :meth:`predict`."""
        X = np.asarray(X, dtype=float)
        loss_q = np.column_stack([m.predict(X) for m in self.loss_models_])
        stat = loss_q[:, 1] if self.change_model_ is None else self.change_model_.decision_function(X)
        return self._answer(self.distribution_.predict_distribution(X), loss_q, stat)

    def predict(self, frame: pd.DataFrame) -> dict:
        """Answers for a paired frame: ``torque_now_nm`` (median) with ``torque_now_low_nm/high_nm`` (conformal
        interval), ``proba`` (n, 3) and ``sets`` (n, 3, SEVERITIES order), ``best`` (rank), ``p_loosened``,
        ``loss_nm`` with ``loss_low_nm/high_nm``, ``change`` (exceeds the repeatability) and
        ``change_statistic`` (the detector's); ``complete`` marks the rows with every input finite (others are NaN)."""
        X = self.inputs(frame)
        complete = np.all(np.isfinite(X), axis=1)
        out = {"complete": complete}
        if complete.any():
            part = self.predict_matrix(X[complete])
            for k, v in part.items():
                full = np.full((len(X),) + v.shape[1:], np.nan if v.dtype.kind == "f" else 0, dtype=v.dtype)
                full[complete] = v
                out[k] = full
        return out

    def oof_answer(self) -> dict:
        """The out-of-fold answers on the training rows (cross-validated figures)."""
        return self._answer(TorqueDistribution(self.oof_["torque_bin_proba"]), self.oof_["loss"], self.oof_change_)


# ---------------------------------------------------------------------- figures
def baseline_metrics(frame: pd.DataFrame, answer: dict, prior_loosened: float, train_loss=None) -> dict:
    """Every figure of answers ``answer`` (from :meth:`BaselineModel.predict`) on paired rows ``frame``:
    the loosened decision, the preload lost, false alarms and detections, the torque now, the sets,
    and the trivial baselines."""
    keep = answer["complete"] if "complete" in answer else np.ones(len(frame), bool)
    f = frame[keep]
    a = {k: v[keep] for k, v in answer.items() if k != "complete"}
    tau = f["torque_now"].to_numpy(float)
    loss = f["preload_loss"].to_numpy(float)
    unchanged = f["unchanged"].to_numpy(int).astype(bool)
    rank = np.searchsorted(SEVERITY_THRESHOLDS_NM, tau, side="right")
    loose = binary_metrics(tau, a["p_loosened"], prior_loosened, LOOSENED_BELOW_NM)
    lm = torque_metrics(loss, a["loss_nm"], a["loss_low_nm"], a["loss_high_nm"])
    frac = f["loss_fraction"].to_numpy(float)
    detect = {f">{int(100 * lo)}%": float(np.mean(a["change"][(frac > lo) & ~unchanged]))
              if np.any((frac > lo) & ~unchanged) else None for lo in (0.0, 0.1, 0.2, 0.3, 0.5)}
    ref = loss if train_loss is None else np.asarray(train_loss, float)
    med = float(np.median(ref))
    out = {
        "n": int(len(f)), "n_incomplete": int((~keep).sum()), "n_unchanged": int(unchanged.sum()),
        "loosened": loose,
        "loss_mae_nm": lm["torque_mae_nm"], "loss_interval_coverage": lm["interval_coverage"],
        # by the true loss (N m): none, < 2, 2-5, >= 5 (the law is nearly flat below ~5 N m: large losses
        # look alike)
        "loss_mae_by_loss_nm": {name: float(np.mean(np.abs(a["loss_nm"][sel] - loss[sel]))) if sel.any() else None
                                for name, sel in (("0", loss == 0), ("0-2", (loss > 0) & (loss < 2)),
                                                  ("2-5", (loss >= 2) & (loss < 5)), (">=5", loss >= 5))},
        "loss_interval_mean_width_nm": lm["interval_mean_width_nm"],
        "false_alarm_rate": float(np.mean(a["change"][unchanged])) if unchanged.any() else None,
        "detection_rate_by_loss": detect,
        "detection_rate_loosened": float(np.mean(a["change"][tau < LOOSENED_BELOW_NM])),
        # the detector as a test of "loosened" (tight -> below 7.5 N m) against "unchanged"
        "change_balanced_accuracy_loosened_vs_unchanged": float(
            (np.mean(a["change"][tau < LOOSENED_BELOW_NM]) + np.mean(~a["change"][unchanged])) / 2)
        if unchanged.any() and np.any(tau < LOOSENED_BELOW_NM) else None,
        "torque_now": torque_metrics(tau, a["torque_now_nm"], a["torque_now_low_nm"], a["torque_now_high_nm"]),
        "severity_now": severity_metrics(rank, a["proba"], a["best"]),
        "sets": set_metrics(rank, a["sets"]),
        "baselines": {"loosened_balanced_accuracy_constant": 0.5,
                      "loss_median_nm": med, "loss_mae_constant_median_nm": float(np.mean(np.abs(loss - med))),
                      "never_flag": {"false_alarm_rate": 0.0, "detection_rate": 0.0}},
    }
    return out


def evaluate_views(train: pd.DataFrame, test: pd.DataFrame, views: Sequence[str] = VIEWS, log=None,
                   **kw) -> dict:
    """Train one :class:`BaselineModel` per view on ``train``; its held-out figures on ``test`` and its
    cross-validated ones. Returns ``{view: {"test": ..., "cv": ..., "family": ..., "threshold_nm": ...}}``."""
    log = log or (lambda s: None)
    out = {}
    for v in views:
        t0 = time.perf_counter()
        m = BaselineModel(view=v, **kw).fit(train, log=log)
        ok = train["status"].eq("ok").to_numpy()
        tr = train[ok & np.all(np.isfinite(view_matrix(train, v)), axis=1)]
        test_ok = test[test["status"].eq("ok").to_numpy()]
        out[v] = {"test": baseline_metrics(test_ok, m.predict(test_ok), m.prior_loosened_,
                                           tr["preload_loss"].to_numpy(float)),
                  "cv": m.cv_,
                  "family": m.family_, "change_threshold": m.change_threshold_, "detector": m.detector,
                  "loss_widen_nm": m.loss_widen_nm_, "dropped_train": m.dropped_,
                  "seconds": round(time.perf_counter() - t0, 1)}
        log(f"{v}: {summary_line(out[v]['test'])}")
    return out


def summary_line(m: dict) -> str:
    """One line of the headline figures of :func:`baseline_metrics`."""
    return (f"loosened BA {m['loosened']['balanced_accuracy']:.3f}, loss MAE {m['loss_mae_nm']:.2f} N m "
            f"(90 % interval covers {m['loss_interval_coverage']:.3f}, {m['loss_interval_mean_width_nm']:.2f} N m), "
            f"false alarms {m['false_alarm_rate']:.3f}, detected {m['detection_rate_by_loss']['>0%']:.3f} of "
            f"changed ({m['detection_rate_by_loss']['>20%']:.3f} of > 20 %), torque-now MAE "
            f"{m['torque_now']['torque_mae_nm']:.2f} N m, set coverage {m['sets']['set_coverage']:.3f}")


TARGETS = {"loosened_balanced_accuracy": 0.97, "loss_mae_nm": 1.0, "false_alarm_rate": 0.02}


def markdown_table(results: dict) -> str:
    """The held-out figures of :func:`evaluate_views` as a Markdown table, targets and baselines beside."""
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


def cv_table(paths: Sequence[str], views: Sequence[str], log=None, **kw) -> str:
    """Cross-validated headline figures of each paired file alone (e.g. specs differing in one assumption),
    one Markdown row per (file, view)."""
    rows = ["| file | view | loosened BA | loss MAE N m | false alarms | detected: changed / >20 % | "
            "detector BA loosened vs unchanged | torque-now MAE N m |", "|---|---|---|---|---|---|---|---|"]
    for p in paths:
        df = pd.read_parquet(p)
        for v in views:
            c = BaselineModel(view=v, **kw).fit(df, log=log).cv_
            d = c["detection_rate_by_loss"]
            rows.append(f"| {p} | {v} | {c['loosened']['balanced_accuracy']:.3f} | {c['loss_mae_nm']:.2f} | "
                        f"{c['false_alarm_rate']:.3f} | {d['>0%']:.3f} / {d['>20%']:.3f} | "
                        f"{c['change_balanced_accuracy_loosened_vs_unchanged']:.3f} | "
                        f"{c['torque_now']['torque_mae_nm']:.2f} |")
            if log:
                log(rows[-1])
    return "\n".join(rows)


def main(argv=None) -> int:
    """``python -m classifier.model.baseline --train A.parquet --test B.parquet [--views ...] [--json OUT]``:
    the held-out figures of every view, as a Markdown table (and JSON); or ``--cv A.parquet B.parquet ...``:
    the cross-validated figures of each file alone (the sensitivity to a spec's assumptions)."""
    import argparse
    import json

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--train", nargs="+")
    ap.add_argument("--test", nargs="+")
    ap.add_argument("--cv", nargs="+", help="paired files, each cross-validated alone")
    ap.add_argument("--views", nargs="+", default=list(VIEWS),
                    choices=list(VIEWS) + [v + KNOWN_INSTALL for v in VIEWS])
    ap.add_argument("--families", nargs="+", default=None)
    ap.add_argument("--detector", default="loss", choices=DETECTORS)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    if args.cv:
        print(cv_table(args.cv, args.views, families=args.families, detector=args.detector))
        return 0
    if not (args.train and args.test):
        ap.error("give --train and --test, or --cv")
    train = pd.concat([pd.read_parquet(p) for p in args.train], ignore_index=True)
    test = pd.concat([pd.read_parquet(p) for p in args.test], ignore_index=True)
    res = evaluate_views(train, test, args.views, log=print, families=args.families, detector=args.detector)
    print(markdown_table(res))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1, default=float)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())


# ---------------------------------------------------------------------- files
BASELINE_FORMAT = "clamp-classifier-baseline-model"
BASELINE_FORMAT_VERSION = 1
_STATE = ("view", "coverage", "false_alarm", "families", "n_splits", "random_state", "columns", "family_",
          "family_scores_", "calibration_", "distribution_", "class_prior_", "prior_loosened_", "loss_widen_nm_",
          "loss_models_", "detector", "change_model_", "change_threshold_", "n_", "n_unchanged_", "guard_", "dropped_")


def save_baseline_model(model: BaselineModel, path, info: dict | None = None):
    """Write a fitted :class:`BaselineModel` to ``path``: a zip of ``manifest.json`` (format, payload SHA-256,
    inputs, cross-validated figures, ``info``) and ``payload.skops`` (skops, no pickle; only the types of
    :data:`classifier.model.persistence.TRUSTED_TYPES` beside skops's defaults). Atomic."""
    import hashlib
    import json
    import zipfile
    from pathlib import Path

    import skops.io as sio

    from .persistence import TRUSTED_TYPES, ModelFileError, _json_safe

    blob = sio.dumps({k: getattr(model, k) for k in _STATE})
    extra = sorted(set(sio.get_untrusted_types(data=blob)) - set(TRUSTED_TYPES))
    if extra:
        raise ModelFileError(f"the baseline model contains types not on TRUSTED_TYPES: {', '.join(extra)}")
    manifest = {"format": BASELINE_FORMAT, "format_version": BASELINE_FORMAT_VERSION,
                "payload_sha256": hashlib.sha256(blob).hexdigest(), "inputs": model.input_names,
                "cv": _json_safe(model.cv_), "info": _json_safe(info or {})}
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("manifest.json", json.dumps(manifest, indent=1, sort_keys=True))
        z.writestr("payload.skops", blob)
    tmp.replace(path)
    return path


def load_baseline_model(path) -> BaselineModel:
    """Read a file of :func:`save_baseline_model`; :class:`~classifier.model.persistence.ModelFileError`
    (one line) when it is not one, is damaged or holds untrusted types."""
    import hashlib
    import json
    import zipfile
    from pathlib import Path

    import skops.io as sio

    from .persistence import TRUSTED_TYPES, ModelFileError

    path = Path(path)
    try:
        with zipfile.ZipFile(path) as z:
            manifest = json.loads(z.read("manifest.json"))
            blob = z.read("payload.skops")
    except (OSError, KeyError, ValueError, zipfile.BadZipFile) as exc:
        raise ModelFileError(f"{path}: not a baseline model file ({type(exc).__name__}: {exc})") from None
    if manifest.get("format") != BASELINE_FORMAT:
        raise ModelFileError(f"{path}: not a baseline model file (format {manifest.get('format')!r})")
    if manifest.get("format_version") != BASELINE_FORMAT_VERSION:
        raise ModelFileError(f"{path}: baseline model format version {manifest.get('format_version')!r}; this "
                             f"package reads {BASELINE_FORMAT_VERSION}")
    if hashlib.sha256(blob).hexdigest() != manifest.get("payload_sha256"):
        raise ModelFileError(f"{path}: the payload does not match its checksum (damaged or altered)")
    untrusted = sorted(set(sio.get_untrusted_types(data=blob)) - set(TRUSTED_TYPES))
    if untrusted:
        raise ModelFileError(f"{path}: untrusted types in the payload: {', '.join(untrusted)}")
    state = sio.loads(blob, trusted=list(TRUSTED_TYPES))
    model = BaselineModel.__new__(BaselineModel)
    for k in _STATE:
        setattr(model, k, state[k])
    model.cv_ = manifest.get("cv", {})
    return model
