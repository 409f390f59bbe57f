"""What the shipped product assumes, in the campaign's fit scales: the calibrated clamp law's identified
parameters against torque, and the assembly scatter at a fixed torque of the default training spec
(``datasets/specs/default.toml``: nut factor, stiffness, damping, softening, friction and mass scatter, drawn by
the generator's own :func:`~classifier.generate.sampling.assembly_from_draws`).

A campaign's fits are stated relative to these: the rig's law as a departure from the shipped law, its scatter
as a multiple of the shipped scatter (1 = the default world, 0.3 = a third of it).

Example
-------
>>> round(float(law_value("f_n", 10.0)), 2)
136.49
>>> bool(scatter_sd("f_n", 1.0) > scatter_sd("f_n", 12.0))      # a loose clamp scatters more
True
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..generate.sampling import assembly_from_draws
from ..generate.spec import SCATTERED, load_spec
from ..physics.clamp_law import clamp_parameters, unseated_fraction
from ..physics.rig_law import PARAMETERS, identified_parameters, shipped_scale, to_scale
from ..resources import data_file

__all__ = ["law_value", "law_scale", "scatter_sd", "seating", "SCATTER_TORQUES"]

#: N m; torques at which the shipped scatter is computed (interpolated in log torque between them)
SCATTER_TORQUES = np.geomspace(0.5, 12.0, 9)
_DRAWS = 3000


def law_value(name: str, torque):
    """The shipped law's identified parameter ``name`` (f_n Hz, zeta -, alpha m^-2 s^-2, F_c N) at ``torque``."""
    return identified_parameters(clamp_parameters(np.asarray(torque, float)))[name]


#: :func:`law_value` in the parameter's fit scale
law_scale = shipped_scale


def seating(torque):
    """The shipped law's unseated fraction at ``torque`` (1 loose -> 0 tight): the basis of the law's departures."""
    return unseated_fraction(np.asarray(torque, float))


@lru_cache(maxsize=1)
def _scatter_table() -> dict:
    spec = load_spec(data_file("specs/default.toml"))
    rng = np.random.default_rng(20261218)
    out = {p: [] for p in PARAMETERS}
    for tau in SCATTER_TORQUES:
        z = rng.standard_normal((_DRAWS, len(SCATTERED)))
        draws = [assembly_from_draws(spec, i, float(tau), dict(zip(SCATTERED, row))) for i, row in enumerate(z)]
        vals = identified_parameters(type("P", (), {f: np.array([getattr(a, f) for a in draws])
                                                    for f in ("k", "m", "c", "b", "F_c")}))
        for p in PARAMETERS:
            out[p].append(float(np.std(to_scale(p, vals[p]), ddof=1)))
    return {p: np.array(v) for p, v in out.items()}


def scatter_sd(name: str, torque):
    """The default world's standard deviation across assemblies at a fixed ``torque`` (N m) of parameter
    ``name`` in its fit scale (Monte Carlo, 3000 draws per tabulated torque, fixed seed)."""
    t = np.clip(np.asarray(torque, float), SCATTER_TORQUES[0], SCATTER_TORQUES[-1])
    return np.interp(np.log(t), np.log(SCATTER_TORQUES), _scatter_table()[name])
