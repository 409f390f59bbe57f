"""The monolithic reference: the coupled casing + clamp equations solved with scipy alone.

    python examples/cosim_reference.py [--torque 5] [--t-end 1.0]
"""
import argparse
import time

import numpy as np

from classifier.cosim.reference import clamp_coefficients, solve_reference
from classifier.cosim.studies import CONVERGENCE_CASING


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    ap.add_argument("--t-end", type=float, default=1.0, help="length of the run (s)")
    args = ap.parse_args()
    t = np.arange(0.0, args.t_end + 5e-5, 1e-4)
    t0 = time.perf_counter()
    ref = solve_reference(clamp_coefficients(args.torque), CONVERGENCE_CASING, t)
    print(f"solve_ivp (DOP853, rtol 1e-10): {ref['n_rhs']} right-hand sides in {time.perf_counter() - t0:.2f} s")
    print(f"max |x| {np.max(np.abs(ref['x'])):.3e} m, max |a_abs| {np.max(np.abs(ref['a_abs'])):.2f} m/s^2")


if __name__ == "__main__":
    main()
