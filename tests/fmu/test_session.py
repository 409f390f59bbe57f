"""FmuSession, the one FMU instance every run goes through: against fmpy's own simulate_fmu (an independent
driver of the same binary), a discarded step, Model Exchange start-up, and refusals that name the file."""
import math
from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import simulate_fmu

from classifier.fmu import FmuCallError, FmuSession, simulate
from classifier.fmu.session import DISCARD

HARMONIC = {"excitation": 3, "f_exc": 136.0}
ESCAPE = dict(spring=1, k=7.947e4, b=-1.736e11, excitation=3, F0=6.378, f_exc=95.0)


def test_fixed_step_run_is_fmpys_simulate_fmu_to_the_bit(any_fmu):
    version, path = any_fmu
    ours = simulate(path, 0.05, 1e-4, ["x", "v", "a_abs"], start_values=HARMONIC)
    ref = simulate_fmu(path, start_values=HARMONIC, stop_time=0.05, output_interval=1e-4,
                       output=["x", "v", "a_abs"], fmi_type="CoSimulation")
    np.testing.assert_allclose(ours["time"], ref["time"], rtol=0, atol=1e-15)
    for name in ("x", "v", "a_abs"):
        assert np.array_equal(ours[name], ref[name]), name
    assert np.max(np.abs(ours["x"])) > 1e-5                   # the pipe really moves


def test_discarded_step_raises_discard_and_the_escaped_output_says_why(any_fmu):
    version, path = any_fmu
    with FmuSession(path, "clamp") as s:
        assert s.fmi_version == version and not s.escaped()
        s.initialize(ESCAPE)
        assert not s.escaped()
        with pytest.raises(FmuCallError) as exc:
            for i in range(500):
                s.do_step(i * 1e-3, 1e-3)
        assert exc.value.status == DISCARD and s.escaped()
        assert "escaped the potential well" in s.failure(exc.value)
        assert f"{math.sqrt(7.947e4 / 1.736e11):.6g}" in s.last_message()
        assert s.time < 0.5


def test_simulate_raises_the_fmus_refusal_with_its_message(fmu2):
    messages = []
    with pytest.raises(FmuCallError):
        simulate(fmu2, 0.5, 1e-3, ["x"], start_values=ESCAPE, messages=messages)
    assert any("escaped the potential well" in m for _, _, m in messages)


def test_model_exchange_session_starts_in_continuous_time_mode(any_fmu):
    """After initialize, states and time can be set and the derivatives read: der(v) of the linear clamp
    under a force F_in is (F_in - c v - k x) / m, by hand."""
    version, path = any_fmu
    m, k, c, F = 0.162, 1.129e5, 9.996, 2.5
    with FmuSession(path, "me", interface="ModelExchange") as s:
        s.initialize({"spring": 1, "m": m, "k": k, "c": c, "b": 0.0, "F_c": 0.0, "excitation": 1})
        s.set({"F_in": F})
        s.fmu.setTime(0.01)
        n = s.model_description.numberOfContinuousStates
        x = np.zeros(n)
        x[:2] = [1e-4, -0.02]
        s.fmu.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), n)
        assert s.get(["der(x)", "der(v)"]) == pytest.approx([-0.02, (F - c * -0.02 - k * 1e-4) / m], rel=1e-12)


def test_bad_interface_and_unknown_variable_are_refused_by_name(fmu2):
    with pytest.raises(ValueError, match="interface must be one of"):
        FmuSession(fmu2, interface="Scheduled")
    with FmuSession(fmu2, "clamp") as s:
        with pytest.raises(KeyError, match="ClampPipe-fmi2.fmu has no variable 'nope'"):
            s.set({"nope": 1.0})


def test_state_saved_restored_and_serialized_reruns_identically(any_fmu):
    version, path = any_fmu
    with FmuSession(path, "clamp") as s:
        s.initialize(HARMONIC)
        for i in range(50):
            s.do_step(i * 1e-3, 1e-3)
        state = s.get_state()
        blob = s.serialize_state(state)
        first = [(s.do_step(0.05 + i * 1e-3, 1e-3), s.get(["x"])[0])[1] for i in range(50)]
        s.set_state(s.deserialize_state(blob), 0.05)
        assert s.time == 0.05
        again = [(s.do_step(0.05 + i * 1e-3, 1e-3), s.get(["x"])[0])[1] for i in range(50)]
        s.free_state(state)
    assert first == again and max(map(abs, first)) > 0
