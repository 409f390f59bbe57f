"""Shared independent reference: steady states of the Duffing oscillator by time integration."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp


def duffing_steady_state(w_n, mu, alpha, f, W, x0=0.0, v0=0.0, settle_tau=8.0, fit_cycles=20,
                         base=False):
    """Integrate x'' + 2 mu x' + w_n^2 x + alpha x^3 = f cos(W t) to steady state.

    Returns the fundamental amplitude of x (least squares over the last ``fit_cycles``
    periods) and, if ``base`` (the force is -A_b cos, f = A_b), the fundamental amplitude
    of the absolute acceleration -(2 mu x' + w_n^2 x + alpha x^3).
    """
    sgn = -1.0 if base else 1.0

    def rhs(t, y):
        x, v = y
        return [v, sgn * f * np.cos(W * t) - 2 * mu * v - w_n**2 * x - alpha * x**3]

    period = 2 * np.pi / W
    t_settle = settle_tau / mu
    n_settle = np.ceil(t_settle / period)
    t_end = (n_settle + fit_cycles) * period
    t_fit = np.linspace(n_settle * period, t_end, fit_cycles * 64, endpoint=False)
    sol = solve_ivp(rhs, (0.0, t_end), [x0, v0], t_eval=t_fit, rtol=1e-9, atol=1e-12,
                    method="DOP853")
    x, v = sol.y
    basis = np.column_stack([np.cos(W * t_fit), np.sin(W * t_fit)])
    cx, *_ = np.linalg.lstsq(basis, x, rcond=None)
    out = {"a": float(np.hypot(*cx)), "x_end": float(x[-1]), "v_end": float(v[-1])}
    if base:
        acc = -(2 * mu * v + w_n**2 * x + alpha * x**3)
        ca, *_ = np.linalg.lstsq(basis, acc, rcond=None)
        out["acc"] = float(np.hypot(*ca))
    return out


@pytest.fixture
def steady_state():
    return duffing_steady_state
