"""How a recording was swept, measured from its tracked drive frequency: the protocol as it was run.

:func:`measure_sweep` takes the drive frequency of the analysis windows (Hz) against their centre times (s)
and returns the :class:`~classifier.protocol.Protocol` of a curve read from a recording (``curve.protocol``;
:mod:`classifier.rig.sweep` adds the measured level and g_n):

``kind``
    ``"sweep"`` (continuous) or ``"stepped"`` (dwells at constant frequency).
``direction``
    ``"up"`` or ``"down"`` (the trend of the frequency).
``f_low``, ``f_high``
    the frequency range the curve actually covers (its lowest and highest point), Hz.
``rate_hz_per_s``
    sweep rate (Hz/s, > 0): the slope of a straight line fitted to frequency against time, robustly
    (points more than 5 scaled MADs off the line are left out, then refitted). None for a stepped sine.
``rate_fit_rms_hz``
    RMS residual (Hz) of that fit; ``sweep_law`` says what it means: ``"linear"`` when the residual is
    within :data:`LINEAR_RMS_HZ` + :data:`LINEAR_RMS_REL` x span, else ``"log"`` when ln f against time fits
    at least three times better (an exponential sweep, ``log_rate_per_s`` = d ln f / dt, 1/s), else
    ``"irregular"``.
``swept``, :meth:`~classifier.protocol.Protocol.start_stop`
    the fitted line at the record's first and last sample: the band the drive swept, including the ends
    the processing drops (for a stepped sine: the first and last dwell's frequency).
``dwell``, ``step``
    stepped sine: mean dwell (s) between the changes of frequency (each change midway between the last window
    of one dwell and the first of the next; first to last change over their number less one, so the record's
    cut ends do not enter) and median frequency step (Hz); else None.

:func:`table_protocol` is the protocol of a processed curve (a curve table: no time).

Example
-------
>>> import numpy as np
>>> t = np.linspace(0.1, 9.9, 200); f = 150.0 - 2.0 * t                      # a 2 Hz/s down-sweep
>>> m = measure_sweep(t, f, t_start=0.0, t_stop=10.0)
>>> m.kind, m.direction, round(m.rate_hz_per_s, 6), m.sweep_law, round(m.start_stop()[0], 6)
('sweep', 'down', 2.0, 'linear', 150.0)
"""
from __future__ import annotations

import numpy as np

from ..protocol import RATE_MEASURED, RATE_STATED, Protocol

LINEAR_RMS_HZ = 0.02     # Hz: residual of a linear sweep's fit allowed for noise in the tracked frequency
LINEAR_RMS_REL = 0.002   # of the span: a log sweep over 110-150 Hz leaves ~0.4 Hz RMS (1 % of the span)
MAX_REFITS = 20          # rounds of the robust line fit (3 left a 3 s hold after a 20 s sweep half shed)


def _robust_line(t: np.ndarray, y: np.ndarray) -> tuple[float, float, float, np.ndarray]:
    """Least-squares line y = a + b t with points off by more than 5 scaled MADs refitted without them,
    until the kept points no longer change (a hold at the record's end is shed over several rounds).
    Returns (a, b, rms residual of the kept points, kept mask)."""
    keep = np.isfinite(t) & np.isfinite(y)
    for _ in range(MAX_REFITS):
        b, a = np.polyfit(t[keep], y[keep], 1)
        r = y - (a + b * t)
        mad = 1.4826 * np.median(np.abs(r[keep] - np.median(r[keep])))
        new = keep & (np.abs(r) <= max(5 * mad, 1e-9))
        if new.sum() < 3 or np.array_equal(new, keep):
            break
        keep = new
    b, a = np.polyfit(t[keep], y[keep], 1)
    r = y[keep] - (a + b * t[keep])
    return float(a), float(b), float(np.sqrt(np.mean(r * r))), keep


def _dwell(t: np.ndarray, groups: list[np.ndarray], centres: np.ndarray) -> float:
    """Mean dwell (s) from the times of the frequency changes; with fewer than two changes, the centres'."""
    changes = np.array([0.5 * (t[a[-1]] + t[b[0]]) for a, b in zip(groups[:-1], groups[1:])])
    if changes.size >= 2:
        return float((changes[-1] - changes[0]) / (changes.size - 1))
    return float((centres[-1] - centres[0]) / max(1, centres.size - 1))


def measure_sweep(t: np.ndarray, f: np.ndarray, *, t_start: float, t_stop: float,
                  dwell_groups: list[np.ndarray] | None = None, direction: str | None = None) -> Protocol:
    """The sweep as measured (see the module docstring for the fields; no level: ``levels_g`` is empty).

    Parameters
    ----------
    t, f : centre time (s) and drive frequency (Hz) of the analysis windows used, in time order.
    t_start, t_stop : time (s) of the record's first and last sample.
    dwell_groups : stepped sine: index groups of ``t``/``f`` at one frequency each (None: continuous).
    direction : the direction found by the caller (default: from the fitted slope).
    """
    t = np.asarray(t, float)
    f = np.asarray(f, float)
    lo, hi = float(np.min(f)), float(np.max(f))
    if dwell_groups is not None:
        centres = np.array([np.mean(t[g]) for g in dwell_groups])
        freqs = np.array([np.median(f[g]) for g in dwell_groups])
        if direction is None:
            direction = "up" if freqs[-1] >= freqs[0] else "down"
        return Protocol("stepped", lo, hi, direction, None, _dwell(t, dwell_groups, centres), (), None,
                        step=float(np.median(np.abs(np.diff(freqs)))), swept=_band(freqs[0], freqs[-1]))
    a, b, rms, _ = _robust_line(t, f)
    span = float(np.max(f) - np.min(f))
    law, log_rate = "linear", None
    if rms > LINEAR_RMS_HZ + LINEAR_RMS_REL * span:
        law = "irregular"
        if np.all(f > 0):
            la, lb, _, keep = _robust_line(t, np.log(f))
            log_rms = float(np.sqrt(np.mean((f[keep] - np.exp(la + lb * t[keep])) ** 2)))
            if log_rms * 3 <= rms:
                law, log_rate = "log", abs(lb)
    if direction is None:
        direction = "up" if b >= 0 else "down"
    rate = abs(b) if abs(b) > 0 else None
    return Protocol("sweep", lo, hi, direction, rate, None, (), None, swept=_band(a + b * t_start, a + b * t_stop),
                    sweep_law=law, rate_fit_rms_hz=rms, log_rate_per_s=log_rate,
                    rate_source=RATE_MEASURED if rate is not None else None)


def _band(start: float, stop: float) -> tuple[float, float] | None:
    """(low, high) of a drive's start and stop frequencies (None when they are one)."""
    lo, hi = sorted((float(start), float(stop)))
    return (lo, hi) if hi > lo else None


def table_protocol(frequency: np.ndarray, direction: str, level_g: float, g_n: float | None,
                   rate_hz_per_s: float | None = None) -> Protocol:
    """The protocol of a processed curve (no time): the covered range, the direction and level; the kind
    and rate are unknown (None) unless the table states a rate (Hz/s): then a sweep at that rate."""
    f = np.asarray(frequency, float)
    rate = None if rate_hz_per_s is None or not np.isfinite(rate_hz_per_s) else abs(float(rate_hz_per_s))
    return Protocol("sweep" if rate is not None else None, float(np.nanmin(f)), float(np.nanmax(f)), direction,
                    rate, None, (float(level_g),), g_n, rate_source=RATE_STATED if rate is not None else None)
