"""CSV recordings: reader and writer.

Layout (see ``datasets/rig_samples/README.md``)::

    # clamp rig recording                     free comment lines start with '#'
    # sample_rate_hz: 10000                   needed when there is no time column
    # units: base=g, response=g               optional when the column names carry the units
    # g_n: 9.80665                            optional: m/s^2 per g of this file (default 9.80665)
    # torque_nm: 5                            any other '# key: value' line -> Recording.meta
    time_s,base_g,response_g
    0.0000,0.0000,0.0000
    ...

Delimiters ``,`` ``;`` tab or blanks; with ``;`` or tab a decimal comma is accepted. Units come from the
column names (``base_g``, ``response_m_s2``, ``base [g]``, ``base (m/s^2)``), else from ``# units:``, else
from ``units=``; ``units=`` always wins. A time column (``time``, ``t``, ``time_s``, ``time_ms``,
``time [s]``) or ``# sample_rate_hz:`` (or ``# dt_s:``) gives the time base. Empty cells are missing
samples (NaN).

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.rig.recording import Recording
>>> t = np.arange(4000) / 5000; rec = Recording(9.80665 * np.sin(2*np.pi*135*t), 2 * np.cos(2*np.pi*135*t), 5000.0)
>>> path = os.path.join(tempfile.mkdtemp(), "sweep.csv"); write_csv(rec, path)
>>> back = read_csv(path); back.units, back.channels["base"], round(float(np.nanmax(back.base)), 4)
({'base': 'g', 'response': 'g'}, 'base_g', 9.8066)
"""
from __future__ import annotations

import os

import numpy as np
import pandas as pd

from .channels import TIME_UNITS, is_time_name, pick_channels, split_unit
from .errors import RigDataError
from .recording import Recording, make_recording
from .textfile import NOT_A_TABLE, delimiter_of, parse_meta, parse_units, split_header
from .units import to_si_factor
from ..errors import InvalidArgumentError


def _number(path, meta, key):
    try:
        return float(meta[key])
    except ValueError:
        raise RigDataError(path, f"'# {key}: {meta[key]}' is not a number") from None


def read_table(path) -> tuple[pd.DataFrame, dict, list[str]]:
    """The numeric table of a CSV file, its ``# key: value`` metadata and its comment lines."""
    comments, header, line_no = split_header(path)
    sep = delimiter_of(header)
    decimal = "."
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for i, line in enumerate(fh):
            if i > line_no and line.strip() and not line.lstrip().startswith("#"):
                if sep in (";", "\t") and "," in line:
                    decimal = ","
                break
    try:
        df = pd.read_csv(path, sep=sep if sep else r"\s+", comment="#", skiprows=line_no, decimal=decimal,
                         skipinitialspace=True, engine="c" if sep else "python")
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        raise RigDataError(path, NOT_A_TABLE) from None
    except pd.errors.EmptyDataError:
        raise RigDataError(path, "no data rows") from None
    df.columns = [str(c).strip() for c in df.columns]
    if df.empty:
        raise RigDataError(path, "no data rows under the header")
    for col in df.columns:
        if not pd.api.types.is_numeric_dtype(df[col]):
            num = pd.to_numeric(df[col].astype(str).str.strip().replace({"": np.nan, "nan": np.nan, "NaN": np.nan}),
                                errors="coerce")
            bad = num.isna() & df[col].notna() & (df[col].astype(str).str.strip() != "")
            if bad.any():
                i = int(np.flatnonzero(bad.to_numpy())[0])
                raise RigDataError(path, f"column {col!r} has {int(bad.sum())} non-numeric values "
                                         f"(first in data row {i + 1}: {str(df[col].iloc[i])[:20]!r})")
            df[col] = num
    return df, parse_meta(comments), comments


def read_csv(path, *, base_channel=None, response_channel=None, units=None, g_n=None,
             sample_rate=None) -> Recording:
    """Read a CSV recording (layout in the module docstring) into a :class:`Recording` (m/s^2).

    Parameters
    ----------
    base_channel, response_channel : column names (or positions) overriding the automatic choice.
    units : one unit for both channels, or ``{"base": ..., "response": ...}``; overrides the file.
    g_n : m/s^2 per g, overriding ``# g_n:``.
    sample_rate : Hz, overriding ``# sample_rate_hz:`` (ignored when there is a time column).
    """
    path = os.fspath(path)
    df, meta, _ = read_table(path)
    names = list(df.columns)
    ib, ir = pick_channels(path, names, base_channel, response_channel)
    file_units = parse_units(meta["units"]) if "units" in meta else {}
    found = {}
    for role, i in (("base", ib), ("response", ir)):
        bare, unit = split_unit(names[i])
        if unit is None:
            unit = file_units if isinstance(file_units, str) else \
                file_units.get(role, file_units.get(bare.lower()))
        found[role] = unit
    time_cols = [c for c in names if is_time_name(c)]
    time = None
    if time_cols and sample_rate is None:
        bare, tunit = split_unit(time_cols[0])
        factor = TIME_UNITS.get((tunit or "s").lower())
        if factor is None:
            raise RigDataError(path, f"time column {time_cols[0]!r} has unit {tunit!r} (s, ms or us)")
        time = df[time_cols[0]].to_numpy(float) * factor
        if np.isnan(time).any():
            raise RigDataError(path, f"time column {time_cols[0]!r} has {int(np.isnan(time).sum())} empty or NaN cells")
    elif sample_rate is None:
        if "sample_rate_hz" in meta or "sample_rate" in meta:
            sample_rate = _number(path, meta, "sample_rate_hz" if "sample_rate_hz" in meta else "sample_rate")
        elif "dt_s" in meta:
            sample_rate = 1.0 / _number(path, meta, "dt_s")
        else:
            raise RigDataError(path, "no time column (time_s) and no '# sample_rate_hz:' line")
    gn = g_n if g_n is not None else (_number(path, meta, "g_n") if "g_n" in meta else None)
    return make_recording(path, "csv", base=df.iloc[:, ib].to_numpy(float), response=df.iloc[:, ir].to_numpy(float),
                          units=found, channels={"base": names[ib], "response": names[ir]}, time=time,
                          sample_rate=sample_rate, t0=0.0, g_n=gn, units_override=units, meta=meta)


_SUFFIX = {"g": "g", "m/s^2": "m_s2"}


def write_csv(rec: Recording, path, *, units: str = "g", time_column: bool = True, digits: int = 7,
              extra_meta: dict | None = None) -> None:
    """Write a recording in the CSV layout of this module.

    units : ``"g"`` (with the recording's g_n, stated in the file) or ``"m/s^2"``.
    time_column : write ``time_s``; else a ``# sample_rate_hz:`` line.
    digits : significant digits of the values.
    """
    if units not in _SUFFIX:
        raise InvalidArgumentError("units must be 'g' or 'm/s^2'")
    k = 1.0 / to_si_factor(units, rec.g_n)
    cols = {}
    if time_column:
        cols["time_s"] = np.char.mod("%.10g", rec.time)      # enough digits for 50 kHz over hours
    cols[f"base_{_SUFFIX[units]}"] = rec.base * k
    cols[f"response_{_SUFFIX[units]}"] = rec.response * k
    lines = ["# clamp rig recording (classifier.rig.csv_io)", f"# g_n: {rec.g_n!r}"]
    if not time_column:
        lines.append(f"# sample_rate_hz: {rec.sample_rate!r}")
    for key, value in (extra_meta or {}).items():
        lines.append(f"# {key}: {value}")
    with open(path, "w", newline="") as fh:
        fh.write("\n".join(lines) + "\n")
        pd.DataFrame(cols).to_csv(fh, index=False, float_format=f"%.{digits}g", na_rep="")
