"""First-order multiple-scales solution of the primary resonance (paper Eq. 28, 29, 35).

Per unit mass (w_n^2 = k/m, mu = zeta w_n = c/(2m), alpha = b/m, f = F/m),
detuning ``sigma = W - w_n`` (rad/s), ``kappa = 3 alpha / (8 w_n)`` (1/(m^2 s)),
``x = a cos(W t - gamma)``:

* amplitude-frequency (Eq. 28): ``[mu^2 + (sigma - kappa a^2)^2] a^2 = f^2 / (4 w_n^2)``
* phase (Eq. 29): ``tan gamma = -mu / (sigma - kappa a^2)``, gamma in (0, pi) the lag
* detuning of amplitude (Eq. 35): ``sigma = kappa a^2 +- sqrt(f^2/(4 w_n^2 a^2) - mu^2)``
* unstable where ``mu^2 + (sigma - kappa a^2)(sigma - 3 kappa a^2) < 0``
* backbone ``W = w_n + kappa a^2``
* onset of hysteresis ``|sigma_c| = sqrt(3) mu``, ``f_c^2 = 256 w_n^3 mu^3 / (9 sqrt(3) |alpha|)``

Valid for weak nonlinearity and light damping: eps = |alpha| a^2 / w_n^2 <= 0.1
(backbone error < 0.1 %), mu << w_n, |sigma| << w_n.  Beyond eps = 0.1 every
function here issues :class:`~classifier.physics.validity.WeakNonlinearityWarning`.
"""
from __future__ import annotations

import numpy as np

from .harmonic_balance import FrequencyResponse, positive_real_roots
from .validity import nonlinearity_eps, warn_if_ms_invalid

__all__ = [
    "ms_kappa",
    "ms_amplitude",
    "ms_detuning",
    "ms_phase",
    "ms_is_stable",
    "ms_backbone",
    "ms_hysteresis_onset",
    "ms_fold_frequencies",
]


def ms_kappa(w_n, alpha):
    """Backbone coefficient ``kappa = 3 alpha / (8 w_n)`` (1/(m^2 s)).

    Examples
    --------
    >>> ms_kappa(1.0, 8.0)
    3.0
    """
    return 3.0 * alpha / (8.0 * w_n)


def ms_is_stable(a, W, w_n, mu, alpha):
    """Stability of a multiple-scales steady state: ``mu^2 + (s - k a^2)(s - 3 k a^2) > 0``.

    Parameters
    ----------
    a : array_like
        Amplitude, m.
    W : array_like
        Excitation angular frequency, rad/s.
    w_n, mu, alpha : float
        rad/s, 1/s, 1/(m^2 s^2).

    Examples
    --------
    >>> bool(ms_is_stable(0.1, 1.0, 1.0, 0.01, 0.0))
    True
    """
    a = np.asarray(a, dtype=float)
    sigma = np.asarray(W, dtype=float) - w_n
    ka2 = ms_kappa(w_n, alpha) * a * a
    return (mu**2 + (sigma - ka2) * (sigma - 3 * ka2) > 0) & np.isfinite(a)


def ms_amplitude(W, w_n, mu, alpha, f, warn=True) -> FrequencyResponse:
    """All branches of Eq. 28 on a frequency grid.

    Solves ``kappa^2 u^3 - 2 sigma kappa u^2 + (mu^2 + sigma^2) u - f^2/(4 w_n^2) = 0``
    for ``u = a^2``.

    Parameters
    ----------
    W : array_like
        Excitation angular frequency, rad/s.
    w_n : float
        Natural angular frequency, rad/s.
    mu : float
        zeta w_n = c/(2m), 1/s.
    alpha : float
        b/m, 1/(m^2 s^2).
    f : float
        F/m, m/s^2.

    Returns
    -------
    FrequencyResponse

    Examples
    --------
    >>> r = ms_amplitude([1.0], 1.0, 0.01, 0.0, 0.02)   # linear peak f / (2 w_n mu)
    >>> float(r.a[0, 0])
    1.0
    """
    W = np.atleast_1d(np.asarray(W, dtype=float))
    sigma = W - w_n
    kap = ms_kappa(w_n, alpha)
    h2 = f**2 / (4.0 * w_n**2)
    one = np.ones_like(W)
    u = positive_real_roots(kap**2 * one, -2 * sigma * kap, mu**2 + sigma**2, -h2 * one)
    a = np.sqrt(u)
    eps = nonlinearity_eps(a, w_n, alpha)
    if warn:
        warn_if_ms_invalid(eps, where="ms_amplitude")
    return FrequencyResponse(W=W, a=a, stable=ms_is_stable(a, W[:, None], w_n, mu, alpha), eps=eps)


def ms_detuning(a, w_n, mu, alpha, f, warn=True):
    """Eq. 35: the two detunings (rad/s) at which amplitude ``a`` (m) is a steady state.

    ``sigma = kappa a^2 -+ sqrt(f^2 / (4 w_n^2 a^2) - mu^2)``; NaN where
    ``a > f / (2 w_n mu)`` (above the peak no steady state exists).

    Returns
    -------
    (sigma_low, sigma_high) : tuple of ndarray

    Examples
    --------
    >>> lo, hi = ms_detuning(0.5, 1.0, 0.01, 0.0, 0.02)
    >>> round(float(hi), 6), round(float(lo), 6)
    (0.017321, -0.017321)
    """
    a = np.asarray(a, dtype=float)
    if warn:
        warn_if_ms_invalid(nonlinearity_eps(a, w_n, alpha), where="ms_detuning")
    rad = f**2 / (4 * w_n**2 * a**2) - mu**2
    root = np.sqrt(np.where(rad >= 0, rad, np.nan))
    ka2 = ms_kappa(w_n, alpha) * a**2
    return ka2 - root, ka2 + root


def ms_phase(a, W, w_n, mu, alpha):
    """Eq. 29: phase lag ``gamma`` (rad, in (0, pi)) of ``x = a cos(W t - gamma)``.

    ``gamma = atan2(mu, -(sigma - kappa a^2))``, i.e. ``tan gamma = -mu/(sigma - kappa a^2)``
    on the correct branch (gamma -> pi above resonance).

    Examples
    --------
    >>> round(float(ms_phase(0.1, 1.0, 1.0, 0.01, 0.0)), 6)
    1.570796
    """
    a = np.asarray(a, dtype=float)
    sigma = np.asarray(W, dtype=float) - w_n
    return np.arctan2(mu, -(sigma - ms_kappa(w_n, alpha) * a * a))


def ms_backbone(a, w_n, alpha, warn=True):
    """Multiple-scales backbone ``W = w_n + kappa a^2`` (rad/s).

    Examples
    --------
    >>> round(float(ms_backbone(0.1, 1.0, 8.0)), 6)
    1.03
    """
    a = np.asarray(a, dtype=float)
    if warn:
        warn_if_ms_invalid(nonlinearity_eps(a, w_n, alpha), where="ms_backbone")
    return w_n + ms_kappa(w_n, alpha) * a * a


def ms_hysteresis_onset(w_n, mu, alpha):
    """Onset of the bistable (jump) band.

    Returns
    -------
    (sigma_c, f_c) : tuple of float
        Detuning at onset ``sign(alpha) sqrt(3) mu`` (rad/s) and the critical force per
        unit mass ``f_c = sqrt(256 w_n^3 mu^3 / (9 sqrt(3) |alpha|))`` (m/s^2); for
        ``f > f_c`` the response curve has three branches in a band.  alpha = 0 gives
        ``(0, inf)``.

    Examples
    --------
    >>> s, fc = ms_hysteresis_onset(1.0, 0.01, 0.1)
    >>> round(s, 5), round(fc, 5)
    (0.01732, 0.01281)
    """
    if alpha == 0:
        return 0.0, float("inf")
    sigma_c = float(np.sign(alpha) * np.sqrt(3.0) * mu)
    f_c = float(np.sqrt(256.0 * w_n**3 * mu**3 / (9.0 * np.sqrt(3.0) * abs(alpha))))
    return sigma_c, f_c


def ms_fold_frequencies(w_n, mu, alpha, f, warn=True):
    """Fold (jump) points of Eq. 28: ``mu^2 + (sigma - kappa u)(sigma - 3 kappa u) = 0``.

    With ``h^2 = f^2/(4 w_n^2)`` the folds solve ``4 kappa^2 mu^2 u^4 - 4 kappa^2 h^2 u^3 + h^4 = 0``
    and lie at ``sigma = kappa u + h^2 / (2 kappa u^2)``.

    Returns
    -------
    (W, a) : tuple of ndarray
        Fold frequencies (rad/s, ascending) and amplitudes (m); empty if f <= f_c.

    Examples
    --------
    >>> W, a = ms_fold_frequencies(1.0, 0.01, 0.1, 0.02)
    >>> W.size
    2
    """
    if alpha == 0 or f == 0:
        return np.array([]), np.array([])
    kap = ms_kappa(w_n, alpha)
    h2 = f**2 / (4.0 * w_n**2)
    roots = np.roots([4 * kap**2 * mu**2, -4 * kap**2 * h2, 0.0, 0.0, h2**2])
    u = roots[(np.abs(roots.imag) <= 1e-8 * np.abs(roots)) & (roots.real > 0)].real
    sigma = kap * u + h2 / (2 * kap * u**2)
    W, a = w_n + sigma, np.sqrt(u)
    if warn and a.size:
        warn_if_ms_invalid(nonlinearity_eps(a, w_n, alpha), where="ms_fold_frequencies")
    order = np.argsort(W)
    return W[order], a[order]
