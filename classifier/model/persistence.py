"""Model files: skops payload + JSON manifest in one zip, checked on load.

Layout of a model file (a zip archive, extension ``.clamp-model`` by convention)::

    manifest.json    format name and version, sha256 of the payload, feature names/units/descriptions per
                     feature set, training provenance (data spec hash, files, seed), versions, metrics
    payload.skops    the fitted estimators (skops format: no pickle)

Loading checks, in order: it is a zip with both members; the format name; the format version is not newer
than :data:`FORMAT_VERSION`; the payload's sha256 matches the manifest (a tampered or damaged file is refused);
every type the payload would instantiate is on the explicit :data:`TRUSTED_TYPES` list (skops refuses
anything else; ``trust=True`` is never used); the feature names and units match this package's
:data:`classifier.features.FEATURES` (a model made for other features is refused). Any failure raises
:class:`ModelFileError` with one line.

The checksum protects integrity, not authenticity: whoever can rewrite the file can rewrite the manifest too;
safety against code execution comes from skops and the trusted-type list.

Example
-------
>>> save_model(model, "clamp.clamp-model")                       # doctest: +SKIP
>>> model = load_model("clamp.clamp-model")                      # doctest: +SKIP
>>> read_manifest("clamp.clamp-model")["info"]["data"]["spec_sha256"]   # doctest: +SKIP
"""
from __future__ import annotations

import hashlib
import json
import os
import zipfile
from pathlib import Path

from ..errors import ClampError
from ..features import FEATURE_UNITS, FEATURES
from .trained import SetModel, TrainedModel

FORMAT_NAME = "clamp-classifier-model"
#: Version of the file layout and payload structure; bump on any incompatible change.
FORMAT_VERSION = 2
MANIFEST = "manifest.json"
PAYLOAD = "payload.skops"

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
    import skops.io as sio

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
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr(MANIFEST, json.dumps(manifest, indent=1, sort_keys=True))
        z.writestr(PAYLOAD, blob)
    tmp.replace(path)
    return path


def _open(path: Path) -> tuple[dict, bytes]:
    if not path.is_file():
        raise ModelFileError(f"no such model file: {path}")
    try:
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            if MANIFEST not in names or PAYLOAD not in names:
                raise ModelFileError(f"{path}: not a clamp model file (missing {MANIFEST} or {PAYLOAD})")
            manifest = json.loads(z.read(MANIFEST))
            blob = z.read(PAYLOAD)
    except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, ValueError) as exc:
        raise ModelFileError(f"{path}: not a clamp model file ({type(exc).__name__}: {exc})") from None
    return manifest, blob


def read_manifest(path: str | os.PathLike) -> dict:
    """The manifest of a model file (no estimators loaded; format name and version checked)."""
    path = Path(path)
    manifest, _ = _open(path)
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
    if version < FORMAT_VERSION:
        raise ModelFileError(f"{path}: model format version {version} predates the torque-distribution models "
                             f"(version {FORMAT_VERSION}); retrain it with clamp train")


def _untrusted_names(exc: Exception) -> str:
    """The type names skops refused, from its exception (its message lists them)."""
    found = getattr(exc, "unsafe_set", None) or getattr(exc, "args", [None])[0]
    if isinstance(found, (set, list, tuple)):
        return ", ".join(sorted(str(t) for t in found))
    return " ".join(str(exc).split())


def load_model(path: str | os.PathLike) -> TrainedModel:
    """Load and check a model file (see the module docstring for the checks). Raises ModelFileError."""
    import skops.io as sio

    path = Path(path)
    manifest, blob = _open(path)
    _check_manifest(path, manifest)
    if hashlib.sha256(blob).hexdigest() != manifest.get("payload_sha256"):
        raise ModelFileError(f"{path}: payload checksum mismatch: the file was modified or damaged")
    for fs in manifest.get("feature_sets", []):
        for f in fs.get("features", []):
            unit = FEATURE_UNITS.get(f.get("name"))
            if unit is None:
                raise ModelFileError(f"{path}: made for other features: {f.get('name')!r} is not a feature of "
                                     f"this package")
            if unit != f.get("unit"):
                raise ModelFileError(f"{path}: made for other features: {f['name']} in {f.get('unit')!r}, "
                                     f"this package uses {unit!r}")
    # One pass over the payload: skops audits the whole tree against its defaults plus TRUSTED_TYPES and
    # refuses the file before constructing anything if a type is on neither list (the same check as
    # get_untrusted_types + a comparison, which would walk the 3,000-node tree a second time).
    from skops.io.exceptions import UntrustedTypesFoundException

    try:
        payload = sio.loads(blob, trusted=list(TRUSTED_TYPES))
    except UntrustedTypesFoundException as exc:
        raise ModelFileError(f"{path}: payload contains untrusted type(s): {_untrusted_names(exc)}") from None
    except Exception as exc:
        raise ModelFileError(f"{path}: payload could not be loaded ({type(exc).__name__}: "
                             f"{str(exc).splitlines()[0] if str(exc) else ''})") from None
    if payload.get("format_version") != manifest["format_version"]:
        raise ModelFileError(f"{path}: manifest and payload disagree on the format version")
    sets = []
    for sp, fs in zip(payload["set_models"], manifest["feature_sets"]):
        if list(sp["features"]) != [f["name"] for f in fs["features"]]:
            raise ModelFileError(f"{path}: manifest and payload disagree on the features of {sp['name']}")
        cv = manifest.get("info", {}).get("metrics", {}).get(sp["name"], {})
        sets.append(SetModel.from_payload(sp, cv))
    if len(sets) != len(manifest["feature_sets"]) or not sets:
        raise ModelFileError(f"{path}: manifest and payload disagree on the feature sets")
    return TrainedModel(sets, coverage=payload["coverage"], info=manifest.get("info", {}))
