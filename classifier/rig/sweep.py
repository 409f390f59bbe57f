"""A recording of one sweep -> a :class:`~classifier.curves.TransmissibilityCurve`.

Steps (all SI inside; g only for ``level_g``):

1. **track** the drive from the base channel: band (spectrum), phase of the band-passed analytic signal
   (:mod:`classifier.rig.tracking`);
2. **fit** the fundamental of both channels over windows of ``n_periods`` drive periods at the lowest drive
   frequency, overlapping by half (:func:`classifier.rig.window_fits.window_fits`): amplitudes by least squares of
   sine + cosine + DC at the tracked phase; drive frequency at the window centre from the fitted phase of the
   base's fundamental (:func:`classifier.rig.window_fits.refine_frequency`);
3. drop windows with under 80 % of their samples present, a phase residual over 0.5 rad (a frequency step
   inside the window, or no clean drive), a base amplitude under 20 % of the median (a dropout), or a centre
   within two windows of either end of the record (the tracking's band-pass rings there);
4. **continuous sweep**: one point per window; **stepped sine** (detected when most windows see no
   frequency change, the changes coming in steps): one point per dwell, the median over the windows of the
   dwell's settled part (its last ``1 - settle`` fraction);
5. transmissibility = |response fundamental| / |base fundamental|; level = median base amplitude / g_n,
   rounded to 0.1 g (0.01 g below 0.5 g); its spread and everything per window are kept in ``curve.meta``;
   direction from the frequency trend; points in sweep order;
6. the sweep as it was run, ``curve.protocol`` (:func:`classifier.rig.sweep_law.measure_sweep`):
   kind, direction, range covered, rate (Hz/s, a robust linear fit of frequency against time, its residual
   telling a linear sweep from a log sweep), dwell and step of a stepped sine, the measured level (g,
   ``levels_g``) and g_n (m/s^2).

Example
-------
>>> import numpy as np
>>> from classifier.rig.recording import Recording
>>> fs = 5000.0; t = np.arange(int(4 * fs)) / fs; th = 2 * np.pi * (150 * t - 0.5 * 5.0 * t ** 2)  # 150 -> 130 Hz
>>> g = 9.80665; rec = Recording(1.02 * g * np.sin(th), 3.06 * g * np.sin(th - 0.3), fs)
>>> c = sweep_to_curve(rec)
>>> c.direction, c.level_g, round(c.protocol.levels_g[0], 3), bool(np.allclose(c.transmissibility, 3.0, rtol=1e-4))
('down', 1.0, 1.02, True)
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..curves import TransmissibilityCurve
from .errors import RigDataError
from .window_fits import refine_frequency, window_fits
from .recording import Recording
from .sweep_law import measure_sweep
from .tracking import drive_band, drive_phase

N_PERIODS = 8
MIN_VALID = 0.8
MAX_PHASE_RMS = 0.5
MIN_SPAN_HZ = 0.5


def nominal_level(level_g: float) -> float:
    """Round a measured level (g) to the nearest 0.1 g, or 0.01 g below 0.5 g.

    >>> nominal_level(0.987), nominal_level(2.04), nominal_level(0.234)
    (1.0, 2.0, 0.23)
    """
    step = 0.1 if level_g >= 0.5 else 0.01
    return float(round(round(level_g / step) * step, 3))


def _dwells(f: np.ndarray, span: float) -> list[np.ndarray] | None:
    """Index groups of windows at constant frequency when the sweep is stepped, else None."""
    if f.size < 6:
        return None
    df = np.abs(np.diff(f))
    typical = span / (f.size - 1)              # per-window change of a continuous sweep over the same span
    if np.median(df) > 0.1 * typical:
        return None
    noise = 1.4826 * np.median(np.abs(df - np.median(df)))
    step = max(10 * noise, 0.02, 0.2 * typical)
    groups = np.split(np.arange(f.size), np.flatnonzero(df > step) + 1)
    groups = [g for g in groups if g.size >= 3]
    return groups if len(groups) >= 3 else None


def sweep_to_curve(rec: Recording, *, n_periods: float = N_PERIODS, settle: float = 0.5,
                   level_g: float | None = None, direction: str | None = None,
                   source: str | None = None, timings: dict | None = None) -> TransmissibilityCurve:
    """Transmissibility curve of one sweep.

    Parameters
    ----------
    rec : the recording (accelerations in m/s^2).
    n_periods : window length in drive periods at the lowest drive frequency (8: ~70 ms at 110 Hz).
    settle : stepped sine only: fraction of each dwell left out at its start (transient).
    level_g : override the level (g); default: measured from the base channel, rounded.
    direction : override ``"up"``/``"down"``; default: from the frequency trend.
    source : curve source; default: the recording's file name.
    timings : if a dict, receives the seconds spent in ``"track"`` and ``"fit"`` (benchmarks).

    Raises
    ------
    RigDataError : too short for one sweep (fewer than three usable windows), no clean sine drive in the base
        channel, no sweep (the frequency spans less than 0.5 Hz), or a frequency that goes both up and down.
    """
    clock = time.perf_counter()
    band, window, hop = _analysis_windows(rec, n_periods)
    phase = drive_phase(rec.base, rec.sample_rate, band)
    tracked = time.perf_counter()
    w, idx = _usable_windows(rec, phase, window, hop)
    f = w["frequency"][idx]
    span = float(f.max() - f.min())
    if span < MIN_SPAN_HZ:
        raise RigDataError(rec.source, f"no sweep: the drive frequency stays at {np.median(f):.4g} Hz "
                                       f"(span {span:.2g} Hz)")
    T = w["response_amplitude"][idx] / w["base_amplitude"][idx]
    dwells = _dwells(f, span)
    f_out, T_out, t_out = _points(f, T, w["time"][idx], dwells, settle)
    found = _direction(rec, f_out, span)
    base_amp = w["base_amplitude"][idx]
    measured = float(np.median(base_amp) / rec.g_n)
    level = nominal_level(measured) if level_g is None else float(level_g)
    swept = measure_sweep(w["time"][idx], f, t_start=rec.t0, t_stop=rec.t0 + (rec.n - 1) / rec.sample_rate,
                          dwell_groups=dwells, direction=found)
    swept = replace(swept, direction=direction or found, levels_g=(measured,), g_n=float(rec.g_n))
    meta = _meta(rec, w, idx, "continuous" if dwells is None else "stepped", band, window, hop, t_out)
    if direction is not None and direction != found:
        meta["direction_found"] = found
    if timings is not None:
        timings["track"] = tracked - clock
        timings["fit"] = time.perf_counter() - tracked
    return TransmissibilityCurve(f_out, T_out, level, direction or found,
                                 source if source is not None else (rec.source or "rig"), meta, swept)


def _analysis_windows(rec: Recording, n_periods: float) -> tuple[tuple[float, float], int, int]:
    """Step 1: the drive's band (Hz) and the analysis windows' length and hop (samples); RigDataError for a
    broadband base channel or a recording too short for the windows."""
    fs = rec.sample_rate
    band = drive_band(rec.base, fs)
    lo = max(band[0], 1.0)
    if band[1] - band[0] > 0.25 * fs:
        raise RigDataError(rec.source, f"no clean sine drive in the base channel: its spectrum is broadband "
                                       f"({band[0]:.3g}-{band[1]:.3g} Hz)")
    window = int(round(n_periods * fs / lo))
    hop = max(1, window // 2)
    min_len = window + 4 * hop
    if rec.n < min_len:
        raise RigDataError(rec.source, f"too short for one sweep: {rec.duration:.3g} s; at {lo:.4g} Hz the "
                                       f"analysis needs at least {min_len / fs:.3g} s")
    return band, window, hop


def _usable_windows(rec: Recording, phase: np.ndarray, window: int, hop: int) -> tuple[dict, np.ndarray]:
    """Steps 2-3: the fits of every window (frequencies refined) and the indices of the usable ones;
    RigDataError when fewer than three are usable."""
    fs = rec.sample_rate
    w = window_fits(phase, rec.base, rec.response, fs, window, hop, rec.t0)
    med_base = np.nanmedian(w["base_amplitude"])
    keep = ((w["valid"] >= MIN_VALID) & (w["phase_rms"] <= MAX_PHASE_RMS) & np.isfinite(w["base_amplitude"])
            & np.isfinite(w["response_amplitude"]) & (w["base_amplitude"] >= 0.2 * med_base)
            & (w["frequency"] > 0))
    w["frequency"] = refine_frequency(w, hop, fs, keep)
    edge = 2 * window / fs                                          # the band-pass rings at the ends
    inner = (w["time"] - rec.t0 > edge) & (rec.t0 + rec.duration - w["time"] > edge)
    keep &= inner
    idx = np.flatnonzero(keep)
    if idx.size < 3:
        if inner.sum() >= 3:
            raise RigDataError(rec.source, f"no clean sine drive in the base channel: {idx.size} of "
                                           f"{int(inner.sum())} analysis windows usable")
        raise RigDataError(rec.source, f"too short for one sweep: only {idx.size} usable analysis windows "
                                       f"in {rec.duration:.3g} s")
    return w, idx


def _points(f: np.ndarray, T: np.ndarray, t: np.ndarray, dwells: list[np.ndarray] | None,
            settle: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Step 4: (frequency Hz, transmissibility, time s) of the curve's points: one per window of a
    continuous sweep, one per dwell of a stepped sine (over the dwell's settled part)."""
    if dwells is None:
        return f, T, t
    sel = [g[int(np.floor(settle * g.size)):] for g in dwells]
    sel = [s if s.size else g[-1:] for s, g in zip(sel, dwells)]
    return (np.array([np.mean(f[s]) for s in sel]), np.array([np.median(T[s]) for s in sel]),
            np.array([np.mean(t[s]) for s in sel]))


def _direction(rec: Recording, f_out: np.ndarray, span: float) -> str:
    """Step 5: ``"up"`` or ``"down"`` from the frequency trend; RigDataError for a frequency that reverses by
    more than 20 % of its span (not one sweep)."""
    k = max(1, f_out.size // 20)
    smooth = np.convolve(f_out, np.ones(k) / k, mode="valid")
    d = np.diff(smooth)
    up_travel, down_travel = d[d > 0].sum(), -d[d < 0].sum()
    if min(up_travel, down_travel) > 0.2 * span:
        raise RigDataError(rec.source, f"the drive frequency goes both up ({up_travel:.3g} Hz) and down "
                                       f"({down_travel:.3g} Hz): one sweep per file")
    return "up" if up_travel >= down_travel else "down"


def _meta(rec: Recording, w: dict, idx: np.ndarray, mode: str, band, window: int, hop: int,
          t_out: np.ndarray) -> dict:
    """Step 5: ``curve.meta``: the level's spread, every window's fit (the sweep as run is ``curve.protocol``)."""
    fs = rec.sample_rate
    base_amp = w["base_amplitude"][idx]
    return {
        "level_spread": float((np.percentile(base_amp, 95) - np.percentile(base_amp, 5)) / np.median(base_amp)),
        "mode": mode,
        "band_hz": band,
        "window_s": window / fs,
        "hop_s": hop / fs,
        "windows_used": int(idx.size),
        "windows_dropped": int(w["time"].size - idx.size),
        "time_s": t_out,
        "sample_rate_hz": fs,
        "channels": dict(rec.channels),
        "units": dict(rec.units),
        "format": rec.format,
        "file": rec.source,
        "windows": {k2: v[idx] for k2, v in w.items()},
    }
