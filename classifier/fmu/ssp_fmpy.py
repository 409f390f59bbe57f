"""Run an SSP package with fmpy's SSP support (``fmpy.ssp.simulation.simulate_ssp``).

fmpy's runner takes one parameter set whose names are ``component.variable``; an SSP usually binds a
set to a component with names relative to it. :func:`simulate_ssp_with_set` reads such a set (.ssv)
from the package, prefixes its names with the component's, and runs the system: a fixed-step
Jacobi master over FMI 1/2 Co-Simulation FMUs, every connector starting at 0.
"""
from __future__ import annotations

import os
import zipfile
from pathlib import Path

import numpy as np

from ..errors import ClampError


class SspRunError(ClampError):
    """An SSP package fmpy cannot run as asked: the message names the file and the part."""


def simulate_ssp_with_set(ssp: str | os.PathLike, resource: str, component: str, *, stop: float,
                          step: float) -> dict[str, np.ndarray]:
    """Run ``ssp`` from 0 to ``stop`` (s) at ``step`` (s), the parameter set ``resource`` (a path in the
    package) applied to ``component``.

    Returns ``time`` (s): the communication points t_1 ... t_n (fmpy records each row after the step
    from the row's time, so its values belong to the step's end), and one array per connector, keyed
    ``component.connector``.
    """
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    ssp = Path(ssp)
    if not ssp.is_file():
        raise SspRunError(f"{ssp}: no such SSP file")
    with zipfile.ZipFile(ssp) as z:
        if resource not in z.namelist():
            raise SspRunError(f"{ssp}: no parameter set {resource}")
    pset = read_ssv(str(ssp), resource=resource)
    for p in pset.parameters:
        p.name = f"{component}.{p.name}"
    rows = simulate_ssp(str(ssp), stop_time=stop, step_size=step, parameter_set=pset)
    out = {"time": rows["time"] + step}
    for name in rows.dtype.names[1:]:
        out[name] = np.asarray(rows[name], float)
    return out
