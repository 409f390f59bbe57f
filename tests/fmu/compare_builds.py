"""Compare the outputs of two builds of the FMUs bit for bit (a refactoring of fmu_src/ must not move
a single bit): every output of ClampPipe and EngineCasing, FMI 2 and FMI 3, Co-Simulation and Model
Exchange (fmpy's CVode), on the harmonic force, the base sweep (read past its end), a grazing clearance
contact, each spring law, the base-acceleration input, and an FMU state saved, serialized, restored
and run on.

    python tests/fmu/compare_builds.py OLD_FMU_DIR NEW_FMU_DIR

OLD_FMU_DIR, NEW_FMU_DIR: folders with ClampPipe-fmi{2,3}.fmu and EngineCasing-fmi{2,3}.fmu (e.g. built
with ``cmake -S fmu_src -B B -DCLAMP_FMU_OUT=DIR`` from each tree). Prints one line per case and exits 1
if any output differs. Not a test (it needs two builds); a tool for the one who changes the C.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

CLAMP_OUT = ["x", "v", "a_abs", "F_support", "f_drive", "a_base", "x_amp", "a_abs_amp", "F_support_amp",
             "transmissibility", "phase", "escaped"]
CASING_OUT = ["a_casing", "a_1x", "a_2x", "a_noise", "f_shaft", "theta_shaft"]

#: name -> (start values, stop time s, output interval s)
CLAMP_CASES = {
    "harmonic cubic": (dict(spring=1, excitation=3, f_exc=136.0), 0.3, 1e-3),
    "harmonic clearance": (dict(spring=2, excitation=3, k=1.129e5, gap=7.6e-5), 0.3, 1e-3),
    "harmonic clamp law": (dict(spring=3, excitation=3, torque=5.0), 0.3, 1e-3),
    "grazing clearance": (dict(spring=2, excitation=3, k=1.129e5, gap=2.0e-4, F0=2.5, f_exc=120.0), 0.3, 1e-3),
    "softening cubic": (dict(spring=1, excitation=3, b=-5e9, F0=9.0, f_exc=128.0), 0.3, 1e-3),
    "sweep cubic past its end": (dict(spring=1, excitation=4, f_start=120.0, f_stop=140.0, sweep_rate=200.0), 0.2,
                                 5e-4),
    "sweep clearance down": (dict(spring=2, excitation=4, gap=7.6e-5, f_start=150.0, f_stop=120.0,
                                  sweep_rate=300.0), 0.2, 5e-4),
    "sweep clamp law, friction": (dict(spring=3, excitation=4, torque=1.0, f_start=125.0, f_stop=145.0,
                                       sweep_rate=400.0), 0.1, 5e-4),
    "friction cubic": (dict(spring=1, excitation=3, F_c=0.5, v_eps=1e-3), 0.2, 1e-3),
}
CASING_CASES = {
    "run-up with noise": (dict(noise_rms=2.0, noise_components=40), 1.0, 1e-3),
    "run-down": (dict(f_shaft_start=150.0, f_shaft_stop=100.0, run_up_rate=50.0), 1.0, 1e-3),
}


def simulate(path: Path, fmi_type: str, start: dict, stop: float, dt: float, outputs: list[str], **kw):
    return simulate_fmu(str(path), fmi_type=fmi_type, start_values=start, stop_time=stop, output_interval=dt,
                        output=outputs, **kw)


def base_input(stop: float):
    t = np.linspace(0.0, stop, 401)
    signal = np.zeros(t.size, dtype=[("time", float), ("a_base_in", float)])
    signal["time"], signal["a_base_in"] = t, 20.0 * np.sin(2 * np.pi * 130.0 * t)
    return signal


def state_round_trip(path: Path, fmi: int) -> np.ndarray:
    """CS: run to 0.05 s, get + serialize the state, run to 0.1 s; deserialize + set, run to 0.1 s again:
    both ends' outputs, and the serialized bytes' length."""
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(str(path))
    cls = FMU2Slave if fmi == 2 else FMU3Slave
    fmu = cls(modelIdentifier=md.coSimulation.modelIdentifier, unzipDirectory=unzip, guid=md.guid)
    fmu.instantiate()
    if fmi == 2:
        fmu.setupExperiment(startTime=0.0)
        fmu.setInteger([vr["spring"], vr["excitation"]], [2, 4])
        fmu.setReal([vr["gap"], vr["f_start"], vr["f_stop"], vr["sweep_rate"]], [7.6e-5, 125.0, 145.0, 200.0])
        get = fmu.getReal
    else:
        fmu.setInt64([vr["spring"], vr["excitation"]], [2, 4])
        fmu.setFloat64([vr["gap"], vr["f_start"], vr["f_stop"], vr["sweep_rate"]], [7.6e-5, 125.0, 145.0, 200.0])
        get = fmu.getFloat64
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    out = [vr[n] for n in CLAMP_OUT if n != "escaped"]
    t, h = 0.0, 1e-3
    while t < 0.05 - 1e-12:
        fmu.doStep(t, h); t += h
    names = ("getFMUstate", "serializeFMUstate", "deSerializeFMUstate", "setFMUstate", "freeFMUstate") if fmi == 2 \
        else ("getFMUState", "serializeFMUState", "deserializeFMUState", "setFMUState", "freeFMUState")
    get_state, serialize, deserialize, set_state, free_state = (getattr(fmu, n) for n in names)
    state = get_state()
    blob = serialize(state)
    t_saved = t
    while t < 0.1 - 1e-12:
        fmu.doStep(t, h); t += h
    first = np.array(get(out))
    restored = deserialize(blob)
    set_state(restored)
    t = t_saved
    while t < 0.1 - 1e-12:
        fmu.doStep(t, h); t += h
    second = np.array(get(out))
    free_state(state); free_state(restored)
    fmu.terminate(); fmu.freeInstance()
    return np.concatenate([first, second, [len(blob)]])


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def main(old: Path, new: Path) -> int:
    bad = 0
    for fmi in (2, 3):
        runs = []
        for name, (start, stop, dt) in CLAMP_CASES.items():
            for kind in ("CoSimulation", "ModelExchange"):
                runs.append((f"ClampPipe FMI {fmi} {kind} {name}", "ClampPipe", kind, start, stop, dt, CLAMP_OUT, {}))
        runs.append((f"ClampPipe FMI {fmi} CoSimulation base input", "ClampPipe", "CoSimulation",
                     dict(spring=1, excitation=2), 0.2, 5e-4, CLAMP_OUT, dict(input=base_input(0.2))))
        for name, (start, stop, dt) in CASING_CASES.items():
            for kind in ("CoSimulation", "ModelExchange"):
                runs.append((f"EngineCasing FMI {fmi} {kind} {name}", "EngineCasing", kind, start, stop, dt,
                             CASING_OUT, {}))
        for label, model, kind, start, stop, dt, outputs, kw in runs:
            a = simulate(old / f"{model}-fmi{fmi}.fmu", kind, start, stop, dt, outputs, **kw)
            b = simulate(new / f"{model}-fmi{fmi}.fmu", kind, start, stop, dt, outputs, **kw)
            ok = same(a, b)
            bad += not ok
            print(f"{'same' if ok else 'DIFFERENT':9s} {label} ({len(a)} rows)")
        a = state_round_trip(old / f"ClampPipe-fmi{fmi}.fmu", fmi)
        b = state_round_trip(new / f"ClampPipe-fmi{fmi}.fmu", fmi)
        ok = same(a, b) and same(a[:a.size // 2], a[a.size // 2:-1])
        bad += not ok
        print(f"{'same' if ok else 'DIFFERENT':9s} ClampPipe FMI {fmi} CoSimulation state saved, serialized, restored")
    print(f"{bad} case(s) differ")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2])))
