"""The baseline-referenced model: today's torque from a clamp measured against its own installation session.

Trained on paired rows (``clamp generate`` with a ``[pairs]`` spec, :mod:`classifier.generate.pairs`; read by
:func:`classifier.model.baseline_data.load_pairs`). From the pair's inputs (a view of
:mod:`classifier.model.baseline_data`: the changes between the sessions and the baseline session's own
features) it gives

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

The other jobs live beside it: the views and paired files (:mod:`~classifier.model.baseline_data`), the
figures (:mod:`~classifier.model.baseline_figures`), the model file (:mod:`~classifier.model.baseline_file`),
the report's section (:mod:`~classifier.training_report.baseline_report`) and, outside the model, the study of every view
(:mod:`classifier.studies.baseline_study`, ``python -m classifier.studies.baseline_study``).

Example
-------
>>> model = BaselineModel().fit(pd.read_parquet("out/pairs.parquet"))            # doctest: +SKIP
>>> held_out = pd.read_parquet("out/pairs_heldout.parquet")                        # doctest: +SKIP
>>> model.predict(held_out)[:3], model.predict_proba(held_out)[:3]               # doctest: +SKIP
>>> out = model.answer(held_out)                                                  # doctest: +SKIP
>>> out["torque_now_nm"][:3], out["loss_low_nm"][:3], out["change"][:3]           # doctest: +SKIP
"""
from __future__ import annotations

import math
import time
from typing import Callable, Sequence

import numpy as np
import pandas as pd
from sklearn.ensemble import HistGradientBoostingClassifier, HistGradientBoostingRegressor
from sklearn.model_selection import GroupKFold
from threadpoolctl import threadpool_limits

from ..generate.pairs import LOOSENED_BELOW_NM
from ..severity import severity_index
from .baseline_data import VIEWS, split_view, view_columns, view_matrix
from .baseline_figures import baseline_metrics
from .ood import DomainGuard
from .predictive import PredictiveCalibration, TorqueDistribution
from .torque_model import N_BINS, TorqueBinClassifier, choose_family, distribution_families
from ..errors import InvalidArgumentError
from .errors import DatasetError, TrainingError

#: change detectors: "loss" (statistic: the predicted median preload loss, N m), "classifier" (the
#: log-odds of a gradient-boosting classifier of changed / unchanged pairs) or "frequency" (the median
#: preload loss predicted from the resonance-frequency changes alone, N m: blind to session drift of the
#: damping, the friction and the cubic stiffness, which move the peak's height and width far more than its
#: frequency)
DETECTORS = ("loss", "classifier", "frequency")
#: the inputs of the "frequency" detector (those of them the model has): the relative changes of the
#: resonance at each level and of the zero-amplitude backbone frequency, and where on the law the baseline
#: started (its resonances)
FREQUENCY_INPUTS = ("pair_rel_f_res_lo_hz", "pair_rel_f_res_hi_hz", "pair_rel_f0_backbone_hz",
                    "a_feat_f_res_lo_hz", "a_feat_f_res_hi_hz")


def conformal_quantile(scores, level: float) -> float:
    """The ceil((n + 1) level)-th smallest of ``scores`` (split conformal); +inf when n is too small."""
    s = np.sort(np.asarray(scores, dtype=float))
    k = int(math.ceil((len(s) + 1) * level)) - 1
    return float("inf") if k >= len(s) else float(s[max(k, 0)])


def _change_classifier(random_state: int):
    return HistGradientBoostingClassifier(max_iter=100, learning_rate=0.1, max_leaf_nodes=15, min_samples_leaf=30,
                                          random_state=random_state)


def _quantile_regressor(q: float, random_state: int):
    return HistGradientBoostingRegressor(loss="quantile", quantile=q, max_iter=100, learning_rate=0.1,
                                         max_leaf_nodes=15, min_samples_leaf=30, random_state=random_state)


def _groups(f: pd.DataFrame) -> np.ndarray:
    """CV groups of paired rows: the sample index (one pair per assembly), or the assembly key of
    :func:`~classifier.model.baseline_data.load_pairs` when files with other seeds repeat an index."""
    if "group" in f and f["sample"].duplicated().any():
        return f["group"].astype(str).to_numpy()
    return f["sample"].to_numpy()


class BaselineModel:
    """Torque now, preload lost and a change detector from paired sessions (see the module docstring).

    Shaped like a scikit-learn estimator (parameters in the constructor, fitted attributes ending in ``_``,
    ``predict`` and ``predict_proba`` answering arrays) but not one: it learns three targets of a paired
    frame at once (``torque_now``, ``preload_loss``, ``unchanged``), with the rows' ``status`` and the CV
    groups (``sample``, ``group``) from the same frame, so ``fit`` takes that frame, not ``(X, y)``;
    ``sklearn.utils.estimator_checks`` (which feeds bare arrays) does not apply.

    Parameters
    ----------
    view : str, default="measured"
        Which inputs (:data:`VIEWS`); ``measured`` for a usable model, the others for ceilings.
    coverage : float, default=0.9
        Stated coverage of the torque interval, the severity set and the loss interval.
    false_alarm : float, default=0.02
        The largest share of unchanged clamps the change detector may flag.
    families : sequence of str, optional
        Torque-distribution families to compare (default: all of ``distribution_families``).
    n_splits : int, default=5
        GroupKFold folds (grouped by pair) for the family choice and every calibration.
    random_state : int, default=0
    columns : sequence of str, optional
        Explicit input columns instead of the view's (then ``view`` is only a name).
    detector : str, default="loss"
        The change detector's statistic (:data:`DETECTORS`); its threshold is calibrated either way.
    """

    def __init__(self, view: str = "measured", coverage: float = 0.9, false_alarm: float = 0.02,
                 families: Sequence[str] | None = None, n_splits: int = 5, random_state: int = 0,
                 columns: Sequence[str] | None = None, detector: str = "loss"):
        if split_view(view)[0] not in VIEWS and columns is None:
            raise InvalidArgumentError(f"unknown view {view!r}; known: {', '.join(VIEWS)}")
        if not 0 < coverage < 1 or not 0 < false_alarm < 1:
            raise InvalidArgumentError(f"coverage {coverage!r} and false_alarm {false_alarm!r} must be in (0, 1)")
        self.view, self.coverage, self.false_alarm = view, coverage, false_alarm
        self.families, self.n_splits, self.random_state = families, n_splits, random_state
        self.columns = list(columns) if columns is not None else None
        if detector not in DETECTORS:
            raise InvalidArgumentError(f"unknown detector {detector!r}; known: {', '.join(DETECTORS)}")
        self.detector = detector

    def inputs(self, frame: pd.DataFrame) -> np.ndarray:
        """(n, p) inputs of this model from a paired frame."""
        if self.columns is None:
            return view_matrix(frame, self.view)
        missing = [c for c in self.columns if c not in frame]
        if missing:
            raise DatasetError(f"the paired data lack column(s) {', '.join(missing[:4])}")
        return frame[self.columns].to_numpy(dtype=float)

    @property
    def input_names(self) -> list[str]:
        return self.columns if self.columns is not None else view_columns(self.view)

    # ------------------------------------------------------------------ fit
    def fit(self, frame: pd.DataFrame, *, log: Callable[[str], None] | None = None,
            n_jobs: int = 1) -> "BaselineModel":
        """Fit on a paired frame.

        Parameters
        ----------
        frame : DataFrame of shape (n_pairs, n_columns)
            Paired rows (:func:`~classifier.model.baseline_data.load_pairs`): the view's inputs and the
            targets ``torque_now`` (N m), ``preload_loss`` (N m of torque), ``unchanged`` (0/1); rows with
            status ok and complete inputs are used, the rest counted in ``dropped_``.
        log : callable, optional
            Receives one line per step.
        n_jobs : int, default=1
            Caps the estimators' threads (many small fits: threads only cost).

        Returns
        -------
        self
        """
        with threadpool_limits(limits=max(1, n_jobs)):
            return self._fit(frame, log or (lambda s: None))

    def _fit(self, frame: pd.DataFrame, log: Callable[[str], None]) -> "BaselineModel":
        ok = frame["status"].eq("ok").to_numpy() if "status" in frame else np.ones(len(frame), bool)
        X = self.inputs(frame)
        keep = ok & np.all(np.isfinite(X), axis=1)
        self.dropped_ = int(len(frame) - keep.sum())
        X, f = X[keep], frame[keep]
        tau = f["torque_now"].to_numpy(float)
        loss = f["preload_loss"].to_numpy(float)
        unchanged = f["unchanged"].to_numpy(int).astype(bool)
        if len(X) < 5 * self.n_splits or unchanged.sum() < 2 or (~unchanged).sum() < 2:
            raise TrainingError(f"{len(X)} complete pairs ({int(unchanged.sum())} unchanged): the baseline model needs "
                             f"at least {5 * self.n_splits} with both unchanged and changed clamps")
        folds = list(GroupKFold(n_splits=self.n_splits).split(X, tau, _groups(f)))
        torque_oof = self._fit_torque_now(X, tau, folds, log)
        loss_oof = self._fit_preload_loss(X, loss, folds)
        self._fit_change_detector(X, unchanged, loss_oof, folds, loss)
        self.n_ = int(len(X))
        inst = f["torque_install"].to_numpy(float)
        self.install_range_ = (float(inst.min()), float(inst.max()))   # N m, the installations it saw
        self.n_unchanged_ = int(unchanged.sum())
        self.oof_ = {"torque_bin_proba": torque_oof, "loss": loss_oof, "index": f.index.to_numpy()}
        self.guard_ = DomainGuard().fit(X, feature_names=self.input_names)
        self.cv_ = baseline_metrics(f, self.oof_answer(), self.prior_loosened_)
        log(f"  {self.view}: chose {self.family_}; loss interval widened by {self.loss_widen_nm_:.3f} N m; change "
            f"threshold ({self.detector}) {self.change_threshold_:.3f} from {self.n_unchanged_} unchanged pairs")
        return self

    def _fit_torque_now(self, X, tau, folds, log) -> np.ndarray:
        """The torque-now distribution: families compared out of fold, the best calibrated and refitted.
        Returns its out-of-fold bin probabilities."""
        fams = distribution_families(self.random_state)
        scores, oof = {}, {}
        for name in list(self.families or fams):
            t0 = time.perf_counter()
            proba = np.zeros((len(X), N_BINS))
            for tr, te in folds:
                proba[te] = TorqueBinClassifier(fams[name]).fit(X[tr], tau[tr]).predict_proba(X[te])
            oof[name] = proba
            scores[name] = float(np.mean(TorqueDistribution(proba).crps_log(tau)))
            log(f"  {self.view}: {name}: ranked probability score {scores[name]:.4f} ({time.perf_counter() - t0:.1f} s)")
        self.family_ = choose_family(scores)
        self.family_scores_ = scores
        self.calibration_ = PredictiveCalibration(self.coverage).fit(TorqueDistribution(oof[self.family_]), tau)
        self.distribution_ = TorqueBinClassifier(fams[self.family_]).fit(X, tau)
        counts = np.bincount(severity_index(tau), minlength=3) + 1.0
        self.class_prior_ = counts / counts.sum()
        self.prior_loosened_ = float(np.mean(tau < LOOSENED_BELOW_NM))
        return oof[self.family_]

    def _fit_preload_loss(self, X, loss, folds) -> np.ndarray:
        """The preload lost: conformalised quantile regression. Returns the out-of-fold (n, 3) quantiles."""
        qs = ((1 - self.coverage) / 2, 0.5, (1 + self.coverage) / 2)
        loss_oof = np.zeros((len(X), 3))
        for tr, te in folds:
            for j, q in enumerate(qs):
                loss_oof[te, j] = _quantile_regressor(q, self.random_state).fit(X[tr], loss[tr]).predict(X[te])
        cqr = np.maximum(loss_oof[:, 0] - loss, loss - loss_oof[:, 2])
        self.loss_widen_nm_ = conformal_quantile(cqr, self.coverage)
        self.loss_models_ = [_quantile_regressor(q, self.random_state).fit(X, loss) for q in qs]
        return loss_oof

    def _fit_change_detector(self, X, unchanged, loss_oof, folds, loss=None) -> None:
        """The detector's statistic out of fold, its threshold from the unchanged pairs' values."""
        self.change_columns_ = None
        if self.detector == "loss":        # the predicted median loss
            stat = loss_oof[:, 1]
            self.change_model_ = None
        elif self.detector == "frequency":     # the median loss from the frequency changes alone
            cols = [self.input_names.index(c) for c in FREQUENCY_INPUTS if c in self.input_names]
            if not cols:
                raise DatasetError(f"detector 'frequency' needs some of {', '.join(FREQUENCY_INPUTS)} among the inputs")
            self.change_columns_ = cols
            stat = np.zeros(len(X))
            for tr, te in folds:
                stat[te] = _quantile_regressor(0.5, self.random_state).fit(X[tr][:, cols], loss[tr]).predict(
                    X[te][:, cols])
            self.change_model_ = _quantile_regressor(0.5, self.random_state).fit(X[:, cols], loss)
        else:                              # a classifier of changed / unchanged; statistic: its log-odds
            stat = np.zeros(len(X))
            for tr, te in folds:
                stat[te] = _change_classifier(self.random_state).fit(X[tr], ~unchanged[tr]).decision_function(X[te])
            self.change_model_ = _change_classifier(self.random_state).fit(X, ~unchanged)
        self.change_threshold_ = conformal_quantile(stat[unchanged], 1 - self.false_alarm)
        self.oof_change_ = stat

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

    def change_statistic(self, X: np.ndarray, loss_q: np.ndarray) -> np.ndarray:
        """The change detector's statistic for inputs X (n, p), given the loss quantiles ``loss_q`` (n, 3)."""
        if self.change_model_ is None:
            return loss_q[:, 1]
        cols = getattr(self, "change_columns_", None)
        if cols is not None:
            return self.change_model_.predict(X[:, cols])
        return self.change_model_.decision_function(X)

    def answer_matrix(self, X: np.ndarray) -> dict:
        """Answers for inputs X, ndarray of shape (n_samples, n_inputs) of this model's view (all finite):
        arrays keyed as in :meth:`answer`."""
        X = np.asarray(X, dtype=float)
        loss_q = np.column_stack([m.predict(X) for m in self.loss_models_])
        stat = self.change_statistic(X, loss_q)
        return self._answer(self.distribution_.predict_distribution(X), loss_q, stat)

    def predict(self, frame: pd.DataFrame) -> np.ndarray:
        """The torque now (median of its distribution) of each pair: ndarray of shape (n_pairs,), N m; NaN
        where an input is missing. The rest of the answer: :meth:`answer`."""
        return self.answer(frame)["torque_now_nm"]

    def predict_proba(self, frame: pd.DataFrame) -> np.ndarray:
        """Probabilities of the severity classes now: ndarray of shape (n_pairs, 3), columns in
        :data:`~classifier.severity.SEVERITIES` order; NaN where an input is missing."""
        return self.answer(frame)["proba"]

    def answer(self, frame: pd.DataFrame) -> dict:
        """Every answer for a paired frame, each an ndarray with one row per pair: ``torque_now_nm`` (median,
        (n,)) with ``torque_now_low_nm/high_nm`` (conformal interval), ``proba`` (n, 3) and ``sets`` (n, 3, in
        SEVERITIES order), ``best`` (n,) (rank), ``p_loosened``, ``loss_nm`` with ``loss_low_nm/high_nm``,
        ``change`` (exceeds the repeatability) and ``change_statistic`` (the detector's), each (n,);
        ``complete`` (n,) marks the rows with every input finite (others are NaN)."""
        X = self.inputs(frame)
        complete = np.all(np.isfinite(X), axis=1)
        out = {"complete": complete}
        if complete.any():
            part = self.answer_matrix(X[complete])
            for k, v in part.items():
                full = np.full((len(X),) + v.shape[1:], np.nan if v.dtype.kind == "f" else 0, dtype=v.dtype)
                full[complete] = v
                out[k] = full
        return out

    def oof_answer(self) -> dict:
        """The out-of-fold answers on the training rows (cross-validated figures)."""
        return self._answer(TorqueDistribution(self.oof_["torque_bin_proba"]), self.oof_["loss"], self.oof_change_)

