"""A master that rolls back: step-size control by step doubling with get/set FMU state.

    python examples/rollback_master.py [--rtol 1e-3] [--fmi 3]

Each trial step is taken once whole and once as two halves from the saved state; if the two
disagree by more than rtol (the clamp's response changing fast, at the resonance crossing)
both FMUs are restored to the saved state and the step is retried smaller.
"""
import argparse

import numpy as np

from classifier.cosim.master import CoSimMaster, relative_error
from classifier.cosim.reference import clamp_coefficients, solve_reference
from classifier.cosim.studies import CONVERGENCE_CASING
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rtol", type=float, default=1e-3, help="local error per step (-)")
    ap.add_argument("--fmi", type=int, choices=(2, 3), default=3, help="FMI version of both FMUs")
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    ap.add_argument("--t-end", type=float, default=1.0, help="length of the run (s)")
    args = ap.parse_args()
    casing = CONVERGENCE_CASING
    master = CoSimMaster(fmu_path(args.fmi), casing_fmu_path(args.fmi), torque=args.torque, casing_start=casing)
    r = master.run_adaptive(t_end=args.t_end, rtol=args.rtol, h_init=1e-4, h_min=1e-6, h_max=1e-3)
    ref = solve_reference(clamp_coefficients(args.torque), casing, r.time)
    h = np.diff(r.time)
    print(f"{r.steps} accepted and {r.rejected} rolled-back steps in {r.wall_time:.2f} s; "
          f"steps {h.min():.2e} .. {h.max():.2e} s")
    print(f"relative max error x {relative_error(r.values['x'], ref['x']):.2e}, "
          f"a_abs {relative_error(r.values['a_abs'], ref['a_abs']):.2e}")


if __name__ == "__main__":
    main()
