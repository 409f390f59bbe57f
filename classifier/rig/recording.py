"""A rig recording: base (shaker control) and response acceleration of one sweep, in SI.

Every reader returns a :class:`Recording` built by :func:`make_recording`, which is where units are
converted (explicitly: ``g`` times the file's g_n, else 9.80665 m/s^2), a time column is put on a uniform grid
and the signals are checked (:mod:`classifier.rig.validate`).

Samples are always on a uniform grid ``t0 + i / sample_rate``. A sample that is missing from the file (a NaN,
or a gap in its time column) is NaN here; the sweep processing leaves NaN samples out of its fits.

Example
-------
>>> import numpy as np
>>> t = np.arange(2000) / 5000.0
>>> rec = make_recording("demo.csv", "csv", base=np.sin(2 * np.pi * 135 * t),
...                      response=3 * np.cos(2 * np.pi * 135 * t), units={"base": "g", "response": "g"},
...                      time=t)
>>> rec.sample_rate, round(float(np.nanmax(rec.base)), 3), rec.units
(5000.0, 9.807, {'base': 'g', 'response': 'g'})
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .errors import RigDataError
from .grid import to_uniform_grid
from .units import G_N, to_si_factor
from .validate import check_signals

ROLES = ("base", "response")
#: the largest acceleration a recording may hold (m/s^2, ~1e5 g): beyond any accelerometer; larger values are
#: a damaged or mis-scaled file (and would overflow the spectra: 1e308 squared)
MAX_ACCELERATION_M_S2 = 1e6
#: the sample rates a recording may have (Hz): a time base outside is damaged (1e-300 Hz overflows the spectra)
SAMPLE_RATE_RANGE_HZ = (1.0, 1e7)


@dataclass
class Recording:
    """One sweep at one level: two acceleration channels on a uniform time grid.

    base, response : acceleration (m/s^2); NaN where a sample is missing.
    sample_rate : Hz.
    t0 : time of the first sample (s).
    channels : role (``"base"``, ``"response"``) -> channel name in the file.
    units : role -> unit as found in the file (or given as an override), e.g. ``"g"``.
    g_n : m/s^2 per g used to convert ``g`` (9.80665 unless the file said otherwise).
    source : the file (path); ``""`` for synthetic data.
    format : ``"csv"``, ``"tdms"``, ``"uff58"``, ``"mat"``, ``"mat73"`` or ``"synthetic"``.
    meta : anything else the file carried (key -> value), plus notes of the reader.
    """

    base: np.ndarray
    response: np.ndarray
    sample_rate: float
    t0: float = 0.0
    channels: dict = field(default_factory=lambda: {"base": "base", "response": "response"})
    units: dict = field(default_factory=lambda: {"base": "m/s^2", "response": "m/s^2"})
    g_n: float = G_N
    source: str = ""
    format: str = "synthetic"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        self.base = np.asarray(self.base, dtype=float)
        self.response = np.asarray(self.response, dtype=float)
        if self.base.ndim != 1 or self.base.shape != self.response.shape:
            raise RigDataError(self.source, f"base and response must be 1-D of equal length "
                                            f"(got {self.base.shape} and {self.response.shape})")
        if not (np.isfinite(self.sample_rate) and self.sample_rate > 0):
            raise RigDataError(self.source, f"sample rate must be positive (got {self.sample_rate})")
        self.sample_rate = float(self.sample_rate)

    @property
    def n(self) -> int:
        """Number of samples."""
        return self.base.size

    @property
    def duration(self) -> float:
        """Length of the record (s)."""
        return self.n / self.sample_rate

    @property
    def time(self) -> np.ndarray:
        """Sample times (s)."""
        return self.t0 + np.arange(self.n) / self.sample_rate


def _unit_for(role: str, found, units_override, source=None, name=None) -> str | None:
    """The unit of a channel: the file's, or the override where the file states none. An override that
    disagrees with a unit the file states is refused with both named (the file knows its own unit; a wrong
    flag would silently rescale the signal)."""
    if units_override is None:
        return found
    given = units_override if isinstance(units_override, str) else units_override.get(role)
    if given is None:
        return found
    if found is not None and str(found).strip() and _same_unit(found, given) is False:
        raise RigDataError(source, f"the {role} channel {name or role!r} states its unit as {found!r}, but "
                                   f"{given!r} was given (--units {given}): leave out --units for files that "
                                   f"state their unit")
    return given


def _same_unit(a, b) -> bool | None:
    """Whether two unit strings are the same acceleration unit (None when either is not one)."""
    try:
        return abs(to_si_factor(a) - to_si_factor(b)) <= 1e-12 * to_si_factor(a)
    except ValueError:
        return None


def make_recording(source, fmt: str, *, base, response, units: Mapping[str, str | None],
                   channels: Mapping[str, str] | None = None, time=None, sample_rate: float | None = None,
                   t0: float = 0.0, g_n: float | None = None, units_override=None,
                   meta: Mapping | None = None, check: bool = True) -> Recording:
    """Build a checked :class:`Recording` from raw channel values as found in a file.

    Parameters
    ----------
    source : the file (for messages).
    fmt : format name (see :class:`Recording`).
    base, response : raw values in their file units.
    units : role -> unit string found in the file (None: not stated).
    channels : role -> channel name in the file.
    time : sample times (s), or None with ``sample_rate`` (Hz) given.
    g_n : m/s^2 per g if the file states it (default 9.80665).
    units_override : a unit for both channels, or role -> unit, for files that state none; one that
        disagrees with a unit the file states is refused (RigDataError naming both).
    check : run :func:`classifier.rig.validate.check_signals`.

    Raises
    ------
    RigDataError : unit missing or not an acceleration, bad time column, bad signals.
    """
    g = float(g_n) if g_n is not None else G_N
    values, found = {}, {}
    for role, raw in (("base", base), ("response", response)):
        name = (channels or {}).get(role, role)
        unit = _unit_for(role, units.get(role), units_override, source, name)
        if unit is None or str(unit).strip() == "":
            raise RigDataError(source, f"no unit for the {role} channel {name!r}: the file does not state one; "
                                       f"give it: --units g or --units m/s2 (Python: units='g')")
        try:
            factor = to_si_factor(unit, g)
        except ValueError as exc:
            raise RigDataError(source, f"{role} channel {name!r}: {exc}") from None
        try:
            arr = np.asarray(raw, dtype=float).ravel()
        except (TypeError, ValueError):
            raise RigDataError(source, f"{role} channel {name!r} is not numeric") from None
        with np.errstate(over="ignore", invalid="ignore"):
            values[role] = arr * factor
        if np.nanmax(np.abs(values[role]), initial=0.0) > MAX_ACCELERATION_M_S2:
            raise RigDataError(source, f"{role} channel {name!r} has values beyond {MAX_ACCELERATION_M_S2:g} m/s^2 "
                                       f"(~1e5 g: no accelerometer measures that; a damaged or mis-scaled file)")
        found[role] = str(unit)
    extra = dict(meta or {})
    if values["base"].size != values["response"].size:
        raise RigDataError(source, f"base and response have different lengths "
                                   f"({values['base'].size} and {values['response'].size})")
    if time is not None:
        sample_rate, t0, (values["base"], values["response"]), notes = to_uniform_grid(
            source, time, values["base"], values["response"])
        extra.update(notes)
    elif sample_rate is None:
        raise RigDataError(source, "no time column and no sample rate")
    try:
        sample_rate = float(sample_rate)
    except (TypeError, ValueError):
        raise RigDataError(source, f"sample rate {sample_rate!r} is not a number") from None
    if not (np.isfinite(sample_rate) and sample_rate > 0):
        raise RigDataError(source, f"sample rate must be positive (got {sample_rate})")
    if not SAMPLE_RATE_RANGE_HZ[0] <= sample_rate <= SAMPLE_RATE_RANGE_HZ[1]:
        raise RigDataError(source, f"sample rate {sample_rate:g} Hz is outside [{SAMPLE_RATE_RANGE_HZ[0]:g}, "
                                   f"{SAMPLE_RATE_RANGE_HZ[1]:g}] Hz (a damaged or mis-scaled time base)")
    if check:
        check_signals(source, values["base"], values["response"], sample_rate,
                      names=channels or {"base": "base", "response": "response"})
    return Recording(values["base"], values["response"], sample_rate, float(t0),
                     dict(channels or {"base": "base", "response": "response"}), found, g,
                     str(source), fmt, extra)
