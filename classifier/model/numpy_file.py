"""The numpy part of a model file: what prediction needs, as plain arrays beside the skops payload.

Two zip members (:mod:`classifier.model.persistence` writes them and records their sha256 in the manifest):

    predict.json   per feature set: name, features, family, class prior, the calibration's coverage and
                   levels, the domain check's names/units/scalars, the estimator's kind and smoothing;
                   ``null`` estimator parts for a family without a numpy path (with the reason)
    predict.npz    the arrays, keys ``s<i>.<name>`` (standardisation mean/scale, logistic coefficients and
                   intercepts, or the k-NN training matrix and labels; bins and bin prior; domain check
                   arrays); read with ``allow_pickle=False``

:func:`export_parts` builds both from a fitted model (reading attributes only); :func:`model_from_parts` builds
a :class:`~classifier.model.trained.TrainedModel` whose sub-models predict with numpy alone
(:class:`~classifier.model.numpy_estimators.NumpyTorqueBins`,
:class:`~classifier.model.domain_check.DomainCheck`). Nothing here imports scikit-learn or skops.

Add the numpy part to a model file without retraining (load through skops, export, save)::

    python -m classifier.model.persistence MODEL [MODEL...]
"""
from __future__ import annotations

import io
import json
import zipfile

import numpy as np

from .. import limits
from ..errors import ClampError
from .domain_check import DomainCheck
from .numpy_estimators import NotExportable, NumpyTorqueBins, export_bins
from .predictive import PredictiveCalibration
from .trained import SetModel, TrainedModel

META = "predict.json"
ARRAYS = "predict.npz"
LAYOUT = 1                  # version of the two members' layout


class NumpyPartError(ClampError, ValueError):
    """A model file's numpy part that is not one this package writes (a member not an array, another layout);
    :mod:`classifier.model.persistence` reports it as the model file's error."""


def export_set(i: int, s: SetModel) -> tuple[dict, dict]:
    """(predict.json entry, {``s<i>.<key>``: array}) of fitted set ``i`` (reads attributes only)."""
    cal = s.calibration
    guard = s.guard.domain_check() if hasattr(s.guard, "domain_check") else s.guard
    entry = {"name": s.name, "features": list(s.features), "family": s.family,
             "calibration": {"coverage": float(cal.coverage), "interval_level": float(cal.interval_level_),
                             "set_levels": [float(v) for v in cal.set_levels_]},
             "guard": guard.scalars()}
    arrays = {"class_prior": np.asarray(s.class_prior, float), **guard.arrays()}
    try:
        est_scalars, est_arrays = export_bins(s.distribution)
        entry["estimator"], entry["no_numpy_path"] = est_scalars, None
        arrays.update({f"est.{k}": v for k, v in est_arrays.items()})
    except NotExportable as exc:
        entry["estimator"], entry["no_numpy_path"] = None, f"family {s.family}: {exc}"
    return entry, {f"s{i}.{k}": v for k, v in arrays.items()}


def export_parts(model: TrainedModel) -> tuple[bytes, bytes]:
    """(predict.json bytes, predict.npz bytes) of a fitted model."""
    sets, arrays = [], {}
    for i, s in enumerate(model.set_models):
        entry, arr = export_set(i, s)
        sets.append(entry)
        arrays.update(arr)
    meta = {"layout": LAYOUT, "coverage": float(model.coverage), "sets": sets}
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return json.dumps(meta, indent=1, sort_keys=True).encode(), buf.getvalue()


def missing_numpy_path(meta: dict) -> list[str]:
    """Why the numpy path cannot serve the model: one line per feature set without it ([] when it can)."""
    return [f"{e['name']}: {e['no_numpy_path']}" for e in meta.get("sets", []) if e.get("no_numpy_path")]


def read_arrays(npz_bytes: bytes) -> dict[str, np.ndarray]:
    """The arrays of a predict.npz, each member's size checked in the npz's directory and while inflating
    (:data:`classifier.limits.MODEL_ARRAY_BYTES`), no pickle; LimitError, ValueError or BadZipFile."""
    out = {}
    with zipfile.ZipFile(io.BytesIO(npz_bytes)) as z:
        limits.check_zip_directory(z, limits.MODEL_MEMBERS * 64)
        for name in z.namelist():
            if not name.endswith(".npy"):
                raise NumpyPartError(f"member {name!r} is not a .npy array")
            raw = limits.read_zip_member(z, name, limits.MODEL_ARRAY_BYTES)
            out[name[:-4]] = np.load(io.BytesIO(raw), allow_pickle=False)
    return out


def read_parts(meta_bytes: bytes, npz_bytes: bytes) -> tuple[dict, dict[str, np.ndarray]]:
    """(predict.json as a dict, predict.npz as {key: array}); ValueError on a layout this package does not
    read."""
    meta = json.loads(meta_bytes)
    if not isinstance(meta, dict) or meta.get("layout") != LAYOUT:
        got = meta.get("layout") if isinstance(meta, dict) else type(meta).__name__
        raise NumpyPartError(f"numpy part layout {got!r}, this package reads {LAYOUT}")
    return meta, read_arrays(npz_bytes)


def model_from_arrays(meta: dict, arrays: dict, cv_by_set: dict, info: dict) -> TrainedModel:
    """The model of the two parts as :func:`read_parts` gives them, once
    :func:`classifier.model.file_validation.check_numpy_part` accepted them. ``cv_by_set``: set name -> CV
    record (from the manifest)."""
    sets = []
    for i, e in enumerate(meta["sets"]):
        a = {k[len(f"s{i}."):]: v for k, v in arrays.items() if k.startswith(f"s{i}.")}
        est = {k[4:]: v for k, v in a.items() if k.startswith("est.")}
        c = e["calibration"]
        sets.append(SetModel(
            e["name"], list(e["features"]), NumpyTorqueBins.from_parts(e["estimator"], est),
            PredictiveCalibration.from_levels(c["coverage"], c["interval_level"], c["set_levels"]),
            DomainCheck.from_parts(e["guard"], a), e["family"], np.asarray(a["class_prior"], float),
            cv_by_set.get(e["name"], {})))
    return TrainedModel(sets, coverage=meta["coverage"], info=info)


def model_from_parts(meta_bytes: bytes, npz_bytes: bytes, cv_by_set: dict, info: dict) -> TrainedModel:
    """The model of the two members, unvalidated (the loader validates between :func:`read_parts` and
    :func:`model_from_arrays`)."""
    meta, arrays = read_parts(meta_bytes, npz_bytes)
    return model_from_arrays(meta, arrays, cv_by_set, info)
