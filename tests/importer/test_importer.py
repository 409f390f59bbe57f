"""The ClampPipe FMU through an importer that is not fmpy (tests/importer/fmi_harness.c).

Co-Simulation must give fmpy's answers to the bit when the same communication points are used;
Model Exchange, integrated by the harness's own fixed-step RK4 with event location, trusting the
FMU's flags, must agree with Co-Simulation within the RK4 error.
"""
import math

import numpy as np
import pytest

from classifier.fmu import ClampPipe, fmu_path

HARMONIC = dict(spring=1, excitation=3)                       # Table 2's 136 Hz force, linear
SWEEPS = {                                                     # a fast base sweep through resonance
    "cubic": dict(spring=1, b=-1e10, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
    "clearance": dict(spring=2, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
    "clamp_law": dict(spring=3, torque=1.0, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
}
# how long ME and CS are compared: the clearance spring under a base sweep is sensitive to
# perturbations (two CS runs at tolerances 1e-9 and 1e-12 part by 1.3e-6 at 0.1 s, 1e-5 at
# 0.13 s), so there the comparison is over its first 0.1 s
WINDOW = {"cubic": 0.3, "clearance": 0.1, "clamp_law": 0.3}
ESCAPE = dict(spring=1, k=7.947e4, b=-1.736e11, excitation=3, F0=6.378, f_exc=95.0)  # Eq. 33 (-)


def fmpy_cs(version, params, stop, step, outputs=("x",)):
    with ClampPipe(version, str(fmu_path(version))) as fmu:
        r = fmu.run(params, stop_time=stop, output_interval=step, outputs=list(outputs))
    assert r.status == "ok", r.message
    return r


def rel_max(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_harmonic_cs_is_fmpy_to_the_bit_and_me_agrees(clamp):
    cs = clamp.run("cs", HARMONIC, stop=0.3, step=1e-4, outputs=("x", "v", "a_abs"))
    ref = fmpy_cs(clamp.version, HARMONIC, 0.3, 1e-4, ("x", "v", "a_abs"))
    assert cs.status == "ok"
    for name in ("x", "v", "a_abs"):
        assert np.array_equal(cs.values[name], ref.values[name]), name
    me = clamp.run("me", HARMONIC, stop=0.3, step=1e-4, me_step=1e-5, outputs=("x", "v", "a_abs"))
    assert me.status == "ok"
    assert rel_max(me.values["x"], cs.values["x"]) < 1e-7
    # the steady state is the receptance amplitude F0 / |k - m w^2 + i c w| (closed form)
    w = 2 * math.pi * 136.0
    amp = 6.378 / abs(1.129e5 - 0.162 * w * w + 1j * 9.996 * w)
    late = cs.t > 0.25
    assert np.max(np.abs(cs.values["x"][late])) == pytest.approx(amp, rel=2e-3)


@pytest.mark.parametrize("law", list(SWEEPS))
def test_sweep_with_each_spring_law(clamp, law):
    params, stop = SWEEPS[law], WINDOW[law]
    cs = clamp.run("cs", params, stop=stop, step=1e-3, outputs=("x", "transmissibility"))
    ref = fmpy_cs(clamp.version, params, stop, 1e-3, ("x", "transmissibility"))
    assert cs.status == "ok"
    assert np.array_equal(cs.values["x"], ref.values["x"])
    assert np.array_equal(cs.values["transmissibility"], ref.values["transmissibility"])
    # ME against CS at tolerance 1e-12 (its RK4 converges to it at fourth order)
    tight = clamp.run("cs", params, stop=stop, step=1e-3, tol=1e-12, outputs=("x", "transmissibility"))
    me = clamp.run("me", params, stop=stop, step=1e-3, me_step=5e-6, outputs=("x", "transmissibility"))
    assert me.status == "ok"
    assert rel_max(me.values["x"], tight.values["x"]) < 1e-6
    late = cs.t > 0.05
    assert rel_max(me.values["transmissibility"][late], tight.values["transmissibility"][late]) < 1e-5
    assert np.max(np.abs(cs.values["x"])) > 1e-5   # the pipe really moves


def test_clearance_kinks_tell_the_solver_to_restart(clamp):
    """Every crossing of a clearance kink changes the right-hand side's form: the FMU says
    valuesOfContinuousStatesChanged, so an importer that restarts only when told does restart."""
    me = clamp.run("me", dict(spring=2, excitation=3), stop=0.05, step=1e-3, me_step=1e-5)
    kinks = [e for e in me.events if e[1] == "indicator" and e[2] in (0, 1)]
    assert me.status == "ok" and len(kinks) >= 20
    assert all(changed for _, _, _, changed in kinks)


@pytest.mark.parametrize("interface, completed", [("cs", None), ("me", True), ("me", False)],
                         ids=["cs", "me", "me-no-completed-step"])
def test_escape_is_reported_alike(clamp, interface, completed):
    """FMI 2 and 3, CS and ME: Discard with the message, `escaped` true, x stops at the barrier.
    ME without completedIntegratorStep: the event indicator z_escape alone finds it."""
    r = clamp.run(interface, ESCAPE, stop=0.5, step=1e-3, me_step=1e-6, completed=completed,
                  outputs=("x",), booleans=("escaped",))
    barrier = math.sqrt(7.947e4 / 1.736e11)
    assert r.status in ("discard", "terminated") and r.t_end < 0.1
    assert "escaped the potential well" in r.log_text() and f"{barrier:.6g}" in r.log_text()
    assert r.values["escaped"][0] == 0 and r.values["escaped"][-1] == 1
    assert np.all(r.values["escaped"][:-1] == 0)
    assert np.max(np.abs(r.values["x"])) < 1.1 * barrier   # not 12 times it
    if interface == "me":
        assert abs(r.values["x"][-1]) == pytest.approx(barrier, rel=1e-6)


# ---- defect 1: a grazing contact in Co-Simulation ---------------------------------------------

def test_grazing_contact_does_not_hang(clamp):
    """spring = 2, excitation = 4, defaults otherwise: near t = 17.87 s x grazes the dead-zone
    edge; this doStep used to run for more than 12 minutes. A timeout makes a hang a failure."""
    r = clamp.run("cs", dict(spring=2, excitation=4), stop=20.0, step=1e-2, timeout=60)
    assert r.status == "ok" and r.t_end == 20.0
    ref = fmpy_cs(clamp.version, dict(spring=2, excitation=4), 20.0, 1e-2)
    assert np.array_equal(r.values["x"], ref.values["x"])


def test_grazing_sweep_across_the_threshold(clamp_fmus):
    """Amplitudes finely across the one at which the response just touches the edge: every run
    ends, and the kinks stay at most four a drive period (in and out at both edges)."""
    fmu = clamp_fmus[2]
    for amp in np.linspace(1.96, 2.04, 33):
        r = fmu.run("cs", dict(spring=2, excitation=4, amp_g=float(amp)), start=0.0, stop=19.0, step=1e-2,
                    log=True, timeout=60)
        assert r.status == "ok", (amp, r.log_text()[-500:])
        kinks = sum("clearance kink" in line for line in r.logs)
        cycles = 110.0 * 19.0 + 0.5 * 19.0 ** 2      # drive cycles of the 1 Hz/s sweep from 110 Hz
        assert kinks <= 4 * cycles + 4, amp


def test_a_collapsing_step_ends_with_an_error_not_a_hang(clamp):
    """The hard cap: friction regularised over 1e-9 m/s is all but discontinuous, so the steps
    collapse at the first velocity reversal; the doStep ends with Error and a message within a
    bounded number of steps per period (it used to allow 1e8 steps a call, minutes of work)."""
    r = clamp.run("cs", dict(F_c=5.0, v_eps=1e-9), stop=0.05, step=0.05, timeout=30)
    assert r.status == "error"
    assert "integrator: more than 1000000 steps in one period" in r.log_text()


# ---- defect 4: a serialized state resumes in a fresh process ----------------------------------

@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("when", ["instantiated", "initialized"])
def test_state_restored_in_a_fresh_process(clamp, tmp_path, interface, when):
    params = SWEEPS["cubic"]
    blob = tmp_path / "state.bin"
    whole = clamp.run(interface, params, stop=0.3, step=1e-3, me_step=1e-5, save_at=(0.15, blob))
    assert whole.status == "ok" and blob.stat().st_size > 0
    resumed = clamp.run(interface, params if when == "initialized" else {}, start=0.15, stop=0.3, step=1e-3,
                        me_step=1e-5, restore=blob, restore_when=when)
    assert resumed.status == "ok", resumed.log_text()
    tail = whole.t >= 0.15 - 1e-12
    assert len(resumed.t) == np.count_nonzero(tail)
    if interface == "cs":   # the same steps: the same bits
        assert np.array_equal(resumed.values["x"], whole.values["x"][tail])
    else:                   # the harness's own clock is rounded differently from 0.15 s
        assert rel_max(resumed.values["x"], whole.values["x"][tail]) < 1e-9


@pytest.mark.parametrize("when", ["instantiated", "initialized"])
def test_me_restored_without_event_iteration_keeps_latching_periods(clamp, tmp_path, when):
    """Issue 23: an importer that restores a serialized state and integrates on in Continuous-Time
    Mode (fmusim's --initial-fmu-state-file) learns no next event time; the FMU asks for event mode
    from the first completedIntegratorStep, so the drive-period latch goes on and x_amp follows the
    uninterrupted run (the first period after the restore is latched at its exact boundary)."""
    params = SWEEPS["cubic"]
    blob = tmp_path / "state.bin"
    kw = dict(step=1e-3, me_step=1e-5, outputs=("x", "x_amp"))
    whole = clamp.run("me", params, stop=0.3, save_at=(0.15, blob), **kw)
    assert whole.status == "ok" and blob.stat().st_size > 0
    resumed = clamp.run("me", params if when == "initialized" else {}, start=0.15, stop=0.3, restore=blob,
                        restore_when=when, event_after_restore=False, **kw)
    assert resumed.status == "ok", resumed.log_text()
    tail = whole.t >= 0.15 - 1e-12
    amp, ref = resumed.values["x_amp"], whole.values["x_amp"][tail]
    assert len(np.unique(amp)) == len(np.unique(ref)) > 15, "x_amp froze after the restore"  # ~20 periods
    assert rel_max(amp, ref) < 1e-8
    assert rel_max(resumed.values["x"], whole.values["x"][tail]) < 1e-8


def test_me_importer_that_steps_past_time_events(clamp):
    """An importer that ignores the announced time events: the FMU asks for event mode at the step
    that reaches or passes a drive-period boundary, latches there and announces a boundary ahead
    (never one in the past). The late latch (at most one 1e-5 s step into the next period of
    ~7.5 ms) moves x_amp by about that step over the period: under 1 %."""
    params = SWEEPS["cubic"]
    kw = dict(stop=0.3, step=1e-3, me_step=1e-5, outputs=("x_amp",))
    exact = clamp.run("me", params, **kw)
    sloppy = clamp.run("me", params, ignore_time_events=True, **kw)
    assert sloppy.status == "ok", sloppy.log_text()
    assert [e for e in sloppy.events if e[1] == "time"] == []
    late = sloppy.t >= 0.02
    assert np.all(sloppy.values["x_amp"][late] > 0)
    assert rel_max(sloppy.values["x_amp"][late], exact.values["x_amp"][late]) < 1e-2


def test_me_importer_that_steps_past_several_periods(clamp):
    """A 2500 Hz drive (0.4 ms periods) under 1 ms steps that ignore the time events: each step passes
    one to three boundaries. The FMU latches once, skips the boundaries already passed and says so;
    every next time event it announces lies ahead of the time it was announced at."""
    import re

    r = clamp.run("me", dict(spring=1, excitation=3, f_exc=2500.0), stop=0.02, step=1e-3, me_step=1e-3,
                  ignore_time_events=True, log=True, outputs=("x_amp",))
    assert r.status == "ok", r.log_text()
    found = [tuple(map(float, m.groups())) for m in
             (re.search(r"t = (\S+) s is \d+ drive period\(s\) past the announced time event (\S+) s", line)
              for line in r.logs) if m]
    assert len(found) >= 15
    for (t_prev, _), (_, announced) in zip(found, found[1:]):
        assert announced > t_prev
    assert np.all(np.isfinite(r.values["x_amp"]))


# ---- defect 5 and bad start values ------------------------------------------------------------

@pytest.mark.parametrize("interface", ["cs", "me"])
def test_start_values_of_the_states_are_used(clamp, interface):
    """x(0) = 1e-4 m, v(0) = 0, no excitation: the free decay of the damped oscillator."""
    m, k, c, x0 = 0.162, 1.129e5, 9.996, 1e-4
    r = clamp.run(interface, dict(excitation=1, x=x0, v=0.0), stop=0.02, step=1e-4, me_step=1e-6)
    assert r.status == "ok"
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta * zeta)
    t = r.t
    exact = x0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    assert r.values["x"][0] == x0
    assert rel_max(r.values["x"], exact) < 1e-7


@pytest.mark.parametrize("params, words", [
    (dict(x=math.nan), "x = nan is not a finite number"),
    (dict(v=math.inf), "v = inf is not a finite number"),
    (dict(m=0.0), "m = 0 is outside its range"),
    (dict(spring=4), "spring = 4 is not one of its values"),
    (dict(torque=20.0), "torque = 20 is outside its range"),
])
def test_bad_start_values_are_refused_with_a_message(clamp, params, words):
    r = clamp.run("cs", params, stop=0.01, step=1e-3)
    assert r.status == "error"
    assert words in r.log_text()


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("when", ["instantiated", "initialized"])
def test_casing_state_restored_in_a_fresh_process(casing_fmus, tmp_path, version, when):
    fmu = casing_fmus[version]
    blob = tmp_path / "casing.bin"
    whole = fmu.run("cs", {}, stop=1.0, step=1e-3, outputs=("a_casing",), save_at=(0.5, blob))
    resumed = fmu.run("cs", {}, start=0.5, stop=1.0, step=1e-3, outputs=("a_casing",), restore=blob,
                      restore_when=when)
    assert whole.status == "ok" and resumed.status == "ok", resumed.log_text()
    tail = whole.t >= 0.5 - 1e-12
    assert np.array_equal(resumed.values["a_casing"], whole.values["a_casing"][tail])
    assert np.max(np.abs(whole.values["a_casing"])) > 0.0


def test_clamp_simulate_passes_the_grazing_point(tmp_path):
    """`clamp simulate` (fmpy underneath) at the defect's parameters, in a subprocess with a
    timeout, so that a hang fails instead of blocking the suite."""
    import subprocess
    import sys

    out = tmp_path / "graze.csv"
    proc = subprocess.run([sys.executable, "-c", "import sys; from classifier.cli import main; sys.exit(main())",
                           "simulate", "--set", "spring=2", "--set", "excitation=4", "--stop-time", "20",
                           "--step", "0.05", "--outputs", "x", "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data[-1, 0] == pytest.approx(20.0) and np.all(np.isfinite(data[:, 1]))
