"""The rig bundle: a folder ``RIG/`` holding what a campaign taught, written whole or not at all.

    RIG/rig.json        format, campaign identity (manifest and every recording's sha256), software versions,
                        FMU identity; the law, scatter, repeatability, prior and warnings
    RIG/identified.csv  one row per clamp session: values and standard errors of f_n, zeta, alpha, F_c
    RIG/report.md       the report (:mod:`.report`), with RIG/law.png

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
from .report import write_report

__all__ = ["RIG_FORMAT", "RIG_FORMAT_VERSION", "write_bundle", "identity_of"]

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


def _payload(cal: RigCalibration, identity: dict) -> dict:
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
            "models": None}        # single-session and baseline models for this rig: not yet built (report)


def _write_identified(cal: RigCalibration, path: Path) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["clamp", "session", "torque_nm", *[c for p in PARAMETERS for c in (p, f"{p}_se")], "rms_relative",
                    "files"])
        for r in cal.rows:
            w.writerow([r.clamp, r.session, "" if r.torque_nm is None else r.torque_nm,
                        *[f"{x:.10g}" for p in PARAMETERS for x in (r.value[p], r.sigma[p])],
                        f"{r.rms_relative:.6g}", ";".join(r.files)])


def write_bundle(cal: RigCalibration, out: str | Path, *, overwrite: bool = False, fmi_version: int = 2) -> Path:
    """Write the rig bundle for ``cal`` to the folder ``out`` (module docstring); returns its path."""
    out = Path(out)
    if out.exists() and not overwrite:
        raise CampaignError(f"{out}: exists; choose another --out or pass --overwrite")
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        identity = identity_of(cal, fmi_version)
        (stage / "rig.json").write_text(json.dumps(_payload(cal, identity), indent=1, default=float), encoding="utf-8")
        _write_identified(cal, stage / "identified.csv")
        write_report(cal, stage, identity)
        if out.exists():
            shutil.rmtree(out)
        stage.rename(out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    return out
