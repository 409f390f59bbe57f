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
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from ..generate.run import generate
from ..generate.spec import parse_spec
from ..model.against_ceiling import parameter_figures
from ..model.dataset import load_dataset
from ..model.evaluate import evaluate_model
from ..model.baseline_data import load_pairs
from ..model.baseline_file import load_baseline_model
from ..model.persistence import load_model
from ..physics.rig_law import KNOTS, PARAMETERS, RigLaw
from ..resources import SHIPPED_BASELINE, installed_model
from .bundle import write_bundle, write_identified
from .calibrate import calibrate_rows
from .false_alarm import clopper_pearson
from .identified import identify_campaign
from .law_fit import PRIOR_SD
from .learning_curve import learning_curve
from .manifest import read_manifest
from .paired_figures import paired_differences
from .rig_drift import DEFAULT_DRIFT
from .rig_model import rig_spec_text
from .study_ceiling import identified_ceiling
from .study_report import report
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


#: the rig's session drift between a clamp's sessions (the ``[pairs]`` sigmas; chosen before any run, not the
#: default world's 3 % damping / 5 % softening / 5 % friction): what the campaign's repeat pairs should find
TRUTH_DRIFT = {"gain_sigma": 0.01, "stiffness_sigma": 0.003, "damping_sigma": 0.04, "cubic_sigma": 0.03,
               "friction_sigma": 0.06}
#: the calibration's design these figures are of (docs/rig-calibration*.md tell the three apart)
DESIGN = "third"
#: new clamps of the test set identified for the ceiling of :mod:`.study_ceiling` (about 3 s of a core each)
CEILING_CLAMPS = 200
#: sessions of the campaign: s1 and s2 are calibrated from; s3 of the re-measured clamps only feeds the
#: learning curve's 16 pairs
MAIN_SESSIONS = ("s1", "s2")


def _campaign(work: Path, spec, drift: dict, log, seed: int = 31) -> tuple[Path, Path]:
    """The campaign's files (every session) and two manifests: all sessions, and the calibrated ones."""
    folder = work / "campaign"
    full, main = folder / "campaign_all.toml", folder / "campaign.toml"
    if not main.exists():
        t0 = time.perf_counter()
        clamps = [(c, t, s + ["s3"] if len(s) > 1 else s) for c, t, s in campaign_clamps("day")]
        truth: dict = {}
        written, _ = write_campaign(folder, clamps, seed=seed, spec=spec, drift=drift, session_truth=truth)
        (folder / "session_truth.json").write_text(json.dumps([[c, s, v] for (c, s), v in truth.items()]))
        written.rename(full)
        blocks = full.read_text(encoding="utf-8").split("\n\n")
        main.write_text("\n\n".join(b for b in blocks if 'session = "s3"' not in b), encoding="utf-8")
        log(f"campaign written ({time.perf_counter() - t0:.0f} s)")
    return full, main


def _identified(work: Path, full: Path, workers: int, log) -> list:
    """Every session of the full campaign identified (kept in work/identified_all.csv for a later run)."""
    csv_path = work / "identified_all.csv"
    campaign = read_manifest(full)
    if csv_path.exists():
        return _identified_rows(csv_path, campaign)
    t0 = time.perf_counter()
    rows = identify_campaign(campaign, workers=workers, progress=lambda d, n, r: log(f"identified {d}/{n}"))
    write_identified(SimpleNamespace(rows=rows), csv_path)
    (work / "identify_seconds.txt").write_text(f"{time.perf_counter() - t0:.1f}")
    return rows


def identification_check(rows: list, truth_file: Path) -> dict:
    """How far each session's identified parameters lie from that session's true ones, against the standard
    errors the identification states: per parameter (fit scale) the RMS error, the RMS stated error and the sd of
    their ratio z (1 when the stated errors are right; above 1 the identification's noise passes for scatter)."""
    from ..physics.rig_law import to_scale

    truth = {(c, s): v for c, s, v in json.loads(truth_file.read_text())}
    out = {}
    for p in PARAMETERS:
        err, se = [], []
        for r in rows:
            t = truth.get((r.clamp, r.session))
            if t is not None and np.isfinite(r.y(p)):
                err.append(r.y(p) - float(to_scale(p, t[p])))
                se.append(r.y_se(p))
        err, se = np.array(err), np.array(se)
        out[p] = {"n": int(len(err)), "rms_error": float(np.sqrt(np.mean(err ** 2))),
                  "rms_stated": float(np.sqrt(np.mean(se ** 2))), "z_sd": float(np.std(err / np.maximum(se, 1e-300)))}
    return out


def _dataset(work: Path, name: str, text: str, workers: int) -> Path:
    """A dataset generated from ``text`` (kept in ``work``)."""
    spec, out = work / f"{name}.toml", work / f"{name}.parquet"
    spec.write_text(text)
    if not out.exists():
        generate(spec, out, workers=workers, progress=False)
    return out


def _oracle(work: Path, truth: RigLaw, prefix: str, samples: int, workers: int, log, session: dict):
    """The model family trained on the rig's TRUE world (its clamps each in a session of the rig's drift): the best
    this model could do with a perfect calibration (kept in work/oracle.clamp-model)."""
    from ..model.persistence import save_model
    from ..model.train import train
    from .rig_model import RIG_FAMILIES

    path = work / "oracle.clamp-model"
    if not path.exists():
        text = rig_spec_text(truth, name=f"{prefix}-oracle", samples=samples, seed=779, session=session)
        data = _dataset(work, "oracle", text, workers)
        save_model(train([str(data)], families=list(RIG_FAMILIES), n_splits=5, log=log), path)
    return load_model(path)


def effective_scatter(spec, drift: dict, torques=(1.0, 2.0, 4.0, 6.0, 9.0, 12.0), draws: int = 4000) -> dict:
    """What a campaign's scatter fit should find on this rig: per parameter, the spread across clamps at a fixed
    torque of ONE session each (the assembly scatter of ``spec`` and one session's ``drift``), as a multiple of
    the default world's (:func:`.shipped_world.scatter_sd`), the mean over the campaign's ``torques`` (Monte
    Carlo on the drawn parameters, no FMU)."""
    from ..generate.sampling import assembly_from_draws
    from ..generate.spec import SCATTERED
    from ..physics.rig_law import identified_parameters, to_scale
    from .shipped_world import scatter_sd
    from .synthetic import drifted

    rng = np.random.default_rng(5)
    ratios = {p: [] for p in PARAMETERS}
    for tau in torques:
        sessions = [drifted(assembly_from_draws(spec, 0, tau, dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED))))),
                            rng, drift)[0] for _ in range(draws)]
        vals = identified_parameters(SimpleNamespace(**{f: np.array([getattr(a, f) for a in sessions])
                                                        for f in ("k", "m", "c", "b", "F_c")}))
        for p in PARAMETERS:
            ratios[p].append(float(np.std(to_scale(p, vals[p]), ddof=1) / scatter_sd(p, tau)))
    return {p: float(np.mean(v)) for p, v in ratios.items()}


def default_world() -> RigLaw:
    """The default world as a rig: the shipped law, the default scatter (the "no harm" check)."""
    return RigLaw.shipped()


def fresh_rig() -> RigLaw:
    """A second draw of the same kind of rig (seed 2027), drawn after the first (seed 2026) had informed two
    design choices (the campaign only widens a level; cross-conformal folds by torque): the figures that no
    choice saw. Chosen, with the design frozen, before its first run."""
    return final_rig(seed=2027)


def third_rig() -> RigLaw:
    """A third draw of the same kind of rig (seed 2028), for the figures of the second design (the world drawn
    as a new clamp's predictive spread, the levels SET by the cross-conformal scores, the test clamps in sessions
    of the rig's drift): the fresh rig (seed 2027) had by then shown the first design's figures, so it too had
    informed a choice. Chosen, with the second design frozen, before its first run."""
    return final_rig(seed=2028)


def fourth_rig() -> RigLaw:
    """A fourth draw (seed 2029), for the figures of the third design (the law's departure with the amplitude the
    campaign supports, the shipped scatter, drift and levels wherever the campaign does not refute them), chosen
    after the default world had shown the second design's harm and before its first run."""
    return final_rig(seed=2029)


#: the study's rigs: name -> (the spec names' prefix, the rig's law, its session drift, the campaign's seed);
#: "final" is the development rig (seed 2026), "fresh" the first design's untouched one, "third" the second's
RIGS = {"final": ("final-rig", final_rig, TRUTH_DRIFT, 31), "fresh": ("fresh-rig", fresh_rig, TRUTH_DRIFT, 41),
        "third": ("third-rig", third_rig, TRUTH_DRIFT, 51), "fourth": ("fourth-rig", fourth_rig, TRUTH_DRIFT, 61),
        "default": ("default-world", default_world, DEFAULT_DRIFT, 31)}


def run(work: Path, samples: int, test: int, workers: int, log=print, rig_name: str = "final") -> dict:
    """The study of rig ``rig_name`` (:data:`RIGS`) in ``work``; each stage whose output is there from an earlier
    run of the same rig is kept (the campaign's files, its identification, the rig bundle, the test sets, the
    oracle model), so a run cut short goes on where it stopped."""
    prefix, make_truth, truth_drift, campaign_seed = RIGS[rig_name]
    truth = make_truth()
    # the rig's new clamps, each measured in one session of the rig's drift (as every campaign session is)
    spec_text = rig_spec_text(truth, name=f"{prefix}-test", samples=test, seed=777, session=truth_drift)
    if (work / "truth.toml").exists() and (work / "truth.toml").read_text() != spec_text:
        raise SystemExit(f"{work}: holds another rig's study; choose another --work")
    (work / "truth.toml").write_text(spec_text)
    full, manifest = _campaign(work, parse_spec(spec_text, str(work / "truth.toml")), truth_drift, log,
                               seed=campaign_seed)
    rows_all = _identified(work, full, workers, log)
    rows = [r for r in rows_all if r.session in MAIN_SESSIONS]
    rig = work / "rig"
    if not (rig / "baseline.clamp-baseline").exists():
        t0 = time.perf_counter()
        cal = calibrate_rows(rows, read_manifest(manifest))
        write_bundle(cal, rig, overwrite=True, train={"samples": samples, "pairs": 2500, "workers": workers}, log=log)
        (work / "calibrate_seconds.txt").write_text(f"{time.perf_counter() - t0:.1f}")
    bundle = json.loads((rig / "rig.json").read_text())
    log("the test clamps and pairs")
    data = load_dataset(work / "test.parquet") if (work / "test.parquet").exists() else \
        load_dataset(_dataset(work, "test", spec_text, workers))
    pairs_text = rig_spec_text(truth, name=f"{prefix}-test-pairs", samples=int(1.5 * test), seed=778,
                               pairs={**truth_drift, "unchanged_share": 0.5})
    test_pairs = load_pairs(_dataset(work, "test_pairs", pairs_text, workers)).frame
    out = {"calibrate_seconds": float((work / "calibrate_seconds.txt").read_text()),
           "identify_seconds": float((work / "identify_seconds.txt").read_text())
           if (work / "identify_seconds.txt").exists() else None,
           "test_clamps": int(len(data.frame)), "samples": samples, "sessions": len(rows),
           "scatter": {p: (f["scale"], f["interval"]) for p, f in bundle["scatter"].items()},
           "warnings": bundle["warnings"], "baseline_bundle": {k: v for k, v in bundle["models"]["baseline"].items()
                                                               if k not in ("dataset",)},
           "truth_drift": truth_drift, "rig": rig_name, "design": DESIGN,
           "scatter_truth": effective_scatter(parse_spec(spec_text, "<truth>"), truth_drift),
           "identification_check": identification_check(rows_all, full.parent / "session_truth.json")}
    simulated, recalibrated = _rig_models(rig / "model.clamp-model", manifest)
    out["recalibration"] = recalibrated.info["rig_calibration"]["recalibration"]
    # the default world's oracle too is this pipeline on the true world (the shipped model had 10000 clamps and
    # three families to choose from: its difference from the rig model is not all the campaign's doing)
    oracle = _oracle(work, truth, prefix, samples, workers, log, truth_drift)
    frames = {}
    for name, model in (("shipped model", load_model(installed_model())), ("rig model", simulated),
                        ("rig model, recalibrated", recalibrated), ("oracle", oracle)):
        metrics, frames[name] = evaluate_model(model, data)
        out[name] = _figures(metrics)
    out["differences"] = paired_differences(frames["shipped model"], frames["rig model, recalibrated"])
    out["differences_oracle"] = paired_differences(frames["oracle"], frames["rig model, recalibrated"])
    try:
        par = parameter_figures(data) or {}
    except ValueError as exc:          # the torque posterior assumes a softening clamp; a rig may harden
        par = {}
        out["ceiling_note"] = f"no Bayes ceiling: {str(exc)[-120:]}"
    out["ceiling"] = {"balanced_accuracy": par.get("balanced_accuracy"), "torque_mae_nm": par.get("torque_mae_nm"),
                      "loosened_balanced_accuracy": par.get("below_7.5_balanced_accuracy")}
    cal = calibrate_rows(rows, read_manifest(manifest))
    out["ceiling_identified"] = identified_ceiling(
        data.frame, parse_spec(spec_text, str(work / "truth.toml")), cal,
        {k: frames[k] for k in ("rig model, recalibrated", "oracle", "shipped model")}, n=CEILING_CLAMPS,
        workers=workers, cache=work / "ceiling_identified.json", log=log)
    out["baseline"] = {name: baseline_rates(load_baseline_model(path), test_pairs) for name, path in
                       (("shipped baseline model", SHIPPED_BASELINE), ("rig baseline model", rig / "baseline.clamp-baseline"))}
    out["learning_curve"] = learning_curve(rows_all, truth)
    return out


def baseline_rates(model, frame) -> dict:
    """False alarms (unchanged pairs flagged) and detection of losses over 30 % and over 0 of ``model`` on the
    paired rows ``frame``, each with its count and its 90 % Clopper-Pearson interval."""
    f = frame[frame["status"].eq("ok")].reset_index(drop=True)
    answer = model.answer(f)
    keep = np.asarray(answer["complete"], bool)
    flag = np.asarray(answer["change"], bool)[keep]
    g = f[keep]
    unchanged = g["unchanged"].to_numpy(bool)
    frac = g["loss_fraction"].to_numpy(float)
    out = {"n": int(keep.sum()), "incomplete": int((~keep).sum())}
    for name, sel in (("false_alarm", unchanged), ("detected_loss_gt_30pct", ~unchanged & (frac > 0.3)),
                      ("detected_any_loss", ~unchanged)):
        k, n = int(flag[sel].sum()), int(sel.sum())
        out[name] = {"rate": k / n if n else None, "k": k, "n": n, "interval": list(clopper_pearson(k, n)) if n else None}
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
    saved, its levels set again on the campaign's clamps (:mod:`.recalibrate`)."""
    from ..model.predictive import PredictiveCalibration

    simulated = load_model(path)
    old = simulated.info.get("rig_calibration", {}).get("recalibration", {}).get("sets", {})
    for sm in simulated.set_models:
        o = old.get(sm.name, {}).get("old")
        if o:
            sm.calibration = PredictiveCalibration.from_levels(simulated.coverage, o["interval_level"], o["set_levels"])
    return simulated, load_model(path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="the rig-calibration study (issue 21)")
    ap.add_argument("--out", default="docs/rig-calibration.md")
    ap.add_argument("--samples", type=int, default=3000)
    ap.add_argument("--test", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--work", help="keep the campaign, bundle and test set here")
    ap.add_argument("--rig", choices=tuple(RIGS), default="final",
                    help="final: the development rig unlike the default world (seed 2026); fresh: another draw "
                         "(seed 2027), the first design's untouched rig; third: a third (seed 2028), the second "
                         "design's; fourth: a fourth (seed 2029), the third design's; default: the default world itself (no harm)")
    args = ap.parse_args(argv)
    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="rig-study-"))
    work.mkdir(parents=True, exist_ok=True)
    r = run(work, args.samples, args.test, args.workers, rig_name=args.rig)
    (work / "study.json").write_text(json.dumps(r, indent=1, default=float))
    Path(args.out).write_text(report(r))
    print(report(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
