"""The FMU's trajectories against an independent scipy solution (DOP853, rtol 1e-13).

0.3 s from rest under the paper's harmonic force (F0 = 6.378 N at 136 Hz, Eq. 30/33), for
the linear, hardening and softening cubic (Eq. 33 with either sign) and the clearance
spring (Eq. 4, gap 7.6e-5 m), through Co-Simulation and Model Exchange, FMI 2 and FMI 3.
"""
import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.integrate import solve_ivp

M, C, F0, F_EXC = 0.162, 9.996, 6.378, 136.0
CASES = {
    "linear": (dict(spring=1, k=1.129e5, b=0.0), 1e-6),
    "hardening": (dict(spring=1, k=7.947e4, b=1.736e11), 1e-6),
    "softening": (dict(spring=1, k=7.947e4, b=-1.736e11), 1e-6),
    "clearance": (dict(spring=2, k=1.129e5, gap=7.6e-5), 1e-4),
    # the calibrated law's elements: softening cubic and regularised Coulomb friction
    "friction": (dict(spring=1, k=1.178e5, b=-1.2e10, F_c=0.5, v_eps=0.01), 1e-6),
}
T_EVAL = np.linspace(0.0, 0.3, 3001)


def friction_force(p, v):
    return p.get("F_c", 0.0) * np.tanh(v / p.get("v_eps", 1e-3))


def spring_force(p, x):
    if p["spring"] == 2:
        d = p["gap"] / 2
        return p["k"] * (x - d) if x > d else (p["k"] * (x + d) if x < -d else 0.0)
    return p["k"] * x + p["b"] * x ** 3


def reference(p):
    """solve_ivp, restarted at every clearance kink so that no step straddles one."""
    rhs = lambda t, y: [y[1], (F0 * np.cos(2 * np.pi * F_EXC * t) - C * y[1] - spring_force(p, y[0])
                                  - friction_force(p, y[1])) / M]
    events = []
    if p["spring"] == 2:
        for level in (p["gap"] / 2, -p["gap"] / 2):
            ev = lambda t, y, level=level: y[0] - level
            ev.terminal = True
            events.append(ev)
    x = np.empty_like(T_EVAL)
    t0, y0 = 0.0, np.zeros(2)
    while t0 < T_EVAL[-1]:
        sol = solve_ivp(rhs, (t0, T_EVAL[-1]), y0, method="DOP853", rtol=1e-13, atol=1e-16,
                        events=events or None, dense_output=True)
        t1 = sol.t[-1]
        mask = (T_EVAL >= t0) & (T_EVAL <= t1)
        x[mask] = sol.sol(T_EVAL[mask])[0]
        t0, y0 = t1, sol.y[:, -1]
        if sol.status == 1:  # at a kink: step over it by a hair
            t0 += 1e-13
            y0 = sol.sol(t0)
    return x


@pytest.fixture(scope="module")
def references():
    return {name: reference(p) for name, (p, _) in CASES.items()}


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("case", list(CASES))
def test_trajectory_matches_scipy(any_fmu, interface, case, references):
    _, path = any_fmu
    params, tol = CASES[case]
    start = dict(params, excitation=3, F0=F0, f_exc=F_EXC, m=M, c=C)
    r = simulate_fmu(path, stop_time=0.3, output_interval=1e-4, fmi_type=interface, start_values=start,
                     output=["x"], relative_tolerance=1e-10)
    x_ref = references[case]
    x = np.interp(T_EVAL, r["time"], r["x"])
    err = np.max(np.abs(x - x_ref)) / np.max(np.abs(x_ref))
    assert err <= tol, f"{case} {interface}: relative max error {err:.2e} > {tol:.0e}"


def test_clearance_kinks_are_crossed_in_the_run(references):
    """The clearance case really exercises the kinks (amplitude well beyond half the gap)."""
    assert np.max(np.abs(references["clearance"])) > 5 * CASES["clearance"][0]["gap"] / 2


@pytest.mark.parametrize("case", ["softening", "clearance", "friction"])
def test_any_communication_step(any_fmu, case, references):
    """One doStep over the whole run lands where 3000 small ones do (and where scipy does)."""
    from classifier.fmu import ClampPipe

    version, path = any_fmu
    params, tol = CASES[case]
    start = dict(params, excitation=3, F0=F0, f_exc=F_EXC, m=M, c=C)
    with ClampPipe(version, path) as fmu:
        one = fmu.run(start, stop_time=0.3, output_interval=0.3, outputs=["x"], tolerance=1e-10)
        many = fmu.run(start, stop_time=0.3, output_interval=1e-4, outputs=["x"], tolerance=1e-10)
    x_ref = references[case] if case in references else None
    scale = np.max(np.abs(many.values["x"]))
    assert abs(one.values["x"][-1] - many.values["x"][-1]) <= tol * scale
    if x_ref is not None:
        assert abs(one.values["x"][-1] - x_ref[-1]) <= tol * scale
