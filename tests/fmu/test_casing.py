"""The EngineCasing FMUs (FMI 2 and 3): checkers, the equations against hand closed forms and the
Python mirror, noise statistics, FMU state, bad input, and instantiate/free cycles."""
import math
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from classifier.cosim.casing import (DEFAULTS, RANGES, CasingSignal, casing_acceleration, casing_parameters,
                                     noise_components, shaft_angle, shaft_frequency, splitmix64)
from classifier.fmu import casing_fmu_path
from classifier.fmu.slave import instantiate

OUTPUTS = ["a_casing", "a_1x", "a_2x", "a_noise", "f_shaft", "theta_shaft"]
INTEGERS = ("noise_components", "seed")
TWO_PI = 2 * math.pi


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def casing(request):
    return request.param, str(casing_fmu_path(request.param))


class Casing:
    """One EngineCasing instance through fmpy, with the FMU's log messages collected."""

    def __init__(self, version, path, interface="CS", logging=False, unzipdir=None):
        self.version, self.interface = version, interface
        self.md = read_model_description(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.unzipdir = unzipdir or extract(path)
        self._own_unzipdir = unzipdir is None
        self.messages = []
        self.fmu = instantiate(self.md, self.unzipdir, "casing", self.messages, logging=logging,
                               interface="CoSimulation" if interface == "CS" else "ModelExchange")

    def text(self):
        return " | ".join(m for _, _, m in self.messages)

    def set(self, values):
        for name, value in values.items():
            vr = [self.vars[name].valueReference]
            if name in INTEGERS:
                (self.fmu.setInteger if self.version == 2 else self.fmu.setInt32)(vr, [int(value)])
            else:
                (self.fmu.setReal if self.version == 2 else self.fmu.setFloat64)(vr, [float(value)])

    def get(self, names=OUTPUTS):
        getter = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
        return np.array(getter([self.vars[n].valueReference for n in names]))

    def start(self, params=None, start_time=0.0):
        if self.version == 2:
            self.fmu.setupExperiment(startTime=start_time)
            self.set(params or {})
            self.fmu.enterInitializationMode()
        else:
            self.set(params or {})
            self.fmu.enterInitializationMode(startTime=start_time)
        self.fmu.exitInitializationMode()
        if self.interface == "ME":
            (self.fmu.newDiscreteStates if self.version == 2 else self.fmu.updateDiscreteStates)()
            self.fmu.enterContinuousTimeMode()
        return self

    def steps(self, t0, n, h):
        out = []
        for i in range(n):
            self.fmu.doStep(t0 + i * h, h)
            out.append(self.get())
        return np.array(out)

    def get_state(self):
        return self.fmu.getFMUstate() if self.version == 2 else self.fmu.getFMUState()

    def set_state(self, state):
        (self.fmu.setFMUstate if self.version == 2 else self.fmu.setFMUState)(state)

    def free_state(self, state):
        (self.fmu.freeFMUstate if self.version == 2 else self.fmu.freeFMUState)(state)

    def serialize(self, state):
        return bytes(self.fmu.serializeFMUstate(state) if self.version == 2 else self.fmu.serializeFMUState(state))

    def deserialize(self, blob):
        return self.fmu.deSerializeFMUstate(blob) if self.version == 2 else self.fmu.deserializeFMUState(blob)

    def close(self):
        self.fmu.freeInstance()
        if self._own_unzipdir:
            shutil.rmtree(self.unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def rel_error(a, b):
    """max |a - b| over the largest |b|: the error relative to the signal's size."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300))


# ---- the two checkers and the archive --------------------------------------------------------
def test_fmpy_validate_finds_nothing(casing):
    assert validate_fmu(casing[1]) == []


def test_fmutool_check_is_clean(casing, tmp_path):
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    proc = subprocess.run([exe, "-input", casing[1], "-check"], capture_output=True, text=True, cwd=tmp_path,
                          timeout=120)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text
    assert "seems to be compliant with FMI" in text and "No semantic error" in text, text
    levels = [line.split("|")[0].strip() for line in text.splitlines() if "|" in line]
    assert set(levels) <= {"INFO"}, text


def test_fmu_holds_both_interfaces_binary_sources_and_documented_variables(casing):
    version, path = casing
    md = read_model_description(path)
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == "EngineCasing"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.numberOfContinuousStates == 0 and md.numberOfEventIndicators == 0
    names = zipfile.ZipFile(path).namelist()
    assert ("binaries/linux64/EngineCasing.so" if version == 2 else "binaries/x86_64-linux/EngineCasing.so") in names
    for src in ("model.c", "config.h", "instance.c", "state_codec.c", f"fmi{version}_layer.c", "token.h"):
        assert f"sources/{src}" in names
    assert ("sources/buildDescription.xml" in names) == (version == 3)
    variables = {v.name: v for v in md.modelVariables}
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type in ("Real", "Float64"):
            assert v.unit, f"{v.name} has no unit"
        if v.causality == "parameter":
            assert v.variability == "fixed" and v.min is not None and v.max is not None, v.name
            lo, hi = RANGES[v.name]           # the mirror enforces the same ranges ...
            assert (float(v.min), float(v.max)) == (lo, hi), v.name
            assert float(v.start) == DEFAULTS[v.name], v.name   # ... and has the same defaults
    assert set(DEFAULTS) == {v.name for v in md.modelVariables if v.causality == "parameter"}
    assert {v.name for v in md.modelVariables if v.causality == "output"} == set(OUTPUTS)
    assert variables["f_shaft"].unit == "Hz" and variables["f_shaft"].displayUnit == "rpm"
    hz = next(u for u in md.unitDefinitions if u.name == "Hz")
    assert [(d.name, d.factor) for d in hz.displayUnits] == [("rpm", 60.0)]
    if version == 3:
        assert variables["time"].causality == "independent"


# ---- the equations ---------------------------------------------------------------------------
def test_shaft_frequency_and_angle_against_hand_closed_forms():
    # run-up (defaults): 50 Hz until 0.2 s, +10 Hz/s, 150 Hz from 10.2 s
    t = np.array([0.0, 0.1, 0.2, 1.2, 5.2, 10.2, 11.0])
    assert np.allclose(shaft_frequency(t), [50, 50, 50, 60, 100, 150, 150], rtol=0, atol=1e-12)
    hand = [0.0, 50 * 0.1, 50 * 0.2, 10 + 50 * 1 + 10 * 1 ** 2 / 2, 10 + 50 * 5 + 10 * 5 ** 2 / 2,
            10 + 1000, 10 + 1000 + 150 * 0.8]
    np.testing.assert_allclose(shaft_angle(t), TWO_PI * np.array(hand), rtol=1e-14, atol=1e-13)
    # run-down 150 -> 50 Hz at 20 Hz/s from 0.5 s: holds 150, then 130 at 1.5 s, 50 from 5.5 s
    down = dict(f_shaft_start=150.0, f_shaft_stop=50.0, run_up_rate=20.0, run_up_start=0.5)
    t = np.array([0.25, 0.5, 1.5, 5.5, 7.0])
    assert np.allclose(shaft_frequency(t, **down), [150, 150, 130, 50, 50], rtol=0, atol=1e-12)
    hand = [150 * 0.25, 75, 75 + 150 - 10, 75 + 5 * (150 + 50) / 2, 75 + 500 + 50 * 1.5]
    np.testing.assert_allclose(shaft_angle(t, **down), TWO_PI * np.array(hand), rtol=1e-14)
    # independent check: theta = 2 pi * integral of f (trapezoid is exact on a piecewise-linear f)
    grid = np.union1d(np.linspace(0, 7, 70001), [0.5, 5.5])
    integral = np.concatenate([[0.0], np.cumsum(np.diff(grid) * (shaft_frequency(grid[1:], **down)
                                                                 + shaft_frequency(grid[:-1], **down)) / 2)])
    np.testing.assert_allclose(shaft_angle(grid, **down), TWO_PI * integral, rtol=1e-12, atol=1e-9)
    # equal start and stop: a constant shaft
    assert np.all(shaft_frequency(t, f_shaft_start=80.0, f_shaft_stop=80.0) == 80.0)
    np.testing.assert_allclose(shaft_angle(t, f_shaft_start=80.0, f_shaft_stop=80.0), TWO_PI * 80 * t, rtol=1e-15)


def test_fmu_frequency_and_angle_at_given_times_with_variable_steps(casing):
    """Variable communication steps landing on hand-picked times of a run-down."""
    version, path = casing
    down = dict(f_shaft_start=150.0, f_shaft_stop=50.0, run_up_rate=20.0, run_up_start=0.5)
    times = [0.25, 0.5, 1.5, 5.5, 7.0]
    hand_f = [150, 150, 130, 50, 50]
    hand_theta = TWO_PI * np.array([150 * 0.25, 75, 75 + 150 - 10, 75 + 500, 75 + 500 + 50 * 1.5])
    with Casing(version, path) as c:
        c.start(down)
        got, t = [], 0.0
        for target in times:
            c.fmu.doStep(t, target - t)
            t = target
            got.append(c.get(["f_shaft", "theta_shaft"]))
    got = np.array(got)
    np.testing.assert_allclose(got[:, 0], hand_f, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got[:, 1], hand_theta, rtol=1e-14)


RUN_UP = dict(f_shaft_start=40.0, f_shaft_stop=160.0, run_up_rate=30.0, run_up_start=0.1, phase_2x=0.7,
              amplitude_exponent=1.5, noise_components=32, seed=7, noise_rms=0.8)


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_outputs_equal_the_python_mirror_over_a_run_up(casing, interface):
    version, path = casing
    r = simulate_fmu(path, fmi_type=interface, start_values=RUN_UP, stop_time=4.5, output_interval=5e-4,
                     output=OUTPUTS)
    assert len(r) == 9001 and r["f_shaft"][-1] == 160.0
    ref = casing_acceleration(r["time"], **RUN_UP)
    for name in OUTPUTS:
        assert rel_error(r[name], ref[name]) <= 1e-10, name
    assert rel_error(r["a_casing"], r["a_1x"] + r["a_2x"] + r["a_noise"]) < 1e-15


def test_scalar_evaluator_equals_the_vectorised_mirror():
    t = np.linspace(-0.1, 12.0, 997)
    ref = casing_acceleration(t, **RUN_UP)
    signal = CasingSignal(casing_parameters(), **RUN_UP)
    got = np.array([signal(x) for x in t])
    assert rel_error(got, ref["a_casing"]) <= 1e-14
    assert signal.outputs(3.0)["f_shaft"] == pytest.approx(40.0 + 30.0 * 2.9, rel=1e-15)
    assert signal.frequency(-1.0) == 40.0 and signal.frequency(5.0) == 160.0


def test_1x_amplitude_scales_with_speed_to_the_exponent(casing):
    """45 Hz until 0.1 s, a ramp to f_ref = 135 Hz at 900 Hz/s, then 135 Hz: the 1x amplitude is
    amp_1x (f / f_ref)^2, read at the hand-computed times where theta is a whole number of turns."""
    version, path = casing
    p = dict(f_shaft_start=45.0, f_shaft_stop=135.0, run_up_rate=900.0, run_up_start=0.1, noise_rms=0.0,
             amp_2x=0.0)
    # revolutions: 45 t before 0.1 s; 4.5 + 9 + 135 (t - 0.2) after 0.2 s
    peaks = [k / 45 for k in range(1, 5)] + [0.2 + (k - 13.5) / 135 for k in range(14, 21)]
    with Casing(version, path) as c:
        c.start(p)
        got, t = [], 0.0
        for target in peaks:
            c.fmu.doStep(t, target - t)
            t = target
            got.append(c.get())
    got = np.array(got)
    np.testing.assert_allclose(got[:, 5] / TWO_PI, [45 * x for x in peaks[:4]] + list(range(14, 21)), rtol=1e-13)
    np.testing.assert_allclose(got[:4, 1], 9.80665 * (45 / 135) ** 2, rtol=1e-12)
    np.testing.assert_allclose(got[4:, 1], 9.80665, rtol=1e-12)
    assert got[4, 1] / got[0, 1] == pytest.approx(9.0, rel=1e-12)
    assert np.all(got[:, 2] == 0.0) and np.all(got[:, 3] == 0.0)
    # the envelope follows the speed during the ramp too: a_1x / cos(theta) = amp_1x (f / f_ref)^2
    with Casing(version, path) as c:
        y = c.start(p).steps(0.0, 3000, 1e-4)
    ok = np.abs(np.cos(y[:, 5])) > 0.3
    assert ok.sum() > 1500 and np.ptp(y[ok, 4]) == 90.0
    np.testing.assert_allclose(y[ok, 1] / np.cos(y[ok, 5]), 9.80665 * (y[ok, 4] / 135) ** 2, rtol=1e-9)
    # other exponents: 0 keeps the amplitude, 3 grows it with the cube of the speed
    for exponent in (0.0, 3.0):
        with Casing(version, path) as c:
            c.start({**p, "amplitude_exponent": exponent})
            c.fmu.doStep(0.0, 1 / 45)
            assert c.get(["a_1x"])[0] == pytest.approx(9.80665 * (45 / 135) ** exponent, rel=1e-12)


def test_splitmix64_reference_vector_and_noise_table():
    # the published reference outputs of splitmix64 for seed 1234567
    assert splitmix64(1234567, 5) == [6457827717110365317, 3203168211198807973, 9817491932198370423,
                                      4593380528125082431, 16408922859458223821]
    f, phi = noise_components(noise_components=64, seed=1)
    z = splitmix64(1, 128)
    u = np.array([(x >> 11) / 2.0 ** 53 for x in z])
    df = (2000 - 20) / 64
    np.testing.assert_array_equal(f, 20 + (np.arange(64) + u[0::2]) * df)
    np.testing.assert_array_equal(phi, TWO_PI * u[1::2])
    assert np.all((f >= 20 + np.arange(64) * df) & (f < 20 + np.arange(1, 65) * df))


def test_noise_rms_and_band(casing):
    """2 s of the FMU's noise alone at 8 kHz: its RMS is noise_rms and its power lies in the band."""
    version, path = casing
    p = dict(amp_1x=0.0, amp_2x=0.0, noise_rms=0.5, noise_f_low=200.0, noise_f_high=1500.0, noise_components=64)
    fs, n = 8000.0, 16000
    with Casing(version, path) as c:
        c.start(p)
        vr = [c.vars["a_noise"].valueReference]
        getter = c.fmu.getReal if version == 2 else c.fmu.getFloat64
        x = np.empty(n)
        for i in range(n):
            c.fmu.doStep(i / fs, 1 / fs)
            x[i] = getter(vr)[0]
    assert np.sqrt(np.mean(x ** 2)) == pytest.approx(0.5, rel=0.03)
    spectrum = np.abs(np.fft.rfft(x * np.hanning(n))) ** 2
    freq = np.fft.rfftfreq(n, 1 / fs)
    inside = (freq >= 200.0 - 3.0) & (freq <= 1500.0 + 3.0)
    assert spectrum[inside].sum() / spectrum.sum() > 0.9999
    # every component is where the table says (equal amplitudes: equal peaks, up to the window's scalloping)
    f_j, _ = noise_components(**{**DEFAULTS, **p})
    assert np.all((f_j >= 200.0) & (f_j < 1500.0))
    local = np.array([spectrum[np.abs(freq - fj) <= 1.0].max() for fj in f_j])
    assert local.min() > 0.4 * spectrum.max()


@pytest.mark.parametrize("p", [dict(noise_components=0), dict(noise_rms=0.0)])
def test_no_noise(casing, p):
    version, path = casing
    with Casing(version, path) as c:
        y = c.start(p).steps(0.0, 50, 1e-3)
    assert np.all(y[:, 3] == 0.0) and np.all(y[:, 0] == y[:, 1] + y[:, 2])


# ---- FMU state -------------------------------------------------------------------------------
def test_save_run_restore_rerun_is_identical(casing):
    version, path = casing
    with Casing(version, path) as c:
        c.start(RUN_UP)
        c.steps(0.0, 300, 1e-3)
        state = c.get_state()
        first = c.steps(0.3, 200, 1e-3)
        c.set_state(state)
        again = c.steps(0.3, 200, 1e-3)
        c.free_state(state)
    assert np.array_equal(first, again)
    ref = casing_acceleration(0.3 + 1e-3 * np.arange(1, 201), **RUN_UP)
    assert rel_error(first[:, 0], ref["a_casing"]) <= 1e-10


RESUME = textwrap.dedent("""
    import sys, numpy as np
    sys.path.insert(0, {tests!r})
    from test_casing import Casing
    version, blob, path, out = int(sys.argv[1]), open(sys.argv[2], 'rb').read(), sys.argv[3], sys.argv[4]
    with Casing(version, path) as c:
        c.start()                       # default parameters: the state must bring RUN_UP's
        c.set_state(c.deserialize(blob))
        np.save(out, c.steps(0.3, 200, 1e-3))
""")


def test_serialized_state_resumes_in_a_new_process(casing, tmp_path):
    version, path = casing
    with Casing(version, path) as c:
        c.start(RUN_UP)
        c.steps(0.0, 300, 1e-3)
        blob = c.serialize(c.get_state())
        expected = c.steps(0.3, 200, 1e-3)
    (tmp_path / "state.bin").write_bytes(blob)
    script = tmp_path / "resume.py"
    script.write_text(RESUME.format(tests=str(Path(__file__).parent)))
    subprocess.run([sys.executable, str(script), str(version), str(tmp_path / "state.bin"), path,
                    str(tmp_path / "out.npy")], check=True, timeout=120)
    assert np.array_equal(np.load(tmp_path / "out.npy"), expected)


@pytest.mark.parametrize("damage, words", [("truncate", "bytes given"), ("flip", "checksum"),
                                           ("version", "format version"), ("magic", "not a serialized")])
def test_damaged_serialized_state_is_rejected(casing, damage, words):
    version, path = casing
    with Casing(version, path) as c:
        c.start()
        blob = bytearray(c.serialize(c.get_state()))
        if damage == "truncate":
            blob = blob[:-9]
        elif damage == "flip":
            blob[60] ^= 0x01
        elif damage == "version":
            blob[4] = 99
        else:
            blob[0:4] = b"XXXX"
        with pytest.raises(FMICallException):
            c.deserialize(bytes(blob))
        assert words in c.text()


# ---- bad input -------------------------------------------------------------------------------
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
        with pytest.raises(FMICallException):
            c.set(params)
        assert words in c.text()
        c.start()                            # the FMU is still usable, with its old value
        assert np.all(np.isfinite(c.steps(0.0, 5, 1e-3)))


@pytest.mark.parametrize("low, high", [(2000.0, 2000.0), (500.0, 400.0)])
def test_noise_band_must_not_be_empty(casing, low, high):
    version, path = casing
    with Casing(version, path) as c:
        c.set({"noise_f_low": low, "noise_f_high": high})       # each is in range; the pair is checked at exit
        with pytest.raises(FMICallException):
            c.start()
        assert f"noise_f_low = {low:g} Hz must be below noise_f_high = {high:g} Hz" in c.text()
        with pytest.raises(FMICallException):                    # no NaN output: an Error instead
            c.get(["a_casing"])
        with pytest.raises(FMICallException):
            c.fmu.doStep(0.0, 1e-3)
        c.fmu.reset()                                            # reset brings the defaults back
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
        with pytest.raises(FMICallException):
            c.fmu.doStep(t, h)
        assert words in c.text()
        c.fmu.doStep(0.0, 1e-3)                                   # nothing moved: the next good step works
        assert np.all(np.isfinite(c.get()))


def test_communication_point_tolerance(casing):
    version, path = casing
    with Casing(version, path) as c:
        c.start(start_time=100.0)
        c.fmu.doStep(100.0 + 5e-8, 1e-3)                          # within 1e-9 * 100 s
        with pytest.raises(FMICallException):
            c.fmu.doStep(100.001 + 2e-7, 1e-3)
        assert "does not match" in c.text()


def test_wrong_calls_and_references(casing):
    version, path = casing
    with Casing(version, path) as c:
        with pytest.raises(FMICallException):
            c.fmu.doStep(0.0, 1e-3)                               # before initialization
        assert "doStep: not in step mode" in c.text()
        c.start()
        with pytest.raises(FMICallException):
            c.set({"f_ref": 100.0})
        assert "f_ref = 100 refused: f_ref is a fixed parameter" in c.text()
        with pytest.raises(FMICallException):
            c.set({"seed": 3})
        assert "seed = 3 refused: seed is a fixed parameter" in c.text()
        with pytest.raises(FMICallException):
            (c.fmu.setReal if version == 2 else c.fmu.setFloat64)([20], [1.0])   # an output
        assert "value reference 20 is not a parameter and cannot be set" in c.text()
        for vr in (19, 99):
            with pytest.raises(FMICallException):
                (c.fmu.getReal if version == 2 else c.fmu.getFloat64)([vr])
            assert f"no Float64 variable has value reference {vr}" in c.text()
        with pytest.raises(FMICallException):
            (c.fmu.getInteger if version == 2 else c.fmu.getInt32)([5])
        assert "no integer variable has value reference 5" in c.text()
        with pytest.raises(FMICallException):
            c.fmu.exitInitializationMode()
        assert "fmi%dExitInitializationMode: not allowed in the current state" % version in c.text()
        with pytest.raises(FMICallException):
            c.fmu.getDirectionalDerivative([20], [1], [1.0])
        assert "GetDirectionalDerivative" in c.text()
        with pytest.raises(FMICallException):
            c.fmu.setDebugLogging(True, ["logNoSuchThing"])
        assert "unknown log category 'logNoSuchThing'" in c.text()
        c.fmu.doStep(0.0, 0.25)
        assert np.all(np.isfinite(c.get()))
        if version == 3:
            assert c.get(["time"])[0] == 0.25


def test_log_categories_are_honoured(casing):
    version, path = casing
    with Casing(version, path, logging=True) as c:
        c.fmu.setDebugLogging(False, ["logEvents"])
        c.start()
        c.fmu.doStep(0.0, 1e-3)
        assert not any(cat == "logEvents" for _, cat, _ in c.messages)
        assert any(cat == "logCalls" and "doStep" in m for _, cat, m in c.messages)
    with Casing(version, path) as c:
        c.fmu.setDebugLogging(True, ["logEvents"])
        c.start(dict(f_shaft_start=150.0, f_shaft_stop=50.0))
        assert any(cat == "logEvents" and "run-down" in m and "64 components" in m for _, cat, m in c.messages)
        assert not any(cat == "logCalls" for _, cat, _ in c.messages)


def test_model_exchange_has_no_states_and_follows_set_time(casing):
    version, path = casing
    with Casing(version, path, interface="ME") as c:
        c.start(RUN_UP)
        for t in (0.05, 1.0, 3.3):
            c.fmu.setTime(t)
            ref = casing_acceleration(t, **RUN_UP)
            np.testing.assert_allclose(c.get(), [float(ref[n]) for n in OUTPUTS], rtol=1e-12, atol=1e-12)
        assert c.md.numberOfContinuousStates == 0


def test_two_hundred_instantiate_free_cycles(casing):
    version, path = casing
    if version == 2:
        from fmpy.fmi2 import FMU2Slave as Slave
    else:
        from fmpy.fmi3 import FMU3Slave as Slave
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


def test_source_fmu_rebuilds_with_fmpy(casing, tmp_path):
    """The sources inside the FMU are enough for fmpy to compile a working binary."""
    from fmpy.build import build_platform_binary

    version, path = casing
    unzipdir = Path(extract(path, unzipdir=tmp_path / "fmu"))
    shutil.rmtree(unzipdir / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipdir, build_dir=tmp_path / "build")
    assert any((unzipdir / "binaries").rglob("EngineCasing.so"))
    kw = dict(stop_time=0.2, output_interval=1e-3, output=OUTPUTS, start_values=RUN_UP)
    rebuilt, reference = simulate_fmu(str(unzipdir), **kw), simulate_fmu(path, **kw)
    for name in OUTPUTS:
        assert rel_error(rebuilt[name], reference[name]) <= 1e-14, name
