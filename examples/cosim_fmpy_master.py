"""Co-simulation with a master written on fmpy: EngineCasing drives ClampPipe.

    python examples/cosim_fmpy_master.py [--torque 5] [--t-end 1.0]

Runs the coupled system four ways and compares each with the monolithic scipy reference:
FMI 2.0 and FMI 3.0 FMUs at the default fixed step (1e-4 s, average hold), and a variable
step schedule (fine near the resonance crossing, coarse elsewhere).
"""
import argparse

import numpy as np

from classifier.cosim.master import CoSimMaster, relative_error
from classifier.cosim.reference import clamp_coefficients, solve_reference
from classifier.cosim.studies import CONVERGENCE_CASING, DEFAULT_STEP
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    ap.add_argument("--t-end", type=float, default=1.0, help="length of the run (s)")
    args = ap.parse_args()
    casing = CONVERGENCE_CASING                     # the 1x order sweeps 125 -> 145 Hz in 1 s

    for fmi in (2, 3):
        master = CoSimMaster(fmu_path(fmi), casing_fmu_path(fmi), torque=args.torque, casing_start=casing)
        r = master.run_fixed(args.t_end, DEFAULT_STEP)
        ref = solve_reference(clamp_coefficients(args.torque), casing, r.time)
        print(f"FMI {fmi}, fixed step {DEFAULT_STEP:g} s: {r.steps} steps in {r.wall_time:.2f} s, "
              f"error x {relative_error(r.values['x'], ref['x']):.2e}, "
              f"a_abs {relative_error(r.values['a_abs'], ref['a_abs']):.2e}")

    # variable steps: 5e-5 s while the 1x order is within 4 Hz of the clamp's resonance, 2e-4 s elsewhere
    f_n = 135.0
    points = [0.0]
    while points[-1] < args.t_end - 1e-12:
        t = points[-1]
        f_1x = casing["f_shaft_start"] + casing["run_up_rate"] * t
        points.append(min(args.t_end, t + (5e-5 if abs(f_1x - f_n) < 4.0 else 2e-4)))
    master = CoSimMaster(fmu_path(3), casing_fmu_path(2), torque=args.torque, casing_start=casing)
    r = master.run_points(np.array(points))
    ref = solve_reference(clamp_coefficients(args.torque), casing, r.time)
    print(f"FMI 3 clamp + FMI 2 casing, variable steps 5e-5..2e-4 s: {r.steps} steps in {r.wall_time:.2f} s, "
          f"error x {relative_error(r.values['x'], ref['x']):.2e}")


if __name__ == "__main__":
    main()
