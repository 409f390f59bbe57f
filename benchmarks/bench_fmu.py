"""Benchmark of the ClampPipe FMU (issue 2). Run: ``python benchmarks/bench_fmu.py``.

Prints, in one run:
1. microseconds per doStep + getReal through fmpy for 1e5 steps of 1e-4 s, split into the
   time inside the FMU (a C harness calling the same binary, same loop) and fmpy's overhead;
   the C timings are medians of 5 runs, fmpy's of 3;
2. the C-side cost per simulated second of the 40 s rig sweep (one long doStep), and of the
   same sweep in doSteps of 1 ms, the run whose error is measured (every communication point
   ends an integrator step, so that run takes more, shorter steps than the one long doStep);
3. the same sweep with scipy's solve_ivp at equal accuracy (x sampled at the same 1 ms points
   from its dense output), as a ratio (the baseline) against the FMU run in 1 ms doSteps: time
   and error of one and the same run on each side.
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from classifier.fmu import fmu_path  # noqa: E402

HERE = Path(__file__).parent
N_STEPS, H = 100_000, 1e-4
SWEEP_T = 40.0


def build_harness(tmp: Path) -> Path:
    exe = tmp / "fmu_harness"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-O2", "-std=c99", "-I", str(headers), str(HERE / "fmu_harness.c"), "-o", str(exe), "-ldl"],
                   check=True)
    return exe


def harness(exe, so, guid, *args, repeat: int = 5) -> float:
    """Seconds of the harness's timed part: the median of ``repeat`` runs, since one run of 10-70 ms
    on a shared machine is now and then slowed several-fold by the other jobs."""
    times = []
    for _ in range(repeat):
        p = subprocess.run([str(exe), so, guid, *map(str, args)], capture_output=True, text=True, check=True)
        times.append(float(p.stdout.strip()))
    return float(np.median(times))


def fmpy_loop(unzipdir, md) -> float:
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="ClampPipe", instanceName="b")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    vr = [30]
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(N_STEPS):
        s.doStep(t, H)
        t += H
        s.getReal(vr)
    dt = time.perf_counter() - t0
    s.terminate()
    s.freeInstance()
    return dt


CLAMP = None  # the calibrated 5 N m clamp, filled in main()


def clamp_5nm() -> dict:
    from classifier.physics.clamp_law import clamp_parameters

    p = clamp_parameters(5.0)
    return {name: float(p[name]) for name in ("m", "k", "c", "b", "F_c", "v_eps")}


def scipy_sweep(rtol: float, method: str, t_eval) -> tuple[float, np.ndarray]:
    """The 1 g up-sweep of the 5 N m clamp, as a researcher would script it with solve_ivp."""
    p = CLAMP
    m, k, c, b, Fc, ve, A = p["m"], p["k"], p["c"], p["b"], p["F_c"], p["v_eps"], 9.8

    def rhs(t, y):
        theta = 2 * np.pi * (110.0 * t + 0.5 * t * t)
        x, v = y
        return [v, -(c * v + k * x + b * x ** 3 + Fc * np.tanh(v / ve)) / m - A * np.sin(theta)]

    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, SWEEP_T), [0.0, 0.0], method=method, rtol=rtol, atol=rtol * 1e-6, t_eval=t_eval)
    return time.perf_counter() - t0, sol.y[0]


def fmu_sampled(tolerance: float, t_eval) -> np.ndarray:
    from classifier.fmu import ClampPipe

    params = dict(CLAMP, spring=1, excitation=4, amp_g=1.0, g_n=9.8, f_start=110.0, f_stop=150.0, sweep_rate=1.0)
    with ClampPipe(2) as fmu:
        r = fmu.run(params, stop_time=SWEEP_T, output_interval=t_eval[1] - t_eval[0], outputs=["x"],
                    tolerance=tolerance)
    return r.values["x"]


def main():
    global CLAMP
    CLAMP = clamp_5nm()
    path = str(fmu_path(2))
    md = read_model_description(path)
    unzipdir = extract(path)
    so = str(Path(unzipdir) / "binaries" / "linux64" / "ClampPipe.so")
    t_eval = np.linspace(0.0, SWEEP_T, int(SWEEP_T / 1e-3) + 1)
    fmu_tols = (1e-6, 1e-8, 1e-10)
    with tempfile.TemporaryDirectory() as tmp:
        exe = build_harness(Path(tmp))
        c_steps = harness(exe, so, md.guid, "steps", N_STEPS, H)
        py_steps = float(np.median([fmpy_loop(unzipdir, md) for _ in range(3)]))
        c_sweep = {tol: harness(exe, so, md.guid, "sweep", SWEEP_T, tol, *CLAMP.values()) for tol in fmu_tols}
        c_sampled = {tol: harness(exe, so, md.guid, "sweep", SWEEP_T, tol, *CLAMP.values(), t_eval[1])
                     for tol in fmu_tols}
    reference = fmu_sampled(1e-13, t_eval)
    scale = np.max(np.abs(reference))
    inside = 1e6 * c_steps / N_STEPS
    total = 1e6 * py_steps / N_STEPS
    print(f"doStep(1e-4 s) + getReal, {N_STEPS} steps")
    print(f"  through fmpy            {total:8.3f} us/step")
    print(f"  inside the FMU (C loop) {inside:8.3f} us/step")
    print(f"  fmpy overhead           {total - inside:8.3f} us/step   (FMU / overhead = {inside / (total - inside):.3f})")
    print(f"40 s rig sweep, 1 g, 5 N m clamp (friction), one doStep; error = max |x - x_ref| / max |x_ref| over the"
          f" sweep, x_ref at tolerance 1e-13")
    print(f"  {'FMU tol':>8s} {'error':>8s} {'C ms/s':>8s} {'(1 ms)':>8s} | {'method':6s} {'rtol':>6s} {'error':>8s}"
          f" {'ms/s':>8s} {'ratio':>7s}")
    scipy_runs = {}
    for tol in fmu_tols:
        fmu_err = np.max(np.abs(fmu_sampled(tol, t_eval) - reference)) / scale
        c_ms = 1e3 * c_sweep[tol] / SWEEP_T
        c_ms_sampled = 1e3 * c_sampled[tol] / SWEEP_T
        for method in ("RK45", "DOP853"):
            for rtol in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
                if (method, rtol) not in scipy_runs:
                    sp_time, x_sp = scipy_sweep(rtol, method, t_eval)
                    scipy_runs[(method, rtol)] = (sp_time, np.max(np.abs(x_sp - reference)) / scale)
                sp_time, sp_err = scipy_runs[(method, rtol)]
                if sp_err <= fmu_err:
                    break
            print(f"  {tol:8.0e} {fmu_err:8.1e} {c_ms:8.3f} {c_ms_sampled:8.3f} | {method:6s} {rtol:6.0e} {sp_err:8.1e} "
                  f"{1e3 * sp_time / SWEEP_T:8.2f} {sp_time / c_sampled[tol]:6.0f}x")
    print("ratio = scipy time / FMU C-side time of the run in 1 ms doSteps (the (1 ms) column), whose x the FMU's"
          " error is taken from; scipy at the loosest rtol that is at least as accurate. C ms/s: the same sweep in"
          " one long doStep (no error measured: only its end point is seen)")


if __name__ == "__main__":
    main()
