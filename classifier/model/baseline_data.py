"""The baseline model's inputs: paired Parquet files (``clamp generate`` with a ``[pairs]`` spec) and the
views of a pair (which columns a model sees).

Views (:data:`VIEWS`) are the same pipeline on other inputs: ``measured`` (the pair's changes,
:data:`~classifier.generate.pairs.PAIR_FEATURE_NAMES`, and the baseline session's own features: the model),
``noise_free`` (the same before sensor gain and noise: the ceiling of the measurement), ``true_parameters``
(the drawn parameters of both sessions, as log ratios and the baseline's logs: the ceiling of the physics),
``current_only`` (today's session alone, no baseline: what the baseline adds). A view with the suffix
``+install`` also knows the installation torque (the torque-wrench setting, recorded when the clamp was fitted).

:func:`load_pairs` reads and checks paired files (one line naming the file when one is not paired);
:func:`shared_pairs` finds assemblies two paired sets share; :func:`pairs_shortfall` says why a paired set is
too small to train on, before any training.

Example
-------
>>> view_columns("true_parameters")[:2]
['log_ratio_k', 'log_ratio_c']
>>> min_unchanged(0.02)         # unchanged pairs for a finite 2 % false-alarm threshold
49
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from ..features import FEATURE_SETS
from ..generate.pairs import PAIR_FEATURE_NAMES
from .dataset import assembly_identity, file_metadata, read_parquet
from ..errors import InvalidArgumentError
from .errors import DatasetError

#: the baseline session's own features the model sees beside the changes (its two-level curve set)
BASELINE_SESSION_FEATURES: list[str] = next(fs for fs in FEATURE_SETS if fs.name == "two_level_curve").features
PARAMS = ("k", "c", "b", "F_c", "m")

#: suffix of a view that also knows the installation torque (the torque-wrench setting, recorded at
#: installation): its input ``log_torque_install`` = ln(torque_install / 1 N m)
KNOWN_INSTALL = "+install"

VIEWS = ("measured", "noise_free", "true_parameters", "current_only")

#: the label columns every paired file has (classifier.generate.pairs.PAIR_LABELS)
PAIR_LABEL_COLUMNS = ("sample", "status", "torque_install", "torque_now", "preload_loss", "loss_fraction",
                      "unchanged")


def split_view(view: str) -> tuple[str, bool]:
    """(base view, knows the installation torque)."""
    return (view[:-len(KNOWN_INSTALL)], True) if view.endswith(KNOWN_INSTALL) else (view, False)


def view_columns(view: str) -> list[str]:
    """Input columns of a view (see the module docstring); ``true_parameters`` columns are derived by
    :func:`view_matrix`. A view ending in ``+install`` also has ``log_torque_install``."""
    base, known = split_view(view)
    if known:
        return view_columns(base) + ["log_torque_install"]
    if view == "measured":
        return PAIR_FEATURE_NAMES + [f"a_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "noise_free":
        return [f"clean_{n}" for n in PAIR_FEATURE_NAMES] + [f"a_clean_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "current_only":
        return [f"b_feat_{n}" for n in BASELINE_SESSION_FEATURES]
    if view == "true_parameters":
        return [f"log_ratio_{p}" for p in PARAMS] + [f"a_log_{p}" for p in PARAMS]
    raise InvalidArgumentError(f"unknown view {view!r}; known: {', '.join(VIEWS)}")


def view_matrix(frame: pd.DataFrame, view: str) -> np.ndarray:
    """(n, p) inputs of ``view`` from a paired frame; NaN where a feature is missing."""
    base, known = split_view(view)
    if known:
        if "torque_install" not in frame:
            raise DatasetError(f"view {view}: the installation torque (torque_install, N m) is needed")
        return np.column_stack([view_matrix(frame, base), np.log(frame["torque_install"].to_numpy(float))])
    if view == "true_parameters":
        cols = []
        for p in PARAMS:
            cols.append(np.log(np.abs(frame[f"b_{p}"].to_numpy(float)) / np.abs(frame[f"a_{p}"].to_numpy(float))))
        for p in PARAMS:
            cols.append(np.log(np.abs(frame[f"a_{p}"].to_numpy(float))))
        return np.column_stack(cols)
    names = view_columns(view)
    missing = [n for n in names if n not in frame]
    if missing:
        raise DatasetError(f"the paired data lack column(s) {', '.join(missing[:4])}"
                         f"{'...' if len(missing) > 4 else ''} (made by a [pairs] spec?)")
    return frame[names].to_numpy(dtype=float)


def complete_rows(frame: pd.DataFrame, view: str) -> np.ndarray:
    """Rows with status ok and every input of ``view`` finite (the rows a model of the view trains on)."""
    ok = frame["status"].eq("ok").to_numpy() if "status" in frame else np.ones(len(frame), bool)
    return ok & np.all(np.isfinite(view_matrix(frame, view)), axis=1)


# ---------------------------------------------------------------------- files
@dataclass
class PairData:
    """Paired rows read by :func:`load_pairs`.

    frame : every row (all statuses: the model counts and drops the others), with ``group`` = the
        assembly's key ``seed:<seed>:<sample>`` (:func:`classifier.model.dataset.assembly_identity`).
    sources : per file: path, rows, Parquet metadata (decoded str).
    """

    frame: pd.DataFrame
    sources: list[dict] = field(default_factory=list)

    @property
    def groups(self) -> np.ndarray:
        return self.frame["group"].astype(str).to_numpy()


def is_paired_file(path: str | os.PathLike) -> bool:
    """True when the Parquet file's columns are those of a paired dataset (reads the schema only)."""
    try:
        names = set(pq.read_schema(path).names)
    except Exception:  # noqa: BLE001 - not Parquet: not paired (the reader says why)
        return False
    return all(c in names for c in PAIR_LABEL_COLUMNS)


def _read_pair_file(p: Path) -> pd.DataFrame:
    if p.suffix.lower() == ".toml":
        raise DatasetError(f"{p}: a spec, not data: generate the pairs first (clamp generate --spec {p} --out "
                         f"pairs.parquet) and give the Parquet file")
    if not p.is_file():
        raise FileNotFoundError(f"no such data file: {p}")
    df = read_parquet(p)
    missing = [c for c in PAIR_LABEL_COLUMNS if c not in df.columns]
    if missing:
        single = "torque" in df.columns or "torque_nm" in df.columns
        raise DatasetError(f"{p}: not a paired dataset (no column {', '.join(missing)}): "
                         + ("it holds single sessions, give it with --data; " if single else "")
                         + "paired data come from a spec with [pairs], e.g. datasets/specs/pairs.toml")
    return df


def load_pairs(paths: Sequence[str | os.PathLike] | str | os.PathLike) -> PairData:
    """Read paired Parquet files (the columns of :func:`classifier.generate.pairs.pair_schema`).

    Raises FileNotFoundError for a missing file, ValueError (one line naming the file) for a file that is
    not Parquet, not paired, or has no pair with status ok."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    frames, sources = [], []
    for p in map(Path, paths):
        df = _read_pair_file(p)
        if not df["status"].eq("ok").any():
            raise DatasetError(f"{p}: no pair with status 'ok' ({len(df)} rows)")
        meta = file_metadata(p)
        df["group"] = assembly_identity(meta, df["sample"], p.name)
        df["source_file"] = p.name
        frames.append(df)
        sources.append({"path": str(p), "rows": int(len(df)), "metadata": meta})
    return PairData(pd.concat(frames, ignore_index=True), sources)


def shared_pairs(a: PairData, b) -> list[str]:
    """Assembly keys present in both (``b`` a PairData or a single-session Dataset): a training and a test
    set must share none."""
    return sorted(set(a.groups) & set(np.asarray(b.groups, dtype=str)))


def min_unchanged(false_alarm: float) -> int:
    """The fewest unchanged pairs whose split-conformal ``1 - false_alarm`` quantile is finite."""
    n = 1
    while int(math.ceil((n + 1) * (1 - false_alarm))) > n:
        n += 1
    return n


def pairs_shortfall(frame: pd.DataFrame, view: str = "measured", n_splits: int = 5,
                    false_alarm: float = 0.02) -> str | None:
    """Why a paired frame is too small to train the baseline model on (one line), or None. It needs
    ``5 n_splits`` complete pairs, two changed ones, and :func:`min_unchanged` unchanged ones (else the
    change detector's threshold is infinite: it would never flag)."""
    keep = complete_rows(frame, view)
    unchanged = frame["unchanged"].to_numpy(int).astype(bool) & keep
    n, n_u = int(keep.sum()), int(unchanged.sum())
    need_u = min_unchanged(false_alarm)
    if n < 5 * n_splits or n - n_u < 2 or n_u < need_u:
        return (f"{n} complete pairs ({n_u} unchanged): the baseline model needs at least {5 * n_splits} "
                f"({5} per fold), two changed and {need_u} unchanged (for a {100 * false_alarm:g} % false-alarm "
                f"threshold); generate more pairs")
    return None
