"""Run the EngineCasing + ClampPipe system in Ecos and print x after every step as one JSON line.

Reads {"casing": uri, "clamp": uri, "step": h (s), "steps": n} on stdin; a uri is an FMU path or a
proxyfmu:// address. A subprocess (tests/engines/test_remote.py), so that a stalled transport ends
with the caller's timeout instead of blocking the tests.
"""
import json
import sys


def main():
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure   # here: pytest imports this file

    job = json.loads(sys.stdin.read())
    EcosLib.set_log_level("err")
    with EcosSimulationStructure() as ss:
        ss.add_model("casing", job["casing"])
        ss.add_model("clamp", job["clamp"])
        ss.make_real_connection("casing::a_casing", "clamp::a_base_in")
        ss.add_parameter_set("start", {"clamp::spring": 3, "clamp::excitation": 2, "clamp::torque": 5.0})
        with EcosSimulation(structure=ss, step_size=job["step"]) as sim:
            ok = bool(sim.init(parameter_set="start"))
            x = []
            for _ in range(job["steps"]):
                sim.step()
                x.append(sim.get_real("clamp::x"))
            t = sim.get_time()
            sim.terminate()
    print(json.dumps(dict(ok=ok, t=t, x=x)))


if __name__ == "__main__":
    main()
