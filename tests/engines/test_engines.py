"""The ClampPipe FMU in two co-simulation engines from PyPI: Ecos (ecospy) and OSP libcosim (libcosimpy).

Reference: fmpy on the same communication grid. The engines call the same binary with the same
step sizes; what differs is how they count time (Ecos adds h to a double, libcosim counts integer
nanoseconds, fmpy multiplies), so the communication points differ by rounding (Ecos: up to 1.7e-14 s
after 3000 steps). That moves the drive phase by ~1e-11 rad and may change the adaptive
integrator's step sequence inside a doStep, whose effect is bounded by its relative tolerance
(1e-9): the agreement asked is 1e-9 of the peak (measured: libcosim 5e-14 to 2.4e-12, Ecos 2e-13
to 1.4e-11, the largest on the 3000-step harmonic run where its clock is furthest off). The clearance spring under a sweep is sensitive to
perturbations (tests/importer: two tolerances part by 1e-6 at 0.1 s), so there the window is 0.1 s.

libcosim is FMI 2 Co-Simulation only: it is never given an FMI 3 FMU (libcosimpy segfaults then),
and it runs in a subprocess (libcosim_worker.py).
"""
import math

import numpy as np
import pytest
from fmpy import read_model_description

from classifier.fmu import ClampPipe

from .engines import ecos_run, ecos_variable_types, libcosim_run

HARMONIC = dict(spring=1, excitation=3)
SWEEPS = {
    1: dict(spring=1, b=-1e10, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
    2: dict(spring=2, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
    3: dict(spring=3, torque=1.0, excitation=4, f_start=125.0, f_stop=140.0, sweep_rate=20.0),
}
WINDOW = {1: 0.3, 2: 0.1, 3: 0.3}
ESCAPE = dict(spring=1, k=7.947e4, b=-1.736e11, excitation=3, F0=6.378, f_exc=95.0)  # Eq. 33 (-)
AGREE = 1e-9          # of the peak: see the module docstring


def fmpy_run(version, path, params, stop, step, outputs=("x",)):
    with ClampPipe(version, str(path)) as fmu:
        return fmu.run(params, stop_time=stop, output_interval=step, outputs=list(outputs))


def rel_max(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def on_grid(ref, r, name, step):
    """fmpy's ``name`` at the engine's communication points (libcosim's start at the first step)."""
    idx = np.rint(r.t / step).astype(int)
    assert np.max(np.abs(ref.time[idx] - r.t)) < 1e-13 * max(1.0, r.t[-1])     # the same grid, to rounding
    return ref.values[name][idx]


def engines_for(version):
    return ["ecos", "libcosim"] if version == 2 else ["ecos"]


def run(engine, path, params, **kw):
    return (ecos_run if engine == "ecos" else libcosim_run)(path, params, **kw)


def parameter_names(path):
    return [v.name for v in read_model_description(str(path)).modelVariables if v.causality == "parameter"]


# ---- every parameter settable (issue 23: spring and excitation were Enumerations) -------------

def test_selectors_are_integers_with_ranges(clamp_fmu, version):
    """No engine needed: every parameter has a type both engines set (libcosim ignores FMI 2
    Enumerations, Ecos skips FMI 3 ones), and the integer ones carry the range the FMU checks."""
    md = read_model_description(str(clamp_fmu[version]))
    params = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    assert {v.type for v in params.values()} <= {"Real", "Float64", "Integer", "Int64"}
    expect = {"spring": ("1", "3", "1", "3 calibrated clamp law"), "excitation": ("1", "4", "3", "4 base sine sweep")}
    for name, (lo, hi, start, meaning) in expect.items():
        v = params[name]
        assert v.type == ("Integer" if version == 2 else "Int64"), name
        assert (str(v.min), str(v.max), str(v.start)) == (lo, hi, start), name
        assert meaning in v.description, name           # the enumeration's meaning kept


def test_ecos_lists_every_parameter_with_a_settable_type(ecospy, clamp_fmu, version):
    names = parameter_names(clamp_fmu[version])
    types = ecos_variable_types(clamp_fmu[version], names)
    assert sorted(types) == sorted(names), f"Ecos skipped {sorted(set(names) - set(types))}"
    assert types["spring"] == types["excitation"] == "integer"


def test_libcosim_lists_every_parameter_with_a_settable_type(libcosimpy, clamp_fmu):
    names = parameter_names(clamp_fmu[2])
    r = libcosim_run(clamp_fmu[2], {}, stop=1e-3, step=1e-3)
    assert sorted(set(names) - set(r.variables)) == [], "libcosim ignored some parameters"
    assert r.variables["spring"] == r.variables["excitation"] == "INTEGER"


@pytest.mark.parametrize("engine", ["ecos", "libcosim"])
def test_spring_3_set_in_the_engine_changes_the_response(ecospy, libcosimpy, clamp_fmu, engine):
    """The calibrated clamp law at 1 N m is much softer than the default cubic (Table 2 k): the
    engine's result must move with spring = 3 and be fmpy's with spring = 3."""
    law = dict(spring=3, torque=1.0)
    kw = dict(stop=0.05, step=1e-3, outputs=("x", "k_eff"))
    cubic = run(engine, clamp_fmu[2], {}, **kw)
    clamp = run(engine, clamp_fmu[2], law, **kw)
    ref = fmpy_run(2, clamp_fmu[2], law, 0.05, 1e-3, ("x", "k_eff"))
    assert cubic.values["k_eff"][-1] == pytest.approx(112900.0)
    assert clamp.values["k_eff"][-1] == pytest.approx(ref.values["k_eff"][-1], rel=1e-15)
    assert rel_max(clamp.values["x"], cubic.values["x"]) > 0.1
    assert rel_max(clamp.values["x"], on_grid(ref, clamp, "x", 1e-3)) < AGREE


# ---- the runs, against fmpy on the same grid ---------------------------------------------------

def test_harmonic_force_in_each_engine(ecospy, libcosimpy, clamp_fmu, version):
    ref = fmpy_run(version, clamp_fmu[version], HARMONIC, 0.3, 1e-4, ("x", "a_abs"))
    w = 2 * math.pi * 136.0                  # the receptance amplitude (closed form)
    amp = 6.378 / abs(1.129e5 - 0.162 * w * w + 1j * 9.996 * w)
    for engine in engines_for(version):
        r = run(engine, clamp_fmu[version], HARMONIC, stop=0.3, step=1e-4, outputs=("x", "a_abs"))
        assert r.ok and r.t[-1] == pytest.approx(0.3), engine
        for name in ("x", "a_abs"):
            assert rel_max(r.values[name], on_grid(ref, r, name, 1e-4)) < AGREE, (engine, name)
        assert np.max(np.abs(r.values["x"][r.t > 0.25])) == pytest.approx(amp, rel=2e-3), engine


@pytest.mark.parametrize("spring", [1, 2, 3])
def test_sweep_with_each_spring_law_in_each_engine(ecospy, libcosimpy, clamp_fmu, version, spring):
    params, stop = SWEEPS[spring], WINDOW[spring]
    ref = fmpy_run(version, clamp_fmu[version], params, stop, 1e-3, ("x", "transmissibility"))
    assert np.max(np.abs(ref.values["x"])) > 1e-5          # the pipe really moves
    for engine in engines_for(version):
        r = run(engine, clamp_fmu[version], params, stop=stop, step=1e-3, outputs=("x", "transmissibility"))
        assert r.ok, (engine, r.message)
        assert r.t[-1] == pytest.approx(stop), engine
        for name in ("x", "transmissibility"):
            assert rel_max(r.values[name], on_grid(ref, r, name, 1e-3)) < AGREE, (engine, name)


def test_grazing_sweep_in_each_engine(ecospy, libcosimpy, clamp_fmu):
    """spring 2, the rig sweep at 2 g: near 17.87 s the response grazes the dead-zone edge (the
    doStep that used to hang). Both engines pass it and end where fmpy does."""
    params = dict(spring=2, excitation=4)
    ref = fmpy_run(2, clamp_fmu[2], params, 19.0, 1e-2, ("x", "f_drive"))
    for engine in ("ecos", "libcosim"):
        r = run(engine, clamp_fmu[2], params, stop=19.0, step=1e-2, outputs=("x", "f_drive"))
        assert r.ok and r.t[-1] == pytest.approx(19.0), engine
        assert r.values["f_drive"][-1] == pytest.approx(129.0, rel=1e-12), engine     # 110 Hz + 19 s x 1 Hz/s
        assert np.all(np.isfinite(r.values["x"])), engine
        early = r.t < 1.0                                   # before the sensitive contact history
        assert rel_max(r.values["x"][early], on_grid(ref, r, "x", 1e-2)[early]) < AGREE, engine


# ---- the escape: what each engine does with Discard --------------------------------------------

def test_escape_in_ecos_keeps_stepping(ecospy, clamp_fmu, version):
    """Ecos ignores the Discard (and the Errors of the doSteps after it): its clock runs to the
    stop time. The FMU holds: `escaped` turns true at the step fmpy stops at, and x stays where
    the escape was found (every later doStep is refused)."""
    barrier = math.sqrt(7.947e4 / 1.736e11)
    ref = fmpy_run(version, clamp_fmu[version], ESCAPE, 0.2, 1e-3)
    assert ref.status == "escape"
    r = ecos_run(clamp_fmu[version], ESCAPE, stop=0.2, step=1e-3, booleans=("escaped",))
    assert r.t[-1] == pytest.approx(0.2)                     # the engine went on
    first = int(np.argmax(r.values["escaped"] > 0))
    assert first > 0 and r.t[first] == pytest.approx(ref.time[-1] + 1e-3)
    assert np.all(r.values["x"][first:] == r.values["x"][first])
    assert barrier < abs(r.values["x"][first]) < 1.1 * barrier
    assert rel_max(r.values["x"][:first], ref.values["x"][:first]) < AGREE


def test_escape_in_libcosim_stops_the_execution(libcosimpy, clamp_fmu):
    """libcosim treats the Discard as a failed step: step() returns false with "Step not
    complete"; the last communication point it reports is the one before the escape."""
    ref = fmpy_run(2, clamp_fmu[2], ESCAPE, 0.2, 1e-3)
    r = libcosim_run(clamp_fmu[2], ESCAPE, stop=0.2, step=1e-3, booleans=("escaped",))
    assert not r.ok and "Step not complete" in r.message
    assert r.t[-1] == pytest.approx(ref.time[-1]) and np.all(r.values["escaped"] == 0)
    assert rel_max(r.values["x"], on_grid(ref, r, "x", 1e-3)) < AGREE


# ---- starts set before initialization, and a restart -------------------------------------------

@pytest.mark.parametrize("engine", ["ecos", "libcosim"])
def test_state_start_values_set_before_initialization(ecospy, libcosimpy, clamp_fmu, engine):
    """x(0) = 1e-4 m, v(0) = 0, no drive (force input held at 0): the damped free decay."""
    m, k, c, x0 = 0.162, 1.129e5, 9.996, 1e-4
    r = run(engine, clamp_fmu[2], dict(excitation=1, x=x0, v=0.0), stop=0.02, step=1e-4)
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta * zeta)
    exact = x0 * np.exp(-zeta * wn * r.t) * (np.cos(wd * r.t) + zeta * wn / wd * np.sin(wd * r.t))
    assert r.ok and rel_max(r.values["x"], exact) < 1e-7
    if engine == "ecos":                    # libcosim shows nothing before its first step
        assert r.values["x"][0] == x0


def test_ecos_reset_repeats_the_run(ecospy, clamp_fmu, version):
    """Neither engine saves or restores an FMU state (no such call in ecospy 0.7 or libcosimpy
    0.0.6, nor in their C libraries' exports); Ecos's reset must give the first run's numbers again."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("err")
    params = {f"pipe::{k}": v for k, v in SWEEPS[3].items()}
    with EcosSimulationStructure() as ss:
        ss.add_model("pipe", str(clamp_fmu[version]))
        ss.add_parameter_set("start", params)
        with EcosSimulation(structure=ss, step_size=1e-3) as sim:
            runs = []
            for _ in range(2):
                assert sim.init(parameter_set="start")
                sim.step(100)
                runs.append((sim.get_time(), sim.get_real("pipe::x"), sim.get_real("pipe::x_amp")))
                sim.reset()
            sim.terminate()
    assert runs[0] == runs[1] and runs[0][0] == pytest.approx(0.1) and runs[0][2] > 0
