"""Where the analytic approximations hold, and the escape of a softening cubic.

The size of the cubic term relative to the linear one at amplitude ``a`` is

    eps = |alpha| a^2 / w_n^2,   alpha = b / m  (N/m^3 / kg = 1/(m^2 s^2)),

the ratio of cubic to linear restoring force.  Measured against the exact
free-oscillation frequency of the undamped Duffing oscillator (period
integral), the backbone errors are:

==========  ===========================  ===============================
eps         multiple scales (Eq. 28)     single-harmonic balance (HB1)
==========  ===========================  ===============================
0.1         0.1 %                        0.01 %
0.5         1.4 % (hard) / 3.6 % (soft)  0.16 % (hard) / 0.8 % (soft)
10 (hard)   66 %                         1.7 %
==========  ===========================  ===============================

Hence the stated ranges: multiple scales for ``eps <= MS_EPS_MAX = 0.1``;
HB1 for ``eps <= HB1_EPS_MAX_HARDENING = 10`` (alpha > 0) and
``eps <= HB1_EPS_MAX_SOFTENING = 0.5`` (alpha < 0; the softening well ends at
eps = 1 where the period becomes infinite).  Outside, the functions still
return their formula's value but issue :class:`WeakNonlinearityWarning`.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

MS_EPS_MAX = 0.1
HB1_EPS_MAX_HARDENING = 10.0
HB1_EPS_MAX_SOFTENING = 0.5

__all__ = [
    "WeakNonlinearityWarning",
    "MS_EPS_MAX",
    "HB1_EPS_MAX_HARDENING",
    "HB1_EPS_MAX_SOFTENING",
    "nonlinearity_eps",
    "warn_if_ms_invalid",
    "warn_if_hb1_invalid",
    "SofteningWell",
    "softening_well",
    "simulate_until_escape",
]


class WeakNonlinearityWarning(UserWarning):
    """An analytic approximation is evaluated outside its stated range of eps."""


def nonlinearity_eps(a, w_n, alpha):
    """Relative size of the cubic term, ``eps = |alpha| a^2 / w_n^2`` (dimensionless).

    Parameters
    ----------
    a : array_like
        Displacement amplitude, m.
    w_n : float
        Linear natural angular frequency, rad/s.
    alpha : float
        Cubic coefficient per unit mass b/m, 1/(m^2 s^2).

    Examples
    --------
    >>> round(float(nonlinearity_eps(1e-3, 1000.0, 1e11)), 3)
    0.1
    """
    a = np.asarray(a, dtype=float)
    return np.abs(alpha) * a**2 / w_n**2


def _max_finite(eps) -> float:
    eps = np.asarray(eps, dtype=float)
    finite = eps[np.isfinite(eps)]
    return float(finite.max()) if finite.size else 0.0


def warn_if_ms_invalid(eps, where: str = "multiple scales", stacklevel: int = 3) -> float:
    """Warn (:class:`WeakNonlinearityWarning`) if any eps exceeds ``MS_EPS_MAX``.

    Returns the largest finite eps.  NaN entries (absent branches) are ignored.

    Examples
    --------
    >>> warn_if_ms_invalid([0.01, 0.05])
    0.05
    """
    e = _max_finite(eps)
    if e > MS_EPS_MAX:
        warnings.warn(
            f"{where}: eps = |b/m| a^2 / w_n^2 = {e:.3g} > {MS_EPS_MAX}; the first-order "
            "multiple-scales result is not valid here (use HB1 or time integration)",
            WeakNonlinearityWarning,
            stacklevel=stacklevel,
        )
    return e


def warn_if_hb1_invalid(eps, alpha: float, where: str = "HB1", stacklevel: int = 3) -> float:
    """Warn if eps exceeds the HB1 range (10 hardening, 0.5 softening).

    Returns the largest finite eps.

    Examples
    --------
    >>> warn_if_hb1_invalid([0.2], alpha=-1.0)
    0.2
    """
    e = _max_finite(eps)
    limit = HB1_EPS_MAX_HARDENING if alpha >= 0 else HB1_EPS_MAX_SOFTENING
    if e > limit:
        kind = "hardening" if alpha >= 0 else "softening"
        warnings.warn(
            f"{where}: eps = {e:.3g} exceeds the single-harmonic-balance range for a {kind} "
            f"cubic (eps <= {limit}); use time integration",
            WeakNonlinearityWarning,
            stacklevel=stacklevel,
        )
    return e


@dataclass(frozen=True)
class SofteningWell:
    """Geometry of the potential well of a softening spring ``F = k x - b x^3`` (b > 0).

    Attributes
    ----------
    x_star : float
        Edge of the stable stiffness region, ``sqrt(k / (3 b))`` (m): dF/dx = 0,
        the restoring force is largest here.
    x_barrier : float
        Top of the potential barrier, ``sqrt(k / b)`` (m): F = 0 again, beyond it the
        spring pushes outwards and the motion runs away.
    force_max : float
        Largest restoring force ``(2/3) k x_star`` (N).
    energy_barrier : float
        Potential energy at the barrier ``k^2 / (4 b)`` (J).
    """

    x_star: float
    x_barrier: float
    force_max: float
    energy_barrier: float


def softening_well(k: float, b: float) -> SofteningWell:
    """Well of ``F = k x - |b| x^3``; ``b`` may be given with either sign.

    Parameters
    ----------
    k : float
        Linear stiffness, N/m (> 0).
    b : float
        Cubic coefficient magnitude, N/m^3.

    Examples
    --------
    >>> w = softening_well(7.947e4, 1.736e11)   # Eq. 33 with the minus sign
    >>> round(w.x_star * 1e4, 2), round(w.x_barrier * 1e4, 2)
    (3.91, 6.77)
    """
    b = abs(float(b))
    if b == 0.0:
        return SofteningWell(np.inf, np.inf, np.inf, np.inf)
    x_star = np.sqrt(k / (3.0 * b))
    return SofteningWell(float(x_star), float(np.sqrt(k / b)), float(2.0 / 3.0 * k * x_star),
                         float(k**2 / (4.0 * b)))


def simulate_until_escape(m, c, k, b, F0, W, t_end, x_limit=None, x0=0.0, v0=0.0):
    """Integrate ``m x'' + c x' + k x + b x^3 = F0 cos(W t)`` and stop on escape.

    Escape is declared when ``|x|`` reaches ``x_limit`` (default: 3 x the barrier
    ``sqrt(k/|b|)`` for b < 0, otherwise never).  Always terminates; never returns NaN.

    Parameters
    ----------
    m, c, k, b : float
        kg, N s/m, N/m, N/m^3 (b < 0 softening).
    F0, W : float
        Force amplitude (N) and angular frequency (rad/s).
    t_end : float
        Simulated time, s.

    Returns
    -------
    dict
        ``escaped`` (bool), ``t_escape`` (s or None), ``x_max_late`` (largest |x| over
        the last quarter of the run, m; None if escaped).

    Examples
    --------
    >>> r = simulate_until_escape(0.162, 9.996, 7.947e4, -1.736e11, 6.378, 600.0, 0.2)
    >>> r["escaped"]
    True
    """
    if x_limit is None:
        x_limit = 3.0 * np.sqrt(k / abs(b)) if b < 0 else np.inf

    def rhs(t, y):
        x, v = y
        return [v, (F0 * np.cos(W * t) - c * v - k * x - b * x**3) / m]

    def hit(t, y):
        return abs(y[0]) - x_limit

    hit.terminal = True
    period = 2.0 * np.pi / W
    sol = solve_ivp(rhs, (0.0, t_end), [x0, v0], rtol=1e-8, atol=1e-12,
                    events=hit if np.isfinite(x_limit) else None, max_step=period / 20.0)
    if sol.t_events is not None and len(sol.t_events[0]):
        return {"escaped": True, "t_escape": float(sol.t_events[0][0]), "x_max_late": None}
    late = sol.t >= 0.75 * t_end
    return {"escaped": False, "t_escape": None, "x_max_late": float(np.abs(sol.y[0][late]).max())}
