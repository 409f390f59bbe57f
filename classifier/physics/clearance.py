"""Clearance (dead-zone) spring, paper Eq. 4 and 31, its cubic fit (Eq. 32) and
its describing function.

A clamp with a full clearance ``s`` (half gap ``d = s/2``) transmits no force while
``|x| <= d`` and ``k (|x| - d) sign(x)`` beyond.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ..errors import InvalidArgumentError
from scipy.optimize import brentq

__all__ = [
    "EQ31_K",
    "EQ31_GAP",
    "clearance_force",
    "CubicFit",
    "cubic_fit",
    "fit_range_for",
    "describing_stiffness",
]

#: Linear support stiffness used in Eq. 31 (Table 2), N/m.
EQ31_K = 1.129e5
#: Full clearance at 5 N m relative to 10 N m (Fig. 8), m; Eq. 31 uses d = 3.8e-5 m.
EQ31_GAP = 7.6e-5


def clearance_force(x, k, gap):
    """Piecewise-linear clearance force (Eq. 4; Eq. 31 with k = 1.129e5, gap = 7.6e-5).

    Parameters
    ----------
    x : array_like
        Displacement, m.
    k : float
        Contact stiffness, N/m.
    gap : float
        Full clearance s (m, >= 0); the dead zone is ``|x| <= gap / 2``.

    Returns
    -------
    ndarray
        Restoring force, N.

    Examples
    --------
    >>> round(float(clearance_force(1e-4, 1.129e5, 7.6e-5)), 4)   # 1.129e5 * (1e-4 - 3.8e-5)
    6.9998
    """
    x = np.asarray(x, dtype=float)
    d = 0.5 * gap
    return k * np.sign(x) * np.maximum(np.abs(x) - d, 0.0)


@dataclass(frozen=True)
class CubicFit:
    """Result of :func:`cubic_fit`: ``F ~ k1 x + b x^3`` on ``[-X, X]``.

    Attributes
    ----------
    k1 : float
        Linear coefficient, N/m.
    b : float
        Cubic coefficient, N/m^3.
    x_range : tuple of float
        The fitted interval ``(-X, X)``, m.
    rms_error : float
        Root-mean-square residual over the interval, N.
    """

    k1: float
    b: float
    x_range: tuple
    rms_error: float


def _moments(k, d, X):
    """Integrals over [0, X] of x^2, x^4, x^6, x f(x), x^3 f(x) for the dead zone."""
    if X <= d:
        fx1 = fx3 = 0.0
    else:
        fx1 = k * ((X**3 - d**3) / 3.0 - d * (X**2 - d**2) / 2.0)
        fx3 = k * ((X**5 - d**5) / 5.0 - d * (X**4 - d**4) / 4.0)
    return X**3 / 3.0, X**5 / 5.0, X**7 / 7.0, fx1, fx3


def cubic_fit(k, gap, X) -> CubicFit:
    """Continuous uniform least-squares fit of ``k1 x + b x^3`` to Eq. 4 on ``[-X, X]``.

    Minimises ``int_{-X}^{X} (f(x) - k1 x - b x^3)^2 dx`` in closed form (the normal
    equations use exact integrals of the piecewise-linear force).  For any X > gap/2
    the result has ``b > 0`` (hardening): the dead-zone force over x grows with x.

    Parameters
    ----------
    k : float
        Contact stiffness, N/m.
    gap : float
        Full clearance s, m.
    X : float
        Half-width of the fitted range, m (> 0).

    Returns
    -------
    CubicFit

    Examples
    --------
    >>> fit = cubic_fit(1.129e5, 7.6e-5, 3.564e-4)    # the range that gives Eq. 32's k1
    >>> round(fit.k1 / 1e4, 3)
    7.947
    """
    X = float(X)
    if X <= 0:
        raise InvalidArgumentError("X must be positive")
    d = 0.5 * gap
    m2, m4, m6, fx1, fx3 = _moments(k, d, X)
    det = m2 * m6 - m4 * m4
    k1 = (fx1 * m6 - fx3 * m4) / det
    b = (m2 * fx3 - m4 * fx1) / det
    # residual: int f^2 - 2 k1 int x f - 2 b int x^3 f + k1^2 m2 + 2 k1 b m4 + b^2 m6
    ff = k**2 * (X - d) ** 3 / 3.0 if X > d else 0.0
    res = ff - 2 * k1 * fx1 - 2 * b * fx3 + k1**2 * m2 + 2 * k1 * b * m4 + b**2 * m6
    return CubicFit(float(k1), float(b), (-X, X), float(np.sqrt(max(res, 0.0) / X)))


def fit_range_for(k, gap, k1=None, b=None, bracket=None) -> float:
    """Half-width X (m) at which :func:`cubic_fit` returns a given ``k1`` or ``b``.

    Exactly one of ``k1`` (N/m) and ``b`` (N/m^3) is given.  k1 rises and b falls
    monotonically with X, so the root is unique in ``bracket`` (default
    ``(1.05 d, 1000 d)``, d = gap/2).

    Examples
    --------
    >>> round(fit_range_for(1.129e5, 7.6e-5, b=1.736e11) * 1e4, 3)
    3.755
    """
    if (k1 is None) == (b is None):
        raise InvalidArgumentError("give exactly one of k1 and b")
    d = 0.5 * gap
    lo, hi = bracket if bracket is not None else (1.05 * d, 1000.0 * d)
    if k1 is not None:
        return float(brentq(lambda X: cubic_fit(k, gap, X).k1 - k1, lo, hi, xtol=1e-14))
    return float(brentq(lambda X: cubic_fit(k, gap, X).b - b, lo, hi, xtol=1e-14))


def describing_stiffness(a, k, half_gap):
    """Equivalent (describing-function) stiffness of the dead-zone spring, N/m.

    ``k_eq(a) = k [1 - (2/pi)(asin(d/a) + (d/a) sqrt(1 - d^2/a^2))]`` for a > d,
    0 for a <= d: the fundamental Fourier coefficient of the force for
    ``x = a cos(theta)``, divided by a.  It rises from 0 to k with amplitude, so a
    clearance spring raises the resonance with level (hardening).

    Parameters
    ----------
    a : array_like
        Displacement amplitude, m (>= 0).
    k : float
        Contact stiffness, N/m.
    half_gap : float
        Half clearance d = s/2, m.

    Examples
    --------
    >>> round(float(describing_stiffness(2 * 3.8e-5, 1.129e5, 3.8e-5)), 1)   # a = 2 d
    44144.2
    """
    a = np.asarray(a, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(a > half_gap, half_gap / np.where(a > 0, a, 1.0), 1.0)
    keq = k * (1.0 - (2.0 / np.pi) * (np.arcsin(r) + r * np.sqrt(np.clip(1.0 - r * r, 0.0, None))))
    return np.where(a > half_gap, keq, 0.0)
