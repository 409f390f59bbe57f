"""A master that rolls back with get/set FMU state: exact restores and step-size control."""
import numpy as np
import pytest

from classifier.cosim.master import CoSimMaster, relative_error
from classifier.cosim.studies import CONVERGENCE_CASING
from classifier.fmu import FmuSession

from .conftest import T_END, TORQUE


@pytest.mark.parametrize("fmi", [2, 3])
def test_restored_state_reruns_identically(fmus, fmi):
    casing, clamp = FmuSession(fmus["casing", fmi], "casing"), FmuSession(fmus["clamp", fmi], "clamp")
    try:
        casing.initialize(CONVERGENCE_CASING)
        clamp.initialize({"spring": 3, "excitation": 2, "torque": TORQUE})

        def advance(t, n, h=1e-4):
            xs = []
            for i in range(n):
                casing.do_step(t + i * h, h, may_roll_back=True)
                clamp.set({"a_base_in": casing.get(["a_casing"])[0]})
                clamp.do_step(t + i * h, h, may_roll_back=True)
                xs.append(clamp.get(["x", "v", "a_abs"]))
            return np.array(xs)

        advance(0.0, 3000)                                    # into the resonance crossing
        saved = clamp.get_state(), casing.get_state()
        first = advance(0.3, 500)
        clamp.set_state(saved[0], 0.3)
        casing.set_state(saved[1], 0.3)
        again = advance(0.3, 500)
        clamp.free_state(saved[0])
        casing.free_state(saved[1])
        assert np.array_equal(first, again) and np.ptp(first[:, 0]) > 0
    finally:
        clamp.close()
        casing.close()


@pytest.mark.parametrize("fmi", [2, 3])
def test_step_doubling_master_rejects_and_rolls_back(fmus, reference, fmi):
    m = CoSimMaster(fmus["clamp", fmi], fmus["casing", fmi], torque=TORQUE, casing_start=CONVERGENCE_CASING)
    errors = []
    for rtol in (1e-2, 1e-3, 1e-4):
        r = m.run_adaptive(T_END, rtol=rtol, h_init=1e-4, h_min=1e-6, h_max=5e-4)
        assert r.status == "ok" and r.time[-1] == pytest.approx(T_END)
        assert r.rejected == len(r.rejected_at) > 0
        errors.append(relative_error(r.values["x"], reference(r.time)["x"]))
        if rtol == 1e-4:
            h = np.diff(r.time)
            assert h.max() / h.min() > 5                      # the step size really varies
    assert errors[0] > errors[1] > errors[2] and errors[2] < 0.005


@pytest.mark.parametrize("fmi", [2, 3])
def test_rejected_trials_leave_no_trace(fmus, fmi):
    """The adaptive run equals a plain run over its accepted half steps: a rollback undoes everything."""
    m = CoSimMaster(fmus["clamp", fmi], fmus["casing", fmi], torque=TORQUE, casing_start=CONVERGENCE_CASING)
    r = m.run_adaptive(0.3, rtol=1e-3)
    assert r.rejected > 0
    halves = np.empty(2 * r.time.size - 1)
    halves[0::2] = r.time
    halves[1::2] = 0.5 * (r.time[:-1] + r.time[1:])
    plain = m.run_points(halves)
    for name in ("x", "a_abs"):
        assert relative_error(plain.values[name][0::2], r.values[name]) < 1e-12, name


def test_a_discarding_clamp_ends_the_adaptive_run_with_its_message(fmus):
    m = CoSimMaster(fmus["clamp", 3], fmus["casing", 3], clamp_start={"spring": 1, "b": -5e10, "c": 2.0},
                    casing_start={**CONVERGENCE_CASING, "amp_1x": 200.0})
    r = m.run_adaptive(T_END, rtol=1e-3, h_min=1e-5)
    assert r.status == "error" and r.message.startswith("clamp: ") and "escaped" in r.message
    assert r.rejected > 0 and r.time[-1] < T_END     # discarded trials were retried smaller first


def test_adaptive_runs_are_reproducible(fmus):
    m = CoSimMaster(fmus["clamp", 3], fmus["casing", 2], torque=TORQUE, casing_start=CONVERGENCE_CASING)
    a = m.run_adaptive(0.3, rtol=1e-3)
    b = m.run_adaptive(0.3, rtol=1e-3)
    assert np.array_equal(a.time, b.time) and np.array_equal(a.values["x"], b.values["x"]) and a.rejected > 0


def test_adaptive_bad_arguments(fmus):
    m = CoSimMaster(fmus["clamp", 2], fmus["casing", 2])
    with pytest.raises(ValueError, match="h_min"):
        m.run_adaptive(1.0, h_init=1e-7, h_min=1e-6)
