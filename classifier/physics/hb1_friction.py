"""Single-harmonic balance (HB1) of the clamp model with cubic spring and tanh friction, base excited.

    m x'' + c v + k x + b x^3 + F_c tanh(v / v_eps) = -m A cos(W t),     A = level_g * g_n (m/s^2)

With ``x = a cos(W t - gamma)`` and the describing functions of :mod:`.describing` (cubic: 3/4 b a^2,
friction: F_c G(a W / v_eps)) the amplitude a (m) solves, per unit mass (w_n^2 = k/m, g = 3/4 b/m)::

    h(a) = a^2 (w_n^2 - W^2 + g a^2)^2 + (c W a / m + F_c G(a W / v_eps) / m)^2 - A^2 = 0

and the pipe's absolute acceleration ``-(c v + k x + b x^3 + F_c tanh(v/v_eps)) / m`` has the fundamental
amplitude ``sqrt(a^2 (w_n^2 + g a^2)^2 + (c W a / m + F_c G / m)^2)``; the transmissibility is that over A.
h(0) = -A^2 < 0 and h > 0 beyond ``a = A m / (c W)``, so the roots alternate between stable
(h crosses upwards, ascending index 0, 2, ...) and saddle (index 1, 3, ...) states.

All roots are bracketed on a log grid of a and refined by the Illinois false-position method (vectorised over frequencies); the branch a sweep
follows is picked by continuation in the order the sweep visits the frequencies: start on the smallest
stable root (from rest), then the stable root nearest (in ln a) to the previous one; when that branch ends
at a fold, the only remaining root is the jump. HB1 is steady state: it has no sweep-rate lag.

Validity: eps = |b/m| a^2 / w_n^2 (:func:`classifier.physics.validity.nonlinearity_eps`); HB1 is within 1 % of the exact softening
backbone up to eps ~ 0.5 (classifier/physics/validity.py); this package calls it outside its range above
:data:`EPS_HB1_MAX` = 0.3.

Example
-------
>>> from classifier.physics.clamp import ClampParameters
>>> p = ClampParameters(m=0.162, k=1.1757e5, c=4.665, b=-1.234e10, F_c=0.1478)
>>> f = np.arange(125.0, 145.0, 0.1)
>>> T, a = hb1_sweep(f, 1.0, "up", p)
>>> round(float(f[np.argmax(T)]), 1), round(float(T.max()), 1)
(134.9, 26.0)
"""
from __future__ import annotations

import numpy as np

from ..units import G_STANDARD
from .clamp import ClampParameters
from .describing import friction_gain
from ..errors import InvalidArgumentError

__all__ = ["EPS_HB1_MAX", "amplitude_roots", "follow_branch", "hb1_sweep", "hb1_transmissibility"]

#: -, largest eps = |alpha| a^2 / w_n^2 at which this package trusts HB1.
EPS_HB1_MAX = 0.3
_N_GRID = 200
_N_ILLINOIS = 8


def _phi(a, W, p: ClampParameters, A):
    """ln(h + A^2) - ln(A^2): the sign of h, and nearly linear in ln a (exactly so for a linear clamp)."""
    w2 = p.k / p.m
    g = 0.75 * p.b / p.m
    damp = p.c * W * a / p.m + p.F_c / p.m * friction_gain(a * W / p.v_eps)
    with np.errstate(divide="ignore"):
        return np.log(a * a * (w2 - W * W + g * a * a) ** 2 + damp * damp) - 2.0 * np.log(A)


def amplitude_roots(W, A, p: ClampParameters, n_grid: int = _N_GRID) -> np.ndarray:
    """All HB1 amplitudes (m) at angular frequencies ``W`` (rad/s) under base acceleration ``A`` (m/s^2).

    Returns an array (len(W), n_max), ascending along axis 1, NaN-padded (n_max >= 1).
    Requires c > 0 and F_c >= 0.

    >>> from classifier.physics.clamp import ClampParameters
    >>> r = amplitude_roots([2 * np.pi * 100.0], 9.80665, ClampParameters(0.162, 1.2e5, 5.0))
    >>> r.shape, bool(abs(r[0, 0] - 9.80665 / abs(1.2e5 / 0.162 - (200 * np.pi) ** 2 + 200j * np.pi * 5.0 / 0.162)) < 1e-12)
    ((1, 1), True)
    """
    if not p.c > 0 or p.F_c < 0:
        raise InvalidArgumentError(f"HB1 needs c > 0 and F_c >= 0 (c = {p.c}, F_c = {p.F_c})")
    W = np.atleast_1d(np.asarray(W, float))
    n = W.size
    w2 = p.k / p.m
    g = 0.75 * p.b / p.m
    a_hi = 1.0001 * A * p.m / (p.c * W)
    bound = np.abs(w2 - W * W) + abs(g) * a_hi**2 + p.c * W / p.m + p.F_c * W / (p.m * p.v_eps)
    a_lo = 1e-3 * A / bound
    s = np.linspace(0.0, 1.0, n_grid)
    la = np.log(a_lo)[:, None] + (np.log(a_hi) - np.log(a_lo))[:, None] * s[None, :]
    hv = _phi(np.exp(la), W[:, None], p, A)
    pos = hv > 0
    ii, jj = np.nonzero(pos[:, 1:] != pos[:, :-1])
    lo, hi = la[ii, jj], la[ii, jj + 1]
    h_lo, h_hi = hv[ii, jj], hv[ii, jj + 1]
    Wi = W[ii]
    side = np.zeros(ii.size)  # +1: lo was kept last time, -1: hi was kept
    for _ in range(_N_ILLINOIS):  # Illinois false position on phi(ln a)
        x = (lo * h_hi - hi * h_lo) / (h_hi - h_lo)
        x = np.where(np.isfinite(x) & (x > lo) & (x < hi), x, 0.5 * (lo + hi))
        hx = _phi(np.exp(x), Wi, p, A)
        move_lo = np.sign(hx) == np.sign(h_lo)  # the root is above x: x replaces lo, hi is kept
        h_hi = np.where(move_lo & (side == -1), 0.5 * h_hi, h_hi)
        h_lo = np.where(~move_lo & (side == 1), 0.5 * h_lo, h_lo)
        lo, h_lo = np.where(move_lo, x, lo), np.where(move_lo, hx, h_lo)
        hi, h_hi = np.where(move_lo, hi, x), np.where(move_lo, h_hi, hx)
        side = np.where(move_lo, -1.0, 1.0)
    roots = np.exp(np.where(np.abs(h_lo) < np.abs(h_hi), lo, hi))
    counts = np.bincount(ii, minlength=n)
    out = np.full((n, max(1, int(counts.max(initial=1)))), np.nan)
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    col = np.arange(ii.size) - start[ii]
    out[ii, col] = roots
    return out


def follow_branch(roots: np.ndarray) -> np.ndarray:
    """The amplitude a sweep follows, given the roots at the frequencies in visit order.

    roots : (n, K) from :func:`amplitude_roots`, rows in the order the sweep visits them.
    Stable states are the roots of even ascending index; start on the smallest, then stay on the one
    nearest (in ln a) to the previous amplitude.

    >>> follow_branch(np.array([[1.0, 2.0, 3.0], [1.1, 2.0, 3.3], [4.0, np.nan, np.nan]])).tolist()
    [1.0, 1.1, 4.0]
    """
    finite = np.isfinite(roots)
    count = finite.sum(axis=1)
    a = np.where(count > 0, roots[:, 0], np.nan)  # a single root (or the smallest: the start from rest)
    for i in np.flatnonzero(count > 1):  # a choice only where several stable states coexist
        if i == 0 or not np.isfinite(a[i - 1]):
            continue
        cand = roots[i][finite[i]][::2]
        a[i] = cand[np.argmin(np.abs(np.log(cand / a[i - 1])))]
    return a


def hb1_transmissibility(a, W, p: ClampParameters, A):
    """Transmissibility (-) of the HB1 state of amplitude ``a`` (m) at ``W`` (rad/s), base acceleration A (m/s^2)."""
    a = np.asarray(a, float)
    W = np.asarray(W, float)
    w2 = p.k / p.m
    g = 0.75 * p.b / p.m
    damp = p.c * W * a / p.m + p.F_c / p.m * friction_gain(a * W / p.v_eps)
    return np.sqrt(a * a * (w2 + g * a * a) ** 2 + damp * damp) / A


def hb1_sweep(frequency, level_g, direction, p: ClampParameters, g_n: float = G_STANDARD):
    """HB1 transmissibility and amplitude along a sweep.

    Parameters
    ----------
    frequency : array (Hz), any order; the branch is followed in the sweep's direction
        (``"up"``: increasing frequency, ``"down"``: decreasing) and results returned in the given order.
    level_g : base acceleration amplitude (g); A = level_g * g_n.
    direction : ``"up"`` or ``"down"``.
    p : :class:`ClampParameters`.
    g_n : m/s^2 per g (default standard gravity).

    Returns
    -------
    (T, a) : transmissibility (-) and relative displacement amplitude (m), arrays like ``frequency``.
    """
    if direction not in ("up", "down"):
        raise InvalidArgumentError(f"direction must be 'up' or 'down', not {direction!r}")
    f = np.asarray(frequency, float)
    A = float(level_g) * g_n
    order = np.argsort(f, kind="stable")
    if direction == "down":
        order = order[::-1]
    W = 2.0 * np.pi * f[order]
    a_visit = follow_branch(amplitude_roots(W, A, p))
    T_visit = hb1_transmissibility(a_visit, W, p, A)
    T = np.empty_like(f)
    a = np.empty_like(f)
    T[order] = T_visit
    a[order] = a_visit
    return T, a
