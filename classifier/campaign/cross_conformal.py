"""Cross-conformal scores of a campaign's labelled clamps, each scored by a model whose world was fitted without it.

The campaign's clamps are split into ``folds`` (stratified by torque: the j-th clamp of every torque goes to fold
j mod folds). For each fold the calibration is fitted again on the other clamps (:func:`.calibrate.calibrate_rows`:
law, scatter), that world's dataset generated through the FMU (``samples`` clamps, local or Dask, resumable in
``work``) and the rig's model family trained on it; the fold's clamps are then scored by that model
(:class:`.recalibrate.CampaignScores`). Pooled, the scores are those of clamps new to the law that scored them,
which :func:`.recalibrate.recalibrate_model` turns into the final model's levels.

A campaign with fewer than :data:`MIN_CLAMPS` labelled clamps, or fewer than 2 folds, gets none (the levels then
can only widen, and the bundle says why).

Example
-------
>>> [sorted(f) for f in stratified_folds([("a", 1.0), ("b", 1.0), ("c", 5.0), ("d", 5.0), ("e", 9.0)], 2)]
[['a', 'c', 'e'], ['b', 'd']]
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from ..generate.run import generate
from ..generate.storage import parts_dir
from .calibrate import calibrate_rows
from .recalibrate import CampaignScores
from .rig_model import RIG_FAMILIES, rig_spec_text
from .scatter import first_sessions

__all__ = ["stratified_folds", "cross_conformal_scores", "MIN_CLAMPS"]

#: labelled clamps below which no cross-conformal calibration is made (a 90 % level needs 9)
MIN_CLAMPS = 9


def stratified_folds(clamps: list[tuple[str, float]], folds: int) -> list[set[str]]:
    """The clamp ids (id, torque) in ``folds`` folds, the j-th clamp of each torque in fold j mod folds."""
    out: list[set[str]] = [set() for _ in range(folds)]
    seen: dict[float, int] = {}
    for cid, t in clamps:
        j = seen.get(t, 0)
        seen[t] = j + 1
        out[j % folds].add(cid)
    return [f for f in out if f]


def _fold_model(cal, name: str, j: int, samples: int, seed: int, work: Path, workers, scheduler, log):
    """The model of fold ``j``'s world (``cal`` fitted without the fold's clamps)."""
    from ..model.train import train

    law = cal.law.rig_law(cal.scatter, name=f"rig law of {name}, fold {j}")
    text = rig_spec_text(law, name=f"{name} fold {j}", samples=samples, seed=seed)
    spec, data = work / f"fold{j}.toml", work / f"fold{j}.parquet"
    if spec.exists() and spec.read_text(encoding="utf-8") != text:       # another campaign's fold: anew
        for p in (spec, data):
            p.unlink(missing_ok=True)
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
    if len(labelled) < MIN_CLAMPS or folds < 2:
        return None, {"folds": 0, "note": f"{len(labelled)} labelled clamps and {folds} folds: no cross-conformal "
                                          f"calibration (it needs {MIN_CLAMPS} clamps and 2 folds); the campaign can "
                                          "only widen the simulated levels"}
    parts = stratified_folds([(r.clamp, r.torque_nm) for r in labelled], folds)
    work.mkdir(parents=True, exist_ok=True)
    pooled: dict[str, CampaignScores] = {}
    for j, ids in enumerate(parts):
        sub = calibrate_rows([r for r in cal.rows if r.clamp not in ids], cal.campaign)
        model = fold_model(sub, name, j, samples, seed + j, work, workers, scheduler, log)
        held = [r for r in labelled if r.clamp in ids]
        for sm in model.set_models:
            sc = CampaignScores.of(sm, held)
            pooled[sm.name] = pooled[sm.name] + sc if sm.name in pooled else sc
        log(f"fold {j}: {len(held)} clamps left out of the law fit, scored")
    return pooled, {"folds": len(parts), "samples": samples, "clamps": [sorted(p) for p in parts]}
