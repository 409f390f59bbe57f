"""The protocol study's per-candidate evaluation cache: the figures (JSON) and the per-row answers (NPZ) of
one candidate, kept beside its data so that a study stopped part-way (or re-run to rewrite the report)
does not train its models again.

An entry is valid only for the same data files (their SHA-256), bootstrap size and :data:`VERSION`; anything
else is recomputed. Bump :data:`VERSION` when the evaluation changes.
"""
from __future__ import annotations

import json
import os
from dataclasses import fields
from pathlib import Path

import numpy as np

from ..resources import file_sha256
from .protocol_study_eval import PairRows, SingleRows

#: version of the evaluation whose results are cached
VERSION = 1


def cache_key(paths: dict, n_boot: int) -> dict:
    """What an entry must match: the data files' SHA-256, the bootstrap size, the version."""
    return {"version": VERSION, "n_boot": int(n_boot), "data": {k: file_sha256(p) for k, p in sorted(paths.items())}}


def _save_rows(path: Path, rows: dict) -> None:
    arrays = {}
    for mode, r in rows.items():
        for f in fields(r):
            arrays[f"{mode}.{f.name}"] = np.asarray(getattr(r, f.name))
    tmp = path.with_name(path.name + ".part.npz")
    np.savez(tmp, **arrays)
    os.replace(tmp, path)


def _load_rows(path: Path) -> dict:
    out = {}
    with np.load(path, allow_pickle=False) as z:
        for mode, cls in (("single", SingleRows), ("pairs", PairRows)):
            kw = {f.name: z[f"{mode}.{f.name}"] for f in fields(cls)}
            kw["prior"] = float(kw["prior"])
            out[mode] = cls(**kw)
    return out


def load(folder: Path, key: dict):
    """(figures, rows) cached in ``folder`` for ``key``, or None."""
    meta, npz = folder / "evaluation.json", folder / "evaluation_rows.npz"
    if not (meta.is_file() and npz.is_file()):
        return None
    try:
        entry = json.loads(meta.read_text(encoding="utf-8"))
        if entry.get("key") != key:
            return None
        return entry["figures"], _load_rows(npz)
    except (ValueError, KeyError, OSError):      # an entry left unreadable by an interrupted run: recompute
        return None


def save(folder: Path, key: dict, figures: dict, rows: dict) -> None:
    """Store one candidate's figures and rows in ``folder``."""
    _save_rows(folder / "evaluation_rows.npz", rows)
    text = json.dumps({"key": key, "figures": figures}, indent=1, default=float)
    tmp = folder / "evaluation.json.part"
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, folder / "evaluation.json")
