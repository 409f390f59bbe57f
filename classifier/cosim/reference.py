"""The monolithic reference: the coupled casing + clamp equations solved directly with scipy.

The casing acceleration a_b(t) is an explicit function of time (:mod:`classifier.cosim.casing`),
so the coupled system is the clamp's own equation of motion with that base input
(ClampPipe with ``excitation = 2``)::

    m x'' + c x' + k x + b x^3 + F_c tanh(x' / v_eps) = -m a_b(t)

solved with ``solve_ivp`` (DOP853) at tight tolerances, with no communication step at all.
The outputs are those of the FMU: x (m), v (m/s), a_abs = x'' + a_b (m/s^2) and
F_support = c v + k x + b x^3 + F_c tanh(v / v_eps) (N).

Example
-------
>>> import numpy as np
>>> from classifier.cosim.reference import clamp_coefficients, solve_reference
>>> ref = solve_reference(clamp_coefficients(5.0), {}, np.linspace(0, 0.5, 5001))   # doctest: +SKIP
>>> ref["x"].shape                                                                # doctest: +SKIP
(5001,)
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
from scipy.integrate import solve_ivp

from ..physics.clamp_law import clamp_parameters
from .casing import CasingSignal, casing_acceleration
from ..errors import InvalidArgumentError

CLAMP_KEYS = ("m", "k", "c", "b", "F_c", "v_eps")


def clamp_coefficients(torque: float) -> dict[str, float]:
    """The coefficients the ClampPipe FMU uses with ``spring = 3`` at ``torque`` (N m).

    m (kg), k (N/m), c (N s/m), b (N/m^3), F_c (N), v_eps (m/s): the calibrated clamp law
    (:func:`classifier.physics.clamp_law.clamp_parameters`, identical to the C code).
    """
    p = clamp_parameters(float(torque))
    return {key: float(p[key]) for key in CLAMP_KEYS}


class ReferenceSolution:
    """The coupled system solved once from rest over [t0, t_end], evaluable at any time.

    Parameters
    ----------
    clamp : m, k, c, b, F_c, v_eps of the clamp (SI; see :func:`clamp_coefficients`).
    casing : EngineCasing parameters that differ from the defaults (SI).
    t0, t_end : the time span (s).
    rtol, atol : tolerances of DOP853 (atol in m and m/s).

    Calling the object with an array of times returns a dict of ``time``, ``x``, ``v``,
    ``a_abs``, ``F_support`` and ``a_base`` arrays, from DOP853's 7th-order dense output.
    ``n_rhs`` is the number of right-hand-side evaluations (the reference's cost).
    """

    def __init__(self, clamp: Mapping[str, float], casing: Mapping[str, float], t0: float, t_end: float,
                 rtol: float = 1e-10, atol: float = 1e-15):
        self.clamp = {key: float(clamp[key]) for key in CLAMP_KEYS}
        self.casing = dict(casing)
        m, k, c, b, fc, ve = (self.clamp[key] for key in CLAMP_KEYS)
        a_b = CasingSignal(self.casing)
        tanh, inv_m = math.tanh, 1.0 / m

        def rhs(t, y):
            x, v = y
            f = c * v + k * x + b * x * x * x + fc * tanh(v / ve)
            return (v, -f * inv_m - a_b(t))

        sol = solve_ivp(rhs, (t0, t_end), [0.0, 0.0], method="DOP853", dense_output=True, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"the reference solve failed: {sol.message}")
        self.t0, self.t_end, self.n_rhs, self._sol = t0, t_end, int(sol.nfev), sol.sol

    def __call__(self, t) -> dict[str, np.ndarray]:
        t = np.asarray(t, dtype=float)
        if t.min() < self.t0 - 1e-12 or t.max() > self.t_end + 1e-12:
            raise InvalidArgumentError(f"times outside the solved span [{self.t0}, {self.t_end}] s")
        m, k, c, b, fc, ve = (self.clamp[key] for key in CLAMP_KEYS)
        x, v = self._sol(t)
        f_support = c * v + k * x + b * x ** 3 + fc * np.tanh(v / ve)
        return {"time": t, "x": x, "v": v, "a_abs": -f_support / m, "F_support": f_support,
                "a_base": casing_acceleration(t, **self.casing)["a_casing"]}


def solve_reference(clamp: Mapping[str, float], casing: Mapping[str, float], t_eval: np.ndarray,
                    rtol: float = 1e-10, atol: float = 1e-15) -> dict[str, np.ndarray]:
    """Solve the coupled system from rest at t_eval[0] and sample it at ``t_eval`` (s).

    The arguments are those of :class:`ReferenceSolution`. Returns its dict of outputs over
    ``t_eval`` with ``n_rhs`` added.
    """
    t_eval = np.asarray(t_eval, dtype=float)
    ref = ReferenceSolution(clamp, casing, float(t_eval[0]), float(t_eval[-1]), rtol, atol)
    return {**ref(t_eval), "n_rhs": ref.n_rhs}
