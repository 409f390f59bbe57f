"""Order tracking: the amplitude of one engine order in a signal, along a run-up.

For order k the signal y(t) is demodulated by the shaft angle theta(t) (rad),
z(t) = y(t) exp(-i k theta(t)), and z is averaged under a Blackman-Harris window of ``window`` seconds;
twice the modulus is the order's amplitude, the argument its phase. The window's side
lobes are 92 dB down, so another component more than 4 / window Hz away from the tracked
order (the other order, the demodulation image, the noise) stays out of the estimate.

Example
-------
>>> import numpy as np
>>> t = np.arange(0, 1, 1e-4); theta = 2 * np.pi * (50 * t + 5 * t**2)
>>> y = 3.0 * np.cos(theta) + 1.0 * np.cos(2 * theta)
>>> tc, amp, ph = order_track(t, y, theta, order=1, window=0.1)
>>> bool(np.allclose(amp, 3.0, rtol=1e-3))
True
"""
from __future__ import annotations

import numpy as np
from ..errors import InvalidArgumentError
from scipy.signal.windows import blackmanharris


def order_track(t: np.ndarray, y: np.ndarray, theta: np.ndarray, order: int = 1, window: float = 0.1,
                hop: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Amplitude and phase of engine order ``order`` in ``y`` along ``t``.

    Parameters
    ----------
    t : uniformly spaced sample times (s).
    y : the signal at ``t`` (any unit; the amplitude has the same unit).
    theta : shaft angle at ``t`` (rad), unwrapped.
    order : engine order k (1 = once per revolution).
    window : length of the window (s); components closer than 4 / window Hz to the order leak in.
    hop : spacing of the returned centres (s); default a quarter window.

    Returns
    -------
    centres (s), amplitude, phase (rad) at the window centres that lie fully inside ``t``.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    theta = np.asarray(theta, dtype=float)
    if not (t.shape == y.shape == theta.shape) or t.ndim != 1:
        raise InvalidArgumentError("t, y and theta must be 1-D arrays of the same length")
    dt = np.diff(t)
    if t.size < 3 or not np.allclose(dt, dt[0], rtol=1e-6, atol=0):
        raise InvalidArgumentError("t must be uniformly spaced with at least 3 samples")
    n_win = int(round(window / dt[0]))
    if n_win < 8 or n_win > t.size:
        raise InvalidArgumentError(f"window = {window} s gives {n_win} samples; need 8..{t.size}")
    hop_n = max(1, int(round((hop if hop else window / 4) / dt[0])))
    w = blackmanharris(n_win, sym=True)
    w /= w.sum()
    z = y * np.exp(-1j * order * theta)
    starts = np.arange(0, t.size - n_win + 1, hop_n)
    # a strided view: one row per window, no copy
    rows = np.lib.stride_tricks.sliding_window_view(z, n_win)[starts]
    mean = rows @ w
    centres = t[starts] + 0.5 * (n_win - 1) * dt[0]
    return centres, 2.0 * np.abs(mean), np.angle(mean)


def order_transmissibility(t, response, excitation, theta, order=1, window=0.1):
    """|response| / |excitation| of one order along the run (e.g. a_abs over a_casing).

    Returns centres (s), transmissibility (-) and the phase lag of the response (rad).
    """
    tc, a_out, p_out = order_track(t, response, theta, order, window)
    _, a_in, p_in = order_track(t, excitation, theta, order, window)
    lag = np.angle(np.exp(1j * (p_in - p_out)))
    return tc, a_out / a_in, lag
