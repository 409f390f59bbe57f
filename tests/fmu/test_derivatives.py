"""Directional (FMI 2, 3) and adjoint (FMI 3) derivatives agree with finite differences."""
import numpy as np
import pytest

from classifier.fmu import FmuSession

UNKNOWNS = ["der(x)", "der(v)", "a_abs", "F_support", "der(q_a_c)", "der(q_F_s)"]
KNOWNS_ME = ["x", "v"]
CASES = {
    "cubic with friction": dict(spring=1, k=7.947e4, b=1.736e11, F_c=0.05, v_eps=0.01, excitation=4, amp_g=2.0),
    "clearance, force input": dict(spring=2, gap=7.6e-5, excitation=1),
    "base input": dict(spring=1, b=-1e10, excitation=2),
}


def me_instance(version, path, params):
    """A Model Exchange instance in continuous-time mode: (session, its fmpy FMU2Model / FMU3Model)."""
    fmu = FmuSession(path, "me", interface="ModelExchange")
    assert fmu.fmi_version == version
    fmu.initialize(params)
    return fmu, fmu.fmu


def set_states(model, x):
    from ctypes import POINTER, c_double
    x = np.ascontiguousarray(x, dtype=float)
    model.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), len(x))


def numeric_column(fmu, model, version, known, x0, h):
    """central difference of all unknowns with respect to one state, by perturbing the state."""
    idx = {"x": 0, "v": 1}[known]
    cols = []
    for sign in (1, -1):
        x = x0.copy()
        x[idx] += sign * h
        set_states(model, x)
        cols.append(np.array(fmu.get(UNKNOWNS)))
    set_states(model, x0)
    return (cols[0] - cols[1]) / (2 * h)


@pytest.mark.parametrize("case", list(CASES))
def test_directional_derivatives_match_finite_differences(any_fmu, case):
    version, path = any_fmu
    fmu, model = me_instance(version, path, CASES[case])
    try:
        model.setTime(0.0123)
        x0 = np.array([2.1e-4, -0.35, 0, 0, 0, 0, 0, 0])
        set_states(model, x0)
        unknown_vrs = [fmu.vr(n) for n in UNKNOWNS]
        for known, h in (("x", 1e-9), ("v", 1e-6)):
            fd = numeric_column(fmu, model, version, known, x0, h)
            seed = [1.0]
            dd = np.array(model.getDirectionalDerivative(unknown_vrs, [fmu.vr(known)], seed))
            np.testing.assert_allclose(dd, fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)))
        if version == 3:
            # adjoint: J^T w equals the directional derivatives contracted with w
            w = np.arange(1.0, len(UNKNOWNS) + 1)
            kv = [fmu.vr("x"), fmu.vr("v")]
            # (fmpy sizes the sensitivity by the unknowns unless told: it is one per known)
            adj = np.array(model.getAdjointDerivative(unknown_vrs, kv, list(w), nSensitivity=len(kv)))
            J = np.column_stack([model.getDirectionalDerivative(unknown_vrs, [k], [1.0]) for k in kv])
            np.testing.assert_allclose(adj, J.T @ w, rtol=1e-12)
    finally:
        fmu.close()


def test_input_derivatives(any_fmu):
    version, path = any_fmu
    fmu, model = me_instance(version, path, dict(excitation=1))
    try:
        dd = model.getDirectionalDerivative([fmu.vr("der(v)"), fmu.vr("a_abs")], [fmu.vr("F_in")], [1.0])
        assert dd[0] == pytest.approx(1 / 0.162) and dd[1] == pytest.approx(1 / 0.162)
    finally:
        fmu.close()
