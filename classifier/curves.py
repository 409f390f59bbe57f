"""The one currency of the project: a transmissibility curve.

Both the generator (FMU runs) and the rig readers (recordings) produce
:class:`TransmissibilityCurve` objects; features are computed from curves only. Each curve carries how it
was measured, typed: ``curve.protocol`` (:class:`classifier.protocol.Protocol`, one level, one direction).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from .errors import InvalidArgumentError, UnusableDataError

from .protocol import Protocol, protocol_of, shown_by

#: the ``meta`` keys that held a curve's protocol before ``curve.protocol``: read into it, then dropped
OLD_PROTOCOL_KEYS = ("protocol", "rate_hz_per_s", "sweep_rate_hz_s", "rate_source", "g_n", "dwell_s", "step_hz",
                     "f_start_hz", "f_stop_hz", "level_g_measured")


@dataclass
class TransmissibilityCurve:
    """Transmissibility over frequency for one level and one sweep direction.

    frequency : Hz, increasing or decreasing in the order the sweep visited them.
    transmissibility : amplitude of the absolute acceleration's fundamental over the base
        acceleration amplitude (-).
    level_g : base acceleration amplitude in g (the rig's unit; 1 g = g_n m/s^2).
    direction : ``"up"`` or ``"down"``.
    source : where it came from (e.g. ``"fmu"``, a file name).
    meta : what else the maker records (the reader's windows, the file, ...), untyped.
    protocol : how it was measured (:class:`~classifier.protocol.Protocol`); a curve made without one gets
        what its data show (:func:`classifier.protocol.shown_by`: band, direction, level; None only when they
        show none: fewer than two frequencies, no level). A curve made with the protocol in ``meta``, as before
        (``meta["protocol"]``, ``"rate_hz_per_s"``, ``"g_n"``, ...: :data:`OLD_PROTOCOL_KEYS`), gets it here,
        read by :meth:`Protocol.from_meta`, and not in ``meta``.
    """

    frequency: np.ndarray
    transmissibility: np.ndarray
    level_g: float
    direction: str = "up"
    source: str = ""
    meta: dict = field(default_factory=dict)
    protocol: Protocol | None = None

    def __post_init__(self):
        self.frequency = np.asarray(self.frequency, dtype=float)
        self.transmissibility = np.asarray(self.transmissibility, dtype=float)
        if self.frequency.shape != self.transmissibility.shape or self.frequency.ndim != 1:
            raise InvalidArgumentError("frequency and transmissibility must be 1-D arrays of equal length")
        if self.direction not in ("up", "down"):
            raise InvalidArgumentError(f"direction must be 'up' or 'down', not {self.direction!r}")
        if self.meta is None:
            self.meta = {}
        if any(k in self.meta for k in OLD_PROTOCOL_KEYS):
            if self.protocol is None:
                self.protocol = Protocol.from_meta(self.meta, self.frequency, self.direction, float(self.level_g))
            self.meta = {k: v for k, v in self.meta.items() if k not in OLD_PROTOCOL_KEYS}
        if self.protocol is None:
            self.protocol = shown_by(self.frequency, self.direction, self.level_g)

    @property
    def g_n(self) -> float | None:
        """m/s^2 per g of ``level_g``, when the curve's protocol states it (else None)."""
        return self.protocol.g_n if self.protocol is not None else None

    def with_protocol(self, protocol: Protocol | None = None, **changes) -> "TransmissibilityCurve":
        """A copy with ``protocol`` (default: this curve's, :func:`~classifier.protocol.protocol_of`) changed by
        ``changes`` (field=value of :class:`~classifier.protocol.Protocol`); the arrays are shared."""
        p = protocol if protocol is not None else protocol_of(self)
        return replace(self, protocol=replace(p, **changes) if changes else p)

    def peak(self) -> tuple[float, float]:
        """Resonance frequency (Hz) and peak transmissibility, by a parabola through the
        highest sample and its two neighbours (not the grid point)."""
        return peak_of(self.frequency, self.transmissibility)

    def on_grid(self, grid: np.ndarray) -> np.ndarray:
        """Transmissibility interpolated on an increasing frequency grid (Hz)."""
        order = np.argsort(self.frequency)
        return np.interp(grid, self.frequency[order], self.transmissibility[order], left=np.nan, right=np.nan)


def peak_of(frequency: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """Interpolated maximum of samples ``values`` over ``frequency``.

    Example
    -------
    >>> f = np.linspace(130, 140, 101); peak_of(f, 1 - (f - 135.03) ** 2)
    (135.03..., 1.0)
    """
    f = np.asarray(frequency, float)
    y = np.asarray(values, float)
    ok = np.isfinite(y)
    if ok.sum() < 3:
        raise UnusableDataError("a curve needs at least three finite points to locate its peak")
    f, y = f[ok], y[ok]
    i = int(np.argmax(y))
    if i == 0 or i == len(y) - 1:
        return float(f[i]), float(y[i])
    f0, f1, f2 = f[i - 1], f[i], f[i + 1]
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    # parabola through the three points (unequal spacing allowed)
    d = (f0 - f1) * (f0 - f2) * (f1 - f2)
    a = (f2 * (y1 - y0) + f1 * (y0 - y2) + f0 * (y2 - y1)) / d
    b = (f2 ** 2 * (y0 - y1) + f1 ** 2 * (y2 - y0) + f0 ** 2 * (y1 - y2)) / d
    if a >= 0:
        return float(f1), float(y1)
    fp = -b / (2 * a)
    c = y1 - a * f1 ** 2 - b * f1
    return float(fp), float(a * fp ** 2 + b * fp + c)
