"""Put samples with a time column on a uniform grid.

A time column whose steps are whole multiples of its median step (within 5 %) is a grid with missing
samples: they become NaN (a gap, "dropped samples"). Other time columns (jitter) are linearly interpolated onto
the grid of their mean step, and the recording's meta says so (``resampled``).

Example
-------
>>> import numpy as np
>>> t = np.delete(np.arange(10) * 1e-3, [4, 5])                  # two dropped samples
>>> fs, t0, (y,), notes = to_uniform_grid("x.csv", t, t * 1e3)
>>> fs, int(np.isnan(y).sum()), notes["gap_samples"]
(1000.0, 2, 2)
"""
from __future__ import annotations

import numpy as np

from .errors import RigDataError


def to_uniform_grid(source, time, *channels):
    """Return ``(sample_rate Hz, t0 s, channels on the grid, notes)``.

    Raises
    ------
    RigDataError : time not finite, not strictly increasing, fewer than two samples.
    """
    t = np.asarray(time, dtype=float).ravel()
    if t.size < 2:
        raise RigDataError(source, "too short: fewer than two samples")
    if not np.all(np.isfinite(t)):
        raise RigDataError(source, f"time column has {int((~np.isfinite(t)).sum())} non-finite values")
    dt_all = np.diff(t)
    if np.any(dt_all <= 0):
        i = int(np.argmax(dt_all <= 0))
        raise RigDataError(source, f"time column is not strictly increasing (at sample {i + 1}, t = {t[i + 1]:g} s)")
    dt = float(np.median(dt_all))
    steps = dt_all / dt
    whole = np.rint(steps)
    notes = {"time_column": True}
    if np.all(np.abs(steps - whole) < 0.05):
        idx = np.concatenate([[0], np.cumsum(whole.astype(np.int64))])
        n = int(idx[-1]) + 1
        out = []
        for ch in channels:
            y = np.full(n, np.nan)
            y[idx] = ch
            out.append(y)
        notes["gap_samples"] = int(n - t.size)
        # refine the step from the whole span (the median of rounded printed steps can be off)
        dt = (t[-1] - t[0]) / (n - 1)
    else:
        dt = (t[-1] - t[0]) / (t.size - 1)          # mean step: the median of jittered steps is biased
        n = int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1
        grid = t[0] + dt * np.arange(n)
        out = [np.interp(grid, t, np.asarray(ch, float)) for ch in channels]
        notes["resampled"] = True
        notes["gap_samples"] = 0
    return float(1.0 / dt), float(t[0]), tuple(out), notes
