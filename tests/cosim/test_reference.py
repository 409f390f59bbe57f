"""The monolithic reference against closed forms (linear clamp, one order at a constant speed)."""
import numpy as np
import pytest

from classifier.cosim.reference import ReferenceSolution, clamp_coefficients, solve_reference
from classifier.physics.clamp_law import clamp_parameters

LINEAR = {"m": 0.162, "k": 1.129e5, "c": 9.996, "b": 0.0, "F_c": 0.0, "v_eps": 1e-3}
ONE_ORDER = {"f_shaft_start": 130.0, "f_shaft_stop": 130.0, "amp_2x": 0.0, "noise_rms": 0.0,
             "amplitude_exponent": 0.0, "amp_1x": 9.80665}


def fundamental(t, y, f):
    """Least-squares amplitude of the f Hz component of y."""
    w = 2 * np.pi * f
    basis = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(np.hypot(coef[0], coef[1]))


def test_linear_steady_state_matches_the_receptance_and_transmissibility():
    m, k, c = LINEAR["m"], LINEAR["k"], LINEAR["c"]
    w = 2 * np.pi * 130.0
    A = ONE_ORDER["amp_1x"]
    dyn = abs(k - m * w * w + 1j * c * w)
    t = np.arange(1.0, 1.2, 1e-5)              # 30 decay times after the start from rest
    ref = solve_reference(LINEAR, ONE_ORDER, np.concatenate([[0.0], t]))
    x, a_abs = ref["x"][1:], ref["a_abs"][1:]
    assert fundamental(t, x, 130.0) == pytest.approx(m * A / dyn, rel=1e-7)
    assert fundamental(t, a_abs, 130.0) == pytest.approx(A * abs(k + 1j * c * w) / dyn, rel=1e-7)
    np.testing.assert_allclose(ref["a_base"][1:], A * np.cos(w * t), atol=1e-9)


def test_dense_output_agrees_with_a_tighter_solve(reference):
    t = np.linspace(0.0, 1.0, 2001)
    tight = solve_reference(reference.clamp, reference.casing, t, rtol=1e-12, atol=1e-17)
    got = reference(t)
    for name in ("x", "a_abs"):
        err = np.max(np.abs(got[name] - tight[name])) / np.max(np.abs(tight[name]))
        assert err < 1e-9, name                                             # measured 3e-10


def test_clamp_coefficients_are_the_clamp_law():
    p = clamp_parameters(1.0)
    got = clamp_coefficients(1.0)
    assert got["b"] == float(p.b) < 0 and got["F_c"] == float(p.F_c) > 0 and got["k"] == float(p.k)


def test_times_outside_the_solved_span_are_refused(reference):
    with pytest.raises(ValueError, match="outside"):
        reference(np.array([0.5, 1.5]))


def test_reference_is_from_rest():
    r = ReferenceSolution(LINEAR, ONE_ORDER, 0.0, 0.01)
    out = r(np.array([0.0]))
    assert out["x"][0] == 0.0 and out["v"][0] == 0.0
