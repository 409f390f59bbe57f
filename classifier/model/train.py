"""Training: compare model families with grouped cross-validation, choose by the stated rule, fit.

For every feature set of :data:`classifier.features.FEATURE_SETS` that the training data supports (its
features finite in at least ``min_rows`` rows), in order from richest to poorest:

1. GroupKFold (``n_splits``, grouped by simulated assembly) out-of-fold predictions of every severity
   family (ordinal cumulative classifier, sigmoid-calibrated inside each fold) and every torque family;
2. choose the families by :func:`classifier.model.families.choose_classifier` / ``choose_regressor``;
3. refit the chosen ones on all rows: the ordinal classifier calibrated on grouped folds, the torque
   regressor with its normalised split-conformal interval, and the out-of-domain guard.

The out-of-fold predictions of the chosen families are the cross-validated metrics in the report.

Example
-------
>>> from classifier.model import train                                     # doctest: +SKIP
>>> model = train(["train.parquet"], n_splits=5)                            # doctest: +SKIP
>>> model.info["metrics"]["two_level_hysteresis"]["cv"]["balanced_accuracy"]  # doctest: +SKIP
0.9...
"""
from __future__ import annotations

import datetime as _dt
import platform
import time
from typing import Callable, Sequence

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import GroupKFold

from ..features import FEATURE_SETS, FEATURE_UNITS
from .conformal import ConformalRegressor
from .dataset import SEVERITIES, Dataset, dataset_from_frame, load_dataset
from .evaluate import severity_metrics, torque_metrics
from .families import choose_classifier, choose_regressor, classifier_families, regressor_families
from .ood import DomainGuard
from .ordinal import OrdinalClassifier
from .trained import SetModel, TrainedModel


def _versions() -> dict[str, str]:
    import sklearn
    import skops

    try:
        from importlib.metadata import version
        pkg = version("clamp-classifier")
    except Exception:
        pkg = "unknown"
    return {"clamp-classifier": pkg, "scikit-learn": sklearn.__version__, "skops": skops.__version__,
            "numpy": np.__version__, "python": platform.python_version()}


def _oof_classifier(base, X, rank, groups, folds, calibration, calib_cv):
    proba = np.zeros((len(X), len(SEVERITIES)))
    for tr, te in folds:
        clf = OrdinalClassifier(base, calibration=calibration, cv=calib_cv).fit(X[tr], rank[tr], groups[tr])
        proba[te] = clf.predict_proba(X[te])
    return proba


def _oof_regressor(base, X, y, folds):
    pred = np.zeros(len(X))
    for tr, te in folds:
        pred[te] = clone(base).fit(X[tr], y[tr]).predict(X[te])
    return pred


def _fit_set(name, features, data: Dataset, n_splits, calibration, calib_cv, alpha, clf_fams, reg_fams,
             guard_params, log) -> tuple[SetModel, dict]:
    X = data.frame[features].to_numpy(dtype=float)
    rank, torque, groups = data.rank, data.torque, data.groups
    folds = list(GroupKFold(n_splits=n_splits).split(X, rank, groups))
    clf_scores, clf_oof = {}, {}
    failed = {}
    for fam, base in clf_fams.items():
        t0 = time.perf_counter()
        try:
            clf_oof[fam] = _oof_classifier(base, X, rank, groups, folds, calibration, calib_cv)
        except ValueError as exc:  # e.g. too few rows for the family (k neighbours > fold size)
            failed[f"severity {fam}"] = str(exc).splitlines()[0]
            log(f"  {name}: severity {fam} failed: {failed[f'severity {fam}']}")
            continue
        m = severity_metrics(rank, clf_oof[fam])
        clf_scores[fam] = {k: m[k] for k in ("balanced_accuracy", "ordinal_mae", "log_loss", "accuracy")}
        log(f"  {name}: severity {fam}: balanced accuracy {m['balanced_accuracy']:.4f}, "
            f"ordinal MAE {m['ordinal_mae']:.4f} ({time.perf_counter() - t0:.1f} s)")
    reg_scores, reg_oof = {}, {}
    for fam, base in reg_fams.items():
        t0 = time.perf_counter()
        try:
            reg_oof[fam] = _oof_regressor(base, X, torque, folds)
        except ValueError as exc:
            failed[f"torque {fam}"] = str(exc).splitlines()[0]
            log(f"  {name}: torque {fam} failed: {failed[f'torque {fam}']}")
            continue
        reg_scores[fam] = {"mae": float(np.mean(np.abs(reg_oof[fam] - torque)))}
        log(f"  {name}: torque {fam}: MAE {reg_scores[fam]['mae']:.3f} N m ({time.perf_counter() - t0:.1f} s)")
    if not clf_scores or not reg_scores:
        raise ValueError(f"{name}: every model family failed ({'; '.join(f'{k}: {v}' for k, v in failed.items())})")
    cf, rf = choose_classifier(clf_scores), choose_regressor(reg_scores)
    log(f"  {name}: chose severity {cf}, torque {rf}")
    classifier = OrdinalClassifier(clf_fams[cf], calibration=calibration, cv=calib_cv).fit(X, rank, groups)
    regressor = ConformalRegressor(reg_fams[rf], alpha=alpha, cv=n_splits).fit(X, torque, groups,
                                                                              oof_prediction=reg_oof[rf])
    guard = DomainGuard(**guard_params).fit(X, features, units=FEATURE_UNITS)
    # out-of-fold interval (scale model refitted per fold would be exact CV+; here: the fitted conformal
    # quantile applied to out-of-fold point predictions and the in-sample scale: indicative only)
    lo, hi = regressor.predict_interval(X)
    half = (hi - lo) / 2
    cv_metrics = severity_metrics(rank, clf_oof[cf])
    cv_metrics.update(torque_metrics(torque, reg_oof[rf], reg_oof[rf] - half, reg_oof[rf] + half))
    cv_metrics["interval_coverage_note"] = "indicative (in-sample scale); see held_out for an honest value"
    record = {"n_rows": int(len(X)), "n_groups": int(len(np.unique(groups))), "classifier_family": cf,
              "regressor_family": rf, "classifier_scores": clf_scores, "regressor_scores": reg_scores,
              "failed_families": failed,
              "cv": cv_metrics}
    oof = {"rank": rank, "torque": torque, "proba": clf_oof[cf], "torque_pred": reg_oof[rf],
           "X": X, "groups": groups, "folds": folds}
    sm = SetModel(name, list(features), classifier, regressor, guard, cf, rf, record)
    return sm, oof


def train(data_paths: Sequence[str] | str | None = None, *, data: Dataset | None = None,
          feature_sets: Sequence[str] | None = None, classifier_names: Sequence[str] | None = None,
          regressor_names: Sequence[str] | None = None, n_splits: int = 5, calibration: str = "sigmoid",
          calibration_cv: int = 3, interval_level: float = 0.9, min_confidence: float = 0.6,
          min_rows: int = 30, ood_tolerance: float = 1.0, ood_joint_factor: float = 1.5, random_state: int = 0,
          n_jobs: int = 1, log: Callable[[str], None] | None = None, keep_oof: bool = True) -> TrainedModel:
    """Train severity and torque models on generator Parquet files.

    Parameters
    ----------
    data_paths : Parquet files (see :mod:`classifier.model.dataset`); or pass ``data`` (a Dataset).
    feature_sets : names from FEATURE_SETS to train (default: every one the data supports).
    classifier_names, regressor_names : families to compare (default: all of
        :func:`~classifier.model.families.classifier_families` / ``regressor_families``).
    n_splits : GroupKFold folds for the family comparison (grouped by assembly).
    calibration, calibration_cv : probability calibration of each cumulative binary classifier
        (``"sigmoid"`` or ``"isotonic"``) and its number of grouped folds.
    interval_level : nominal coverage of the torque prediction interval (0.9 = 90 %).
    min_confidence : top probability below which a prediction is flagged not confident.
    min_rows : a feature set needs this many complete rows (and >= n_splits groups) to be trained.
    ood_tolerance, ood_joint_factor : parameters of :class:`~classifier.model.ood.DomainGuard`.
    random_state, n_jobs : passed to the families.
    log : called with progress lines (default: silent).
    keep_oof : keep the out-of-fold predictions on the model (``model.oof``, not saved) for the report.

    Returns
    -------
    TrainedModel; ``model.info`` holds provenance and cross-validated metrics per feature set.
    """
    log = log or (lambda s: None)
    if data is None:
        if data_paths is None:
            raise ValueError("train needs data_paths or data")
        data = load_dataset(data_paths)
    wanted = list(feature_sets) if feature_sets else [fs.name for fs in FEATURE_SETS]
    known = {fs.name: fs for fs in FEATURE_SETS}
    unknown = [w for w in wanted if w not in known]
    if unknown:
        raise ValueError(f"unknown feature set(s) {', '.join(unknown)}; known: {', '.join(known)}")
    cf_all = classifier_families(random_state, n_jobs)
    rf_all = regressor_families(random_state, n_jobs)
    cnames = list(classifier_names) if classifier_names else list(cf_all)
    rnames = list(regressor_names) if regressor_names else list(rf_all)
    bad = [n for n in cnames if n not in cf_all] + [n for n in rnames if n not in rf_all]
    if bad:
        raise ValueError(f"unknown model family(ies) {', '.join(bad)}; known: severity {', '.join(cf_all)}; "
                         f"torque {', '.join(rf_all)}")
    if not 0 < interval_level < 1:
        raise ValueError("interval_level must be in (0, 1)")
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=max(1, n_jobs)):  # no OpenMP oversubscription in the many small fits
        return _train(data, wanted, cf_all, rf_all, cnames, rnames, n_splits, calibration, calibration_cv,
                      interval_level, min_confidence, min_rows, ood_tolerance, ood_joint_factor, random_state,
                      log, keep_oof)


def _train(data, wanted, cf_all, rf_all, cnames, rnames, n_splits, calibration, calibration_cv, interval_level,
           min_confidence, min_rows, ood_tolerance, ood_joint_factor, random_state, log, keep_oof):
    set_models, oofs, metrics, skipped = [], {}, {}, {}
    t_start = time.perf_counter()
    for fs in FEATURE_SETS:
        if fs.name not in wanted:
            continue
        feats = fs.features
        complete = np.all(np.isfinite(data.frame[feats].to_numpy(dtype=float)), axis=1)
        sub = dataset_from_frame(data.frame[complete].reset_index(drop=True))
        n_groups = len(np.unique(sub.groups)) if len(sub.frame) else 0
        if complete.sum() < min_rows or n_groups < n_splits or len(np.unique(sub.rank)) < 2:
            skipped[fs.name] = f"{int(complete.sum())} complete rows, {n_groups} groups"
            log(f"skipping {fs.name}: {skipped[fs.name]}")
            continue
        log(f"feature set {fs.name}: {len(feats)} features, {int(complete.sum())} rows")
        sm, oof = _fit_set(fs.name, feats, sub, n_splits, calibration, calibration_cv, 1 - interval_level,
                           {n: cf_all[n] for n in cnames}, {n: rf_all[n] for n in rnames},
                           {"tolerance": ood_tolerance, "joint_factor": ood_joint_factor}, log)
        set_models.append(sm)
        oofs[fs.name] = oof
        metrics[fs.name] = sm.cv
    if not set_models:
        raise ValueError(f"no feature set could be trained ({'; '.join(f'{k}: {v}' for k, v in skipped.items())})")
    info = {
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "versions": _versions(),
        "data": {"sources": data.sources, "spec_sha256": data.spec_hashes(), "rows": int(len(data.frame)),
                 "dropped": data.dropped},
        "selection_rule": "severity: max grouped-CV balanced accuracy, ties (0.005) -> min ordinal MAE -> "
                          "min log loss; torque: min grouped-CV MAE, ties (2 %) -> simpler family",
        "ordinal_method": "cumulative binary classifiers P(y > k) (Frank & Hall), sigmoid-calibrated on grouped "
                          "folds, made monotone, re-weighted to equal class priors",
        "interval_method": "normalised split-conformal (CV+ residuals, scale model)",
        "settings": {"n_splits": n_splits, "calibration": calibration, "calibration_cv": calibration_cv,
                     "interval_level": interval_level, "min_confidence": min_confidence,
                     "ood_tolerance": ood_tolerance, "ood_joint_factor": ood_joint_factor,
                     "random_state": random_state},
        "skipped_feature_sets": skipped,
        "metrics": metrics,
        "training_seconds": round(time.perf_counter() - t_start, 1),
    }
    model = TrainedModel(set_models, interval_level=interval_level, min_confidence=min_confidence, info=info)
    if keep_oof:
        model.oof = oofs
    return model
