"""Run one FMU in OSP libcosim (libcosimpy) and print the result as one JSON line.

Reads a job on stdin: {"fmu", "params": name -> value, "stop", "step" (s), "outputs", "booleans"}, or
a system: {"osp": path of an OspSystemStructure.xml, or "ssp": path of an .ssp and "step" (s),
"record": [[simulator, variable], ...], "steps"}.
Prints {"t", "values", "ok", "message", "variables": name -> type}; t from the first step on (libcosim
initializes the FMU in its first step, so nothing can be observed at the start time). Run as a subprocess
(tests/engines/engines.py): libcosimpy can crash the interpreter (an FMI 3 FMU, for one).
"""
import json
import sys

if __name__ == "__main__":     # pytest imports this file (doctest collection): libcosimpy only when run
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message as last_error_message

NS = 1_000_000_000   # libcosim's clock counts nanoseconds


def set_start_values(ex, index, params, variables):
    """Initial values through the engine's own API, by the variable's type as libcosim sees it."""
    for name, value in params.items():
        vr, kind = variables[name]
        if kind == CosimVariableType.INTEGER:
            ex.integer_initial_value(index, vr, int(value))
        elif kind == CosimVariableType.BOOLEAN:
            ex.boolean_initial_value(index, vr, bool(value))
        else:
            ex.real_initial_value(index, vr, float(value))


def run_system(job):
    """{"osp": OspSystemStructure.xml, "record": [[simulator, variable], ...], "steps": n}: the system
    stepped n times at its base step; the recorded reals after every step."""
    if "ssp" in job:      # libcosim's SSP loader: no parameter-set choice in libcosimpy
        ex = CosimExecution.from_ssp_file(job["ssp"], step_size=int(round(job["step"] * NS)))
    else:
        ex = CosimExecution.from_osp_config_file(job["osp"])
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    refs = []
    for sim, name in job["record"]:
        index = ex.slave_index_from_instance_name(sim)
        vr = {v.name.decode(): v.reference for v in ex.slave_variables(index)}[name]
        refs.append((index, vr))
    t, rows, ok, message = [], [], True, ""
    for _ in range(job["steps"]):
        if not ex.step():
            ok, message = False, f"error code {ex.status().error_code}: {last_error_message()}"
            break
        t.append(ex.status().current_time / NS)
        rows.append([observer.last_real_values(i, [vr])[0] for i, vr in refs])
    values = {f"{s}.{n}": [r[j] for r in rows] for j, (s, n) in enumerate(job["record"])}
    print(json.dumps(dict(t=t, values=values, ok=ok, message=message, variables={})))


def main():
    job = json.loads(sys.stdin.read())
    log_output_level(CosimLogLevel.ERROR)
    if "osp" in job or "ssp" in job:
        return run_system(job)
    step_ns = int(round(job["step"] * NS))
    ex = CosimExecution.from_step_size(step_ns)
    index = ex.add_local_slave(CosimLocalSlave(fmu_path=job["fmu"], instance_name="pipe"))
    variables = {v.name.decode(): (v.reference, CosimVariableType(v.type)) for v in ex.slave_variables(index)}
    missing = [k for k in job["params"] if k not in variables]
    if missing:
        print(json.dumps(dict(t=[], values={}, ok=False, message=f"libcosim lists no variable {missing}",
                              variables={k: v[1].name for k, v in variables.items()})))
        return
    set_start_values(ex, index, job["params"], variables)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    reals = [variables[k][0] for k in job["outputs"]]
    bools = [variables[k][0] for k in job["booleans"]]
    t, rows, ok, message = [], [], True, ""
    for _ in range(int(round(job["stop"] / job["step"]))):   # libcosim initializes in the first step:
        if not ex.step():                                     # no values to observe at the start time
            ok, message = False, f"error code {ex.status().error_code}: {last_error_message()}"
            break
        t.append(ex.status().current_time / NS)
        row = list(observer.last_real_values(index, reals))
        if bools:
            row += [float(b) for b in observer.last_boolean_values(index, bools)]
        rows.append(row)
    names = job["outputs"] + job["booleans"]
    values = {k: [r[j] for r in rows] for j, k in enumerate(names)}
    print(json.dumps(dict(t=t, values=values, ok=ok, message=message,
                          variables={k: v[1].name for k, v in variables.items()})))


if __name__ == "__main__":
    main()
