"""The EngineCasing equations: shaft frequency and angle against hand closed forms, the outputs against the
Python mirror (Co-Simulation and Model Exchange), the 1x amplitude's speed law."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from classifier.cosim.casing import CasingSignal, casing_acceleration, casing_parameters, shaft_angle, shaft_frequency

from .casing_instance import OUTPUTS, RUN_UP, TWO_PI, Casing, rel_error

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
            c.do_step(t, target - t)
            t = target
            got.append(c.get(["f_shaft", "theta_shaft"]))
    got = np.array(got)
    np.testing.assert_allclose(got[:, 0], hand_f, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got[:, 1], hand_theta, rtol=1e-14)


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
            c.do_step(t, target - t)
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
            c.do_step(0.0, 1 / 45)
            assert c.get(["a_1x"])[0] == pytest.approx(9.80665 * (45 / 135) ** exponent, rel=1e-12)


def test_model_exchange_has_no_states_and_follows_set_time(casing):
    version, path = casing
    with Casing(version, path, interface="ME") as c:
        c.start(RUN_UP)
        for t in (0.05, 1.0, 3.3):
            c.fmu.setTime(t)
            ref = casing_acceleration(t, **RUN_UP)
            np.testing.assert_allclose(c.get(), [float(ref[n]) for n in OUTPUTS], rtol=1e-12, atol=1e-12)
        assert c.model_description.numberOfContinuousStates == 0
