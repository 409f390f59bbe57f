"""Cross-conformal scores of a campaign's labelled clamps, each scored by a model whose world was fitted without it.

The campaign's clamps are split into ``folds`` by TORQUE (every clamp of a torque in the same fold; the sorted
torques dealt out in turn), so that a fold's clamps sit at a torque its law fit never saw. Leaving out single
clamps is not enough: the other clamps at the same torque pin the law there, so the left-out clamps look more
typical than new clamps at the torques in between (measured on the rig study: the interval level fell from 0.85 to
0.50 and the intervals covered 0.69 of the rig's new clamps at a stated 0.90). Left out by torque, the scores are
those of clamps between measured torques or farther: at worst conservative.
For each fold the law is fitted again on the other clamps (:func:`.calibrate.calibrate_rows`), that law's world
drawn with the FULL campaign's scatter (:meth:`.law_fit.LawFit.world_scales`), its dataset generated through the
FMU (``samples`` clamps, local or Dask, resumable in ``work``) and the rig's model family trained on it; the fold's
clamps are then scored by that model (:class:`.recalibrate.CampaignScores`). A fold's world is as wide as the final
one and only its law knows less (nothing at the fold's torques), so its scores are those of clamps at torques no
law fit saw: at worst larger than a new clamp's under the final model, whose levels
:func:`.recalibrate.recalibrate_model` sets from them (up or down). (The first design let each fold fit its own,
wider, scatter: its scores were then too small for the narrower final model, whose intervals covered 0.835 of the
development rig's new clamps at a stated 0.90.)

A campaign with fewer than :data:`MIN_CLAMPS` labelled clamps, fewer than 2 torques or fewer than 2 folds gets
none (the levels then can only widen, and the bundle says why).

Example
-------
>>> [sorted(f) for f in torque_folds([("a", 1.0), ("b", 1.0), ("c", 5.0), ("d", 5.0), ("e", 9.0)], 2)]
[['a', 'b', 'e'], ['c', 'd']]
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable

from ..generate.run import generate
from ..generate.storage import parts_dir
from . import left_out
from .calibrate import calibrate_rows
from .prior import TorquePrior
from .recalibrate import CampaignScores
from .rig_model import RIG_FAMILIES, rig_spec_text
from .scatter import first_sessions

__all__ = ["torque_folds", "cross_conformal_scores", "MIN_CLAMPS"]

#: labelled clamps below which no cross-conformal calibration is made (a 90 % level needs 9)
MIN_CLAMPS = 9


def torque_folds(clamps: list[tuple[str, float]], folds: int) -> list[set[str]]:
    """The clamp ids (id, torque) in at most ``folds`` folds by torque: the sorted distinct torques dealt out in
    turn (torque j to fold j mod folds), every clamp with its torque."""
    torques = sorted({round(float(t), 6) for _, t in clamps})
    k = max(1, min(folds, len(torques)))
    fold_of = {t: j % k for j, t in enumerate(torques)}
    out: list[set[str]] = [set() for _ in range(k)]
    for cid, t in clamps:
        out[fold_of[round(float(t), 6)]].add(cid)
    return out


def _fold_model(cal, name: str, j: int, samples: int, seed: int, work: Path, workers, scheduler, log, *,
                scales: dict):
    """The model of fold ``j``'s world: the law of ``cal`` (fitted without the fold's clamps) with the full
    campaign's world ``scales`` (:meth:`.law_fit.LawFit.world_scales`)."""
    from ..model.train import train

    law = cal.law.rig_law(cal.scatter, name=f"rig law of {name}, fold {j}", scales=scales)
    text = rig_spec_text(law, name=f"{name} fold {j}", samples=samples, seed=seed)
    spec, data = work / f"fold{j}.toml", work / f"fold{j}.parquet"
    if spec.exists() and spec.read_text(encoding="utf-8") != text:       # another campaign's fold: anew
        for p in (spec, data):
            p.unlink(missing_ok=True)
        shutil.rmtree(parts_dir(data), ignore_errors=True)
    spec.write_text(text, encoding="utf-8")
    resume = parts_dir(data).exists() or data.exists()
    generate(spec, data, workers=workers, scheduler=scheduler, resume=resume, progress=False,
             on_chunk=lambda i0, i1: log(f"fold {j}: generated samples {i0}-{i1}"))
    return train([str(data)], families=list(RIG_FAMILIES), n_splits=3, keep_oof=False)


def cross_conformal_scores(cal, *, name: str, folds: int, samples: int, seed: int, work: Path, workers=None,
                           scheduler=None, log: Callable[[str], None] | None = None,
                           fold_model=_fold_model) -> tuple[dict[str, CampaignScores] | None, dict]:
    """Per feature set, the pooled scores of every labelled clamp by its fold's model (module docstring), and
    what was done (folds with their clamps, or why nothing was)."""
    log = log or (lambda s: None)
    labelled = first_sessions(cal.rows)
    n_torques = len({round(float(r.torque_nm), 6) for r in labelled})
    if len(labelled) < MIN_CLAMPS or folds < 2 or n_torques < 2:
        return None, {"folds": 0, "note": f"{len(labelled)} labelled clamps at {n_torques} torques and {folds} folds: "
                                          f"no cross-conformal calibration (it needs {MIN_CLAMPS} clamps, 2 torques "
                                          "and 2 folds); the campaign can only widen the simulated levels"}
    parts = torque_folds([(r.clamp, r.torque_nm) for r in labelled], folds)
    work.mkdir(parents=True, exist_ok=True)
    pooled: dict[str, CampaignScores] = {}
    scales = cal.law.world_scales(cal.scatter)
    corr = left_out.residual_correlation(cal.rows, cal.scatter)
    rig, ceiling = [], []
    for j, ids in enumerate(parts):
        sub = calibrate_rows([r for r in cal.rows if r.clamp not in ids], cal.campaign)
        model = fold_model(sub, name, j, samples, seed + j, work, workers, scheduler, log, scales=scales)
        held = [r for r in labelled if r.clamp in ids]
        for sm in model.set_models:
            sc = CampaignScores.of(sm, held)
            pooled[sm.name] = pooled[sm.name] + sc if sm.name in pooled else sc
        sm = left_out.set_model_for(model, held)
        if sm is not None:
            torque, cid = [r.torque_nm for r in held], [r.clamp for r in held]
            rig.append(left_out.records(left_out.predict(sm, held), torque, cid, sm.calibration))
            # the models' answers start from the training prior: so does the ceiling beside them
            ceiling.append(left_out.records(left_out.bayes_distribution(held, sub.law, cal.scatter,
                                                                        TorquePrior.training(), corr), torque, cid))
        log(f"fold {j}: {len(held)} clamps left out of the law fit, scored")
    done = {"folds": len(parts), "samples": samples, "clamps": [sorted(p) for p in parts]}
    if rig:
        done["left_out_records"] = {"rig model": left_out.pool(rig), "ceiling": left_out.pool(ceiling)}
    return pooled, done
