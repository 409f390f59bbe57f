"""Curve tables: CSV files of transmissibility curves (the identification's own small reader/writer).

Columns (header row, any order, extra columns ignored): ``frequency_hz`` (Hz), ``transmissibility`` (-),
``level_g`` (g) and optionally ``direction`` (``up``/``down``, default ``up``), ``sweep_rate_hz_per_s``
(Hz/s) and ``g_n`` (m/s^2). Lines starting with ``#`` are comments. One curve per (level_g, direction),
in the order of first appearance, points in file order.

Example
-------
>>> import io
>>> text = "frequency_hz,transmissibility,level_g\\n" + "".join(f"{120 + i},{1 + i},1\\n" for i in range(9))
>>> [c] = read_curve_csv(io.StringIO(text)); c.level_g, c.direction, c.frequency.size
(1.0, 'up', 9)
"""
from __future__ import annotations

import csv
import io
import os
from pathlib import Path
from typing import Sequence

import numpy as np

from ..curves import TransmissibilityCurve

__all__ = ["CurveTableError", "REQUIRED", "read_curve_csv", "write_curve_csv", "is_curve_table"]

REQUIRED = ("frequency_hz", "transmissibility", "level_g")
OPTIONAL = ("direction", "sweep_rate_hz_per_s", "g_n")


class CurveTableError(ValueError):
    """A curve table that cannot be read; the message is one line naming the file and the problem."""


def _rows(handle):
    lines = (ln for ln in handle if ln.strip() and not ln.lstrip().startswith("#"))
    return csv.reader(lines)


def is_curve_table(path) -> bool:
    """True if ``path`` is a text file whose first non-comment line names the required columns."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            header = next(_rows(fh), None)
    except (OSError, UnicodeDecodeError):
        return False
    return header is not None and set(REQUIRED) <= {h.strip().lower() for h in header}


def read_curve_csv(path_or_buffer) -> list[TransmissibilityCurve]:
    """Read a curve table (see module doc); raises :class:`CurveTableError`."""
    name = getattr(path_or_buffer, "name", None) or (os.fspath(path_or_buffer)
                                                      if not isinstance(path_or_buffer, io.IOBase) else "<buffer>")
    label = Path(name).name if isinstance(name, str) else str(name)
    try:
        handle = path_or_buffer if isinstance(path_or_buffer, io.IOBase) else open(path_or_buffer, newline="",
                                                                                  encoding="utf-8")
    except OSError as exc:
        raise CurveTableError(f"{name}: cannot open ({exc.strerror})") from None
    try:
        rows = list(_rows(handle))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise CurveTableError(f"{name}: not a text CSV file ({exc})") from None
    finally:
        if handle is not path_or_buffer:
            handle.close()
    if not rows:
        raise CurveTableError(f"{name}: empty file")
    header = [h.strip().lower() for h in rows[0]]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise CurveTableError(f"{name}: missing column(s) {', '.join(missing)} (have: {', '.join(header)})")
    col = {h: i for i, h in enumerate(header)}
    groups: dict[tuple, dict] = {}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) < len(header):
            raise CurveTableError(f"{name}: row {n} has {len(row)} fields, the header has {len(header)}")
        try:
            f, T, lev = (float(row[col[c]]) for c in REQUIRED)
            rate, gn = (float(row[col[c]]) if c in col and row[col[c]].strip() else None
                        for c in ("sweep_rate_hz_per_s", "g_n"))
        except ValueError:
            raise CurveTableError(f"{name}: row {n} has a non-numeric value: {','.join(row)}") from None
        direction = row[col["direction"]].strip().lower() if "direction" in col else "up"
        if direction not in ("up", "down"):
            raise CurveTableError(f"{name}: row {n}: direction must be 'up' or 'down', not {direction!r}")
        if not (np.isfinite(f) and f > 0 and np.isfinite(lev) and lev > 0 and np.isfinite(T) and T >= 0):
            raise CurveTableError(f"{name}: row {n}: frequency_hz and level_g must be > 0, transmissibility >= 0")
        g = groups.setdefault((lev, direction), {"f": [], "T": [], "meta": {}})
        g["f"].append(f)
        g["T"].append(T)
        for key, val in (("rate_hz_per_s", rate), ("g_n", gn)):
            if val is None:
                continue
            if not (np.isfinite(val) and val > 0):
                raise CurveTableError(f"{name}: row {n}: {key} must be > 0, got {val}")
            g["meta"].setdefault(key, val)
    if not groups:
        raise CurveTableError(f"{name}: no data rows")
    return [TransmissibilityCurve(np.array(g["f"]), np.array(g["T"]), lev, d, source=label, meta=g["meta"])
            for (lev, d), g in groups.items()]


def write_curve_csv(curves: Sequence[TransmissibilityCurve], path) -> Path:
    """Write curves as one curve table (with direction, and rate / g_n where the meta has them)."""
    path = Path(path)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(list(REQUIRED) + list(OPTIONAL))
        for c in curves:
            rate = (c.meta or {}).get("rate_hz_per_s", "")
            gn = (c.meta or {}).get("g_n", "")
            for f, T in zip(c.frequency, c.transmissibility):
                w.writerow([repr(float(f)), repr(float(T)), repr(float(c.level_g)), c.direction, rate, gn])
    return path
