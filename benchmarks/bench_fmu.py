"""Benchmark of the ClampPipe FMU (issue 2). Run: ``python benchmarks/bench_fmu.py``.

Prints, in one run:
1. microseconds per doStep + getReal through fmpy for 1e5 steps of 1e-4 s, split into the
   time inside the FMU (a C harness calling the same binary, same loop) and fmpy's overhead;
   the C timings are medians of 5 runs, fmpy's of 3;
2. the C-side cost per simulated second of the 40 s rig sweep in one long doStep, and of the same
   sweep in doSteps of 1 ms (every communication point ends an integrator step, so that run takes
   more, shorter steps);
3. the error of each of those two runs against a reference (the FMU at tolerance 1e-13), taken
   from its own trajectory: the 1 ms run's x at its 40,000 communication points; the long doStep's
   at 400 points t_j = j * 0.1 s, each from a fresh one-doStep run to t_j (which takes the long
   run's steps and shortens only its last one to end on t_j);
4. the baseline: the same sweep with scipy's solve_ivp (RK45, its default, and DOP853) over a grid
   of rtol (half decades), asked for x at the same points as the FMU run it is compared with and
   its error taken there, and its time at exactly the FMU's error interpolated (log-log) along its
   work-precision front; the ratio is that time over the FMU run's C-side time.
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
N_ENDS = 400                      # sample points of the long doStep's trajectory
FMU_TOLS = (1e-6, 1e-8, 1e-10)
SCIPY_RTOLS = tuple(10.0 ** (-4.0 - 0.5 * j) for j in range(19))   # 1e-4 .. 1e-13, tried until bracketed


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


def harness_ends(exe, so, guid, tol: float) -> np.ndarray:
    """x at t_j = j T / N_ENDS along the one-doStep trajectory at tolerance ``tol``."""
    p = subprocess.run([str(exe), so, guid, "ends", str(SWEEP_T), str(tol), str(N_ENDS), *map(str, CLAMP.values())],
                       capture_output=True, text=True, check=True)
    return np.array([float(line) for line in p.stdout.split()])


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


def time_at_error(runs: list[tuple[float, float]], target: float) -> tuple[float, str]:
    """Time at error ``target`` on the work-precision front of ``runs`` [(seconds, error), ...]:
    log-log interpolation between the two front points that bracket it. The flag is "" when
    bracketed, "<" when even the cheapest run is more accurate (its time, an upper bound) and ">"
    when no run is accurate enough (the costliest run's time, a lower bound)."""
    front, best = [], np.inf
    for t, e in sorted(runs):
        if e < best:
            front.append((t, e))
            best = e
    for (ta, ea), (tb, eb) in zip(front, front[1:]):
        if ea > target >= eb:
            w = (np.log(target) - np.log(ea)) / (np.log(eb) - np.log(ea))
            return float(np.exp(np.log(ta) + w * (np.log(tb) - np.log(ta)))), ""
    if front[0][1] <= target:
        return front[0][0], "<"
    return front[-1][0], ">"


def scipy_work_precision(method: str, t_points, reference, scale, targets):
    """solve_ivp over SCIPY_RTOLS, loosest first, with x asked for only at ``t_points`` (DOP853's
    dense output costs three more right-hand sides in every step that holds an output point), until
    every target error is bracketed; returns [(seconds, error at t_points), ...]."""
    runs = []
    for rtol in SCIPY_RTOLS:
        seconds, x = scipy_sweep(rtol, method, t_points)
        runs.append((seconds, float(np.max(np.abs(x - reference)) / scale)))
        if min(r[1] for r in runs) <= min(targets):
            break
    return runs


def main():
    global CLAMP
    CLAMP = clamp_5nm()
    path = str(fmu_path(2))
    md = read_model_description(path)
    unzipdir = extract(path)
    so = str(Path(unzipdir) / "binaries" / "linux64" / "ClampPipe.so")
    t_eval = np.linspace(0.0, SWEEP_T, int(SWEEP_T / 1e-3) + 1)
    ends_index = np.rint(np.arange(1, N_ENDS + 1) * (SWEEP_T / N_ENDS) / 1e-3).astype(int)
    with tempfile.TemporaryDirectory() as tmp:
        exe = build_harness(Path(tmp))
        c_steps = harness(exe, so, md.guid, "steps", N_STEPS, H)
        py_steps = float(np.median([fmpy_loop(unzipdir, md) for _ in range(3)]))
        c_long = {tol: harness(exe, so, md.guid, "sweep", SWEEP_T, tol, *CLAMP.values()) for tol in FMU_TOLS}
        c_1ms = {tol: harness(exe, so, md.guid, "sweep", SWEEP_T, tol, *CLAMP.values(), t_eval[1])
                 for tol in FMU_TOLS}
        x_ends = {tol: harness_ends(exe, so, md.guid, tol) for tol in FMU_TOLS}
    reference = fmu_sampled(1e-13, t_eval)
    scale = np.max(np.abs(reference))
    err_1ms = {tol: float(np.max(np.abs(fmu_sampled(tol, t_eval) - reference)) / scale) for tol in FMU_TOLS}
    err_long = {tol: float(np.max(np.abs(x_ends[tol] - reference[ends_index])) / scale) for tol in FMU_TOLS}

    inside = 1e6 * c_steps / N_STEPS
    total = 1e6 * py_steps / N_STEPS
    print(f"doStep(1e-4 s) + getReal, {N_STEPS} steps")
    print(f"  through fmpy            {total:8.3f} us/step")
    print(f"  inside the FMU (C loop) {inside:8.3f} us/step")
    print(f"  fmpy overhead           {total - inside:8.3f} us/step   (FMU / overhead = {inside / (total - inside):.3f})")
    print(f"40 s rig sweep, 1 g, 110 -> 150 Hz at 1 Hz/s, 5 N m clamp (friction); error = max |x - x_ref| /"
          f" max |x_ref|, x_ref the FMU at tolerance 1e-13")
    t_ends = t_eval[ends_index]
    scipy = {(label, method): scipy_work_precision(method, t_pts, ref_pts, scale, list(err.values()))
             for label, t_pts, ref_pts, err in (("one doStep", t_ends, reference[ends_index], err_long),
                                                ("1 ms doSteps", t_eval, reference, err_1ms))
             for method in ("RK45", "DOP853")}
    print(f"  {'run':>14s} {'FMU tol':>8s} {'error':>8s} {'C ms/s':>8s} | {'RK45 ms/s':>10s} {'ratio':>7s} |"
          f" {'DOP853 ms/s':>11s} {'ratio':>7s}")
    for label, c_time, err in (("one doStep", c_long, err_long), ("1 ms doSteps", c_1ms, err_1ms)):
        for tol in FMU_TOLS:
            c_ms = 1e3 * c_time[tol] / SWEEP_T
            cells = []
            for method in ("RK45", "DOP853"):
                seconds, flag = time_at_error(scipy[(label, method)], err[tol])
                cells.append(f"{flag:>1s}{1e3 * seconds / SWEEP_T:9.1f} {seconds / c_time[tol]:6.0f}x")
            print(f"  {label:>14s} {tol:8.0e} {err[tol]:8.1e} {c_ms:8.3f} | {cells[0]} | {cells[1]:>19s}")
    print("ratio = solve_ivp's time at the FMU run's error (interpolated on its work-precision front, errors at"
          " the same points) / the FMU run's C-side time. A flag < or > marks a time outside scipy's runs.")
    for (label, method), runs in scipy.items():
        print(f"  solve_ivp {method}, x at the points of the {label} run: " + ", ".join(
            f"rtol {rtol:.0e} {1e3 * t / SWEEP_T:.0f} ms/s err {e:.1e}" for rtol, (t, e) in zip(SCIPY_RTOLS, runs)))


if __name__ == "__main__":
    main()
