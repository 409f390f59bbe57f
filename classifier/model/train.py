"""Training: one torque distribution per feature set, its family chosen by grouped cross-validation.

For every feature set of :data:`classifier.features.FEATURE_SETS` that the training data supports (its
features finite in at least ``min_rows`` rows and ``n_splits`` assemblies), from richest to poorest:

1. GroupKFold (``n_splits``, grouped by simulated assembly) out-of-fold torque distributions of every
   family of :func:`classifier.model.torque_model.distribution_families` (a classifier over the torque
   bins of :mod:`classifier.model.predictive`);
2. the family with the lowest out-of-fold ranked probability score wins
   (:func:`~classifier.model.torque_model.choose_family`);
3. its out-of-fold distributions calibrate the conformal levels of the torque interval and the severity
   set (:class:`~classifier.model.predictive.PredictiveCalibration`); the family is refitted on all rows,
   and the out-of-domain guard is fitted.

The out-of-fold predictions of the chosen family give the cross-validated metrics in the report.
Cost: families x (n_splits + 1) fits per feature set; ``clamp train`` prints each step.

Example
-------
>>> from classifier.model import train                                     # doctest: +SKIP
>>> model = train(["train.parquet"], n_splits=5)                            # doctest: +SKIP
>>> model.info["metrics"]["two_level_hysteresis"]["cv"]["set_coverage"]     # doctest: +SKIP
0.90...
"""
from __future__ import annotations

import datetime as _dt
import platform
import time
from importlib.metadata import version
from typing import Callable, Sequence

import numpy as np
import pandas as pd
import sklearn
import skops
from sklearn.model_selection import GroupKFold
from threadpoolctl import threadpool_limits

from ..features import EXTRA_FEATURE_SETS, FEATURE_SETS, FEATURE_UNITS
from ..severity import SEVERITIES
from .baseline import BaselineModel
from .baseline_data import PairData
from .dataset import Dataset, dataset_from_frame, load_dataset
from .evaluate import prediction_metrics, trivial_baselines
from .ood import DomainGuard
from .predictive import PredictiveCalibration, TorqueDistribution
from .torque_model import DEFAULT_FAMILIES, N_BINS, TorqueBinClassifier, choose_family, distribution_families
from .trained import SetModel, TrainedModel
from ..errors import InvalidArgumentError
from .errors import TrainingError


def _versions() -> dict[str, str]:
    try:
        pkg = version("clamp-classifier")
    except Exception:
        pkg = "unknown"
    return {"clamp-classifier": pkg, "scikit-learn": sklearn.__version__, "skops": skops.__version__,
            "numpy": np.__version__, "python": platform.python_version()}


#: the fewest complete rows (and assemblies) a feature set is trained on; below it the set is skipped.
MIN_ROWS = 30


def _oof_distribution(base, X, torque, folds) -> np.ndarray:
    """(n, bins) out-of-fold bin probabilities of one family."""
    proba = np.zeros((len(X), N_BINS))
    for tr, te in folds:
        proba[te] = TorqueBinClassifier(base).fit(X[tr], torque[tr]).predict_proba(X[te])
    return proba


def _fit_set(name, features, data: Dataset, n_splits, coverage, families, guard_params, log):
    X = data.frame[features].to_numpy(dtype=float)
    rank, torque, groups = data.rank, data.torque, data.groups
    folds = list(GroupKFold(n_splits=n_splits).split(X, rank, groups))
    scores, oof, failed = {}, {}, {}
    for fam, base in families.items():
        t0 = time.perf_counter()
        try:
            oof[fam] = _oof_distribution(base, X, torque, folds)
        except ValueError as exc:          # e.g. too few rows for the family (neighbours > fold size)
            failed[fam] = str(exc).splitlines()[0]
            log(f"  {name}: {fam} failed: {failed[fam]}")
            continue
        scores[fam] = float(np.mean(TorqueDistribution(oof[fam]).crps_log(torque)))
        log(f"  {name}: {fam}: ranked probability score {scores[fam]:.4f} ({time.perf_counter() - t0:.1f} s)")
    if not scores:
        raise TrainingError(f"{name}: every model family failed ({'; '.join(f'{k}: {v}' for k, v in failed.items())})")
    fam = choose_family(scores)
    counts = np.bincount(rank, minlength=len(SEVERITIES)).astype(float) + 1.0
    prior = counts / counts.sum()
    calibration = PredictiveCalibration(coverage).fit(TorqueDistribution(oof[fam]), torque)
    t0 = time.perf_counter()
    distribution = TorqueBinClassifier(families[fam]).fit(X, torque)
    guard = DomainGuard(**guard_params).fit(X, feature_names=features, units=FEATURE_UNITS)
    log(f"  {name}: chose {fam}; refitted on all rows ({time.perf_counter() - t0:.1f} s)")
    sm = SetModel(name, list(features), distribution, calibration, guard, fam, prior, {})
    oof_frame = _oof_frame(sm, oof[fam])
    cv = prediction_metrics(rank, torque, oof_frame, float(prior[:2].sum()))
    cv["baselines"] = trivial_baselines(rank, torque)
    sm.cv = {"n_rows": int(len(X)), "n_groups": int(len(np.unique(groups))), "family": fam,
             "family_scores": scores, "failed_families": failed, "interval_level": calibration.interval_level_,
             "set_levels": list(calibration.set_levels_), "set_capped": list(calibration.set_capped_), "cv": cv}
    return sm, {"rank": rank, "torque": torque, "proba": oof_frame[[f"p_{c}" for c in SEVERITIES]].to_numpy(),
                "bin_proba": oof[fam], "X": X, "groups": groups, "folds": folds}


def _oof_frame(sm: SetModel, bin_proba: np.ndarray):
    """A predict_frame-like table of the out-of-fold distributions (calibrated with the same levels)."""
    a = sm.answer_from(TorqueDistribution(bin_proba))
    names = np.asarray(SEVERITIES, dtype=object)
    out = pd.DataFrame({"best_guess": names[a["best"]], "torque_nm": a["median"], "torque_low_nm": a["low"],
                        "torque_high_nm": a["high"], "p_loosened": a["p_loosened"]})
    for j, c in enumerate(SEVERITIES):
        out[f"p_{c}"] = a["proba"][:, j]
        out[f"in_set_{c}"] = a["sets"][:, j]
    return out


def train(data_paths: Sequence[str] | str | None = None, *, data: Dataset | None = None,
          feature_sets: Sequence[str] | None = None, families: Sequence[str] | None = None,
          n_splits: int = 5, coverage: float = 0.9, min_rows: int = MIN_ROWS, ood_tolerance: float = 1.0,
          ood_joint_factor: float = 1.5, random_state: int = 0, n_jobs: int = 1,
          log: Callable[[str], None] | None = None, keep_oof: bool = True) -> TrainedModel:
    """Train the torque-distribution model on generator Parquet files.

    Parameters
    ----------
    data_paths : Parquet files (see :mod:`classifier.model.dataset`); or pass ``data`` (a Dataset).
    feature_sets : names from FEATURE_SETS to train (default: every one the data supports).
    families : families to compare (default: DEFAULT_FAMILIES, logistic and knn; any of
        :func:`~classifier.model.torque_model.distribution_families`); one name skips the comparison.
    n_splits : GroupKFold folds (grouped by assembly) for the comparison and the conformal calibration.
    coverage : the stated coverage of the severity sets and torque intervals (0.9 = 90 %).
    min_rows : a feature set needs this many complete rows (and >= n_splits assemblies) to be trained.
    ood_tolerance, ood_joint_factor : parameters of :class:`~classifier.model.ood.DomainGuard`.
    random_state, n_jobs : passed to the families; n_jobs caps the threads of the estimators.
    log : called with progress lines (default: silent).
    keep_oof : keep the out-of-fold predictions on the model (``model.oof``, not saved) for the report.

    Returns
    -------
    TrainedModel; ``model.info`` holds provenance and cross-validated metrics per feature set.

    Raises
    ------
    ValueError naming the problem: unknown names, a coverage outside (0, 1), or data too small for every
    feature set (the minimum is ``min_rows`` complete rows and ``n_splits`` assemblies with two classes).
    """
    log = log or (lambda s: None)
    if data is None:
        if data_paths is None:
            raise InvalidArgumentError("train needs data_paths or data")
        data = load_dataset(data_paths)
    wanted = list(feature_sets) if feature_sets else [fs.name for fs in FEATURE_SETS]
    known = {fs.name: fs for fs in FEATURE_SETS + EXTRA_FEATURE_SETS}
    unknown = [w for w in wanted if w not in known]
    if unknown:
        raise InvalidArgumentError(f"unknown feature set(s) {', '.join(unknown)}; known: {', '.join(known)}")
    all_fams = distribution_families(random_state)
    names = list(families) if families else list(DEFAULT_FAMILIES)
    bad = [n for n in names if n not in all_fams]
    if bad:
        raise InvalidArgumentError(f"unknown model family(ies) {', '.join(bad)}; known: {', '.join(all_fams)}")
    if not 0 < coverage < 1:
        raise InvalidArgumentError("coverage must be in (0, 1)")
    if len(data.frame) < min_rows:
        raise TrainingError(f"{len(data.frame)} usable rows: training needs at least {min_rows} (and {n_splits} "
                         f"assemblies); generate more samples")
    with threadpool_limits(limits=max(1, n_jobs)):  # no oversubscription in the many small fits
        return _train(data, wanted, {n: all_fams[n] for n in names}, n_splits, coverage, min_rows,
                      {"tolerance": ood_tolerance, "joint_factor": ood_joint_factor}, random_state, log,
                      keep_oof)


def _train(data, wanted, families, n_splits, coverage, min_rows, guard_params, random_state, log, keep_oof):
    set_models, oofs, metrics, skipped = [], {}, {}, {}
    t_start = time.perf_counter()
    todo = [fs for fs in FEATURE_SETS + EXTRA_FEATURE_SETS if fs.name in wanted]
    for i, fs in enumerate(todo, 1):
        feats = fs.features
        complete = np.all(np.isfinite(data.frame[feats].to_numpy(dtype=float)), axis=1)
        sub = dataset_from_frame(data.frame[complete].reset_index(drop=True))
        n_groups = len(np.unique(sub.groups)) if len(sub.frame) else 0
        if complete.sum() < min_rows or n_groups < n_splits or len(np.unique(sub.rank)) < 2:
            skipped[fs.name] = f"{int(complete.sum())} complete rows, {n_groups} assemblies"
            log(f"[{i}/{len(todo)}] skipping {fs.name}: {skipped[fs.name]} (needs {min_rows} rows, "
                f"{n_splits} assemblies, two classes)")
            continue
        log(f"[{i}/{len(todo)}] feature set {fs.name}: {len(feats)} features, {int(complete.sum())} rows, "
            f"{len(families)} famil{'y' if len(families) == 1 else 'ies'} x {n_splits + 1} fits")
        sm, oof = _fit_set(fs.name, feats, sub, n_splits, coverage, families, guard_params, log)
        set_models.append(sm)
        oofs[fs.name] = oof
        metrics[fs.name] = sm.cv
    if not set_models:
        raise TrainingError(f"no feature set could be trained ({'; '.join(f'{k}: {v}' for k, v in skipped.items())})")
    info = {
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "versions": _versions(),
        "data": {"sources": data.sources, "spec_sha256": data.spec_hashes(), "rows": int(len(data.frame)),
                 "dropped": data.dropped},
        "selection_rule": "lowest grouped-CV ranked probability score of the torque distribution; families "
                          "within 1 % tied, the simpler (logistic < knn < hist_gb) wins",
        "method": "torque distribution over 14 log-spaced bins (a multi-class classifier); class probabilities, "
                  "median torque, the conformal torque interval and the conformal severity set all from it",
        "settings": {"n_splits": n_splits, "coverage": coverage, "families": list(families),
                     "ood_tolerance": guard_params["tolerance"], "ood_joint_factor": guard_params["joint_factor"],
                     "random_state": random_state, "min_rows": min_rows},
        "skipped_feature_sets": skipped,
        "metrics": metrics,
        "training_seconds": round(time.perf_counter() - t_start, 1),
    }
    model = TrainedModel(set_models, coverage=coverage, info=info)
    if keep_oof:
        model.oof = oofs
    return model


#: the families the baseline model compares by default (the shipped baseline model's: logistic alone, the
#: others not better on 2,500 pairs at several times the cost)
BASELINE_FAMILIES = ("logistic",)


def train_baseline(pairs: PairData, *, families: Sequence[str] | None = BASELINE_FAMILIES, n_splits: int = 5,
                   coverage: float = 0.9, false_alarm: float = 0.02, random_state: int = 0, n_jobs: int = 1,
                   log: Callable[[str], None] | None = None, detector: str = "loss") -> BaselineModel:
    """Train the baseline-referenced model (:class:`~classifier.model.baseline.BaselineModel`, the
    ``measured`` view) on paired files read by :func:`~classifier.model.baseline_data.load_pairs`.

    The model's ``info`` holds the provenance (files, their spec hashes, rows), the settings, the
    versions and the training time; :func:`~classifier.model.baseline_file.save_baseline_model` writes it.
    Raises ValueError (one line) when the pairs are too few (see
    :func:`~classifier.model.baseline_data.pairs_shortfall`)."""
    log = log or (lambda s: None)
    t0 = time.perf_counter()
    model = BaselineModel(coverage=coverage, false_alarm=false_alarm, families=list(families) if families else None,
                          n_splits=n_splits, random_state=random_state, detector=detector).fit(pairs.frame, log=log,
                                                                                               n_jobs=n_jobs)
    model.info = {
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "versions": _versions(),
        "data": {"files": [s["path"] for s in pairs.sources], "rows": int(len(pairs.frame)),
                 "spec_sha256": sorted({s["metadata"].get("spec_sha256", "") for s in pairs.sources}),
                 "sources": pairs.sources},
        "settings": {"view": model.view, "families": model.families, "n_splits": n_splits, "coverage": coverage,
                     "false_alarm": false_alarm, "detector": model.detector, "random_state": random_state},
        "trained_seconds": round(time.perf_counter() - t0, 1),
    }
    return model
