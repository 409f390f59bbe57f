"""Rayleigh (proportional) damping, paper Eq. 1-2: ``c = alpha m + beta k``.

The modal damping ratio of a Rayleigh-damped mode at angular frequency w is
``zeta(w) = alpha / (2 w) + beta w / 2``; fixing it at two frequencies f1, f2 (Hz)
gives Eq. 2.
"""
from __future__ import annotations

import numpy as np

__all__ = ["rayleigh_coefficients", "rayleigh_damping", "rayleigh_damping_ratio"]


def rayleigh_coefficients(f1, f2, zeta1, zeta2):
    """Rayleigh coefficients from two modes (paper Eq. 2).

    ``alpha = 4 pi f1 f2 (zeta1 f2 - zeta2 f1) / (f2^2 - f1^2)`` (1/s),
    ``beta = (zeta2 f2 - zeta1 f1) / (pi (f2^2 - f1^2))`` (s).

    Parameters
    ----------
    f1, f2 : float or array_like
        First and second natural frequencies, Hz (f1 != f2).
    zeta1, zeta2 : float or array_like
        Modal damping ratios (dimensionless).

    Returns
    -------
    (alpha, beta) : tuple of float or ndarray
        Mass-proportional coefficient (1/s) and stiffness-proportional coefficient (s).

    Examples
    --------
    >>> a, b = rayleigh_coefficients(100.0, 300.0, 0.02, 0.02)
    >>> round(float(a), 4), round(float(b) * 1e5, 4)
    (18.8496, 1.5915)
    """
    f1, f2, zeta1, zeta2 = (np.asarray(v, dtype=float) for v in (f1, f2, zeta1, zeta2))
    den = f2**2 - f1**2
    alpha = 4.0 * np.pi * f1 * f2 * (zeta1 * f2 - zeta2 * f1) / den
    beta = (zeta2 * f2 - zeta1 * f1) / (np.pi * den)
    return alpha, beta


def rayleigh_damping(m, k, alpha, beta):
    """Viscous damping ``c = alpha m + beta k`` (paper Eq. 1), N s/m.

    Parameters
    ----------
    m : float
        Mass, kg.
    k : float
        Stiffness, N/m.
    alpha : float
        Mass-proportional coefficient, 1/s.
    beta : float
        Stiffness-proportional coefficient, s.

    Examples
    --------
    >>> round(rayleigh_damping(0.162, 1.129e5, 55.06, 9.66e-6), 3)
    10.01
    """
    return alpha * m + beta * k


def rayleigh_damping_ratio(f, alpha, beta):
    """Damping ratio of a Rayleigh-damped mode at frequency ``f`` (Hz).

    ``zeta = alpha / (4 pi f) + pi beta f`` (dimensionless).

    Examples
    --------
    >>> round(float(rayleigh_damping_ratio(835.664 / (2 * 3.141592653589793), 55.06, 9.66e-6)), 4)
    0.037
    """
    f = np.asarray(f, dtype=float)
    return alpha / (4.0 * np.pi * f) + np.pi * beta * f
