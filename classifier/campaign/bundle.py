"""The rig bundle: a folder ``RIG/`` holding what a campaign taught, written whole or not at all.

    RIG/rig.json        format, campaign identity (manifest and every recording's sha256), software versions,
                        FMU identity; the law, scatter, repeatability, prior and warnings
    RIG/identified.csv  one row per clamp session: values and standard errors of f_n, zeta, alpha, F_c
    RIG/report.md       the report (:mod:`.report`), with RIG/law.png
    RIG/spec.toml       the generator spec of the rig's world (:mod:`.rig_model`)
    RIG/model.clamp-model, RIG/train.parquet
                        with ``train``: the single-session model trained for the rig, and its dataset; generated
                        in ``RIG.work/`` beside the bundle (resumed there after an interruption, removed at the end)
    RIG/baseline.clamp-baseline, RIG/pairs.parquet, RIG/pairs_spec.toml
                        with ``train``: the rig's baseline model (:mod:`.rig_baseline`: its paired world with the
                        measured session drift, its threshold held against the campaign's unchanged pairs)

The folder is written beside its destination under a temporary name and renamed into place; an existing RIG is
replaced only with ``overwrite``.

Example
-------
>>> RIG_FORMAT, RIG_FORMAT_VERSION
('clamp-rig', 1)
"""
from __future__ import annotations

import csv
import json
import platform
import shutil
import tempfile
from importlib.metadata import version
from pathlib import Path

from .. import __version__
from ..fmu import fmu_identity, fmu_path
from ..resources import file_sha256
from .calibrate import RigCalibration
from .identified import PARAMETERS
from .manifest import CampaignError
from . import left_out
from .cross_conformal import cross_conformal_scores
from .scatter import first_sessions
from .report import write_report
from .rig_baseline import rig_pairs_spec_text, train_rig_baseline
from .rig_model import rig_spec_text, train_rig_model

__all__ = ["RIG_FORMAT", "RIG_FORMAT_VERSION", "write_bundle", "write_identified", "identity_of"]

RIG_FORMAT = "clamp-rig"
RIG_FORMAT_VERSION = 1


def identity_of(cal: RigCalibration, fmi_version: int = 2) -> dict:
    """Where the calibration comes from: the campaign's files, the software and the FMU."""
    c = cal.campaign
    files = [] if c is None else [{"path": str(e.file), "sha256": file_sha256(e.file)} for e in c.entries]
    return {
        "campaign": {"name": "" if c is None else c.name, "manifest": "" if c is None else str(c.path),
                     "sha256": "" if c is None else c.sha256, "files": files},
        "software": {"clamp-classifier": __version__, "python": platform.python_version(),
                     **{p: version(p) for p in ("numpy", "scipy", "fmpy")}},
        "fmu": fmu_identity(fmu_path(fmi_version)),
    }


def _payload(cal: RigCalibration, identity: dict, models: dict | None) -> dict:
    def fit(f):
        return {"scale": f.scale, "interval": f.interval, "df": f.df, "n_clamps": f.n_clamps, "n_torques": f.n_torques}

    def rep(r):
        return {"sd": r.sd, "interval": r.interval, "df": r.df, "n_clamps": r.n_clamps}

    return {"format": RIG_FORMAT, "format_version": RIG_FORMAT_VERSION, **identity,
            "law": cal.law.as_dict(), "scatter": {p: fit(f) for p, f in cal.scatter.items()},
            "repeatability": {"n_clamps": cal.repeatability["n_clamps"],
                              "parameters": {k: rep(v) for k, v in cal.repeatability["parameters"].items()},
                              "features": {k: rep(v) for k, v in cal.repeatability["features"].items()}},
            "prior": cal.prior.as_dict(), "warnings": list(cal.warnings),
            "spec": "spec.toml", "models": models}


def write_identified(cal: RigCalibration, path: Path) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["clamp", "session", "torque_nm", *[c for p in PARAMETERS for c in (p, f"{p}_se")], "rms_relative",
                    "files"])
        for r in cal.rows:
            w.writerow([r.clamp, r.session, "" if r.torque_nm is None else r.torque_nm,
                        *[f"{x:.10g}" for p in PARAMETERS for x in (r.value[p], r.sigma[p])],
                        f"{r.rms_relative:.6g}", ";".join(r.files)])


def _train(spec_text: str, out: Path, train: dict, log, cal: RigCalibration) -> dict:
    """Generate and train in ``RIG.work/`` (resumable); returns the models' summary."""
    work = out.parent / f"{out.name}.work"
    work.mkdir(parents=True, exist_ok=True)
    spec = work / "spec.toml"
    if spec.exists() and spec.read_text(encoding="utf-8") != spec_text:   # another campaign's world: start anew
        shutil.rmtree(work)
        work.mkdir(parents=True)
    spec.write_text(spec_text, encoding="utf-8")
    c = cal.campaign
    rig = {"name": out.name if c is None else c.name, "campaign_sha256": "" if c is None else c.sha256,
           "bundle": str(out)}
    name = out.name if c is None else c.name
    samples = int(train.get("samples", 3000))
    scores, cross = cross_conformal_scores(cal, name=f"rig {name}", folds=int(train.get("folds", 6)),
                                           samples=int(train.get("fold_samples", max(300, samples // 4))),
                                           seed=int(train.get("seed", 20261218)) + 10, work=work / "folds",
                                           workers=train.get("workers"), scheduler=train.get("scheduler"), log=log)
    summary = train_rig_model(spec, work / "train.parquet", work / "model.clamp-model", rows=cal.rows, rig=rig,
                              workers=train.get("workers"), scheduler=train.get("scheduler"), log=log, scores=scores)
    recs = cross.pop("left_out_records", None)
    if recs is not None:       # before and after on the campaign's clamps, each left out (:mod:`.left_out`)
        recs["shipped model"] = left_out.shipped_records(first_sessions(cal.rows))
        summary["left_out"] = left_out.before_after(recs)
    summary["recalibration"]["cross_conformal"] = cross
    pairs_text, drift, drift_notes = rig_pairs_spec_text(cal, name=f"rig {name}", samples=int(train.get("pairs", 2500)),
                                                  seed=int(train.get("seed", 20261218)) + 1)
    baseline = train_rig_baseline(cal, pairs_text, work, work / "baseline.clamp-baseline", rig=rig,
                                  workers=train.get("workers"), scheduler=train.get("scheduler"), log=log)
    return {"single_session": "model.clamp-model", "dataset": "train.parquet", **summary,
            "baseline": {**baseline, "model": "baseline.clamp-baseline", "data_file": "pairs.parquet",
                         "spec": "pairs_spec.toml", "drift": drift, "drift_notes": drift_notes},
            "work": str(work)}


def write_bundle(cal: RigCalibration, out: str | Path, *, overwrite: bool = False, fmi_version: int = 2,
                 train: dict | None = None, log=None) -> Path:
    """Write the rig bundle for ``cal`` to the folder ``out`` (module docstring); returns its path.

    train : None (no model), or ``{"samples": N, "pairs": P, "folds": K, "fold_samples": M, "seed": S, "workers": W,
        "scheduler": ADDRESS}`` to generate the rig's datasets (N single sessions, P pairs) and train its
        single-session and baseline models, the former's levels from K cross-conformal folds of M clamps each
        (:mod:`.cross_conformal`: their scores set the levels; K = 0: none, the campaign only widens them).
    log : progress lines of the training.
    """
    out = Path(out)
    if out.exists() and not overwrite:
        raise CampaignError(f"{out}: exists; choose another --out or pass --overwrite")
    out.parent.mkdir(parents=True, exist_ok=True)
    name = cal.campaign.name if cal.campaign is not None else out.name
    t = train or {}
    spec_text = rig_spec_text(cal.law.rig_law(cal.scatter, name=f"rig law of {name}"), name=f"rig {name}",
                              samples=int(t.get("samples", 3000)), seed=int(t.get("seed", 20261218)))
    models = _train(spec_text, out, t, log, cal) if train is not None else None
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        identity = identity_of(cal, fmi_version)
        (stage / "spec.toml").write_text(spec_text, encoding="utf-8")
        if models is not None:
            work = Path(models.pop("work"))
            for f in ("model.clamp-model", "train.parquet", "baseline.clamp-baseline", "pairs.parquet",
                      "pairs_spec.toml"):
                shutil.copy2(work / f, stage / f)
        (stage / "rig.json").write_text(json.dumps(_payload(cal, identity, models), indent=1, default=float),
                                        encoding="utf-8")
        write_identified(cal, stage / "identified.csv")
        write_report(cal, stage, identity, models)
        if out.exists():
            shutil.rmtree(out)
        stage.rename(out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    if models is not None:
        shutil.rmtree(work, ignore_errors=True)
    return out
