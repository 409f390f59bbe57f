"""The coupled system as one container FMU (fmucontainer), simulated by fmpy.

    python examples/cosim_container.py [--out out/cosim/container] [--fmi 2] [--step 1e-5]

Builds ClampOnCasing.fmu holding EngineCasing and ClampPipe (the JSON description is
written beside it; `fmucontainer -container ClampOnCasing.json` rebuilds it), simulates it
with fmpy.simulate_fmu like any FMU and compares it with the monolithic reference.
"""
import argparse

import numpy as np

from classifier.cosim.container import build_container, simulate_container
from classifier.cosim.master import relative_error
from classifier.cosim.reference import clamp_coefficients, solve_reference
from classifier.cosim.studies import CONTAINER_STEP, CONVERGENCE_CASING
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/cosim/container", help="folder for the container and its description")
    ap.add_argument("--fmi", type=int, choices=(2, 3), default=2, help="FMI version of the FMUs and the container")
    ap.add_argument("--step", type=float, default=CONTAINER_STEP, help="the container's internal step (s)")
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    ap.add_argument("--t-end", type=float, default=1.0, help="length of the run (s)")
    args = ap.parse_args()
    casing = CONVERGENCE_CASING
    fmu = build_container(args.out, fmu_path(args.fmi), casing_fmu_path(args.fmi), torque=args.torque,
                          step=args.step, fmi_version=args.fmi, casing_start=casing)
    print(f"built {fmu}")
    res = simulate_container(fmu, t_end=args.t_end, output_interval=1e-4)
    ref = solve_reference(clamp_coefficients(args.torque), casing, res["time"])
    for name in ("x", "a_abs"):
        print(f"container (step {args.step:g} s) vs reference, {name}: relative max error "
              f"{relative_error(res[name], ref[name]):.2e}")
    print(f"peak |a_abs| {np.max(np.abs(res['a_abs'])):.2f} m/s^2")


if __name__ == "__main__":
    main()
