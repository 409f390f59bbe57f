"""The rig-calibration study (issue 21): a rig unlike the default world, calibrated from a campaign of 24 labelled
clamps and 8 repeat pairs written as files, and the shipped model against the rig's model on new clamps of that
rig, beside the rig's ceiling. Writes ``docs/rig-calibration.md``.

The rig (kept for these figures, never used to choose anything in :mod:`classifier.campaign`): a
:class:`~classifier.physics.rig_law.RigLaw` whose departures from the shipped law are one draw (seed 2026) of a
Gaussian process as wide as the law fit's prior but with a shorter correlation length (0.5 in ln torque against
the fit's 0.8), so the truth is not a sample of what the fit assumes, and a third of the default assembly
scatter. (Chosen before any run of this study.)

    python -m classifier.campaign.study --out docs/rig-calibration.md [--samples 3000] [--test 400] [--workers 2]

Figures: severity-set coverage and mean size, torque MAE and interval coverage, loosened (< 7.5 N m) balanced
accuracy, for the shipped model and for the rig's model, and the Bayes ceiling on the true parameters under the
rig's own world (:func:`classifier.model.against_ceiling.parameter_figures`).
"""
from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from ..generate.run import generate
from ..generate.spec import parse_spec
from ..model.against_ceiling import parameter_figures
from ..model.dataset import load_dataset
from ..model.evaluate import evaluate_model
from ..model.persistence import load_model
from ..physics.rig_law import KNOTS, PARAMETERS, RigLaw
from ..resources import installed_model
from .bundle import write_bundle
from .calibrate import calibrate, calibrate_rows
from .law_fit import PRIOR_SD
from .manifest import read_manifest
from .rig_model import rig_spec_text
from .synthetic import campaign_clamps, write_campaign

__all__ = ["final_rig", "main"]

def final_rig(seed: int = 2026, width: float = 1.0, length: float = 0.5, scale: float = 1 / 3) -> RigLaw:
    """The study's rig (module docstring)."""
    rng = np.random.default_rng(seed)
    d = np.log(KNOTS)[:, None] - np.log(KNOTS)[None, :]
    corr = np.exp(-d ** 2 / (2 * length ** 2)) + 1e-9 * np.eye(len(KNOTS))
    chol = np.linalg.cholesky(corr)
    dep = {p: width * PRIOR_SD[p] * (chol @ rng.standard_normal(len(KNOTS))) for p in PARAMETERS}
    return RigLaw(dep, {p: scale for p in PARAMETERS}, f"final rig (seed {seed})")


def _figures(metrics: dict) -> dict:
    return {"set_coverage": metrics.get("set_coverage"), "set_mean_size": metrics.get("set_mean_size"),
            "torque_mae_nm": metrics.get("torque_mae_nm"), "interval_coverage": metrics.get("interval_coverage"),
            "loosened_balanced_accuracy": (metrics.get("loosened") or {}).get("balanced_accuracy"),
            "balanced_accuracy": metrics.get("balanced_accuracy")}


def run(work: Path, samples: int, test: int, workers: int, log=print) -> dict:
    """The study in ``work``; each stage whose output is there from an earlier run of the same rig is kept
    (the campaign's files, the rig bundle, the test set), so a run cut short goes on where it stopped."""
    truth = final_rig()
    spec_text = rig_spec_text(truth, name="final-rig-test", samples=test, seed=777)
    if (work / "truth.toml").exists() and (work / "truth.toml").read_text() != spec_text:
        raise SystemExit(f"{work}: holds another rig's study; choose another --work")
    (work / "truth.toml").write_text(spec_text)
    spec = parse_spec(spec_text, str(work / "truth.toml"))
    clamps = campaign_clamps("day")
    manifest = work / "campaign" / "campaign.toml"
    if not manifest.exists():
        t0 = time.perf_counter()
        manifest, _ = write_campaign(work / "campaign", clamps, seed=31, spec=spec)
        log(f"campaign written ({time.perf_counter() - t0:.0f} s)")
    rig = work / "rig"
    if not (rig / "model.clamp-model").exists():
        t0 = time.perf_counter()
        campaign = read_manifest(manifest)
        if (work / "identified").exists():     # an earlier run's identification (the costly part) of these files
            cal = calibrate_rows(_identified_rows(work / "identified" / "identified.csv", campaign), campaign)
        else:
            cal = calibrate(campaign, workers=workers, progress=lambda d, n, r: log(f"identified {d}/{n}"))
        write_bundle(cal, rig, overwrite=True, train={"samples": samples, "workers": workers}, log=log)
        (work / "identified").mkdir(exist_ok=True)
        shutil.copy2(rig / "identified.csv", work / "identified" / "identified.csv")
        (work / "calibrate_seconds.txt").write_text(f"{time.perf_counter() - t0:.1f}")
    bundle = json.loads((rig / "rig.json").read_text())
    t_cal = float((work / "calibrate_seconds.txt").read_text())
    log(f"calibrated in {t_cal:.0f} s; the test clamps")
    if not (work / "test.parquet").exists():
        generate(work / "truth.toml", work / "test.parquet", workers=workers, progress=False)
    data = load_dataset(work / "test.parquet")
    out = {"calibrate_seconds": t_cal, "test_clamps": int(len(data.frame)), "samples": samples,
           "scatter": {p: (f["scale"], f["interval"]) for p, f in bundle["scatter"].items()},
           "warnings": bundle["warnings"]}
    simulated, recalibrated = _rig_models(rig / "model.clamp-model", manifest)
    out["recalibration"] = recalibrated.info["rig_calibration"]["recalibration"]
    for name, model in (("shipped model", load_model(installed_model())), ("rig model", simulated),
                        ("rig model, recalibrated", recalibrated)):
        metrics, _ = evaluate_model(model, data)
        out[name] = _figures(metrics)
    par = parameter_figures(data) or {}
    out["ceiling"] = {"balanced_accuracy": par.get("balanced_accuracy"), "torque_mae_nm": par.get("torque_mae_nm"),
                      "loosened_balanced_accuracy": par.get("below_7.5_balanced_accuracy")}
    return out


def _identified_rows(csv_path: Path, campaign) -> list:
    """Identified rows read back from a bundle's identified.csv, with the features of their recordings."""
    import csv

    from ..features import compute_features
    from ..rig.dispatch import load_curves
    from .identified import IdentifiedSession

    by_key = {(s.clamp, s.session): s for s in campaign.sessions}
    rows = []
    for r in csv.DictReader(open(csv_path, encoding="utf-8")):
        s = by_key[(r["clamp"], r["session"])]
        curves = [c for e in s.entries for c in load_curves(e.file)]
        rows.append(IdentifiedSession(s.clamp, s.session, s.torque_nm, tuple(str(f) for f in s.files),
                                      {p: float(r[p]) for p in PARAMETERS}, {p: float(r[f"{p}_se"]) for p in PARAMETERS},
                                      {k: float(v) for k, v in compute_features(curves).items()
                                       if v is not None and np.isfinite(v)}, float(r["rms_relative"])))
    return rows


def _rig_models(path: Path, manifest: Path):
    """The rig model with its simulated conformal levels (restored from what the recalibration recorded) and as
    saved, its levels widened where the campaign's clamps asked for it."""
    from ..model.predictive import PredictiveCalibration

    simulated = load_model(path)
    old = simulated.info.get("rig_calibration", {}).get("recalibration", {}).get("sets", {})
    for sm in simulated.set_models:
        o = old.get(sm.name, {}).get("old")
        if o:
            sm.calibration = PredictiveCalibration.from_levels(simulated.coverage, o["interval_level"], o["set_levels"])
    return simulated, load_model(path)


def _fmt(v, d=3):
    return "-" if v is None else f"{v:.{d}f}"


def report(r: dict) -> str:
    rows = [("severity-set coverage (stated 0.90)", "set_coverage"), ("mean set size (classes)", "set_mean_size"),
            ("torque MAE (N m)", "torque_mae_nm"), ("torque interval coverage (stated 0.90)", "interval_coverage"),
            ("loosened (< 7.5 N m) balanced accuracy", "loosened_balanced_accuracy"),
            ("3-class balanced accuracy", "balanced_accuracy")]
    lines = ["# Calibrated to a rig unlike the default world", "",
             "Generated by `python -m classifier.campaign.study` (module docstring: the rig, never used to choose "
             "anything in `classifier/campaign/`). A campaign of 24 labelled clamps (6 torques x 4) and 8 repeat "
             "pairs, written as TDMS and CSV files by the FMU, calibrated with `clamp calibrate --train` "
             f"({r['samples']} simulated clamps of the fitted world; {r['calibrate_seconds']:.0f} s on 2 loaded "
             f"cores); then {r['test_clamps']} new clamps of the rig.", "",
             "| figure (new clamps of the rig) | shipped model | rig model (levels from its simulated world) | "
             "rig model (levels widened by the campaign's 24 clamps) | ceiling: true parameters (Bayes, the rig's world) |",
             "|---|---|---|---|---|"]
    for label, key in rows:
        lines.append(f"| {label} | {_fmt(r['shipped model'][key])} | {_fmt(r['rig model'][key])} | "
                     f"{_fmt(r['rig model, recalibrated'][key])} | {_fmt(r['ceiling'].get(key))} |")
    rc = next(iter(r["recalibration"]["sets"].values()), {})
    lines += ["", f"Recalibration on the campaign (the first feature set): interval level "
              f"{_fmt(rc.get('old', {}).get('interval_level'))} -> {_fmt(rc.get('new', {}).get('interval_level'))} "
              f"({rc.get('interval_clamps')} clamps inside the law's range), set levels "
              f"{rc.get('set_coverage')} ({', '.join(rc.get('thin_classes', [])) or 'no class'} too thin for a level of "
              "its own at 24 clamps); the rig law was fitted to the same clamps (not quite exchangeable with new ones)."]
    lines += ["", "Scatter the campaign found (multiple of the default world's; the rig's truth: 0.33): " +
              ", ".join(f"{p} {_fmt(s, 2)} ({_fmt(ci[0], 2)}-{_fmt(ci[1], 2)})" if ci else f"{p} n/a"
                        for p, (s, ci) in r["scatter"].items()) + ".", "",
              "Warnings of the calibration: " + ("; ".join(r["warnings"]) or "none") + ".", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="the rig-calibration study (issue 21)")
    ap.add_argument("--out", default="docs/rig-calibration.md")
    ap.add_argument("--samples", type=int, default=3000)
    ap.add_argument("--test", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--work", help="keep the campaign, bundle and test set here")
    args = ap.parse_args(argv)
    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="rig-study-"))
    work.mkdir(parents=True, exist_ok=True)
    r = run(work, args.samples, args.test, args.workers)
    (work / "study.json").write_text(json.dumps(r, indent=1, default=float))
    Path(args.out).write_text(report(r))
    print(report(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
