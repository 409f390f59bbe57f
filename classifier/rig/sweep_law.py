"""How a recording was swept, measured from its tracked drive frequency: the protocol as it was run.

:func:`measure_sweep` takes the drive frequency of the analysis windows (Hz) against their centre times (s)
and returns the ``curve.meta["protocol"]`` dict of a curve read from a recording:

``kind``
    ``"sweep"`` (continuous) or ``"stepped"`` (dwells at constant frequency).
``direction``
    ``"up"`` or ``"down"`` (the trend of the frequency).
``f_low_hz``, ``f_high_hz``
    the frequency range the curve actually covers (its lowest and highest point).
``rate_hz_s``
    sweep rate (Hz/s, > 0): the slope of a straight line fitted to frequency against time, robustly
    (points more than 5 scaled MADs off the line are left out, then refitted). None for a stepped sine.
``rate_fit_rms_hz``
    RMS residual (Hz) of that fit; ``sweep_law`` says what it means: ``"linear"`` when the residual is
    within :data:`LINEAR_RMS_HZ` + :data:`LINEAR_RMS_REL` x span, else ``"log"`` when ln f against time fits
    at least three times better (an exponential sweep, ``log_rate_per_s`` = d ln f / dt, 1/s), else
    ``"irregular"``.
``f_start_hz``, ``f_stop_hz``
    the fitted line at the record's first and last sample: the band the drive swept, including the ends
    the processing drops (for a stepped sine: the first and last dwell's frequency).
``dwell_s``, ``step_hz``
    stepped sine: mean dwell (s) between the changes of frequency (each change midway between the last window
    of one dwell and the first of the next; first to last change over their number less one, so the record's
    cut ends do not enter) and median frequency step (Hz); else None.
``level_g``, ``level_g_measured``, ``g_n``
    nominal and measured base level (g) and the value of one g (m/s^2) used to convert it.

Example
-------
>>> import numpy as np
>>> t = np.linspace(0.1, 9.9, 200); f = 150.0 - 2.0 * t                      # a 2 Hz/s down-sweep
>>> m = measure_sweep(t, f, t_start=0.0, t_stop=10.0)
>>> m["kind"], m["direction"], round(m["rate_hz_s"], 6), m["sweep_law"], round(m["f_start_hz"], 6)
('sweep', 'down', 2.0, 'linear', 150.0)
"""
from __future__ import annotations

import numpy as np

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
                  dwell_groups: list[np.ndarray] | None = None, direction: str | None = None) -> dict:
    """The sweep as measured (see the module docstring for the keys).

    Parameters
    ----------
    t, f : centre time (s) and drive frequency (Hz) of the analysis windows used, in time order.
    t_start, t_stop : time (s) of the record's first and last sample.
    dwell_groups : stepped sine: index groups of ``t``/``f`` at one frequency each (None: continuous).
    direction : the direction found by the caller (default: from the fitted slope).
    """
    t = np.asarray(t, float)
    f = np.asarray(f, float)
    out = {"kind": "sweep", "direction": direction, "f_low_hz": float(np.min(f)), "f_high_hz": float(np.max(f)),
           "rate_hz_s": None, "rate_fit_rms_hz": None, "sweep_law": None, "log_rate_per_s": None,
           "f_start_hz": None, "f_stop_hz": None, "dwell_s": None, "step_hz": None}
    if dwell_groups is not None:
        centres = np.array([np.mean(t[g]) for g in dwell_groups])
        freqs = np.array([np.median(f[g]) for g in dwell_groups])
        out.update(kind="stepped", f_start_hz=float(freqs[0]), f_stop_hz=float(freqs[-1]),
                   dwell_s=_dwell(t, dwell_groups, centres),
                   step_hz=float(np.median(np.abs(np.diff(freqs)))))
        if direction is None:
            out["direction"] = "up" if freqs[-1] >= freqs[0] else "down"
        return out
    a, b, rms, _ = _robust_line(t, f)
    span = float(np.max(f) - np.min(f))
    law = "linear"
    if rms > LINEAR_RMS_HZ + LINEAR_RMS_REL * span:
        law = "irregular"
        if np.all(f > 0):
            la, lb, _, keep = _robust_line(t, np.log(f))
            log_rms = float(np.sqrt(np.mean((f[keep] - np.exp(la + lb * t[keep])) ** 2)))
            if log_rms * 3 <= rms:
                law = "log"
                out["log_rate_per_s"] = abs(lb)
    out.update(rate_hz_s=abs(b), rate_fit_rms_hz=rms, sweep_law=law, f_start_hz=a + b * t_start,
               f_stop_hz=a + b * t_stop)
    if direction is None:
        out["direction"] = "up" if b >= 0 else "down"
    return out


def table_protocol(frequency: np.ndarray, direction: str, level_g: float, g_n: float | None,
                   rate_hz_s: float | None = None) -> dict:
    """The ``meta["protocol"]`` of a processed curve (no time): the covered range, the direction and level;
    the kind and rate are unknown (None) unless the table states a rate (Hz/s)."""
    f = np.asarray(frequency, float)
    rate = None if rate_hz_s is None or not np.isfinite(rate_hz_s) else abs(float(rate_hz_s))
    return {"kind": None, "direction": direction, "f_low_hz": float(np.nanmin(f)), "f_high_hz": float(np.nanmax(f)),
            "rate_hz_s": rate, "rate_fit_rms_hz": None, "sweep_law": None, "log_rate_per_s": None,
            "f_start_hz": None, "f_stop_hz": None, "dwell_s": None, "step_hz": None,
            "level_g": float(level_g), "level_g_measured": None, "g_n": g_n}
