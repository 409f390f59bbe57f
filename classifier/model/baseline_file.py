"""The baseline model's file: a zip of ``manifest.json`` and ``payload.skops`` (format
``clamp-classifier-baseline-model`` version 1, unchanged since the model moved to this module).

The manifest holds the format, the payload's SHA-256, the input names, the cross-validated figures and
``info`` (provenance, held-out figures); the payload is skops (no pickle) of the fitted state
(:data:`STATE`), loaded only with the types of :data:`classifier.model.persistence.TRUSTED_TYPES` beside
skops's defaults. Loading reads the zip within :mod:`classifier.limits` and validates the state against the
manifest (:func:`classifier.model.file_validation.check_baseline`); each refusal is one ModelFileError line.

Example
-------
>>> save_baseline_model(model, "out/baseline.clamp-baseline", info={"data": ...})   # doctest: +SKIP
>>> load_baseline_model("classifier/shipped/baseline.clamp-baseline").change_threshold_   # doctest: +SKIP
"""
from __future__ import annotations

import hashlib
import json
import zipfile
from pathlib import Path

import skops.io as sio

from .baseline import BaselineModel
from .file_validation import Invalid, check_baseline
from .persistence import TRUSTED_TYPES, ModelFileError, _json_safe, read_members

BASELINE_FORMAT = "clamp-classifier-baseline-model"
BASELINE_FORMAT_VERSION = 1
#: the fitted attributes of a BaselineModel the payload holds
STATE = ("view", "coverage", "false_alarm", "families", "n_splits", "random_state", "columns", "family_",
         "family_scores_", "calibration_", "distribution_", "class_prior_", "prior_loosened_", "loss_widen_nm_",
         "loss_models_", "detector", "change_model_", "change_threshold_", "n_", "n_unchanged_", "guard_", "dropped_")
#: fitted attributes added since version 1, with the value a file written before them means
OPTIONAL_STATE = {"change_columns_": None}


def save_baseline_model(model: BaselineModel, path, info: dict | None = None):
    """Write a fitted :class:`BaselineModel` to ``path``: a zip of ``manifest.json`` (format, payload SHA-256,
    inputs, cross-validated figures, ``info``) and ``payload.skops`` (skops, no pickle; only the types of
    :data:`classifier.model.persistence.TRUSTED_TYPES` beside skops's defaults). Atomic."""
    blob = sio.dumps({**{k: getattr(model, k) for k in STATE},
                      **{k: getattr(model, k, v) for k, v in OPTIONAL_STATE.items()}})
    extra = sorted(set(sio.get_untrusted_types(data=blob)) - set(TRUSTED_TYPES))
    if extra:
        raise ModelFileError(f"the baseline model contains types not on TRUSTED_TYPES: {', '.join(extra)}")
    manifest = {"format": BASELINE_FORMAT, "format_version": BASELINE_FORMAT_VERSION,
                "payload_sha256": hashlib.sha256(blob).hexdigest(), "inputs": model.input_names,
                "cv": _json_safe(model.cv_), "info": _json_safe(info or {}),
                "install_range_nm": _json_safe(getattr(model, "install_range_", None))}
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
            z.writestr("manifest.json", json.dumps(manifest, indent=1, sort_keys=True))
            z.writestr("payload.skops", blob)
        tmp.replace(path)
    except BaseException:               # a failed or interrupted write leaves nothing behind
        tmp.unlink(missing_ok=True)
        raise
    return path


def load_baseline_model(path) -> BaselineModel:
    """Read a file of :func:`save_baseline_model`; :class:`~classifier.model.persistence.ModelFileError`
    (one line) when it is not one, is damaged or holds untrusted types."""
    path = Path(path)
    manifest, found = read_members(path, ("payload.skops",), ("manifest.json", "payload.skops"), "baseline model")
    blob = found["payload.skops"]
    if manifest.get("format") != BASELINE_FORMAT:
        raise ModelFileError(f"{path}: not a baseline model file (format {manifest.get('format')!r})")
    if manifest.get("format_version") != BASELINE_FORMAT_VERSION:
        raise ModelFileError(f"{path}: baseline model format version {manifest.get('format_version')!r}; this "
                             f"package reads {BASELINE_FORMAT_VERSION}")
    if hashlib.sha256(blob).hexdigest() != manifest.get("payload_sha256"):
        raise ModelFileError(f"{path}: the payload does not match its checksum (damaged or altered)")
    try:
        untrusted = sorted(set(sio.get_untrusted_types(data=blob)) - set(TRUSTED_TYPES))
        if untrusted:
            raise ModelFileError(f"{path}: untrusted types in the payload: {', '.join(untrusted)}")
        state = sio.loads(blob, trusted=list(TRUSTED_TYPES))
        model = BaselineModel.__new__(BaselineModel)
        for k in STATE:
            setattr(model, k, state[k])
        for k, v in OPTIONAL_STATE.items():
            setattr(model, k, state.get(k, v))
    except ModelFileError:
        raise
    except Exception as exc:  # noqa: BLE001 - skops raises many types for a payload it cannot read
        raise ModelFileError(f"{path}: the payload could not be read ({type(exc).__name__}: "
                             f"{' '.join(str(exc).split())[:160]})") from None
    try:
        check_baseline(manifest, model)
    except Invalid as exc:
        raise ModelFileError(f"{path}: {exc}") from None
    model.cv_ = manifest.get("cv", {})
    model.info_ = manifest.get("info", {})      # provenance: the training spec (protocol, installation law)
    if manifest.get("install_range_nm") is not None:       # the installation torques it was trained on (N m)
        model.install_range_ = tuple(float(v) for v in manifest["install_range_nm"])
    return model
