"""Run the package's FMUs in two co-simulation engines from PyPI, for the tests.

* Ecos (``ecospy``): FMI 1/2/3 Co-Simulation through fmi4c, in this process; ``proxyfmu`` runs an
  FMU in its own process (``proxyfmu://localhost?file=...``) or in a ``proxyfmu boot`` server over
  TCP (``proxyfmu://HOST:PORT?file=...``).
* OSP libcosim (``libcosimpy``): FMI 2 Co-Simulation only, always in a subprocess
  (``libcosim_worker.py``), because libcosimpy segfaults on what it refuses (an FMI 3 FMU) and a
  crash must fail one test, not kill pytest.

Both return an :class:`EngineRun`: the outputs at t = 0, h, 2 h, ... as the engine reports them.
"""
from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


@dataclass
class EngineRun:
    """What one engine run gave: times (s), output name -> values, and what the engine said."""

    t: np.ndarray
    values: dict[str, np.ndarray]
    ok: bool = True                      # every step call reported success
    message: str = ""
    variables: dict[str, str] = field(default_factory=dict)   # name -> the engine's type name


def proxyfmu_executable() -> Path:
    """ecospy's ``proxyfmu``, given its execute bit if the wheel installed it without one."""
    import ecospy

    exe = Path(ecospy.__file__).parent / "binaries" / "proxyfmu"
    if not os.access(exe, os.X_OK):
        exe.chmod(exe.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return exe


def ecos_identifier(instance: str, name: str) -> str:
    return f"{instance}::{name}"


def ecos_run(fmu: str | os.PathLike, params: dict, *, stop: float, step: float,
             outputs=("x",), booleans=(), uri: str | None = None) -> EngineRun:
    """One ClampPipe-like FMU alone in Ecos: ``params`` set as a parameter set at initialization
    (integers by Python type), then ``round(stop / step)`` steps of ``step``."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("err")
    n = int(round(stop / step))
    names = list(outputs) + list(booleans)
    rows, ok = [], True
    with EcosSimulationStructure() as ss:
        ss.add_model("pipe", uri or os.fspath(fmu))
        ss.add_parameter_set("start", {ecos_identifier("pipe", k): v for k, v in params.items()})
        with EcosSimulation(structure=ss, step_size=step) as sim:
            ok = bool(sim.init(parameter_set="start"))

            def row():
                vals = [sim.get_real(f"pipe::{k}") for k in outputs]
                vals += [float(sim.get_bool(f"pipe::{k}")) for k in booleans]
                rows.append([sim.get_time()] + vals)

            row()
            for _ in range(n):
                sim.step()
                row()
            sim.terminate()
    data = np.array(rows)
    return EngineRun(data[:, 0], {k: data[:, j + 1] for j, k in enumerate(names)}, ok)


def ecos_variable_types(fmu: str | os.PathLike, names) -> dict[str, str]:
    """Which of ``names`` Ecos can read as what: 'real', 'integer', 'bool' or absent (Ecos skips a
    variable of a type it does not support)."""
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("off")
    found = {}
    with EcosSimulationStructure() as ss:
        ss.add_model("pipe", os.fspath(fmu))
        with EcosSimulation(structure=ss, step_size=1e-3) as sim:
            sim.init()
            for name in names:
                for kind, get in (("real", sim.get_real), ("integer", sim.get_integer), ("bool", sim.get_bool)):
                    try:
                        get(f"pipe::{name}")
                    except Exception:   # ecospy raises a bare Exception for an unknown identifier
                        continue
                    found[name] = kind
                    break
            sim.terminate()
    return found


def _libcosim_job(job: dict, timeout: float) -> tuple[dict, dict]:
    """Run one job in libcosim_worker.py (a subprocess: libcosimpy can crash its process); its output and values."""
    proc = subprocess.run([sys.executable, str(HERE / "libcosim_worker.py")], input=json.dumps(job),
                          capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"libcosim worker died ({proc.returncode}): {proc.stderr[-2000:]}")
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    return out, {k: np.array(v, float) for k, v in out["values"].items()}


def libcosim_run(fmu: str | os.PathLike, params: dict, *, stop: float, step: float, outputs=("x",),
                 booleans=(), timeout: float = 120.0) -> EngineRun:
    """One FMU alone in libcosim, in a subprocess; step in whole nanoseconds (libcosim's clock).
    The outputs start at t = step: libcosim initializes the FMU inside its first step."""
    job = dict(fmu=os.fspath(fmu), params=params, stop=stop, step=step, outputs=list(outputs),
               booleans=list(booleans))
    out, values = _libcosim_job(job, timeout)
    return EngineRun(np.array(out["t"]), values, out["ok"], out["message"], out["variables"])


def libcosim_system(path: str | os.PathLike, record, steps: int, step: float | None = None,
                    timeout: float = 300.0) -> EngineRun:
    """An OSP system structure (or, with ``step`` in s, an .ssp package) in libcosim (subprocess):
    ``steps`` base steps, the reals ``record`` ([(simulator, variable), ...]) after each, keyed
    "simulator.variable"."""
    job = dict(record=[list(r) for r in record], steps=int(steps))
    if step is None:
        job["osp"] = os.fspath(path)
    else:
        job.update(ssp=os.fspath(path), step=step)
    out, values = _libcosim_job(job, timeout)
    return EngineRun(np.array(out["t"]), values, out["ok"], out["message"])
