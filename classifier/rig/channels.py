"""Which channel of a file is the base (shaker control) and which the response; units in channel names.

Rules, in order: an explicit ``base_channel=`` / ``response_channel=`` (a name, matched case-insensitively
against the full name or the name without its unit suffix; or an integer position); else a name equal to one
of the aliases; else a name containing one. Anything ambiguous or missing is a :class:`RigDataError` that
lists the names found.

Example
-------
>>> split_unit("response_m_s2"), split_unit("a_base_g"), split_unit("base [g]"), split_unit("time_s")
(('response', 'm_s2'), ('a_base', 'g'), ('base', 'g'), ('time', 's'))
>>> pick_channels("x.csv", ["time_s", "ctrl_g", "pipe_g"])
(1, 2)
"""
from __future__ import annotations

import re
from typing import Sequence

from .errors import RigDataError
from .units import is_acceleration_unit

BASE_ALIASES = ("base", "a_base", "control", "ctrl", "drive", "reference", "ref", "shaker", "table",
                "excitation", "input", "fixture")
RESPONSE_ALIASES = ("response", "resp", "a_abs", "a_response", "pipe", "output", "accel_response", "acc_response")
TIME_NAMES = ("time", "t", "zeit", "timestamp")
TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6}


def split_unit(header: str) -> tuple[str, str | None]:
    """``(name, unit)`` of a column header: ``name [unit]``, ``name (unit)`` or ``name_<unit>`` where the
    suffix is an acceleration unit or, for a time column, s/ms/us."""
    h = str(header).strip()
    m = re.fullmatch(r"(.+?)\s*[\[(]\s*(.*?)\s*[\])]", h)
    if m:
        return m.group(1).strip(), m.group(2)
    parts = h.split("_")
    for i in range(1, len(parts)):
        name, unit = "_".join(parts[:i]), "_".join(parts[i:])
        if is_acceleration_unit(unit) or (name.lower() in TIME_NAMES and unit.lower() in TIME_UNITS):
            return name, unit
    return h, None


def _match(source, names: Sequence[str], want, role: str) -> int:
    if isinstance(want, int) and not isinstance(want, bool):
        if not -len(names) <= want < len(names):
            raise RigDataError(source, f"{role}_channel={want} is out of range ({len(names)} channels)")
        return want % len(names)
    w = str(want).strip().lower()
    hits = [i for i, n in enumerate(names) if n.strip().lower() == w or split_unit(n)[0].lower() == w]
    if len(hits) != 1:
        what = "no" if not hits else "more than one"
        raise RigDataError(source, f"{what} channel named {want!r} for {role}_channel (found: {', '.join(names)})")
    return hits[0]


def _guess(names: Sequence[str], aliases: Sequence[str], exclude: set[int]) -> list[int]:
    bare = [split_unit(n)[0].strip().lower() for n in names]
    exact = [i for i, b in enumerate(bare) if b in aliases and i not in exclude]
    if exact:
        return exact
    return [i for i, b in enumerate(bare) if i not in exclude and any(a in b for a in aliases if len(a) > 2)]


def is_time_name(name: str) -> bool:
    """True for a time column header such as ``time``, ``t``, ``time_s``, ``Time [ms]``."""
    return split_unit(name)[0].strip().lower() in TIME_NAMES


def pick_channels(source, names: Sequence[str], base_channel=None, response_channel=None) -> tuple[int, int]:
    """Positions of the base and the response channel among ``names``."""
    names = [str(n) for n in names]
    skip = {i for i, n in enumerate(names) if is_time_name(n)}
    picked = {}
    for role, want in (("base", base_channel), ("response", response_channel)):
        if want is not None:
            picked[role] = _match(source, names, want, role)
    for role, aliases in (("base", BASE_ALIASES), ("response", RESPONSE_ALIASES)):
        if role in picked:
            continue
        hits = _guess(names, aliases, skip | set(picked.values()))
        if len(hits) != 1:
            what = "no" if not hits else "more than one"
            raise RigDataError(source, f"{what} channel for the {role} ({what} name like "
                                       f"{', '.join(aliases[:4])}; found: {', '.join(names) or 'none'}); "
                                       f"pass {role}_channel=")
        picked[role] = hits[0]
    if picked["base"] == picked["response"]:
        raise RigDataError(source, f"base and response are the same channel {names[picked['base']]!r}")
    return picked["base"], picked["response"]
