"""Rewriting the shipped model or baseline file as a tamperer would: members replaced, checksums recomputed."""
from __future__ import annotations

import hashlib
import io
import json
import zipfile
from pathlib import Path

import numpy as np

from classifier.resources import SHIPPED_MODEL

SHIPPED_BASELINE = Path(SHIPPED_MODEL).with_name("baseline.clamp-baseline")


def members(path=SHIPPED_MODEL) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def arrays(npz: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(npz), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def npz_bytes(arrs: dict) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrs)
    return buf.getvalue()


def write(path, parts: dict[str, bytes], resum: bool = True) -> Path:
    """A model zip of ``parts``; with ``resum`` the manifest's checksums are recomputed (a tamperer's file)."""
    parts = dict(parts)
    if resum and "manifest.json" in parts:
        man = json.loads(parts["manifest.json"])
        if isinstance(man, dict):
            if "payload.skops" in parts:
                man["payload_sha256"] = hashlib.sha256(parts["payload.skops"]).hexdigest()
            if isinstance(man.get("numpy_sha256"), dict):
                man["numpy_sha256"] = {k: hashlib.sha256(parts[k]).hexdigest() for k in man["numpy_sha256"]
                                       if k in parts}
            parts["manifest.json"] = json.dumps(man).encode()
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in parts.items():
            z.writestr(name, data)
    return Path(path)


def with_arrays(path, change) -> Path:
    """The shipped model with ``change(arrays)`` applied to predict.npz, checksums recomputed."""
    parts = members()
    arrs = arrays(parts["predict.npz"])
    change(arrs)
    parts["predict.npz"] = npz_bytes(arrs)
    return write(path, parts)
