"""Stepped sine through the FMU against independent references: the linear closed form, and a scipy
integration of the same ODE with the state carried from point to point (the jump of a bistable
softening clamp appears only because the state is carried)."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from classifier.fmu import ClampPipe
from classifier.fmu.rig_protocol import run_stepped, run_sweep
from classifier.protocol import Protocol

G = 9.8


@pytest.fixture(scope="module")
def fmu(fmu2):
    with ClampPipe(2, path=fmu2) as f:
        yield f


def linear_T(f, m, k, c):
    wn, z = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    r = 2 * np.pi * np.asarray(f) / wn
    return np.sqrt(1 + (2 * z * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * z * r) ** 2)


def scipy_stepped(p, level_g, freqs, dwell):
    """Reference: m x'' + c x' + k x + b x^3 + F_c tanh(x'/v_eps) = -m A sin(2 pi f (t - t_k)), dwell of
    whole periods per point, state carried; fundamental of a_abs over the last period by least squares."""
    m, k, c, b, Fc, ve = p["m"], p["k"], p["c"], p["b"], p["F_c"], p["v_eps"]
    A = level_g * G
    y, out = np.zeros(2), []
    for f in freqs:
        n = max(2, int(np.ceil(dwell * f - 1e-9)))
        w = 2 * np.pi * f

        def rhs(t, s):
            x, v = s
            return [v, -A * np.sin(w * t) - (c * v + k * x + b * x ** 3 + Fc * np.tanh(v / ve)) / m]

        tt = np.linspace((n - 1) / f, n / f, 257)[:-1]
        sol = solve_ivp(rhs, (0, n / f), y, method="DOP853", rtol=1e-8, atol=1e-11, dense_output=True)
        x, v = sol.sol(tt)
        a = -(c * v + k * x + b * x ** 3 + Fc * np.tanh(v / ve)) / m
        M = np.column_stack([np.cos(w * tt), np.sin(w * tt)])
        coef = np.linalg.lstsq(M, a, rcond=None)[0]
        out.append(np.hypot(*coef) / A)
        y = sol.y[:, -1]
    return np.array(out)


def test_stepped_linear_matches_closed_form(fmu):
    m, k, c = 0.162, 1.2e5, 5.4
    proto = Protocol.stepped(120.0, 150.0, step=0.5, dwell=0.6, g_n=G, tolerance=1e-8)
    for direction in ("up", "down"):
        curve, status, _ = run_stepped(fmu, {"spring": 1, "m": m, "k": k, "c": c, "b": 0.0, "F_c": 0.0},
                                       1.0, direction, proto)
        assert status == "ok" and curve.direction == direction
        np.testing.assert_allclose(curve.transmissibility, linear_T(curve.frequency, m, k, c), rtol=2e-3)


def test_stepped_carries_the_state_through_a_jump(fmu):
    p = {"m": 0.162, "k": 1.2e5, "c": 3.0, "b": -1.0e10, "F_c": 0.0, "v_eps": 0.01}
    proto = Protocol.stepped(127.0, 139.0, step=0.5, dwell=0.3, g_n=G, tolerance=1e-8)
    curves = {}
    for direction in ("up", "down"):
        curve, status, msg = run_stepped(fmu, {"spring": 1, **p}, 2.0, direction, proto)
        assert status == "ok", msg
        ref = scipy_stepped(p, 2.0, curve.frequency, proto.dwell)
        np.testing.assert_allclose(curve.transmissibility, ref, rtol=5e-3)
        curves[direction] = dict(zip(np.round(curve.frequency, 6), curve.transmissibility))
    # bistable band: the up-sweep falls off its branch later than the down-sweep jumps on
    diff = max(abs(curves["up"][f] - curves["down"][f]) / curves["down"][f] for f in curves["up"])
    assert diff > 0.3


def test_stepped_reports_an_escape(fmu):
    proto = Protocol.stepped(125.0, 140.0, step=0.5, dwell=0.3, g_n=G)
    curve, status, msg = run_stepped(fmu, {"spring": 1, "m": 0.162, "k": 1.2e5, "c": 3.0, "b": -1e11},
                                     20.0, "up", proto)
    assert curve is None and status == "escape" and "escaped" in msg
    # the instance is usable afterwards, by either protocol
    curve, status, _ = run_sweep(fmu, {"spring": 1, "b": 0.0}, 1.0, "up",
                                 Protocol.sweep(125.0, 145.0, rate_hz_per_s=4.0, tolerance=1e-6))
    assert status == "ok" and len(curve.frequency) > 50


def test_retuning_mid_run_keeps_motion_and_phase(fmu):
    """Setting the tunable drive frequency between steps continues the base sine with its phase
    (here mid-period), as a scipy solution of the same two-frequency drive does."""
    m, k, c, A, f1, f2, t1, t2 = 0.162, 1.129e5, 9.996, 9.80665, 130.0, 133.0, 0.0537, 0.12
    s = fmu.session
    s.reset()
    s.initialize({"excitation": 4, "f_start": f1, "f_stop": f1, "amp_g": 1.0, "spring": 1, "b": 0.0},
                 tolerance=1e-10)
    s.do_step(0.0, t1)
    s.set({"f_start": f2, "f_stop": f2})
    s.do_step(t1, t2 - t1)
    x_fmu, f_drive = s.get(("x", "f_drive"))
    s.terminate()
    s.reset()

    def theta(t):
        return 2 * np.pi * (f1 * t if t <= t1 else f1 * t1 + f2 * (t - t1))

    rhs = lambda t, y: [y[1], -(c * y[1] + k * y[0]) / m - A * np.sin(theta(t))]
    y1 = solve_ivp(rhs, (0, t1), [0, 0], method="DOP853", rtol=1e-12, atol=1e-16).y[:, -1]
    x_ref = solve_ivp(rhs, (t1, t2), y1, method="DOP853", rtol=1e-12, atol=1e-16).y[0, -1]
    assert f_drive == pytest.approx(f2)
    assert x_fmu == pytest.approx(x_ref, rel=1e-7, abs=1e-12)
