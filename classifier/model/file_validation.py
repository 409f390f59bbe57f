"""Validation of a model file's content before use: every array's shape, dtype and finiteness, the feature
names and units, the calibration levels, the class and bin counts, against the manifest.

A model file's checksums sit in its own manifest, so they catch damage, not tampering. What keeps a
rewritten file from crashing prediction half-way ("operands could not be broadcast") or answering from NaN
coefficients is this module, run on every load (:mod:`classifier.model.persistence`, both paths, and
:mod:`classifier.model.baseline_file`). Each refusal is :class:`Invalid` with one line naming the part
(``predict.npz s0.est.coef``, ``predict.json sets[1].calibration.set_levels``, ``payload.skops
set two_level_peak``); the loaders turn it into ``ModelFileError``.

The checks of one feature set with p features, c classes of the estimator, 14 torque bins, 3 severities:

=============================  ========================================================================
guard ``low high scale center  float (p,), finite; ``scale`` >= 1e-12; ``precision`` float (p, p), finite
mean_z``
guard names, units             the set's features, in order, in the manifest's units
``class_prior``                float (3,), finite, >= 0
calibration                    coverage in (0, 1); interval level and the 3 set levels in [0, 1]
``est.bins``, ``bin_prior``    int (k,) distinct bins in [0, 14); float (14,) >= 0 summing to 1
logistic                       ``mean scale`` (p,), scale >= 1e-12; ``classes`` int (c,) distinct in [0, 14);
                               ``coef`` (c, p) or (1, p) when c = 2; ``intercept`` (rows of coef,)
knn                            ``train`` (n, p), ``labels`` int (n,) in [0, c), ``k`` in [1, n]
=============================  ========================================================================

Every float of these is also at most :data:`MAX_MAGNITUDE` (1e12) in magnitude.

Example
-------
>>> import numpy as np
>>> check_array({"x": np.zeros(3)}, "x", (4,), "f", "predict.npz s0.")
Traceback (most recent call last):
...
classifier.model.file_validation.Invalid: predict.npz s0.x: shape (3,), expected (4,)
"""
from __future__ import annotations

import math

import numpy as np

from ..severity import SEVERITIES
from .numpy_estimators import N_BINS

GUARD_VECTORS = ("low", "high", "scale", "center", "mean_z")
#: the largest magnitude of any float of a model (the shipped model's largest is ~1e3): with it and
#: :data:`MIN_SCALE`, standardised scores stay below ~1e37 for any finite input, so softmax never meets
#: inf - inf (a coefficient of 1e300 answered NaN)
MAX_MAGNITUDE = 1e12
#: the smallest standardisation or robust scale (the shipped model's smallest is 1.6e-3)
MIN_SCALE = 1e-12
KINDS = {"f": "float", "i": "integer"}


class Invalid(ValueError):
    """One line: the part of the model file and what is wrong with it."""


def check_array(arrays: dict, key: str, shape: tuple, kind: str, where: str) -> np.ndarray:
    """``arrays[key]`` with the given shape and dtype kind (``"f"`` float, finite; ``"i"`` integer)."""
    if key not in arrays:
        raise Invalid(f"{where}{key}: missing")
    a = arrays[key]
    if isinstance(a, np.generic):
        a = np.asarray(a)
    if not isinstance(a, np.ndarray):
        raise Invalid(f"{where}{key}: not an array ({type(a).__name__})")
    ok_kind = a.dtype.kind in ("f", "i", "u") if kind == "f" else a.dtype.kind in ("i", "u")
    if not ok_kind:
        raise Invalid(f"{where}{key}: dtype {a.dtype}, expected {KINDS[kind]}")
    if tuple(a.shape) != tuple(shape):
        raise Invalid(f"{where}{key}: shape {tuple(a.shape)}, expected {tuple(shape)}")
    if kind == "f" and not np.all(np.isfinite(a)):
        raise Invalid(f"{where}{key}: {int(np.size(a) - np.isfinite(a).sum())} value(s) not finite")
    if kind == "f" and a.size and np.abs(a).max() > MAX_MAGNITUDE:
        raise Invalid(f"{where}{key}: values beyond {MAX_MAGNITUDE:g} in magnitude (largest {np.abs(a).max():.3g})")
    return a


def check_level(value, where: str, low: float = 0.0, high: float = 1.0, open_ends: bool = False) -> float:
    """A number in [low, high] ((low, high) with ``open_ends``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise Invalid(f"{where}: {value!r} is not a number")
    v = float(value)
    inside = (low < v < high) if open_ends else (low <= v <= high)
    if not (math.isfinite(v) and inside):
        raise Invalid(f"{where}: {v!r} is outside {'(' if open_ends else '['}{low:g}, {high:g}"
                      f"{')' if open_ends else ']'}")
    return v


def _positive(a: np.ndarray, where: str) -> None:
    if not np.all(a >= MIN_SCALE):
        raise Invalid(f"{where}: {int((~(a >= MIN_SCALE)).sum())} value(s) below {MIN_SCALE:g}")


def _int_range(a: np.ndarray, high: int, where: str, distinct: bool = False) -> None:
    if a.size and (a.min() < 0 or a.max() >= high):
        raise Invalid(f"{where}: values outside [0, {high})")
    if distinct and len(np.unique(a)) != len(a):
        raise Invalid(f"{where}: repeated values")


def check_calibration(cal: dict, where: str) -> None:
    """Coverage in (0, 1), interval level and one set level per severity in [0, 1]."""
    if not isinstance(cal, dict):
        raise Invalid(f"{where}: not a table")
    check_level(cal.get("coverage"), f"{where}.coverage", open_ends=True)
    check_level(cal.get("interval_level"), f"{where}.interval_level")
    levels = cal.get("set_levels")
    if not isinstance(levels, list) or len(levels) != len(SEVERITIES):
        raise Invalid(f"{where}.set_levels: expected {len(SEVERITIES)} levels, found {levels!r:.60}")
    for j, v in enumerate(levels):
        check_level(v, f"{where}.set_levels[{j}]")


def check_guard(guard: dict, arrays: dict, features: list, units: list, where_json: str, where: str) -> None:
    """The domain check of a set: names and units of the features, the range vectors and the precision."""
    if not isinstance(guard, dict):
        raise Invalid(f"{where_json}: not a table")
    if guard.get("feature_names") != features:
        raise Invalid(f"{where_json}.feature_names: not the set's features")
    if guard.get("units") != units:
        raise Invalid(f"{where_json}.units: not the manifest's units of the features")
    for k in ("tolerance", "joint_factor", "joint_limit"):
        check_level(guard.get(k), f"{where_json}.{k}", 0.0, 1e12)
    p = len(features)
    for k in GUARD_VECTORS:
        check_array(arrays, k, (p,), "f", where)
    _positive(arrays["scale"], f"{where}scale")
    check_array(arrays, "precision", (p, p), "f", where)


def check_bins(scalars: dict, est: dict, p: int, where_json: str, where: str) -> None:
    """The torque-bin estimator of a set (``est``: the arrays without the ``est.`` prefix)."""
    if not isinstance(scalars, dict):
        raise Invalid(f"{where_json}: not a table")
    check_level(scalars.get("smoothing"), f"{where_json}.smoothing")
    bins = check_array(est, "bins", (len(np.asarray(est.get("bins", ())).ravel()),), "i", where)
    if not 1 <= len(bins) <= N_BINS:
        raise Invalid(f"{where}bins: {len(bins)} bins, expected 1 to {N_BINS}")
    _int_range(bins, N_BINS, f"{where}bins", distinct=True)
    prior = check_array(est, "bin_prior", (N_BINS,), "f", where)
    if prior.min() < 0 or abs(prior.sum() - 1) > 1e-6:
        raise Invalid(f"{where}bin_prior: not a probability vector (sum {prior.sum():.6g})")
    kind = scalars.get("kind")
    if kind == "constant":
        return
    if kind not in ("logistic", "knn"):
        raise Invalid(f"{where_json}.kind: {kind!r} is not logistic, knn or constant")
    for k in ("mean", "scale"):
        check_array(est, k, (p,), "f", where)
    _positive(est["scale"], f"{where}scale")
    n_classes = len(np.asarray(est.get("classes", ())).ravel())
    classes = check_array(est, "classes", (n_classes,), "i", where)
    if n_classes < 2:
        raise Invalid(f"{where}classes: {n_classes} class(es), expected at least 2")
    _int_range(classes, N_BINS, f"{where}classes", distinct=True)
    if kind == "logistic":
        rows = 1 if n_classes == 2 else n_classes
        check_array(est, "coef", (rows, p), "f", where)
        check_array(est, "intercept", (rows,), "f", where)
    else:
        n = len(np.asarray(est.get("labels", ())).ravel())
        check_array(est, "train", (n, p), "f", where)
        _int_range(check_array(est, "labels", (n,), "i", where), n_classes, f"{where}labels")
        k = check_array(est, "k", (), "i", where)
        if not 1 <= int(k) <= n:
            raise Invalid(f"{where}k: {int(k)} neighbours of {n} training rows")


def manifest_sets(manifest: dict) -> list[tuple[str, list, list]]:
    """(name, feature names, units) of each of the manifest's feature sets."""
    fs = manifest.get("feature_sets")
    if not isinstance(fs, list) or not fs:
        raise Invalid("manifest.json feature_sets: missing or empty")
    out = []
    for j, f in enumerate(fs):
        feats = f.get("features") if isinstance(f, dict) else None
        if not isinstance(feats, list) or not feats or not all(isinstance(x, dict) for x in feats):
            raise Invalid(f"manifest.json feature_sets[{j}]: no feature list")
        names, units = [x.get("name") for x in feats], [x.get("unit") for x in feats]
        if not all(isinstance(v, str) for v in names + units + [f.get("name")]):
            raise Invalid(f"manifest.json feature_sets[{j}]: a set, feature or unit name that is not text")
        out.append((f.get("name"), names, units))
    return out


def check_set(entry: dict, arrays: dict, expected: tuple[str, list, list], i: int, part_json: str,
              part_arrays: str) -> None:
    """One feature set's entry and arrays (keys without the ``s<i>.`` prefix) against the manifest's."""
    name, features, units = expected
    wj, wa = f"{part_json} sets[{i}]", f"{part_arrays} s{i}."
    if not isinstance(entry, dict):
        raise Invalid(f"{wj}: not a table")
    if entry.get("name") != name:
        raise Invalid(f"{wj}.name: {entry.get('name')!r}, the manifest says {name!r}")
    if entry.get("features") != features:
        raise Invalid(f"{wj}.features: not the manifest's features of {name}")
    check_calibration(entry.get("calibration"), f"{wj}.calibration")
    check_guard(entry.get("guard"), arrays, features, units, f"{wj}.guard", wa)
    check_array(arrays, "class_prior", (len(SEVERITIES),), "f", wa)
    if arrays["class_prior"].min() < 0:
        raise Invalid(f"{wa}class_prior: negative values")
    if entry.get("estimator") is None:
        if not isinstance(entry.get("no_numpy_path"), str):
            raise Invalid(f"{wj}.estimator: missing, and no reason why (no_numpy_path)")
    else:
        est = {k[4:]: v for k, v in arrays.items() if k.startswith("est.")}
        check_bins(entry["estimator"], est, len(features), f"{wj}.estimator", f"{wa}est.")


def check_numpy_part(manifest: dict, meta, arrays: dict, part_json: str = "predict.json",
                     part_arrays: str = "predict.npz") -> None:
    """The numpy part (predict.json as a dict, predict.npz as {key: array}) against the manifest."""
    expected = manifest_sets(manifest)
    if not isinstance(meta, dict):
        raise Invalid(f"{part_json}: not a table")
    check_level(meta.get("coverage"), f"{part_json} coverage", open_ends=True)
    sets = meta.get("sets")
    if not isinstance(sets, list) or len(sets) != len(expected):
        raise Invalid(f"{part_json} sets: {len(sets) if isinstance(sets, list) else 'no'} feature sets, the "
                      f"manifest has {len(expected)}")
    known = {f"s{i}." for i in range(len(sets))}
    stray = sorted(k for k in arrays if k[:k.find(".") + 1] not in known)
    if stray:
        raise Invalid(f"{part_arrays} {stray[0]}: not an array of any feature set")
    for i, (entry, exp) in enumerate(zip(sets, expected)):
        sub = {k[len(f"s{i}."):]: v for k, v in arrays.items() if k.startswith(f"s{i}.")}
        check_set(entry, sub, exp, i, part_json, part_arrays)


def check_set_models(manifest: dict, set_models: list, part: str = "payload.skops") -> None:
    """The fitted sets of the skops payload against the manifest: each set read into the numpy part's
    arrays (:func:`classifier.model.numpy_file.export_set`, attributes only) and checked as those are; a
    family without a numpy path (hist_gb) has its estimator's input width checked."""
    from .numpy_file import export_set

    expected = manifest_sets(manifest)
    if len(set_models) != len(expected):
        raise Invalid(f"{part}: {len(set_models)} feature sets, the manifest has {len(expected)}")
    for i, (s, exp) in enumerate(zip(set_models, expected)):
        try:
            entry, arrays = export_set(i, s)
        except Invalid:
            raise
        except Exception as exc:  # noqa: BLE001 - a payload of the wrong objects fails in many ways
            raise Invalid(f"{part} set {exp[0]}: not a fitted feature set ({type(exc).__name__}: "
                          f"{' '.join(str(exc).split())[:120]})") from None
        sub = {k[len(f"s{i}."):]: v for k, v in arrays.items()}
        check_set(entry, sub, exp, i, f"{part} set {exp[0]}:", f"{part} set {exp[0]}:")
        if entry.get("estimator") is None:
            width = getattr(getattr(s.distribution, "estimator_", None), "n_features_in_", len(exp[1]))
            if width != len(exp[1]):
                raise Invalid(f"{part} set {exp[0]}: the estimator takes {width} features, the set has "
                              f"{len(exp[1])}")


def _width(est, what: str, p: int, where: str) -> None:
    width = getattr(est, "n_features_in_", None)
    if width != p:
        raise Invalid(f"{where} {what}: takes {width} inputs, the manifest lists {p}")


def _fraction(model, name: str, where: str) -> None:
    check_level(getattr(model, name, None), f"{where} {name}", open_ends=True)


def check_baseline(manifest: dict, model, part: str = "payload.skops") -> None:
    """A loaded baseline model's state against its manifest: the inputs, the fractions in (0, 1), the
    calibration levels, the torque estimator's arrays (as the numpy part's rules), the domain guard's arrays,
    the preload-loss and change models' input widths, the finite thresholds."""
    from .numpy_estimators import NotExportable, export_bins

    inputs = manifest.get("inputs")
    if not isinstance(inputs, list) or not inputs or not all(isinstance(x, str) for x in inputs):
        raise Invalid("manifest.json inputs: missing or not a list of names")
    try:
        names = list(model.input_names)
    except Exception as exc:  # noqa: BLE001 - a state of the wrong objects fails in many ways
        raise Invalid(f"{part} view/columns: not a baseline model's ({type(exc).__name__})") from None
    if names != inputs:
        raise Invalid(f"{part} inputs: not the manifest's inputs")
    p = len(inputs)
    for name in ("coverage", "false_alarm"):
        _fraction(model, name, part)
    cal = getattr(model, "calibration_", None)
    check_calibration({"coverage": getattr(cal, "coverage", None),
                       "interval_level": getattr(cal, "interval_level_", None),
                       "set_levels": list(getattr(cal, "set_levels_", None) or [])}, f"{part} calibration_")
    try:
        scalars, arrays = export_bins(model.distribution_)
        check_bins(scalars, arrays, p, f"{part} distribution_", f"{part} distribution_.")
    except NotExportable:
        _width(getattr(model.distribution_, "estimator_", None), "distribution_", p, part)
    except Invalid:
        raise
    except Exception as exc:  # noqa: BLE001
        raise Invalid(f"{part} distribution_: not a torque-bin model ({type(exc).__name__})") from None
    check_array({"class_prior_": np.asarray(getattr(model, "class_prior_", None))}, "class_prior_",
                (len(SEVERITIES),), "f", f"{part} ")
    try:
        guard = model.guard_.domain_check()
    except Exception as exc:  # noqa: BLE001
        raise Invalid(f"{part} guard_: not a domain guard ({type(exc).__name__})") from None
    check_guard(guard.scalars(), guard.arrays(), inputs, list(guard.units), f"{part} guard_", f"{part} guard_.")
    losses = getattr(model, "loss_models_", None)
    if not isinstance(losses, list) or len(losses) != 3:
        raise Invalid(f"{part} loss_models_: expected 3 quantile models")
    for j, m in enumerate(losses):
        _width(m, f"loss_models_[{j}]", p, part)
    if getattr(model, "change_model_", None) is not None:
        cols = getattr(model, "change_columns_", None)      # the "frequency" detector: a subset of the inputs
        if cols is not None:
            if (not isinstance(cols, (list, tuple)) or not cols or len(set(cols)) != len(cols)
                    or not all(isinstance(c, (int, np.integer)) and 0 <= int(c) < p for c in cols)):
                raise Invalid(f"{part} change_columns_: {cols!r:.60} is not a list of distinct input indices below {p}")
        _width(model.change_model_, "change_model_", p if cols is None else len(cols), part)
    for name in ("change_threshold_", "loss_widen_nm_", "prior_loosened_"):
        v = getattr(model, name, None)
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or math.isnan(v):
            raise Invalid(f"{part} {name}: {v!r:.40} is not a number")
