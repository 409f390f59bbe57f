"""Describing functions (single-harmonic gains) of the clamp model's nonlinear forces.

For ``x = a cos(theta)``, ``v = -a W sin(theta)``:

* cubic spring ``b x^3``: fundamental ``(3/4) b a^2 * x``, i.e. an added stiffness ``3/4 b a^2`` (N/m);
* regularised Coulomb friction ``F_c tanh(v / v_eps)``: fundamental ``F_c G(a W / v_eps)`` in phase with
  ``v / |v|_max``, with

      G(r) = (4/pi) int_0^{pi/2} tanh(r sin psi) sin psi dpsi            (dimensionless, 0 <= G < 4/pi)

  i.e. an added viscous damping ``F_c G(r) / (a W)`` (N s/m). Limits: ``G(r) = r - r^3/4 + ...`` for
  small r (the linear viscous slope F_c / v_eps), ``G(r) = 4/pi - pi / (6 r^2) + ...`` for large r (Coulomb).

G is tabulated once: adaptive quadrature at 481 points of ln r (r = 1e-3 ... 1e3), a cubic spline through
them resampled at 12001 points, interpolated linearly (error < 1e-6 of G); outside the table the two series
above are used (their truncation error there is < 1e-7).

Example
-------
>>> round(float(friction_gain(1e6)), 6) == round(4 / np.pi, 6)
True
>>> round(float(friction_gain(1.0)), 4)
0.8117
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.integrate import quad
from scipy.interpolate import CubicSpline

__all__ = ["friction_gain", "friction_gain_exact", "cubic_stiffness_gain", "R_TABLE_MIN", "R_TABLE_MAX"]

#: -, ends of the tabulated range of r = a W / v_eps.
R_TABLE_MIN = 1e-3
R_TABLE_MAX = 1e3
_N_TABLE = 481
_N_FINE = 12001


def friction_gain_exact(r: float) -> float:
    """G(r) by adaptive quadrature (slow reference; r = velocity amplitude / v_eps, dimensionless).

    >>> round(friction_gain_exact(0.01), 8)   # ~ r - r^3/4
    0.00999975
    """
    r = float(r)
    if r == 0.0:
        return 0.0
    # the integrand rises over psi ~ 1/r near 0: give quad that breakpoint
    pts = [min(1.0 / abs(r), np.pi / 4)] if abs(r) > 1 else None
    val, _ = quad(lambda p: np.tanh(r * np.sin(p)) * np.sin(p), 0.0, np.pi / 2, points=pts,
                  epsabs=1e-13, epsrel=1e-12, limit=200)
    return 4.0 / np.pi * val


@lru_cache(maxsize=1)
def _table() -> tuple[np.ndarray, np.ndarray]:
    s = np.linspace(np.log(R_TABLE_MIN), np.log(R_TABLE_MAX), _N_TABLE)
    g = np.array([friction_gain_exact(np.exp(v)) for v in s])
    fine = np.linspace(s[0], s[-1], _N_FINE)
    return fine, CubicSpline(s, g)(fine)


def friction_gain(r) -> np.ndarray:
    """G(r) of the tanh friction (dimensionless), vectorised; odd in r.

    Parameters
    ----------
    r : array_like, velocity amplitude over the regularisation velocity, ``a W / v_eps`` (-).

    >>> friction_gain([0.0, 1e-5]).round(8).tolist()
    [0.0, 1e-05]
    """
    r = np.asarray(r, dtype=float)
    x = np.abs(r)
    out = np.empty_like(x)
    lo = x < R_TABLE_MIN
    hi = x > R_TABLE_MAX
    mid = ~lo & ~hi
    out[lo] = x[lo] - 0.25 * x[lo] ** 3
    with np.errstate(divide="ignore"):
        out[hi] = 4.0 / np.pi - np.pi / (6.0 * x[hi] ** 2)
    if np.any(mid):
        grid, values = _table()
        out[mid] = np.interp(np.log(x[mid]), grid, values)
    return np.sign(r) * out


def cubic_stiffness_gain(b, a) -> np.ndarray:
    """Equivalent stiffness of ``b x^3`` at amplitude ``a``: ``3/4 b a^2`` (N/m; b in N/m^3, a in m).

    >>> float(cubic_stiffness_gain(-1.2e10, 1e-4))
    -90.0
    """
    return 0.75 * np.asarray(b, float) * np.asarray(a, float) ** 2
