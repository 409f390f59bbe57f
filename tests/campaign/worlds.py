"""Identified campaign tables drawn from known worlds (no FMU): the generator's own assemblies at chosen torques,
under a chosen law and scatter scale, turned into identified parameters with a stated identification error."""
from __future__ import annotations

import numpy as np

from classifier.campaign.identified import PARAMETERS, IdentifiedSession
from classifier.generate.sampling import assembly_from_draws
from classifier.campaign.synthetic import identified_of, world_spec
from classifier.generate.spec import SCATTERED

#: relative identification errors (1 sigma) given to the drawn parameters: f_n, zeta, alpha, F_c
ID_ERROR = {"f_n": 2e-4, "zeta": 0.02, "alpha": 0.03, "F_c": 0.03}


def draw_rows(torques, per_torque: int, *, law="calibrated", scale=1.0, seed=0, sessions=1,
              session_sd: dict | None = None, spec=None) -> list[IdentifiedSession]:
    """``per_torque`` clamps at each torque (of ``spec``'s world, else the law's at that scatter scale); each
    measured in ``sessions`` sessions whose parameters move by ``session_sd`` (relative, 1 sigma) between
    sessions, plus the identification error."""
    spec = world_spec(law, scale) if spec is None else spec
    rng = np.random.default_rng(seed)
    rows = []
    for t in torques:
        for j in range(per_torque):
            a = assembly_from_draws(spec, j, float(t), dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED)))))
            true = identified_of(a)
            for s in range(sessions):
                moved = {p: true[p] * (1 + (session_sd or {}).get(p, 0.0) * rng.standard_normal()) for p in PARAMETERS}
                value = {p: float(moved[p] * (1 + ID_ERROR[p] * rng.standard_normal())) for p in PARAMETERS}
                sigma = {p: float(abs(moved[p]) * ID_ERROR[p]) for p in PARAMETERS}
                rows.append(IdentifiedSession(f"t{t:g}-{j}", f"s{s}", float(t), (), value, sigma,
                                              {"f_peak_1g_hz": value["f_n"] * 0.99}, 0.01))
    return rows


def true_mean_scale(name: str, torque: float, *, law="calibrated", scale=1.0, n=4000, seed=99) -> float:
    """The world's mean of ``name`` in its fit scale across assemblies at ``torque`` (Monte Carlo)."""
    from classifier.campaign.identified import to_scale

    spec = world_spec(law, scale)
    rng = np.random.default_rng(seed)
    vals = [identified_of(assembly_from_draws(spec, i, float(torque), dict(zip(SCATTERED, z))))[name]
            for i, z in enumerate(rng.standard_normal((n, len(SCATTERED))))]
    return float(np.mean(to_scale(name, np.array(vals))))
