"""Training data: Parquet files written by the dataset generator, one row per simulated assembly.

File contract (the generator writes it, :func:`load_dataset` checks it)
-----------------------------------------------------------------------
Columns (either spelling; the generator's, ``datasets/specs/README.md``, first)
    features: ``feat_<name>`` or ``<name>`` for every name of :data:`classifier.features.FEATURE_NAMES`
    (float64; NaN where a feature is unavailable; absent columns are taken as NaN);
    ``torque`` or ``torque_nm`` (float64, N m, the clamp's tightening torque);
    ``severity`` (string, one of ``severe`` < 3 N m <= ``loose`` < 7.5 N m <= ``tight``; recomputed from the
    torque if absent, checked against it if present; the generator's ``severity_rank`` is ignored);
    ``group`` (the simulated assembly; rows of one group never straddle a CV split; default: the sample; a
    file's groups are keyed by the spec's seed, see :func:`assembly_identity`);
    ``sample`` or ``sample_id`` (unique per row); ``status`` (``"ok"`` rows are used, others, e.g.
    ``"escape"`` or ``"failed"``, are counted and dropped).
    Other columns (drawn parameters, curves) are kept in the frame and ignored by the models.
    After loading, the frame has the canonical names: FEATURE_NAMES, ``torque_nm``, ``severity``, ``group``,
    ``sample_id``, ``status``.
Parquet key-value metadata (all optional, bytes): ``spec_sha256``, ``spec``, ``seed``, ``package_version``,
    ``fmu_guid``, with or without the generator's ``clamp.`` prefix; read with
    ``pyarrow.parquet.read_metadata(path).metadata``.

Example
-------
>>> severity_of([1.0, 5.0, 10.0]).tolist()
['severe', 'loose', 'tight']
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from ..features import FEATURE_NAMES
from ..resources import file_sha256
from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_of, severity_rank  # noqa: F401 (SEVERITIES: classifier.model's public name)
from .errors import DatasetError

LABEL_COLUMNS = ("torque_nm", "severity", "group", "sample_id", "status")
METADATA_KEYS = ("spec_sha256", "spec", "seed", "package_version", "fmu_guid")


@dataclass
class Dataset:
    """Rows usable for training.

    frame : the ``status == "ok"`` rows (all columns).
    dropped : number of rows dropped per status (e.g. {"escape": 3}).
    sources : per file: path, sha256 of the file, rows, and its Parquet metadata (decoded str).
    """

    frame: pd.DataFrame
    dropped: dict[str, int] = field(default_factory=dict)
    sources: list[dict] = field(default_factory=list)

    @property
    def groups(self) -> np.ndarray:
        return self.frame["group"].astype(str).to_numpy()

    @property
    def torque(self) -> np.ndarray:
        return self.frame["torque_nm"].to_numpy(dtype=float)

    @property
    def rank(self) -> np.ndarray:
        return severity_rank(self.frame["severity"])

    def spec_hashes(self) -> list[str]:
        """Distinct ``spec_sha256`` values of the source files ('' where a file has none)."""
        return sorted({s["metadata"].get("spec_sha256", "") for s in self.sources})


def file_metadata(path: str | os.PathLike) -> dict[str, str]:
    """The Parquet key-value metadata of ``path`` as str -> str (pandas' own schema key left out)."""
    raw = pq.read_metadata(path).metadata or {}
    out = {}
    for k, v in raw.items():
        key = k.decode("utf-8", "replace")
        if key in ("pandas", "ARROW:schema"):
            continue
        out[key[len("clamp."):] if key.startswith("clamp.") else key] = v.decode("utf-8", "replace")
    return out


def _canonical(df: pd.DataFrame, name: str) -> pd.DataFrame:
    """Rename the generator's spellings to the canonical ones (feat_X -> X, torque -> torque_nm, ...)."""
    ren = {f"feat_{n}": n for n in FEATURE_NAMES if f"feat_{n}" in df.columns}
    clash = [n for n in ren.values() if n in df.columns]
    df = df.drop(columns=clash).rename(columns=ren)
    if "torque_nm" not in df.columns and "torque" in df.columns:
        df = df.rename(columns={"torque": "torque_nm"})
    if "sample_id" not in df.columns:
        df["sample_id"] = (df["sample"].astype(str) if "sample" in df.columns
                           else pd.Series([f"{name}:{i}" for i in range(len(df))], index=df.index))
    if "group" not in df.columns:
        df["group"] = df["sample_id"].astype(str)
    return df


def assembly_identity(meta: dict, sample_ids: pd.Series, file_name: str) -> pd.Series:
    """Group key of each row: the simulated assembly it is. The generator draws sample ``i`` of a spec from
    ``SeedSequence(seed, spawn_key=(i,))`` alone, so two files made with the same seed hold the same
    assemblies at the same indices: the key is ``seed:<seed>:<index>`` (the file name stands in for the seed
    when a file does not record one)."""
    seed = meta.get("seed", "").strip()
    prefix = f"seed:{seed}:" if seed else f"{file_name}:"
    return prefix + sample_ids.astype(str)


def shared_assemblies(a: "Dataset", b: "Dataset") -> list[str]:
    """Assembly keys present in both datasets (a training and a test set must share none)."""
    return sorted(set(a.groups) & set(b.groups))


def read_parquet(path: Path) -> pd.DataFrame:
    """A generated Parquet file as a frame; ValueError (one line) when it is not readable Parquet."""
    try:
        return pq.read_table(path).to_pandas()
    except Exception as exc:  # pyarrow raises several types for a non-Parquet file
        raise DatasetError(f"{path}: not a readable Parquet file ({type(exc).__name__})") from None


def load_dataset(paths: Sequence[str | os.PathLike] | str | os.PathLike) -> Dataset:
    """Read and check generator Parquet files.

    Parameters
    ----------
    paths : one or more Parquet files following the contract above.

    Raises
    ------
    FileNotFoundError for a missing file; ValueError (one line) for a file that breaks the contract
    (missing columns, unknown severity, severity inconsistent with torque, no usable rows).
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    frames, sources = [], []
    for p in map(Path, paths):
        if not p.is_file():
            raise FileNotFoundError(f"no such data file: {p}")
        df = _canonical(read_parquet(p), p.name)
        missing = [c for c in ("torque_nm", "status") if c not in df.columns]
        if missing:
            raise DatasetError(f"{p}: missing column(s) {', '.join(missing)} (see classifier.model.dataset)")
        absent = [n for n in FEATURE_NAMES if n not in df.columns]
        if len(absent) == len(FEATURE_NAMES):
            raise DatasetError(f"{p}: none of the feature columns (classifier.features.FEATURE_NAMES) is present")
        for n in absent:
            df[n] = np.nan
        meta = file_metadata(p)
        df["group"] = assembly_identity(meta, df["group"], p.name)
        df["source_file"] = p.name
        sources.append({"path": str(p), "sha256": file_sha256(p), "rows": int(len(df)), "metadata": meta})
        frames.append(df)
    df = pd.concat(frames, ignore_index=True)
    status = df["status"].astype(str)
    dropped = status[status != "ok"].value_counts().to_dict()
    df = df[status == "ok"].reset_index(drop=True)
    if df.empty:
        raise DatasetError("no rows with status 'ok' in the data")
    expected = severity_of(df["torque_nm"])
    if "severity" in df.columns:
        severity_rank(df["severity"])  # raises on unknown names
        bad = int((df["severity"].astype(str).to_numpy() != expected).sum())
        if bad:
            raise DatasetError(f"{bad} row(s) have a severity inconsistent with torque_nm and the thresholds "
                             f"{SEVERITY_THRESHOLDS_NM} N m")
    else:
        df["severity"] = expected
    df["group"] = df["group"].astype(str)
    return Dataset(df, {str(k): int(v) for k, v in dropped.items()}, sources)


def dataset_from_frame(frame: pd.DataFrame) -> Dataset:
    """A :class:`Dataset` from an in-memory frame with the same columns (no files, no metadata)."""
    df = _canonical(frame.copy(), "frame")
    for n in FEATURE_NAMES:
        if n not in df.columns:
            df[n] = np.nan
    if "status" in df.columns:
        df = df[df["status"].astype(str) == "ok"].reset_index(drop=True)
    if "severity" not in df.columns:
        df["severity"] = severity_of(df["torque_nm"])
    df["group"] = df["group"].astype(str)
    return Dataset(df)
