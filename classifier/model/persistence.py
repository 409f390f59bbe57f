"""Model files: skops payload + JSON manifest in one zip, checked on load.

Layout of a model file (a zip archive, extension ``.clamp-model`` by convention)::

    manifest.json    format name and version, sha256 of the payload, feature names/units/descriptions per
                     feature set, training provenance (data spec hash, files, seed), versions, metrics
    payload.skops    the fitted estimators (skops format: no pickle)
    predict.json     what prediction needs, as plain values and arrays (:mod:`classifier.model.numpy_file`):
    predict.npz      read with numpy alone (``allow_pickle=False``), so that predicting imports neither
                     scikit-learn nor skops; both members' sha256 in the manifest (``numpy_sha256``)

Format versions: 3 (this layout); 2 (no numpy part: loaded through skops, and :func:`load_predictor` says
so); older ones are refused with a message.

:func:`load_model` gives the fitted estimators (skops); :func:`load_predictor` gives a model fit to predict
through the numpy part when every feature set has one (families logistic and knn), else through skops,
recording which in ``model.prediction_path``.

Loading checks, in order: it is a zip with both members; the format name; the format version is not newer
than :data:`FORMAT_VERSION`; the payload's sha256 matches the manifest (a tampered or damaged file is refused);
every type the payload would instantiate is on the explicit :data:`TRUSTED_TYPES` list (skops refuses
anything else; ``trust=True`` is never used); the feature names and units match this package's
:data:`classifier.features.FEATURES` (a model made for other features is refused); every array, level and
count of the part used is valid against the manifest (:mod:`classifier.model.file_validation`: shapes,
dtypes, finite values, calibration levels in [0, 1], class and bin counts). Every read is bounded
(:mod:`classifier.limits`: the file, the member count, each member from the zip's directory and while
inflating, each array of the numpy part). Any failure raises :class:`ModelFileError` with one line naming
the part.

The checksum protects integrity, not authenticity: whoever can rewrite the file can rewrite the manifest too;
safety against code execution comes from skops and the trusted-type list, against wrong or hostile content
from the validation and the size limits.

Example
-------
>>> save_model(model, "clamp.clamp-model")                       # doctest: +SKIP
>>> model = load_model("clamp.clamp-model")                      # doctest: +SKIP
>>> shipped = "classifier/shipped/default.clamp-model"
>>> load_predictor(shipped).prediction_path      # numpy only, no scikit-learn imported
'numpy'
>>> read_manifest(shipped)["info"]["data"]["rows"]         # rows it was trained on
10000
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import zipfile
import zlib
from pathlib import Path

from .. import limits
from ..errors import ClampError
from ..features import FEATURE_UNITS, FEATURES
from . import numpy_file
from .file_validation import Invalid, check_numpy_part, check_set_models, manifest_sets
from .trained import SetModel, TrainedModel

FORMAT_NAME = "clamp-classifier-model"
#: Version of the file layout and payload structure; bump on any incompatible change.
FORMAT_VERSION = 3
#: The oldest version still read (2: the same payload, no numpy part).
MIN_FORMAT_VERSION = 2
MANIFEST = "manifest.json"
PAYLOAD = "payload.skops"
NUMPY_MEMBERS = (numpy_file.META, numpy_file.ARRAYS)

#: Types outside skops's default trust that a model payload may contain; nothing else is loaded.
TRUSTED_TYPES: tuple[str, ...] = (
    "classifier.model.ood.DomainGuard",
    "classifier.model.predictive.PredictiveCalibration",
    "classifier.model.torque_model.TorqueBinClassifier",
    "scipy._lib.array_api_compat.numpy._aliases.asarray",
    "scipy.interpolate._bsplines.BSpline",
    "sklearn.calibration._CalibratedClassifier",
    "sklearn.calibration._SigmoidCalibration",
    "sklearn.ensemble._hist_gradient_boosting.predictor.TreePredictor",
    "sklearn.tree._tree.Tree",
    "sklearn.isotonic.IsotonicRegression",
    "sklearn.metrics._dist_metrics.EuclideanDistance64",
    "sklearn.neighbors._kd_tree.KDTree",
    "sklearn.neighbors._ball_tree.BallTree",
)


class ModelFileError(ClampError):
    """A model file that cannot be used: damaged, tampered, too new, untrusted content or other features."""


def _json_safe(obj):
    return json.loads(json.dumps(obj, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def save_model(model: TrainedModel, path: str | os.PathLike) -> Path:
    """Write ``model`` to ``path`` (atomically: a temporary file renamed into place). Returns the path.

    Raises ModelFileError if the payload would need a type not on TRUSTED_TYPES (it could not be loaded).
    """
    import skops.io as sio  # all of scikit-learn (~2 s): only on the skops path, never for predict

    payload = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "coverage": float(model.coverage),
        "set_models": [s.to_payload() for s in model.set_models],
    }
    blob = sio.dumps(payload)
    extra = sorted(set(sio.get_untrusted_types(data=blob)) - set(TRUSTED_TYPES))
    if extra:
        raise ModelFileError(f"the model contains types not on TRUSTED_TYPES: {', '.join(extra)}")
    by_name = {f.name: f for f in FEATURES}
    manifest = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "payload_sha256": hashlib.sha256(blob).hexdigest(),
        "feature_sets": [
            {**s.manifest_entry(),
             "features": [{"name": n, "unit": by_name[n].unit, "description": by_name[n].description}
                          for n in s.features]}
            for s in model.set_models],
        "coverage": float(model.coverage),
        "info": _json_safe(model.info),
    }
    members = dict(zip(NUMPY_MEMBERS, numpy_file.export_parts(model)))
    manifest["numpy_sha256"] = {k: hashlib.sha256(v).hexdigest() for k, v in members.items()}
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
            z.writestr(MANIFEST, json.dumps(manifest, indent=1, sort_keys=True))
            z.writestr(PAYLOAD, blob)
            for name, data in members.items():
                z.writestr(name, data)
        tmp.replace(path)
    except BaseException:               # a failed or interrupted write leaves nothing behind
        tmp.unlink(missing_ok=True)
        raise
    return path


def member_limit(name: str) -> int:
    """The inflated size limit of a zip member of a model or baseline file (bytes)."""
    return limits.MODEL_META_BYTES if name.endswith(".json") else limits.MODEL_MEMBER_BYTES


def read_members(path: Path, wanted: tuple[str, ...], required: tuple[str, ...], kind: str = "clamp model"
                 ) -> tuple[dict, dict[str, bytes]]:
    """The manifest (a dict) and the ``wanted`` members present of a model or baseline zip, with the size
    limits of :mod:`classifier.limits` (the file, the member count, each member from the zip's directory and
    while inflating). ModelFileError naming the file and the part."""
    if not path.is_file():
        raise ModelFileError(f"no such {kind.replace('clamp ', '')} file: {path}")
    try:
        limits.check_file_size(path, limits.MODEL_FILE_BYTES, "the file")
        with zipfile.ZipFile(path) as z:
            limits.check_zip_directory(z, limits.MODEL_MEMBERS)
            names = set(z.namelist())
            if not set(required) <= names:
                raise ModelFileError(f"{path}: not a {kind} file (missing "
                                     f"{' or '.join(sorted(set(required) - names))})")
            manifest = json.loads(limits.read_zip_member(z, MANIFEST, limits.MODEL_META_BYTES))
            found = {m: limits.read_zip_member(z, m, member_limit(m)) for m in wanted if m in names}
    except limits.LimitError as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, ValueError, EOFError, RuntimeError, NotImplementedError,
            zlib.error) as exc:
        raise ModelFileError(f"{path}: not a {kind} file ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split())[:160]})") from None
    if not isinstance(manifest, dict):
        raise ModelFileError(f"{path}: not a {kind} file (the manifest is not a table)")
    return manifest, found


def _open(path: Path, members: tuple[str, ...] = (PAYLOAD,)) -> tuple[dict, dict[str, bytes]]:
    """The manifest and the wanted members present ({name: bytes}); the payload must be there."""
    return read_members(path, members, (MANIFEST, PAYLOAD))


def read_manifest(path: str | os.PathLike) -> dict:
    """The manifest of a model file (no estimators loaded; format name and version checked)."""
    path = Path(path)
    manifest, _ = _open(path, ())
    _check_manifest(path, manifest)
    return manifest


def _check_manifest(path: Path, manifest: dict) -> None:
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT_NAME:
        raise ModelFileError(f"{path}: not a clamp model file (format {manifest.get('format')!r})"
                             if isinstance(manifest, dict) else f"{path}: not a clamp model file")
    version = manifest.get("format_version")
    if not isinstance(version, int):
        raise ModelFileError(f"{path}: no valid format_version in the manifest")
    if version > FORMAT_VERSION:
        raise ModelFileError(f"{path}: model format version {version} is newer than this package reads "
                             f"({FORMAT_VERSION}); upgrade clamp-classifier")
    if not isinstance(manifest.get("info", {}), dict):
        raise ModelFileError(f"{path}: manifest.json info: not a table")
    if version < MIN_FORMAT_VERSION:
        raise ModelFileError(f"{path}: model format version {version} predates the torque-distribution models "
                             f"(version {MIN_FORMAT_VERSION}); retrain it with clamp train")


def _untrusted_names(exc: Exception) -> str:
    """The type names skops refused, from its exception (its message lists them)."""
    found = getattr(exc, "unsafe_set", None) or getattr(exc, "args", [None])[0]
    if isinstance(found, (set, list, tuple)):
        return ", ".join(sorted(str(t) for t in found))
    return " ".join(str(exc).split())


def _check_features(path: Path, manifest: dict) -> None:
    try:
        manifest_sets(manifest)
    except Invalid as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    for fs in manifest["feature_sets"]:
        for f in fs["features"]:
            unit = FEATURE_UNITS.get(f.get("name"))
            if unit is None:
                raise ModelFileError(f"{path}: made for other features: {f.get('name')!r} is not a feature of "
                                     f"this package")
            if unit != f.get("unit"):
                raise ModelFileError(f"{path}: made for other features: {f['name']} in {f.get('unit')!r}, "
                                     f"this package uses {unit!r}")


def _cv_of(manifest: dict, name: str) -> dict:
    """The cross-validated record of set ``name`` in the manifest's info ({} when it has none)."""
    info = manifest.get("info")
    metrics = info.get("metrics") if isinstance(info, dict) else None
    record = metrics.get(name) if isinstance(metrics, dict) else None
    return record if isinstance(record, dict) else {}


def _check_sets(path: Path, manifest: dict, set_entries) -> None:
    """The payload's (or numpy part's) feature sets are the manifest's, in order, with the same features."""
    fs = manifest.get("feature_sets", [])
    if len(set_entries) != len(fs) or not set_entries:
        raise ModelFileError(f"{path}: manifest and payload disagree on the feature sets")
    for sp, f in zip(set_entries, fs):
        if list(sp["features"]) != [x["name"] for x in f["features"]]:
            raise ModelFileError(f"{path}: manifest and payload disagree on the features of {sp['name']}")


def load_model(path: str | os.PathLike) -> TrainedModel:
    """Load and check a model file with its fitted estimators (skops; see the module docstring for the
    checks). Raises ModelFileError."""
    # here, not at the top: skops imports all of scikit-learn (2.5 s of CPU in bench_startup.py), which
    # load_predictor's numpy path must not pay
    import skops.io as sio  # all of scikit-learn (~2 s): only on the skops path, never for predict
    from skops.io.exceptions import UntrustedTypesFoundException

    path = Path(path)
    manifest, found = _open(path)
    blob = found[PAYLOAD]
    _check_manifest(path, manifest)
    if hashlib.sha256(blob).hexdigest() != manifest.get("payload_sha256"):
        raise ModelFileError(f"{path}: payload checksum mismatch: the file was modified or damaged")
    _check_features(path, manifest)
    # One pass over the payload: skops audits the whole tree against its defaults plus TRUSTED_TYPES and
    # refuses the file before constructing anything if a type is on neither list (the same check as
    # get_untrusted_types + a comparison, which would walk the 3,000-node tree a second time).
    try:
        payload = sio.loads(blob, trusted=list(TRUSTED_TYPES))
    except UntrustedTypesFoundException as exc:
        raise ModelFileError(f"{path}: payload contains untrusted type(s): {_untrusted_names(exc)}") from None
    except Exception as exc:
        raise ModelFileError(f"{path}: payload could not be loaded ({type(exc).__name__}: "
                             f"{str(exc).splitlines()[0] if str(exc) else ''})") from None
    if not isinstance(payload, dict):
        raise ModelFileError(f"{path}: payload.skops: not a model payload ({type(payload).__name__})")
    if payload.get("format_version") != manifest["format_version"]:
        raise ModelFileError(f"{path}: manifest and payload disagree on the format version")
    try:
        _check_sets(path, manifest, payload["set_models"])
        sets = [SetModel.from_payload(sp, _cv_of(manifest, sp["name"])) for sp in payload["set_models"]]
        check_set_models(manifest, sets)
        coverage = payload["coverage"]
    except Invalid as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ModelFileError(f"{path}: payload.skops: not a model payload ({type(exc).__name__}: {exc})") from None
    return TrainedModel(sets, coverage=coverage, info=manifest.get("info", {}))


def _numpy_members(path: Path, manifest: dict, found: dict) -> tuple[bytes, bytes] | None:
    """The checked numpy members, or None when the file has none (format 2)."""
    sums = manifest.get("numpy_sha256")
    if manifest["format_version"] < 3 or not sums:
        return None
    for name in NUMPY_MEMBERS:
        if name not in found:
            raise ModelFileError(f"{path}: the manifest lists {name} but the file lacks it")
        if hashlib.sha256(found[name]).hexdigest() != sums.get(name):
            raise ModelFileError(f"{path}: {name} checksum mismatch: the file was modified or damaged")
    return found[NUMPY_MEMBERS[0]], found[NUMPY_MEMBERS[1]]


def load_predictor(path: str | os.PathLike) -> TrainedModel:
    """A model to predict with: from the file's numpy part when every feature set has one (no scikit-learn or
    skops imported), else :func:`load_model`. ``model.prediction_path`` says which and why.
    The same checks as :func:`load_model` (checksums of the members used, format, features). Raises
    ModelFileError."""
    path = Path(path)
    manifest, found = _open(path, NUMPY_MEMBERS)
    _check_manifest(path, manifest)
    _check_features(path, manifest)
    parts = _numpy_members(path, manifest, found)
    if parts is None:
        why = f"the file (model format version {manifest['format_version']}) has no numpy part"
    else:
        meta, arrays = _read_numpy_part(path, manifest, parts)
        why = "; ".join(numpy_file.missing_numpy_path(meta))
    if why:
        model = load_model(path)
        model.prediction_path = f"skops (scikit-learn): {why}"
        return model
    cv = {fs.get("name"): _cv_of(manifest, fs.get("name")) for fs in manifest.get("feature_sets", [])}
    model = numpy_file.model_from_arrays(meta, arrays, cv, manifest.get("info", {}))
    model.prediction_path = "numpy"
    return model


def _read_numpy_part(path: Path, manifest: dict, parts: tuple[bytes, bytes]) -> tuple[dict, dict]:
    """predict.json and predict.npz read (with their limits) and validated against the manifest
    (:func:`classifier.model.file_validation.check_numpy_part`); ModelFileError naming the part."""
    try:
        meta, arrays = numpy_file.read_parts(*parts)
        check_numpy_part(manifest, meta, arrays, NUMPY_MEMBERS[0], NUMPY_MEMBERS[1])
    except (Invalid, limits.LimitError) as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    except (ValueError, KeyError, TypeError, OSError, EOFError, zipfile.BadZipFile, RuntimeError, NotImplementedError,
            zlib.error) as exc:
        raise ModelFileError(f"{path}: the numpy part could not be read ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split())[:160]})") from None
    return meta, arrays


def main(argv=None) -> int:  # pragma: no cover - a maintenance command, run by hand
    """``python -m classifier.model.persistence MODEL...``: rewrite model files with their numpy part (load
    through skops, export, save; no retraining)."""
    ap = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    ap.add_argument("models", nargs="+")
    for path in ap.parse_args(argv).models:
        save_model(load_model(path), path)
        print(f"{path}: numpy part written")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
