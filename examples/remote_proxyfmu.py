"""The engine system in Ecos with each FMU in its own proxyfmu process, or on another machine.

    python examples/remote_proxyfmu.py                      # each FMU in a local process
    python examples/remote_proxyfmu.py --host HOST:PORT     # in a `proxyfmu boot --port PORT` on HOST

On the other machine: `pip install ecospy` (Linux: also Debian's libtbb12), give the wheel's
proxyfmu its run bit, and start `proxyfmu boot --port PORT` (python -c "import ecospy, os;
print(os.path.dirname(ecospy.__file__))" shows where: binaries/proxyfmu). The FMUs are uploaded
to it from here; it listens on every interface, instances on ports 7000-9999: firewall them.
Each proxyfmu process writes logs/<instance>.txt under its working folder when that folder exists.
"""
import argparse
import os
import stat
from pathlib import Path

import ecospy
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--host", default="localhost", help="HOST:PORT of a proxyfmu boot server (default: local)")
    ap.add_argument("--torque", type=float, default=5.0, help="clamp torque (N m)")
    args = ap.parse_args()
    exe = Path(ecospy.__file__).parent / "binaries" / "proxyfmu"
    if not os.access(exe, os.X_OK):                       # the wheel installs it without its run bit
        exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    EcosLib.set_log_level("warn")
    with EcosSimulationStructure() as ss:
        ss.add_model("casing", f"proxyfmu://{args.host}?file={casing_fmu_path(2)}")
        ss.add_model("clamp", f"proxyfmu://{args.host}?file={fmu_path(3)}")
        ss.make_real_connection("casing::a_casing", "clamp::a_base_in")
        ss.add_parameter_set("start", {"clamp::spring": 3, "clamp::excitation": 2, "clamp::torque": args.torque})
        with EcosSimulation(structure=ss, step_size=1e-4) as sim:
            sim.init(parameter_set="start")
            sim.step(1000)
            print(f"t = {sim.get_time():.4f} s: x = {sim.get_real('clamp::x'):.6e} m, "
                  f"F_support = {sim.get_real('clamp::F_support'):.6e} N")
            sim.terminate()


if __name__ == "__main__":
    main()
