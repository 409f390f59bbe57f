"""Benchmark of the ClampPipe FMU (issue 2). Run: ``python benchmarks/bench_fmu.py``.

Prints, in one run:
1. microseconds per doStep + getReal through fmpy for 1e5 steps of 1e-4 s, split into the
   time inside the FMU (a C harness calling the same binary, same loop) and fmpy's overhead;
2. the C-side cost per simulated second of the 40 s rig sweep (one long doStep);
3. the same sweep with scipy's solve_ivp at equal accuracy, as a ratio (the baseline).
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


def harness(exe, so, guid, *args) -> tuple[float, str]:
    p = subprocess.run([str(exe), so, guid, *map(str, args)], capture_output=True, text=True, check=True)
    return float(p.stdout.strip()), p.stderr.strip()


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


def scipy_sweep(rtol: float) -> tuple[float, float]:
    """The 1 g up-sweep with the default linear clamp (Table 2), as a researcher would script it."""
    m, k, c, A = 0.162, 1.129e5, 9.996, 9.8

    def rhs(t, y):
        theta = 2 * np.pi * (110.0 * t + 0.5 * t * t)
        return [y[1], (-c * y[1] - k * y[0]) / m - A * np.sin(theta)]

    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, SWEEP_T), [0.0, 0.0], method="DOP853", rtol=rtol, atol=rtol * 1e-6)
    return time.perf_counter() - t0, float(sol.y[0, -1])


def main():
    path = str(fmu_path(2))
    md = read_model_description(path)
    unzipdir = extract(path)
    so = str(Path(unzipdir) / "binaries" / "linux64" / "ClampPipe.so")
    with tempfile.TemporaryDirectory() as tmp:
        exe = build_harness(Path(tmp))
        c_steps, _ = harness(exe, so, md.guid, "steps", N_STEPS, H)
        py_steps = fmpy_loop(unzipdir, md)
        c_sweep, x_c = harness(exe, so, md.guid, "sweep", SWEEP_T, 1e-8)
        c_sweep_ref, x_ref = harness(exe, so, md.guid, "sweep", SWEEP_T, 1e-12)
    x_c = float(x_c.split("=")[1])
    x_ref = float(x_ref.split("=")[1])
    fmu_err = abs(x_c - x_ref)
    # scipy at the same accuracy: tighten until its end-point error is no worse than the FMU's
    for rtol in (1e-8, 1e-9, 1e-10, 1e-11):
        sp_time, x_sp = scipy_sweep(rtol)
        if abs(x_sp - x_ref) <= max(fmu_err, 1e-15) * 1.5:
            break
    inside = 1e6 * c_steps / N_STEPS
    total = 1e6 * py_steps / N_STEPS
    print(f"doStep(1e-4 s) + getReal, {N_STEPS} steps")
    print(f"  through fmpy            {total:8.3f} us/step")
    print(f"  inside the FMU (C loop) {inside:8.3f} us/step")
    print(f"  fmpy overhead           {total - inside:8.3f} us/step   (FMU / overhead = {inside / (total - inside):.3f})")
    print(f"40 s rig sweep, one doStep (rtol 1e-8; end-point error vs rtol 1e-12: {fmu_err:.2e} m)")
    print(f"  C side                  {1e3 * c_sweep / SWEEP_T:8.3f} ms per simulated second")
    print(f"  scipy solve_ivp DOP853  {1e3 * sp_time / SWEEP_T:8.3f} ms per simulated second (rtol {rtol:g},"
          f" end-point error {abs(x_sp - x_ref):.2e} m)")
    print(f"  ratio scipy / FMU       {sp_time / c_sweep:8.0f} x")


if __name__ == "__main__":
    main()
