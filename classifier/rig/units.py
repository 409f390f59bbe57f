"""Acceleration units found in rig files, and their factors to m/s^2.

The only place where g enters: a unit ``g`` is converted with the file's own g_n when the file states one,
else the standard g_n = 9.80665 m/s^2 (the paper used 9.8; pass ``g_n=9.8`` to reproduce it).

Example
-------
>>> to_si_factor("g"), to_si_factor("m/s^2"), to_si_factor("m_s2"), to_si_factor("mm/s²")
(9.80665, 1.0, 1.0, 0.001)
>>> to_si_factor("g", g_n=9.8)
9.8
"""
from __future__ import annotations

import re

from ..errors import InvalidArgumentError
from ..units import G_STANDARD as G_N  # noqa: E402 (m/s^2, one g of a rig level unless a file says otherwise)

_LENGTH = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "um": 1e-6, "µm": 1e-6, "in": 0.0254, "ft": 0.3048}
_G_NAMES = {"g", "gn", "g_n", "gs", "g0", "grav"}


def normalise_unit(unit: str) -> str:
    """A canonical spelling of an acceleration unit: ``'g'`` or ``'<length>/s^2'``; other strings are
    returned lower-cased and stripped of blanks (not recognised by :func:`to_si_factor`).

    >>> normalise_unit(" M/S**2 "), normalise_unit("m s-2"), normalise_unit("G"), normalise_unit("ms^-2")
    ('m/s^2', 'm/s^2', 'g', 'm/s^2')
    """
    u = str(unit).strip().strip("[]()").strip()
    if u.lower() in _G_NAMES:
        return "g"
    v = u.replace("²", "2").replace("**", "^").replace(" ", "").replace("·", "")
    v = v.replace("µ", "u").lower()
    m = re.fullmatch(r"(mm|cm|um|m|in|ft)(?:/s\^?2|_s\^?2|s\^?-2|/sec\^?2|/s/s|_s_s|ps2)", v)
    if m is None:
        m = re.fullmatch(r"(mm|cm|um|m|in|ft)s\^?2", v) if v in ("ms2", "mms2", "cms2") else None
    if m:
        return f"{m.group(1)}/s^2"
    return v


def to_si_factor(unit: str, g_n: float = G_N) -> float:
    """Factor that turns a value in ``unit`` into m/s^2.

    Raises
    ------
    ValueError : the unit is not an acceleration (e.g. ``'V'``) or not recognised.
    """
    u = normalise_unit(unit)
    if u == "g":
        return float(g_n)
    if u.endswith("/s^2") and u[:-4] in _LENGTH:
        return _LENGTH[u[:-4]]
    raise InvalidArgumentError(f"unit {unit!r} is not an acceleration unit this reader knows (g, m/s^2, mm/s^2, in/s^2, ...)")


def is_acceleration_unit(unit) -> bool:
    """True when :func:`to_si_factor` knows ``unit``."""
    if unit is None:
        return False
    try:
        to_si_factor(unit)
    except ValueError:
        return False
    return True
