"""The clamp's parameters: one type for the clamp law, the generator, the identification and the paper's
equations, with the conversions between its physical and modal forms.

    m x'' + c v + k x + b x^3 + F_c tanh(v / v_eps) = -m a_b(t)      (x relative, v = x', SI units)

Modal form: w_n = sqrt(k/m) (rad/s), f_n = w_n / 2 pi (Hz), zeta = c / (2 sqrt(k m)) (-), mu = c / (2 m) (1/s),
alpha = b / m (1/(m^2 s^2)). The fields may be floats (one clamp) or numpy arrays of one shape (a law
evaluated at many torques); :meth:`ClampParameters.fmu_parameters` and :meth:`ClampParameters.scalar` need
one clamp.

Types that add something to the parameters (and say so) subclass it: :class:`ClampAtTorque` (what a clamp
law gives at a torque), :class:`classifier.generate.sampling.Assembly` (a sampled assembly with its labels),
:class:`classifier.physics.table2.EquationCoefficients` (the clamp with a harmonic force).

Example
-------
>>> p = ClampParameters.from_modal(136.0, 0.02, -7.4e10, 0.15, m=0.162)
>>> round(p.k), round(p.c, 4), round(p.b / 1e10, 3)
(118291, 5.5372, -1.199)
>>> sorted(p.fmu_parameters())[:3]
['F_c', 'b', 'c']
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..fmu_enums import Spring

__all__ = ["ClampParameters", "ClampAtTorque", "V_EPS_DEFAULT", "FMU_PARAMETERS"]

#: m/s, the regularisation velocity of the tanh friction when none is given (the calibrated law's V_EPS).
V_EPS_DEFAULT = 0.05
#: the ClampPipe FMU parameters a clamp sets (besides ``spring``), in this order.
FMU_PARAMETERS = ("m", "k", "c", "b", "F_c", "v_eps")


@dataclass(frozen=True)
class ClampParameters:
    """The clamp-pipe parameters (floats, or arrays of one shape).

    m : kg, the pipe's mass. k : N/m, support stiffness. c : N s/m, viscous damping.
    b : N/m^3, cubic stiffness (< 0 softening). F_c : N, Coulomb friction force (tanh-regularised).
    v_eps : m/s, regularisation velocity of the friction. clearance : m, the full clearance s of the
    clamp (None when unknown, e.g. identified from curves: the FMU's cubic support does not use it).
    """

    m: float
    k: float
    c: float
    b: float = 0.0
    F_c: float = 0.0
    v_eps: float = V_EPS_DEFAULT
    clearance: float | None = None

    @classmethod
    def from_modal(cls, f_n, zeta, alpha, F_c, m, v_eps=V_EPS_DEFAULT) -> "ClampParameters":
        """From f_n (Hz), zeta (-), alpha = b/m (1/(m^2 s^2)), F_c (N) at mass m (kg), v_eps (m/s)."""
        w_n = 2.0 * np.pi * float(f_n)
        return cls(m=float(m), k=float(m) * w_n**2, c=2.0 * float(zeta) * float(m) * w_n,
                   b=float(alpha) * float(m), F_c=float(F_c), v_eps=float(v_eps))

    @property
    def w_n(self):
        """Linear natural angular frequency sqrt(k/m), rad/s."""
        return np.sqrt(self.k / self.m)

    @property
    def f_n(self):
        """Linear natural frequency, Hz."""
        return self.w_n / (2.0 * np.pi)

    @property
    def zeta(self):
        """Viscous damping ratio c / (2 sqrt(k m)), -."""
        return self.c / (2.0 * np.sqrt(self.k * self.m))

    @property
    def mu(self):
        """Half the damping per unit mass c / (2 m), 1/s."""
        return self.c / (2 * self.m)

    @property
    def alpha(self):
        """b / m, 1/(m^2 s^2)."""
        return self.b / self.m

    @property
    def per_unit_mass(self) -> dict:
        """``{"c_m": c/m (1/s), "k_m": k/m (1/s^2), "b_m": b/m (1/(m^2 s^2))}``, the paper's Eq. 34 form."""
        return {"c_m": self.c / self.m, "k_m": self.k / self.m, "b_m": self.b / self.m}

    def scalar(self) -> "ClampParameters":
        """This clamp's own parameters as floats, as a plain :class:`ClampParameters` (one clamp only)."""
        s = None if self.clearance is None else float(self.clearance)
        return ClampParameters(*(float(getattr(self, n)) for n in FMU_PARAMETERS), clearance=s)

    def fmu_parameters(self) -> dict:
        """ClampPipe FMU parameters of this clamp: the cubic support (spring = 1) with m, k, c, b, F_c, v_eps
        as floats (one clamp only)."""
        return {"spring": Spring.CUBIC, **{n: float(getattr(self, n)) for n in FMU_PARAMETERS}}

    def as_dict(self) -> dict:
        """Field values as a plain dict (field order)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def __getitem__(self, key):  # dict-style access, p["k"]
        return getattr(self, key)


@dataclass(frozen=True, kw_only=True)
class ClampAtTorque(ClampParameters):
    """What a clamp law gives at a torque: the clamp's parameters and the state they come from.

    torque : N m, the tightening torque. preload : N, the bolt preload P = tau / (K D).
    unseated : -, the liner's unseated fraction (the law's lam; 1 fully loose, 0 seated).
    """

    torque: float
    preload: float
    unseated: float
