"""Checks of raw signals that make a recording unusable, each a one-line :class:`RigDataError`.

Rules (per channel, samples on the uniform grid, NaN = missing):

- at least :data:`MIN_SAMPLES` samples;
- no infinite values; not all missing; not constant;
- missing samples: at most :data:`MAX_NAN_FRACTION` of the record and no run longer than
  :data:`MAX_NAN_RUN_S` (a few dropped samples are fine: the fits leave them out; a longer dropout is a
  broken recording);
- not clipped: a flat top, i.e. at least :data:`CLIP_MIN_RUNS` runs of consecutive samples exactly at the
  channel's maximum (or minimum), :data:`CLIP_MIN_SAMPLES` samples in all, each run at least three samples
  and longer than 1.5 times the plateau that the converter's step alone gives an unclipped sine of the
  channel's amplitude and period (:func:`quantisation_plateau`; ~0 for floating-point data, several samples
  for a small signal in 16-bit counts at 50 kHz).

Example
-------
>>> import numpy as np
>>> t = np.arange(5000) / 5000; s = np.sin(2 * np.pi * 135 * t)
>>> check_signals("ok.csv", s, 2 * s, 5000.0)
>>> check_signals("clip.csv", s, np.clip(3 * s, -2.5, 2.5), 5000.0)
Traceback (most recent call last):
...
classifier.rig.errors.RigDataError: clip.csv: response channel 'response' is clipped: 135 flat-top runs at 2.5 (935 samples) and 135 flat-top runs at -2.5 (935 samples)
"""
from __future__ import annotations

import numpy as np

from .errors import RigDataError

MIN_SAMPLES = 64
MAX_NAN_FRACTION = 0.01
MAX_NAN_RUN_S = 0.005
CLIP_MIN_RUNS = 5
CLIP_MIN_SAMPLES = 15


def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start indices and lengths of the runs of True in a boolean array."""
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1)
    return starts, ends - starts


def _flat_runs(x: np.ndarray, value: float, min_len: int) -> tuple[int, int]:
    _, lengths = _runs(x == value)
    long = lengths[lengths >= min_len]
    return int(long.size), int(long.sum())


def quantisation_plateau(finite: np.ndarray) -> float:
    """Longest run (samples) that an unclipped sine of this signal's amplitude and mean period can spend at its
    extreme value because of the converter's step (the smallest difference between values): a coarse
    quantisation of a small signal at a high sample rate has flat tops of its own."""
    levels = np.unique(finite)
    if levels.size < 3:
        return np.inf
    q = float(np.min(np.diff(levels)))
    amp = 0.5 * float(levels[-1] - levels[0])
    centred = finite - 0.5 * (levels[-1] + levels[0])
    up = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    if up.size < 3:
        return np.inf
    period = float(np.median(np.diff(up)))                       # samples per drive period
    return 2.0 * np.sqrt(2.0 * q / amp) * period / (2 * np.pi)  # A (1 - cos d) < q  ->  |d| < sqrt(2 q / A)


def clipping(x: np.ndarray) -> str | None:
    """A description of the flat tops of ``x`` if it looks clipped, else None."""
    finite = x[np.isfinite(x)]
    if finite.size == 0:
        return None
    parts = []
    min_len = None
    for value in (float(finite.max()), float(finite.min())):
        runs, samples = _flat_runs(x, value, 3)
        if runs >= CLIP_MIN_RUNS and samples >= CLIP_MIN_SAMPLES:
            if min_len is None:
                plateau = quantisation_plateau(finite)
                min_len = max(3, int(np.ceil(1.5 * plateau + 1))) if np.isfinite(plateau) else 0
            if not min_len:
                continue
            runs, samples = _flat_runs(x, value, min_len)
            if runs >= CLIP_MIN_RUNS and samples >= CLIP_MIN_SAMPLES:
                parts.append(f"{runs} flat-top runs at {value:.6g} ({samples} samples)")
    return " and ".join(parts) if parts else None


def check_signals(source, base: np.ndarray, response: np.ndarray, sample_rate: float,
                  names: dict | None = None) -> None:
    """Raise :class:`RigDataError` if a channel breaks one of the module's rules; values in any unit."""
    names = names or {"base": "base", "response": "response"}
    for role, x in (("base", base), ("response", response)):
        label = f"{role} channel {names.get(role, role)!r}"
        x = np.asarray(x, dtype=float)
        if x.size < MIN_SAMPLES:
            raise RigDataError(source, f"too short for one sweep: {x.size} samples (need at least {MIN_SAMPLES})")
        if np.isinf(x).any():
            raise RigDataError(source, f"{label} has {int(np.isinf(x).sum())} infinite values")
        nan = np.isnan(x)
        if nan.all():
            raise RigDataError(source, f"{label} has no numeric values")
        if nan.any():
            starts, lengths = _runs(nan)
            longest = int(lengths.max())
            limit = max(2, int(MAX_NAN_RUN_S * sample_rate))
            if longest > limit:
                i = int(starts[np.argmax(lengths)])
                raise RigDataError(source, f"{label} has a run of {longest} missing/NaN samples "
                                           f"({longest / sample_rate * 1e3:.1f} ms, at t = {i / sample_rate:.4g} s "
                                           f"from the start; at most {MAX_NAN_RUN_S * 1e3:g} ms is bridged)")
            if nan.mean() > MAX_NAN_FRACTION:
                raise RigDataError(source, f"{label}: {100 * nan.mean():.1f} % of the samples are missing/NaN "
                                           f"(at most {100 * MAX_NAN_FRACTION:g} %)")
        finite = x[~nan]
        if np.ptp(finite) == 0:
            raise RigDataError(source, f"{label} is constant ({finite[0]:.6g}): no signal")
        clip = clipping(x)
        if clip:
            raise RigDataError(source, f"{label} is clipped: {clip}")
