"""Analytic test signals: a linear single-degree-of-freedom pipe under a base sine sweep or stepped sine.

Independent of the FMU: the absolute acceleration of a linear SDOF on a moving base is the base acceleration
through ``H(s) = (2 zeta w_n s + w_n^2) / (s^2 + 2 zeta w_n s + w_n^2)``, whose steady-state magnitude is the
closed form ``T(r) = sqrt(1 + (2 zeta r)^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2)`` (BRIEF Sec. 4). The filter is
discretised with a first-order hold (exact for a piecewise-linear input; at 20+ samples per period the error is
below 1e-3) and run with ``scipy.signal.lfilter``: 400 k samples in milliseconds.

Example
-------
>>> rec = chirp_recording(f_n=135.0, zeta=0.02, level_g=1.0, f_start=130, f_stop=140, rate=5.0, sample_rate=5000)
>>> rec.duration, round(float(linear_transmissibility(135.0, 135.0, 0.02)), 3)
(2.0002, 25.02)
"""
from __future__ import annotations

import numpy as np
from scipy.signal import cont2discrete, lfilter

from .recording import Recording
from .units import G_N


def linear_transmissibility(f, f_n: float, zeta: float):
    """Closed-form base-excitation transmissibility of a linear SDOF at frequency ``f`` (Hz)."""
    r = np.asarray(f, float) / f_n
    return np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)


def sdof_response(a_base: np.ndarray, fs: float, f_n: float, zeta: float) -> np.ndarray:
    """Absolute acceleration (unit of ``a_base``) of the SDOF, starting at rest."""
    w = 2 * np.pi * f_n
    num, den, _ = cont2discrete(([2 * zeta * w, w * w], [1.0, 2 * zeta * w, w * w]), 1.0 / fs, method="foh")
    return lfilter(np.ravel(num), den, a_base)


def _recording(phase, fs, f_n, zeta, level_g, meta) -> Recording:
    base = level_g * G_N * np.sin(phase)
    return Recording(base, sdof_response(base, fs, f_n, zeta), float(fs), 0.0, {"base": "base", "response": "response"},
                     {"base": "m/s^2", "response": "m/s^2"}, G_N, "", "synthetic",
                     {"f_n_hz": f_n, "zeta": zeta, "level_g": level_g, **meta})


def chirp_recording(f_n: float, zeta: float, level_g: float = 1.0, f_start: float = 110.0, f_stop: float = 150.0,
                    rate: float = 1.0, sample_rate: float = 10000.0) -> Recording:
    """Linear sweep ``f_start -> f_stop`` (Hz) at ``rate`` (Hz/s) of base amplitude ``level_g`` through the SDOF."""
    duration = abs(f_stop - f_start) / rate
    t = np.arange(int(round(duration * sample_rate)) + 1) / sample_rate
    s = np.sign(f_stop - f_start) * rate
    return _recording(2 * np.pi * (f_start * t + 0.5 * s * t * t), sample_rate, f_n, zeta, level_g,
                      {"f_start_hz": f_start, "f_stop_hz": f_stop, "sweep_rate_hz_s": rate})


def stepped_recording(f_n: float, zeta: float, frequencies, dwell: float = 1.0, level_g: float = 1.0,
                      sample_rate: float = 10000.0) -> Recording:
    """Stepped sine: ``dwell`` seconds at each frequency (Hz), phase continuous, through the SDOF
    (the transient after each step is in the signal)."""
    frequencies = np.asarray(frequencies, float)
    n = int(round(dwell * sample_rate))
    f = np.repeat(frequencies, n)
    phase = 2 * np.pi * np.cumsum(f) / sample_rate
    return _recording(phase, sample_rate, f_n, zeta, level_g, {"frequencies_hz": frequencies, "dwell_s": dwell})
