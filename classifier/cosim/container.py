"""The coupled system as one container FMU, built with fmucontainer (fmu-manipulation-toolbox).

:func:`build_container` writes a JSON description of the assembly (the two FMUs, the link
``EngineCasing.a_casing -> ClampPipe.a_base_in``, the exposed outputs and the start values
that select the clamp's law and torque) and lets ``fmu_manipulation_toolbox`` build the
container FMU from it. The container steps both embedded FMUs at its own fixed internal
step; :func:`simulate_container` runs it like any other FMU (:func:`classifier.fmu.simulate`).

Example
-------
>>> from classifier.fmu import fmu_path, casing_fmu_path
>>> fmu = build_container("out/cosim", fmu_path(2), casing_fmu_path(2), torque=5.0, step=1e-5)  # doctest: +SKIP
>>> r = simulate_container(fmu, t_end=1.0, output_interval=1e-4)                                 # doctest: +SKIP
"""
from __future__ import annotations

import json
import logging
import os
import shutil
from pathlib import Path
from typing import Mapping

import numpy as np

from ..fmu.session import simulate
from .master import CLAMP_COUPLED, CLAMP_OUTPUTS

#: Outputs the container exposes: the clamp's, and the casing's acceleration and shaft.
CASING_OUTPUTS = ("a_casing", "theta_shaft", "f_shaft")


def describe_container(clamp_name: str, casing_name: str, torque: float, step: float,
                       clamp_start: Mapping[str, float] | None = None,
                       casing_start: Mapping[str, float] | None = None, name: str = "ClampOnCasing") -> dict:
    """The fmucontainer JSON description of the assembly (a dict; see the toolbox's container README).

    Parameters
    ----------
    clamp_name, casing_name : file names of the two FMUs inside the FMU directory.
    torque : clamp torque (N m), a start value of the embedded ClampPipe (``spring = 3``).
    step : the container's internal communication step (s).
    clamp_start, casing_start : further start values of the embedded FMUs.
    """
    starts = {**CLAMP_COUPLED, "torque": float(torque), **dict(clamp_start or {})}
    return {
        "name": f"{name}.fmu",
        "step_size": float(step),
        "auto_link": False, "auto_input": False, "auto_output": False, "auto_parameter": False,
        "fmu": [casing_name, clamp_name],
        "link": [[casing_name, "a_casing", clamp_name, "a_base_in"]],
        "output": ([[clamp_name, n, n] for n in CLAMP_OUTPUTS]
                   + [[casing_name, n, n] for n in CASING_OUTPUTS]),
        "start": ([[clamp_name, k, _text(v)] for k, v in starts.items()]
                  + [[casing_name, k, _text(v)] for k, v in dict(casing_start or {}).items()]),
    }


def _text(value) -> str:
    return str(int(value)) if isinstance(value, (bool, int, np.integer)) else repr(float(value))


def build_container(out_dir: str | os.PathLike, clamp_fmu: str | os.PathLike, casing_fmu: str | os.PathLike,
                    torque: float = 5.0, step: float = 1e-5, fmi_version: int = 2,
                    clamp_start: Mapping[str, float] | None = None,
                    casing_start: Mapping[str, float] | None = None, name: str = "ClampOnCasing") -> Path:
    """Build ``out_dir/<name>.fmu`` holding both FMUs; returns its path.

    The two FMUs are copied into ``out_dir`` (the toolbox builds from one folder) next to the
    JSON description ``<name>.json``, which is kept so the container can be rebuilt with the
    ``fmucontainer -container <name>.json`` command line.

    Parameters
    ----------
    fmi_version : FMI version of the container's own interface (2 or 3); the embedded FMUs
        may be either.
    """
    from fmu_manipulation_toolbox.assembly import Assembly  # not a dependency of the package: only when building

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    names = []
    for src in (clamp_fmu, casing_fmu):
        dst = out / Path(src).name
        if Path(src).resolve() != dst.resolve():
            shutil.copyfile(src, dst)
        names.append(dst.name)
    description = describe_container(names[0], names[1], torque, step, clamp_start, casing_start, name)
    json_path = out / f"{name}.json"
    json_path.write_text(json.dumps(description, indent=2) + "\n")
    # The toolbox reports every port left unconnected (the clamp's F_in, its amplitude outputs):
    # expected here, so its log is kept quiet; a real failure raises.
    toolbox_log = logging.getLogger("fmu_manipulation_toolbox")
    level = toolbox_log.level
    toolbox_log.setLevel(logging.CRITICAL)
    try:
        Assembly(json_path.name, fmu_directory=out).make_fmu(fmi_version=fmi_version)
    finally:
        toolbox_log.setLevel(level)
    fmu = out / f"{name}.fmu"
    if not fmu.is_file():
        raise RuntimeError(f"fmucontainer did not write {fmu}")
    return fmu


def simulate_container(fmu: str | os.PathLike, t_end: float, output_interval: float,
                       messages: list | None = None) -> dict[str, np.ndarray]:
    """Simulate the container FMU (Co-Simulation, a fixed communication step ``output_interval``, s, up to
    ``t_end``, s) with :func:`classifier.fmu.simulate`; returns ``time`` and every output.

    The container's own log (it announces its scheduling and solver set-up, partly at status
    Error although nothing failed) goes to ``messages`` if a list is given, not to the console.
    Raises RuntimeError naming the FMU and the container's last messages if the run fails.
    """
    log = messages if messages is not None else []
    try:
        return simulate(fmu, t_end, output_interval, list(CLAMP_OUTPUTS) + list(CASING_OUTPUTS), messages=log,
                        name="container")
    except Exception as exc:
        said = [m for status, _, m in log if status >= 2 and not m.startswith("Solver configure")]
        detail = "; ".join(said[-3:]) or str(exc)
        raise RuntimeError(f"{Path(fmu).name}: the simulation failed: {detail}") from exc
