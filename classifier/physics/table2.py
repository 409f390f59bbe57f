"""Linear identification of the clamp-pipe system (paper Table 2, Eq. 30, 33, 34).

The paper's procedure, reconstructed (the paper does not spell it out):

* ``k = m w_n^2`` from the measured first natural frequency,
* ``c = alpha m + beta k`` (Rayleigh, Eq. 1),
* the fixed-sine response acceleration amplitude ``a`` (47.64 g, g = 9.8) gives the
  displacement amplitude ``A = a / W^2``,
* the force amplitude follows from the linear receptance ``F0 = A |k - m W^2 + i c W|``,
* the printed "phase angle" is the principal value
  ``atan(2 zeta r / (1 - r^2))`` (the physical lag of x behind F is that plus pi
  when r > 1),
* ``zeta = c / (2 m w_n)``, ``r = W / w_n``.

Table 2's k, c and F0 are reproduced to 4 digits only with m = 0.16173 kg, not the
printed 0.162 kg; see :func:`mass_implied_by_table2`.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .clamp import ClampParameters
from .rayleigh import rayleigh_damping

__all__ = [
    "G_PAPER",
    "PAPER_TABLE2",
    "PAPER_EQ32",
    "PAPER_EQ34",
    "LinearIdentification",
    "identify_linear",
    "mass_implied_by_table2",
    "EquationCoefficients",
    "equation_coefficients",
]

#: Standard gravity as used by the paper (1 g = 9.8 m/s^2).
from ..units import G_PAPER  # noqa: E402

#: Table 2 of the paper, as printed (SI units; a in m/s^2, phase in rad).
PAPER_TABLE2 = {
    "w_n": 835.664,
    "W": 854.513,
    "a": 466.872,
    "m": 0.162,
    "alpha": 55.06,
    "beta": 9.66e-6,
    "k": 1.129e5,
    "c": 9.996,
    "A": 6.394e-4,
    "F0": 6.378,
    "phase": -1.028,
    "r": 1.023,
    "zeta": 0.037,
}
#: Response acceleration amplitude of Fig. 7 in g.
PAPER_RESPONSE_G = 47.64
#: Eq. 32 coefficients (N/m, N/m^3).
PAPER_EQ32 = {"k1": 7.947e4, "b": 1.736e11}
#: Eq. 34 coefficients as printed: x'' + c_m x' + k_m x +- b_m x^3 = f cos(W t).
PAPER_EQ34 = {"c_m": 61.7, "k_m": 4.906e5, "b_m": 10.716e11, "f": 39.37, "W": 854.513}


@dataclass(frozen=True)
class LinearIdentification:
    """Result of :func:`identify_linear` (SI units).

    Attributes
    ----------
    k : float            stiffness, N/m
    c : float            damping, N s/m
    A : float            displacement amplitude, m
    F0 : float           force amplitude, N
    phase_paper : float  ``atan(2 zeta r/(1 - r^2))``, rad (the paper's convention)
    phase_lag : float    physical lag of x behind F, ``atan2(c W, k - m W^2)``, rad in [0, pi]
    r : float            frequency ratio W / w_n
    zeta : float         damping ratio c / (2 m w_n)
    """

    k: float
    c: float
    A: float
    F0: float
    phase_paper: float
    phase_lag: float
    r: float
    zeta: float

    def as_dict(self) -> dict:
        """Field values as a plain dict."""
        return asdict(self)


def identify_linear(w_n, W, accel_amp, m, alpha, beta) -> LinearIdentification:
    """Table 2's linear identification from a fixed-sine test.

    Parameters
    ----------
    w_n : float
        First natural angular frequency, rad/s.
    W : float
        Excitation angular frequency, rad/s.
    accel_amp : float
        Response acceleration amplitude, m/s^2.
    m : float
        Modal mass, kg.
    alpha, beta : float
        Rayleigh coefficients, 1/s and s.

    Returns
    -------
    LinearIdentification

    Examples
    --------
    >>> r = identify_linear(835.664, 854.513, 47.64 * 9.8, 0.16173, 55.06, 9.66e-6)
    >>> round(r.k, -2), round(r.c, 3), round(r.F0, 3), round(r.phase_paper, 3)
    (112900.0, 9.996, 6.378, -1.028)
    """
    k = m * w_n**2
    c = rayleigh_damping(m, k, alpha, beta)
    A = accel_amp / W**2
    F0 = A * abs(k - m * W**2 + 1j * c * W)
    r = W / w_n
    zeta = c / (2.0 * m * w_n)
    phase_paper = float(np.arctan(2 * zeta * r / (1 - r * r)))
    phase_lag = float(np.arctan2(c * W, k - m * W**2))
    return LinearIdentification(float(k), float(c), float(A), float(F0), phase_paper, phase_lag,
                                float(r), float(zeta))


def mass_implied_by_table2(table=None) -> dict:
    """Masses (kg) that make Table 2's printed k, c and F0 follow from its other entries.

    * from k: ``m = k / w_n^2``
    * from c: ``m = c / (alpha + beta w_n^2)`` (c = alpha m + beta m w_n^2)
    * from F0: the root of ``F0(m) = A |m w_n^2 - m W^2 + i c(m) W| = F0_printed``
      (F0 is linear in m, so ``m = F0_printed / F0(1)``)

    Examples
    --------
    >>> ms = mass_implied_by_table2()
    >>> [round(v, 4) for v in ms.values()]
    [0.1617, 0.1617, 0.1617]
    """
    t = PAPER_TABLE2 if table is None else table
    m_k = t["k"] / t["w_n"] ** 2
    m_c = t["c"] / (t["alpha"] + t["beta"] * t["w_n"] ** 2)
    unit = identify_linear(t["w_n"], t["W"], t["a"], 1.0, t["alpha"], t["beta"])
    m_F = t["F0"] / unit.F0
    return {"from_k": float(m_k), "from_c": float(m_c), "from_F0": float(m_F)}


@dataclass(frozen=True, kw_only=True)
class EquationCoefficients(ClampParameters):
    """The clamp under a harmonic force, ``m x'' + c x' + k x + b x^3 = F0 cos(W t)``: the clamp's
    parameters (m kg, c N s/m, k N/m, b N/m^3) plus the force amplitude F0 (N) and its angular frequency
    W (rad/s), which a clamp alone does not have.

    ``per_unit_mass`` gives Eq. 34's form ``x'' + (c/m) x' + (k/m) x + (b/m) x^3 = (F0/m) cos``.
    """

    F0: float
    W: float

    @property
    def per_unit_mass(self) -> dict:
        """``{"c_m": c/m (1/s), "k_m": k/m (1/s^2), "b_m": b/m (1/(m^2 s^2)), "f": F0/m (m/s^2), "W"}``."""
        return {**super().per_unit_mass, "f": self.F0 / self.m, "W": self.W}


def equation_coefficients(m, c, k, F0, W, b=0.0) -> EquationCoefficients:
    """Eq. 30 (b = 0) or Eq. 33 (b from Eq. 32) with Eq. 34 as ``.per_unit_mass``.

    Examples
    --------
    >>> e = equation_coefficients(0.162, 9.996, 7.947e4, 6.378, 854.513, b=1.736e11)
    >>> {k: round(v, 2) for k, v in e.per_unit_mass.items() if k in ("c_m", "f")}
    {'c_m': 61.7, 'f': 39.37}
    """
    return EquationCoefficients(m=float(m), c=float(c), k=float(k), b=float(b), F0=float(F0), W=float(W))
