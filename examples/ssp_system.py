"""The engine system as an SSP package, run by fmpy's SSP support and by Ecos, against the project's master.

    python examples/ssp_system.py [--torque 5] [--t-end 0.1]

Writes out/ssp/engine.ssp (SystemStructure.ssd, both FMUs, one parameter set per torque), runs it
in fmpy (simulate_ssp) and in Ecos (ecospy), and prints how far each is from CoSimMaster with the
same fixed step and zero-order hold (the coupling both engines use).
"""
import argparse
from pathlib import Path

import numpy as np

from classifier.cosim.master import CoSimMaster
from classifier.cosim.ssp import parameter_set_name, run_ssp_fmpy, write_ssp
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m), one of 1, 5, 10")
    ap.add_argument("--t-end", type=float, default=0.1, help="length of the run (s)")
    args = ap.parse_args()
    h, n = 1e-4, int(round(args.t_end / 1e-4))
    Path("out/ssp").mkdir(parents=True, exist_ok=True)
    ssp = write_ssp("out/ssp/engine.ssp", torques=(1.0, 5.0, 10.0), step=h, stop=args.t_end)
    master = CoSimMaster(fmu_path(2), casing_fmu_path(2), torque=args.torque).run_fixed(args.t_end, h, hold="zoh")
    peak = np.max(np.abs(master.values["x"]))

    fm = run_ssp_fmpy(ssp, args.torque, stop=args.t_end, step=h)       # its first step sees a_casing = 0
    print(f"fmpy.ssp: max |x - master| = {np.max(np.abs(fm['clamp.x'] - master.values['x'][1:])) / peak:.2e} of the peak")

    from ecospy import EcosSimulation
    with EcosSimulation(ssp_path=str(ssp), step_size=h) as sim:
        sim.init(parameter_set=parameter_set_name(args.torque))
        x = [sim.get_real("clamp::x")]
        for _ in range(n):
            sim.step()
            x.append(sim.get_real("clamp::x"))
        sim.terminate()
    print(f"Ecos:     max |x - master| = {np.max(np.abs(np.array(x) - master.values['x'])) / peak:.2e} of the peak")


if __name__ == "__main__":
    main()
