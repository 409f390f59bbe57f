"""The identified clamp model: parameters and their modal form.

    m x'' + c v + k x + b x^3 + F_c tanh(v / v_eps) = -m a_b(t)      (x relative, SI units)

Modal form (what the fit estimates): f_n = sqrt(k/m) / (2 pi) (Hz), zeta = c / (2 sqrt(k m)) (-),
alpha = b / m (1/(m^2 s^2)), F_c (N); m (kg) and v_eps (m/s) are fixed by the user.

Example
-------
>>> p = ClampModel.from_modal(136.0, 0.02, -7.4e10, 0.15, m=0.162)
>>> round(p.k), round(p.c, 4), round(p.b / 1e10, 3)
(118291, 5.5372, -1.199)
>>> sorted(p.fmu_parameters())[:3]
['F_c', 'b', 'c']
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["ClampModel", "M_DEFAULT", "V_EPS_DEFAULT", "G_N"]

#: kg, the pipe mass of the paper's Table 2 (the calibrated law's M_PIPE).
M_DEFAULT = 0.162
#: m/s, the regularisation velocity of the calibrated law's tanh friction.
V_EPS_DEFAULT = 0.05
#: m/s^2, standard gravity (the paper's own tables use 9.8).
from ..units import G_STANDARD as G_N  # noqa: E402 (m/s^2)


@dataclass(frozen=True)
class ClampModel:
    """Physical parameters: m (kg), k (N/m), c (N s/m), b (N/m^3, < 0 softening), F_c (N), v_eps (m/s)."""

    m: float
    k: float
    c: float
    b: float = 0.0
    F_c: float = 0.0
    v_eps: float = V_EPS_DEFAULT

    @classmethod
    def from_modal(cls, f_n, zeta, alpha, F_c, m=M_DEFAULT, v_eps=V_EPS_DEFAULT) -> "ClampModel":
        """From f_n (Hz), zeta (-), alpha = b/m (1/(m^2 s^2)), F_c (N) at mass m (kg)."""
        w_n = 2.0 * np.pi * float(f_n)
        return cls(m=float(m), k=float(m) * w_n**2, c=2.0 * float(zeta) * float(m) * w_n,
                   b=float(alpha) * float(m), F_c=float(F_c), v_eps=float(v_eps))

    @property
    def w_n(self) -> float:
        """Linear natural angular frequency sqrt(k/m), rad/s."""
        return float(np.sqrt(self.k / self.m))

    @property
    def f_n(self) -> float:
        """Linear natural frequency, Hz."""
        return self.w_n / (2.0 * np.pi)

    @property
    def zeta(self) -> float:
        """Viscous damping ratio c / (2 sqrt(k m)), -."""
        return float(self.c / (2.0 * np.sqrt(self.k * self.m)))

    @property
    def alpha(self) -> float:
        """b / m, 1/(m^2 s^2)."""
        return self.b / self.m

    def as_dict(self) -> dict:
        return asdict(self)

    def fmu_parameters(self) -> dict:
        """ClampPipe FMU parameters of this clamp (cubic spring, enumeration spring = 1)."""
        return {"spring": 1, "m": self.m, "k": self.k, "c": self.c, "b": self.b, "F_c": self.F_c,
                "v_eps": self.v_eps}
