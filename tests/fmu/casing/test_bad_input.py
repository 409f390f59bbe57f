"""Bad values and bad calls to the EngineCasing FMU get Error with a message naming them; the FMU stays usable;
log categories are honoured; many instantiate/free cycles."""

import math
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from classifier.cosim.casing import casing_acceleration
from classifier.fmu import FmuCallError

from .casing_instance import OUTPUTS, Casing

@pytest.mark.parametrize("params, words", [
    (dict(f_shaft_start=math.nan), "f_shaft_start = nan is not a finite number"),
    (dict(run_up_rate=-10.0), "run_up_rate = -10 is outside its range"),
    (dict(run_up_rate=0.0), "run_up_rate = 0 is outside its range"),
    (dict(noise_components=5000), "noise_components = 5000 is outside its range [0, 4096]"),
    (dict(seed=-1), "seed = -1 is outside"),
    (dict(amplitude_exponent=4.5), "amplitude_exponent = 4.5 is outside"),
    (dict(noise_rms=math.inf), "noise_rms = inf is not a finite number"),
])
def test_bad_parameter_values_are_refused_by_the_setter(casing, params, words):
    version, path = casing
    with Casing(version, path) as c:
        with pytest.raises(FmuCallError):
            c.set(params)
        assert words in c.text()
        c.start()                            # the FMU is still usable, with its old value
        assert np.all(np.isfinite(c.steps(0.0, 5, 1e-3)))


@pytest.mark.parametrize("low, high", [(2000.0, 2000.0), (500.0, 400.0)])
def test_noise_band_must_not_be_empty(casing, low, high):
    version, path = casing
    with Casing(version, path) as c:
        c.set({"noise_f_low": low, "noise_f_high": high})       # each is in range; the pair is checked at exit
        with pytest.raises(FmuCallError):
            c.start()
        assert f"noise_f_low = {low:g} Hz must be below noise_f_high = {high:g} Hz" in c.text()
        with pytest.raises(FmuCallError):                    # no NaN output: an Error instead
            c.get(["a_casing"])
        with pytest.raises(FmuCallError):
            c.do_step(0.0, 1e-3)
        c.reset()                                                # reset brings the defaults back
        c.start()
        np.testing.assert_allclose(c.steps(0.0, 3, 1e-3), np.column_stack(
            [casing_acceleration(1e-3 * np.arange(1, 4))[n] for n in OUTPUTS]), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("t, h, words", [(0.0, 0.0, "communicationStepSize = 0 s"),
                                         (0.0, -1e-3, "communicationStepSize = -0.001 s"),
                                         (0.0, math.nan, "communicationStepSize = nan s"),
                                         (0.5, 1e-3, "currentCommunicationPoint = 0.5 s does not match the FMU's time 0 s")])
def test_bad_do_step(casing, t, h, words):
    version, path = casing
    with Casing(version, path) as c:
        c.start()
        with pytest.raises(FmuCallError):
            c.do_step(t, h)
        assert words in c.text()
        c.do_step(0.0, 1e-3)                                   # nothing moved: the next good step works
        assert np.all(np.isfinite(c.get()))


def test_communication_point_tolerance(casing):
    version, path = casing
    with Casing(version, path) as c:
        c.start(start_time=100.0)
        c.do_step(100.0 + 5e-8, 1e-3)                          # within 1e-9 * 100 s
        with pytest.raises(FmuCallError):
            c.do_step(100.001 + 2e-7, 1e-3)
        assert "does not match" in c.text()


def test_wrong_calls_and_references(casing):
    version, path = casing
    with Casing(version, path) as c:
        with pytest.raises(FmuCallError):
            c.do_step(0.0, 1e-3)                               # before initialization
        assert "doStep: not in step mode" in c.text()
        c.start()
        with pytest.raises(FmuCallError):
            c.set({"f_ref": 100.0})
        assert "f_ref = 100 refused: f_ref is a fixed parameter" in c.text()
        with pytest.raises(FmuCallError):
            c.set({"seed": 3})
        assert "seed = 3 refused: seed is a fixed parameter" in c.text()
        with pytest.raises(FmuCallError):
            (c.fmu.setReal if version == 2 else c.fmu.setFloat64)([20], [1.0])   # an output
        assert "value reference 20 is not a parameter and cannot be set" in c.text()
        for vr in (19, 99):
            with pytest.raises(FmuCallError):
                (c.fmu.getReal if version == 2 else c.fmu.getFloat64)([vr])
            assert f"no Float64 variable has value reference {vr}" in c.text()
        with pytest.raises(FmuCallError):
            (c.fmu.getInteger if version == 2 else c.fmu.getInt32)([5])
        assert "no integer variable has value reference 5" in c.text()
        with pytest.raises(FmuCallError):
            c.fmu.exitInitializationMode()
        assert "fmi%dExitInitializationMode: not allowed in the current state" % version in c.text()
        with pytest.raises(FmuCallError):
            c.fmu.getDirectionalDerivative([20], [1], [1.0])
        assert "GetDirectionalDerivative" in c.text()
        with pytest.raises(FmuCallError):
            c.fmu.setDebugLogging(True, ["logNoSuchThing"])
        assert "unknown log category 'logNoSuchThing'" in c.text()
        c.do_step(0.0, 0.25)
        assert np.all(np.isfinite(c.get()))
        if version == 3:
            assert c.get(["time"])[0] == 0.25


def test_log_categories_are_honoured(casing):
    version, path = casing
    with Casing(version, path, logging=True) as c:
        c.fmu.setDebugLogging(False, ["logEvents"])
        c.start()
        c.do_step(0.0, 1e-3)
        assert not any(cat == "logEvents" for _, cat, _ in c.messages)
        assert any(cat == "logCalls" and "doStep" in m for _, cat, m in c.messages)
    with Casing(version, path) as c:
        c.fmu.setDebugLogging(True, ["logEvents"])
        c.start(dict(f_shaft_start=150.0, f_shaft_stop=50.0))
        assert any(cat == "logEvents" and "run-down" in m and "64 components" in m for _, cat, m in c.messages)
        assert not any(cat == "logCalls" for _, cat, _ in c.messages)


def test_two_hundred_instantiate_free_cycles(casing):
    version, path = casing
    Slave = FMU2Slave if version == 2 else FMU3Slave
    md = read_model_description(path)
    unzipdir = extract(path)
    try:
        slave = Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="EngineCasing", instanceName="i")
        for i in range(200):
            slave.instantiate()
            if i % 4 == 0:               # some cycles allocate the multisine table too (the largest one)
                if version == 2:
                    slave.setInteger([13], [4096 if i % 8 == 0 else 16])
                    slave.setupExperiment(startTime=0.0)
                    slave.enterInitializationMode()
                else:
                    slave.setInt32([13], [4096 if i % 8 == 0 else 16])
                    slave.enterInitializationMode(startTime=0.0)
                slave.exitInitializationMode()
                slave.doStep(0.0, 1e-3)
                assert np.isfinite(slave.getReal([23])[0] if version == 2 else slave.getFloat64([23])[0])
            slave.fmi2FreeInstance(slave.component) if version == 2 else slave.fmi3FreeInstance(slave.component)
        slave.freeLibrary()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
