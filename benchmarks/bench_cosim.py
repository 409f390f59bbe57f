"""Benchmark of the co-simulation (issue 7). Run: ``python benchmarks/bench_cosim.py [--t-end 2]``.

Times, in one process, the coupled EngineCasing + ClampPipe run-up (5 N m, the 1x order
sweeping 125 -> 145 Hz at 20 Hz/s) three ways at their documented defaults, each against the
monolithic scipy reference as the baseline:

1. the fmpy master, 1e-4 s average hold (FMI 2 and FMI 3);
2. the container FMU, 1e-5 s, simulated by fmpy (building it is timed apart);
3. the reference, solve_ivp DOP853 rtol 1e-10 (the baseline).

Prints wall times, the speed-up over the reference and the agreement with it.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from classifier.cosim.container import build_container, simulate_container  # noqa: E402
from classifier.cosim.master import CoSimMaster, relative_error  # noqa: E402
from classifier.cosim.reference import ReferenceSolution, clamp_coefficients  # noqa: E402
from classifier.cosim.studies import CONTAINER_STEP, DEFAULT_STEP  # noqa: E402
from classifier.fmu import casing_fmu_path, fmu_path  # noqa: E402

TORQUE = 5.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated time (s)")
    args = ap.parse_args()
    t_end = args.t_end
    casing = {"f_shaft_start": 125.0, "f_shaft_stop": 125.0 + 20.0 * t_end, "run_up_rate": 20.0,
              "run_up_start": 0.0}
    fmus = {v: (fmu_path(v), casing_fmu_path(v)) for v in (2, 3)}   # built before any timing

    t0 = time.perf_counter()
    ref = ReferenceSolution(clamp_coefficients(TORQUE), casing, 0.0, t_end)
    wall_ref = time.perf_counter() - t0
    print(f"reference solve_ivp DOP853: {wall_ref:.2f} s for {t_end:g} s simulated "
          f"({ref.n_rhs} right-hand sides)")

    rows = []
    for v, (clamp, cas) in fmus.items():
        t0 = time.perf_counter()
        r = CoSimMaster(clamp, cas, torque=TORQUE, casing_start=casing).run_fixed(t_end, DEFAULT_STEP)
        wall = time.perf_counter() - t0
        rows.append((f"fmpy master FMI {v}, {DEFAULT_STEP:g} s", wall, relative_error(r.values["x"], ref(r.time)["x"])))

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        fmu = build_container(tmp, fmus[2][0], fmus[2][1], torque=TORQUE, step=CONTAINER_STEP, casing_start=casing)
        wall_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = simulate_container(fmu, t_end, output_interval=DEFAULT_STEP)
        wall = time.perf_counter() - t0
        rows.append((f"container FMU FMI 2, {CONTAINER_STEP:g} s", wall, relative_error(res["x"], ref(res["time"])["x"])))

    print(f"{'run':34s} {'wall (s)':>9s} {'faster than reference':>22s} {'error vs reference':>19s}")
    for name, wall, err in rows:
        print(f"{name:34s} {wall:9.3f} {wall_ref / wall:21.1f}x {err:19.2e}")
    print(f"(building the container took {wall_build:.2f} s, not counted)")


if __name__ == "__main__":
    main()
