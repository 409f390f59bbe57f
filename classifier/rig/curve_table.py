"""Already processed transmissibility curves as a CSV table: reader and writer.

Layout::

    # any comment lines
    frequency_hz,transmissibility,level_g,direction
    110.0,1.21,1.0,up
    ...

``direction`` is optional (default ``up``); so is ``sweep_rate_hz_s`` (Hz/s, one value per curve), also given
as a comment line ``# sweep_rate_hz_s: 1.0``; ``# g_n: 9.8`` states m/s^2 per g; other columns are ignored.
Values are written with 8 significant digits. Rows with the same level and direction form one curve, in the order of the file (the sweep order). Every
curve's ``protocol`` (:func:`classifier.rig.sweep_law.table_protocol`) holds its range, direction, level and
g_n; without a stated rate its ``kind`` and ``rate_hz_per_s`` are None (unknown: a table has no time). The
file's ``sweep_rate_hz_s`` column and comment keep their name (files written before read the same).

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.curves import TransmissibilityCurve
>>> f = np.linspace(130, 140, 11); c = TransmissibilityCurve(f, 1 + f / 100, 1.0, "down")
>>> path = write_curve_table([c], os.path.join(tempfile.mkdtemp(), "curves.csv"))
>>> [(x.level_g, x.direction, x.frequency.size) for x in read_curve_table(path)]
[(1.0, 'down', 11)]
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable

import numpy as np
import pandas as pd

from .. import limits
from ..curves import TransmissibilityCurve
from .errors import RigDataError
from .sweep_law import table_protocol
from .textfile import CURVE_COLUMNS as COLUMNS, NOT_A_TABLE, delimiter_of, parse_meta, split_header


def read_curve_table(path) -> list[TransmissibilityCurve]:
    """Curves of a curve-table CSV, one per (level, direction), in the order of first appearance."""
    path = os.fspath(path)
    df, meta, _ = read_table_any(path)
    missing = [c for c in COLUMNS if c not in df.columns]
    if missing:
        raise RigDataError(path, f"curve table lacks column(s) {', '.join(missing)} (found: {', '.join(df.columns)})")
    if "direction" in df.columns:
        d = df["direction"].astype(str).str.strip().str.lower()
        bad = ~d.isin(["up", "down"])
        if bad.any():
            raise RigDataError(path, f"direction must be 'up' or 'down' (row {int(np.flatnonzero(bad)[0]) + 1}: "
                                     f"{df['direction'].iloc[int(np.flatnonzero(bad)[0])]!r})")
        df["direction"] = d
    else:
        df["direction"] = "up"
    for c in COLUMNS:
        v = pd.to_numeric(df[c], errors="coerce")
        bad = ~np.isfinite(v.to_numpy(dtype=float, na_value=np.nan))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise RigDataError(path, f"column {c!r} has a missing, infinite or non-numeric value in data row {i + 1}")
        df[c] = v
    if (df["frequency_hz"] <= 0).any() or (df["transmissibility"] < 0).any() or (df["level_g"] <= 0).any():
        raise RigDataError(path, "frequency_hz and level_g must be positive and transmissibility not negative")
    g_n = _meta_number(path, meta, "g_n")
    stated_rate = _meta_number(path, meta, "sweep_rate_hz_s")
    if "sweep_rate_hz_s" in df.columns:
        v = pd.to_numeric(df["sweep_rate_hz_s"], errors="coerce")
        if v.isna().any() or (v <= 0).any():
            raise RigDataError(path, "column 'sweep_rate_hz_s' must hold positive numbers (Hz/s)")
        df["sweep_rate_hz_s"] = v
    curves = []
    for (level, direction), g in df.groupby(["level_g", "direction"], sort=False):
        if len(g) < 3:
            raise RigDataError(path, f"the curve at {level:g} g ({direction}) has {len(g)} rows; a curve needs 3")
        rate = stated_rate
        if "sweep_rate_hz_s" in g.columns:
            rates = g["sweep_rate_hz_s"].unique()
            if len(rates) > 1:
                raise RigDataError(path, f"the curve at {level:g} g ({direction}) has several sweep rates "
                                         f"({', '.join(f'{r:g}' for r in rates)} Hz/s); one per curve")
            rate = float(rates[0])
        protocol = table_protocol(g["frequency_hz"].to_numpy(), direction, float(level), g_n, rate)
        stated = {k: v for k, v in meta.items() if k not in ("g_n", "sweep_rate_hz_s")}   # in the protocol
        curves.append(TransmissibilityCurve(g["frequency_hz"].to_numpy(), g["transmissibility"].to_numpy(),
                                            float(level), direction, os.path.basename(path),
                                            {"file": path, "format": "curve_table", **stated}, protocol))
    return curves


def _meta_number(path: str, meta: dict, key: str) -> float | None:
    """A positive number stated as ``# key: value`` in the table's comments, else None."""
    if key not in meta:
        return None
    try:
        v = float(meta[key])
    except (TypeError, ValueError):
        raise RigDataError(path, f"'# {key}: {meta[key]}' is not a number") from None
    if not (np.isfinite(v) and v > 0):
        raise RigDataError(path, f"'# {key}: {meta[key]}' must be a positive number")
    return v


def read_table_any(path):
    """Like :func:`classifier.rig.csv_io.read_table` but keeping text columns (direction)."""
    comments, header, line_no = split_header(path, limits.CURVE_TABLE_BYTES)
    sep = delimiter_of(header)
    try:
        df = pd.read_csv(path, sep=sep if sep else r"\s+", comment="#", skiprows=line_no, skipinitialspace=True,
                         engine="c" if sep else "python")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as exc:
        raise RigDataError(path, NOT_A_TABLE) from None
    df.columns = [str(c).strip().lower() for c in df.columns]
    if df.empty:
        raise RigDataError(path, "no data rows under the header")
    return df, parse_meta(comments), comments


def write_curve_table(curves: Iterable[TransmissibilityCurve], path) -> Path:
    """Write curves in the layout of this module (one block of rows per curve). The sweep rate (Hz/s)
    (``curve.protocol.rate_hz_per_s``) goes into a ``sweep_rate_hz_s`` column when every curve knows it, and a
    common g_n (m/s^2) into a ``# g_n:`` line, so that reading the table back keeps them. Returns the path
    written."""
    curves = list(curves)
    rates = [c.protocol.rate_hz_per_s if c.protocol is not None else None for c in curves]
    g_ns = {c.g_n for c in curves}
    rows = []
    for c, rate in zip(curves, rates):
        cols = {"frequency_hz": c.frequency, "transmissibility": c.transmissibility, "level_g": c.level_g,
                "direction": c.direction}
        if all(r is not None for r in rates):
            cols["sweep_rate_hz_s"] = rate
        rows.append(pd.DataFrame(cols))
    with open(path, "w", newline="") as fh:
        fh.write("# transmissibility curves (classifier.rig.curve_table)\n")
        if len(g_ns) == 1 and None not in g_ns:
            fh.write(f"# g_n: {g_ns.pop():.8g}\n")
        pd.concat(rows).to_csv(fh, index=False, float_format="%.8g")
    return Path(path)
