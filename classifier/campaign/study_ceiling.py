"""The rig's ceiling on NEW clamps, as issue 21 defines it: each new clamp of a study's test set identified from
its stored curves (the identification every campaign session goes through) and its torque posterior computed
under the rig bundle's fitted world (Bayes on the identified parameters,
:func:`.left_out.bayes_distribution`: the campaign's law and scatter, the parameters' correlation, the clamp's
identification errors, the training prior). It knows the fitted world exactly and sees what the identification
sees, so it is what a model of that world's recordings could reach on average; beside it the rig model and the
oracle on the same clamps.

Identifying a clamp costs about 3 s of one core, so a part of the test set is used (``n`` clamps, the first ones:
the test set's order is its random draw). The identifications are kept in ``work/ceiling_identified.json``.

Example
-------
>>> import numpy as np
>>> from classifier.generate.spec import load_spec
>>> spec = load_spec("datasets/specs/small.toml")
>>> row = {f"T_up_{g}g": list(np.linspace(1, 2, len(spec.grid))) for g in (1, 2)}
>>> [(c.level_g, c.direction, c.protocol.levels_g) for c in curves_of_row(row, spec)]
[(1.0, 'up', (1.0,)), (2.0, 'up', (2.0,))]
"""
from __future__ import annotations

import json
import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..curves import TransmissibilityCurve
from ..errors import ClampError
from ..generate.spec import curve_key
from ..identify.identification import identify
from . import left_out
from .identified import IdentifiedSession
from .prior import TorquePrior

__all__ = ["curves_of_row", "identified_ceiling"]


def curves_of_row(row, spec) -> list[TransmissibilityCurve]:
    """The stored (noisy) curves of one generated row, with the protocol each was run with."""
    out = []
    p = spec.protocol
    for level in spec.excitation.levels_g:
        for direction in p.directions:
            values = np.asarray(row[f"T_{curve_key(direction, level)}"], float)
            order = slice(None) if direction == "up" else slice(None, None, -1)
            run = replace(p, direction=direction, levels_g=(float(level),), f_low=float(spec.grid[0]),
                          f_high=float(spec.grid[-1]), swept=p.drive_band)
            out.append(TransmissibilityCurve(spec.grid[order], values[order], float(level), direction, source="fmu",
                                             protocol=run))
    return out


def _identify(job) -> IdentifiedSession | None:
    i, torque, curves = job
    try:
        ident = identify(curves)
    except (ClampError, ValueError):
        return None
    row = IdentifiedSession.of(ident, f"test-{i}", "s1", float(torque))
    return row if all(math.isfinite(v) for v in (*row.value.values(), *row.sigma.values())) else None


def identified_ceiling(frame, spec, cal, models: dict, *, n: int = 200, workers: int = 2, cache: Path | None = None,
                       log=print) -> dict:
    """The ceiling on the first ``n`` rows of the test ``frame`` (module docstring) under the fitted world of
    ``cal`` (:class:`.calibrate.RigCalibration`), with the figures of ``models`` (name -> per-row frame of
    :func:`classifier.model.evaluate.evaluate_model` on the whole test set) on the same clamps."""
    rows = frame.head(n)
    if cache is not None and cache.exists():          # the identifications (the costly part), not the figures
        ident = [None if d is None else IdentifiedSession(**d) for d in json.loads(cache.read_text())]
    else:
        jobs = [(i, float(r["torque_nm"]), curves_of_row(r, spec)) for i, (_, r) in enumerate(rows.iterrows())]
        with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
            ident = list(pool.map(_identify, jobs))
        if cache is not None:
            cache.write_text(json.dumps([None if r is None else r.as_dict() for r in ident]))
    keep = [k for k, r in enumerate(ident) if r is not None]
    clamps = [ident[k] for k in keep]
    log(f"ceiling: {len(clamps)} of {len(ident)} test clamps identified")
    corr = left_out.residual_correlation(cal.rows, cal.scatter)
    torque = np.array([r.torque_nm for r in clamps])
    dist = left_out.bayes_distribution(clamps, cal.law, cal.scatter, TorquePrior.training(), corr)
    ceiling = left_out.summary(left_out.records(dist, torque, [r.clamp for r in clamps]))
    out = {"figures": {"ceiling": {k: v for k, v in ceiling.items() if k != "abs_errors_nm"}}, "paired": {}}
    for name, f in models.items():
        err = np.abs(f.iloc[keep]["torque_nm"].to_numpy(float) - torque)
        out["figures"][name] = {"clamps": len(keep), "torque_mae_nm": float(err.mean())}
        out["paired"][f"{name} - ceiling"] = left_out.paired_mae(ceiling, {"abs_errors_nm": err.tolist()})
    out["identified"], out["asked"] = len(clamps), len(ident)
    return out
