"""The engine system as an OSP system structure, run by OSP libcosim (libcosimpy), against the project's master.

    python examples/osp_libcosim.py [--torque 5] [--t-end 0.1]

Writes out/osp/torque_<T>Nm/OspSystemStructure.xml beside copies of the two FMI 2.0 FMUs (libcosim
takes FMI 2 Co-Simulation only; never give it an FMI 3 FMU: libcosimpy crashes) and steps it.
"""
import argparse

import numpy as np
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from classifier.cosim.master import CoSimMaster
from classifier.cosim.ssp import parameter_set_name, write_osp
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    ap.add_argument("--t-end", type=float, default=0.1, help="length of the run (s)")
    args = ap.parse_args()
    h, n = 1e-4, int(round(args.t_end / 1e-4))
    osp = write_osp(f"out/osp/{parameter_set_name(args.torque)}", args.torque, step=h)

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(str(osp))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    clamp = ex.slave_index_from_instance_name("clamp")
    vr_x = {v.name.decode(): v.reference for v in ex.slave_variables(clamp)}["x"]
    x = []
    for _ in range(n):
        ex.step()
        x.append(obs.last_real_values(clamp, [vr_x])[0])

    master = CoSimMaster(fmu_path(2), casing_fmu_path(2), torque=args.torque).run_fixed(args.t_end, h, hold="zoh")
    ref = master.values["x"][1:]
    print(f"libcosim: max |x - master| = {np.max(np.abs(np.array(x) - ref)) / np.max(np.abs(ref)):.2e} of the peak")


if __name__ == "__main__":
    main()
