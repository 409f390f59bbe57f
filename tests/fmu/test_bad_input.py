"""Bad calls get Error or Discard with a message naming the variable and value; never a crash or NaN."""
import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from classifier.fmu import ClampPipe

from .test_state import start


def messages(fmu):
    return " | ".join(m for _, _, m in fmu.messages)


@pytest.mark.parametrize("name, value, words", [
    ("m", 0.0, "m = 0 is outside"),
    ("m", -1.0, "m = -1 is outside"),
    ("k", -5.0, "k = -5 is outside"),
    ("c", -0.1, "c = -0.1 is outside"),
    ("gap", -1e-6, "gap = -1e-06 is outside"),
    ("m", math.nan, "m = nan is not a finite"),
    ("b", math.inf, "b = inf is not a finite"),
    ("torque", 100.0, "torque = 100 is outside"),
    ("v_eps", 0.0, "v_eps = 0 is outside"),
])
def test_bad_parameter_values(any_fmu, name, value, words):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        r = fmu.run({name: value}, stop_time=0.01, output_interval=1e-3)
        assert r.status == "error"
        assert words in r.message


@pytest.mark.parametrize("name, value, words", [("spring", 4, "spring = 4"), ("excitation", 0, "excitation = 0")])
def test_bad_enumeration_values(any_fmu, name, value, words):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        r = fmu.run({name: value}, stop_time=0.01, output_interval=1e-3)
        assert r.status == "error" and words in r.message


def test_parameter_cannot_be_set_in_step_mode(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        start(fmu, {})
        with pytest.raises(FMICallException):
            fmu.set({"k": 1e5})
        assert "k is a fixed parameter" in messages(fmu)
        with pytest.raises(FMICallException):
            fmu.set({"x": 1e-3})     # an output
        assert "cannot be set" in messages(fmu)


def test_nan_input_is_rejected_and_state_stays_finite(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        start(fmu, {"excitation": 2})
        fmu.set({"a_base_in": 9.8})
        fmu.slave.doStep(0.0, 1e-3)
        with pytest.raises(FMICallException):
            fmu.set({"a_base_in": math.nan})
        assert "a_base_in = nan is not a finite" in messages(fmu)
        fmu.slave.doStep(1e-3, 1e-3)
        assert all(np.isfinite(fmu.get(["x", "v", "a_abs", "F_support"])))


@pytest.mark.parametrize("t, h, words", [(0.0, 0.0, "communicationStepSize = 0"),
                                         (0.0, -1e-3, "communicationStepSize = -0.001"),
                                         (0.5, 1e-3, "does not match the FMU's time")])
def test_bad_do_step(any_fmu, t, h, words):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        start(fmu, {})
        with pytest.raises(FMICallException):
            fmu.slave.doStep(t, h)
        assert words in messages(fmu)


def test_escape_of_the_softening_well_is_discarded_with_a_message(any_fmu):
    """Eq. 33 with the minus sign, driven near its (softened) resonance, leaves the well."""
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        r = fmu.run(dict(spring=1, k=7.947e4, b=-1.736e11, excitation=3, F0=6.378, f_exc=95.0),
                    stop_time=0.5, output_interval=1e-3, outputs=["x", "a_abs"])
        barrier = math.sqrt(7.947e4 / 1.736e11)
        assert r.status == "escape"
        assert "escaped the potential well" in r.message and f"{barrier:.6g}" in r.message
        assert r.last_time < 0.5
        assert np.all(np.isfinite(r.values["x"])) and np.all(np.isfinite(r.values["a_abs"]))
        # the FMU stays usable: a further step is refused, not crashed
        with pytest.raises(FMICallException):
            fmu.slave.doStep(r.last_time, 1e-3)
        if version == 2:
            from fmpy.fmi2 import fmi2Terminated
            assert fmu.slave.getBooleanStatus(fmi2Terminated)


def test_unknown_log_category_is_rejected(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        with pytest.raises(FMICallException):
            fmu.slave.setDebugLogging(True, ["logNoSuchThing"])
        assert "unknown log category 'logNoSuchThing'" in messages(fmu)
        fmu.slave.setDebugLogging(True, ["logEvents", "logStatusError"])


def test_disabled_categories_are_never_logged(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        fmu.slave.setDebugLogging(False, [])          # everything off
        r = fmu.run({"m": -1.0}, stop_time=0.01, output_interval=1e-3)
        assert r.status == "error" and fmu.messages == []
    with ClampPipe(version, path, logging=True) as fmu:
        fmu.slave.setDebugLogging(False, ["logEvents"])
        fmu.run(dict(spring=2, excitation=3), stop_time=0.02, output_interval=1e-3)
        assert not any(cat == "logEvents" for _, cat, _ in fmu.messages)
        fmu.slave.setDebugLogging(True, ["logEvents"])
        fmu.run(dict(spring=2, excitation=3), stop_time=0.02, output_interval=1e-3)
        assert any(cat == "logEvents" and "clearance kink" in m for _, cat, m in fmu.messages)


def test_wrong_token_is_refused(any_fmu):
    version, path = any_fmu
    fmu = ClampPipe(version, path)
    fmu.model_description.guid = "{00000000-0000-0000-0000-000000000000}"
    with pytest.raises(Exception, match="instantiate"):
        fmu.slave
    fmu.close()


def test_thousand_instantiate_free_cycles(any_fmu):
    version, path = any_fmu
    if version == 2:
        from fmpy.fmi2 import FMU2Slave as Slave
    else:
        from fmpy.fmi3 import FMU3Slave as Slave
    with ClampPipe(version, path) as fmu:
        md = fmu.model_description
        slave = Slave(guid=md.guid, unzipDirectory=fmu._unzipdir, modelIdentifier="ClampPipe", instanceName="i")
        for _ in range(1000):
            slave.instantiate()
            slave.fmi2FreeInstance(slave.component) if version == 2 else slave.fmi3FreeInstance(slave.component)
        slave.freeLibrary()


def test_two_instances_do_not_disturb_each_other(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as a, ClampPipe(version, path) as b, ClampPipe(version, path) as ref:
        start(a, {"excitation": 3, "f_exc": 130.0})
        start(b, {"excitation": 3, "f_exc": 140.0, "spring": 2})
        xa = []
        for i in range(200):
            a.slave.doStep(i * 1e-3, 1e-3)
            b.slave.doStep(i * 1e-3, 1e-3)
            xa.append(a.get(["x"])[0])
        r = ref.run({"excitation": 3, "f_exc": 130.0}, stop_time=0.2, output_interval=1e-3, outputs=["x"])
    # equal up to the rounding of the communication points (i * h versus cumulated sums)
    np.testing.assert_allclose(np.array(xa), r.values["x"][1:], rtol=1e-11, atol=1e-17)
