"""Track the drive of a sweep from the base (shaker control) channel.

:func:`drive_band` finds the band the base channel's energy lies in (a smoothed spectrum above 2 % of its
peak); :func:`drive_phase` returns the unwrapped phase (rad) of the base channel's analytic signal after a
band-pass to that band, computed with one FFT and two inverse FFTs (zero-padded, so that the filter does not
wrap around; it rings for a few periods at the record's ends, where the sweep processing drops its windows). The
instantaneous drive frequency is the phase's derivative over 2 pi; :mod:`classifier.rig.window_fits` smooths it by a
quadratic fit of the phase over each analysis window.

Missing samples (NaN) are bridged by linear interpolation for the tracking only; the fits leave them out.

Example
-------
>>> import numpy as np
>>> fs = 5000.0; t = np.arange(20000) / fs
>>> x = np.sin(2 * np.pi * (130 * t + 0.5 * 2.0 * t ** 2)) + 0.3                 # 130 -> 138 Hz, DC offset
>>> lo, hi = drive_band(x, fs); bool(125 < lo < 131 and 137 < hi < 143)
True
>>> phi = drive_phase(x, fs)
>>> f = np.diff(phi) * fs / (2 * np.pi)
>>> round(float(np.median(f[9900:10100])), 2)                                  # at t = 2 s: 134 Hz
134.0
"""
from __future__ import annotations

import numpy as np
from scipy.fft import irfft, next_fast_len, rfft, rfftfreq
from scipy.ndimage import uniform_filter1d

BAND_THRESHOLD = 0.02   # fraction of the peak of the smoothed power spectrum that bounds the drive band
SMOOTH_HZ = 2.0         # smoothing width of the spectrum (Hz)


def fill_missing(x: np.ndarray) -> np.ndarray:
    """``x`` with NaN samples replaced by linear interpolation (ends: nearest value)."""
    x = np.asarray(x, dtype=float)
    bad = np.isnan(x)
    if not bad.any():
        return x
    i = np.arange(x.size)
    out = x.copy()
    out[bad] = np.interp(i[bad], i[~bad], x[~bad])
    return out


def _spectrum(x: np.ndarray, fs: float, pad: int):
    n = x.size
    nfft = next_fast_len(n + pad, real=True)
    X = rfft(x - x.mean(), nfft)
    return X, rfftfreq(nfft, 1.0 / fs), nfft


def _band_of(power: np.ndarray, f: np.ndarray) -> tuple[float, float]:
    df = f[1] - f[0]
    smooth = uniform_filter1d(power, max(1, int(round(SMOOTH_HZ / df))))
    smooth[f < 1.0] = 0.0
    above = np.flatnonzero(smooth >= BAND_THRESHOLD * smooth.max())
    return float(f[above[0]]), float(f[above[-1]])


def drive_band(base: np.ndarray, fs: float) -> tuple[float, float]:
    """Lowest and highest frequency (Hz) of the base channel's drive."""
    x = fill_missing(base)
    X, f, _ = _spectrum(x, fs, 0)
    return _band_of(np.abs(X) ** 2, f)


def _passband(f: np.ndarray, lo: float, hi: float, fs: float) -> np.ndarray:
    """Raised-cosine band-pass: 1 on [lo, hi], falling to 0 over max(2 Hz, 15 %) either side."""
    w = max(2.0, 0.15 * lo)
    a, b = max(0.5, lo - w), min(0.49 * fs, hi + w)
    H = np.zeros_like(f)
    H[(f >= lo) & (f <= hi)] = 1.0
    rise = (f > a) & (f < lo)
    H[rise] = 0.5 * (1 - np.cos(np.pi * (f[rise] - a) / (lo - a)))
    fall = (f > hi) & (f < b)
    H[fall] = 0.5 * (1 + np.cos(np.pi * (f[fall] - hi) / (b - hi)))
    return H


def drive_phase(base: np.ndarray, fs: float, band: tuple[float, float] | None = None) -> np.ndarray:
    """Unwrapped phase (rad) of the band-passed analytic signal of the base channel, one value per sample.

    Parameters
    ----------
    base : base acceleration (any unit; NaN = missing).
    fs : sample rate (Hz).
    band : drive band (Hz); default :func:`drive_band`.
    """
    x = fill_missing(base)
    x = x - x.mean()
    n = x.size
    if band is None:
        band = drive_band(x, fs)
    # zeros after the record so that the filter does not wrap around (the filter still rings for a few periods
    # at both ends of the record; the sweep processing drops the windows there)
    X, f, nfft = _spectrum(x, fs, pad=max(n // 8, int(0.5 * fs)))
    H = _passband(f, band[0], band[1], fs)
    # analytic signal: real part = irfft(X H), imaginary part = its Hilbert transform irfft(-i X H)
    re = irfft(X * H, nfft)[:n]
    im = irfft(-1j * X * H, nfft)[:n]
    return np.unwrap(np.arctan2(im, re))
