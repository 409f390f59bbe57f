"""``clamp demo [--out DIR]``: the main job, end to end.

1. builds (or finds) the ClampPipe FMU;
2. runs the paper's rig protocol through it (base sine up-sweep 110-150 Hz at 1 Hz/s, 1 g and
   2 g, g = 9.8 m/s^2) with the calibrated clamp law at 1, 5 and 10 N m, beside Tables 3-5;
3. the backbone: resonance against response amplitude from sweeps at five levels, beside HB1's;
4. generates a small dataset (``datasets/specs/demo.toml``) and trains a model on it (two families
   each for severity and torque, three folds: enough to show every step; ``clamp train`` compares all
   five families on five folds);
5. writes sample rig recordings (CSV, 5 kHz, with sensor noise and offsets) of three clamps at
   1 g and 2 g, and predicts their severity from the files, as ``clamp predict`` does;
6. the baseline mode: a small paired set (``datasets/specs/pairs_small.toml`` at 120 pairs, half of them
   unchanged), the baseline model trained on it (its section in the report, cross-validated), and one
   clamp measured at installation (10 N m) and again unchanged and after a loss (to 4 N m), predicted
   against its own baseline as ``clamp predict --baseline`` does;
7. leaves the pictures and a summary (``summary.md``, ``summary.json``) in DIR.
"""
from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

from ..units import G_PAPER
from ..fmu_enums import Spring
from ..resources import data_file
from .errors import FLAGGED, OK

TORQUES = (1.0, 5.0, 10.0)
BACKBONE_LEVELS_G = (0.5, 1.0, 1.5, 2.0, 2.5)
DEMO_SPEC = data_file("specs/demo.toml")
#: What the demo trains: enough to show family comparison, calibration and the report, in about a minute.
DEMO_TRAINING = dict(families=["logistic"], n_splits=3)
PAIRS_SPEC = data_file("specs/pairs_small.toml")
#: the demo's paired set: pairs_small.toml with more pairs, half unchanged (>= 49 unchanged pairs give the
#: 2 % false-alarm threshold a finite value)
DEMO_PAIRS = {"samples = 8": "samples = 120", "unchanged_share = 0.3": "unchanged_share = 0.5"}
#: the clamp of the baseline stage: installed at 10 N m, re-measured unchanged and after a loss to 4 N m
BASELINE_CLAMP = {"installation": 10.0, "unchanged": 10.0, "after a loss": 4.0}


class _Stages:
    """Prints each stage with its duration."""

    def __init__(self):
        self.t0 = time.time()
        self.times = {}

    def start(self, name: str):
        self.name, self.t = name, time.time()
        print(f"[{time.time() - self.t0:6.1f} s] {name} ...", flush=True)

    def done(self):
        self.times[self.name] = round(time.time() - self.t, 1)


def _rig_protocol(fmu, out: Path, stages: _Stages, plt) -> list[dict]:
    from ..fmu.rig_protocol import run_sweep
    from ..paper_data import rig_tables
    from ..protocol import Protocol

    stages.start("rig protocol at 1, 5, 10 N m, 1 g and 2 g (Tables 3-5)")
    table = rig_tables()
    rows, curves = [], {}
    for _, row in table.iterrows():
        torque, level = float(row.torque_nm), float(row.level_g)
        curve, status, message = run_sweep(fmu, {"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                           Protocol.sweep(tolerance=1e-7))
        if curve is None:
            rows.append(dict(torque_nm=torque, level_g=level, status=status, message=message))
            continue
        f, T = curve.peak()
        curves[(torque, level)] = curve
        rows.append(dict(torque_nm=torque, level_g=level, status=status, frequency_hz=round(f, 2),
                         paper_frequency_hz=float(row.frequency_hz), transmissibility=round(T, 2),
                         paper_transmissibility=float(row.transmissibility)))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.6), sharey=True)
    for ax, torque in zip(axes, TORQUES):
        paper = table[table.torque_nm == torque]
        for level, color, style, marker in ((1.0, "C0", "-", "o"), (2.0, "C3", "--", "s")):
            c = curves.get((torque, level))
            if c is not None:
                ax.plot(c.frequency, c.transmissibility, style, color=color, label=f"FMU, base {level:g} g")
            pts = paper[paper.level_g == level]
            ax.plot(pts.frequency_hz, pts.transmissibility, marker, color=color, ms=8,
                    mfc=color if level == 1.0 else "white", mew=1.5, ls="none",
                    label=f"paper peak, base {level:g} g (Tables 3-5)")
        ax.set_title(f"clamp tightened to {torque:g} N m")
        ax.set_xlabel("base frequency (Hz)")
        ax.set_xlim(110, 150)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_ylabel("transmissibility (-)")
    fig.suptitle("Rig protocol through the FMU, calibrated clamp law: 110-150 Hz up-sweep at 1 Hz/s, "
                 "base 1 g and 2 g (g = 9.8 m/s^2)")
    fig.tight_layout()
    fig.savefig(out / "transmissibility_per_torque.png", dpi=120)
    plt.close(fig)
    stages.done()
    return rows


def _backbone(fmu, out: Path, stages: _Stages, plt) -> list[dict]:
    """Resonance frequency against the displacement amplitude at resonance, FMU sweeps and HB1."""
    import numpy as np

    from ..fmu.rig_protocol import run_sweep
    from ..physics.clamp_law import clamp_parameters
    from ..protocol import Protocol
    from ..physics.harmonic_balance import hb1_backbone

    stages.start("backbone: sweeps at 0.5-2.5 g")
    points = []
    fig, ax = plt.subplots(figsize=(7, 5))
    for torque, color in zip(TORQUES, ("C3", "C1", "C0")):
        law = clamp_parameters(torque)
        m, k, b = float(law.m), float(law.k), float(law.b)
        f_res, amp = [], []
        for level in BACKBONE_LEVELS_G:
            curve, status, _ = run_sweep(fmu, {"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                         Protocol.sweep(f_low=120.0, f_high=145.0, tolerance=1e-6))
            if curve is None:
                continue
            f, T = curve.peak()
            w = 2 * np.pi * f
            # relative displacement amplitude at resonance from the transmissibility: |x| ~ T A / w^2
            a = T * level * G_PAPER / w ** 2
            f_res.append(f)
            amp.append(a)
            points.append(dict(torque_nm=torque, level_g=level, resonance_hz=round(f, 3), amplitude_m=a))
        ax.plot(np.array(amp) * 1e3, f_res, "o", color=color, label=f"{torque:g} N m, FMU sweeps")
        a_line = np.linspace(0.0, max(amp) * 1.1, 50)
        W = hb1_backbone(a_line, np.sqrt(k / m), b / m)
        ax.plot(a_line * 1e3, W / (2 * np.pi), "-", color=color, lw=1, label=f"{torque:g} N m, harmonic-balance backbone")
    ax.set_xlabel("displacement amplitude at resonance (mm)")
    ax.set_ylabel("resonance frequency (Hz)")
    ax.set_title("Softening backbone of the calibrated clamp law: sweeps at base 0.5-2.5 g")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "backbone.png", dpi=120)
    plt.close(fig)
    stages.done()
    return points


def _fresh_dataset(spec, data: Path) -> dict:
    """Generate ``data`` from ``spec`` anew (an earlier run's file and parts removed)."""
    from ..generate.run import generate

    if data.exists():
        data.unlink()
    shutil.rmtree(data.with_name(data.name + ".parts"), ignore_errors=True)
    return generate(str(spec), str(data))


def _train(out: Path, stages: _Stages):
    from ..model import train
    from ..model.persistence import save_model

    stages.start(f"generating the demo dataset ({DEMO_SPEC.name})")
    gen = _fresh_dataset(DEMO_SPEC, out / "train.parquet")
    stages.done()
    stages.start("training (one family, 3-fold cross-validation grouped by assembly, conformal calibration)")
    model = train([str(out / "train.parquet")], **DEMO_TRAINING)
    model_path = out / "demo.clamp-model"
    save_model(model, model_path)
    stages.done()
    return model, model_path, {"generate": gen}


def _train_baseline(out: Path, stages: _Stages):
    """The small paired set and the baseline model trained on it (saved as DIR/demo.clamp-baseline)."""
    from ..model.baseline_data import load_pairs
    from ..model.baseline_file import save_baseline_model
    from ..model.train import train_baseline

    stages.start(f"generating the paired set ({PAIRS_SPEC.name} at 120 pairs) and training the baseline model")
    text = PAIRS_SPEC.read_text()
    for old, new in DEMO_PAIRS.items():
        if old not in text:
            raise RuntimeError(f"{PAIRS_SPEC}: no line {old!r} to set for the demo's paired set")
        text = text.replace(old, new)
    (out / "pairs.toml").write_text(text)
    gen = _fresh_dataset(out / "pairs.toml", out / "pairs.parquet")
    pairs = load_pairs(out / "pairs.parquet")
    baseline = train_baseline(pairs, n_splits=DEMO_TRAINING["n_splits"])
    path = save_baseline_model(baseline, out / "demo.clamp-baseline", info=baseline.info)
    stages.done()
    return baseline, pairs, path, gen


def _report(out: Path, model, baseline, pairs, stages: _Stages) -> dict:
    from ..training_report.baseline_report import BaselinePairs
    from ..training_report.report import write_report

    stages.start("report (grouped cross-validation of both modes, the baseline mode beside its ceilings)")
    write_report(model, out / "report", importance_repeats=1, pairs=BaselinePairs(baseline, pairs))
    stages.done()
    for png in sorted((out / "report").glob("confusion_*.png"))[:1]:
        shutil.copy(png, out / "confusion_matrix.png")
    return json.loads((out / "report" / "metrics.json").read_text())


def _baseline_predictions(out: Path, baseline_path: Path, stages: _Stages) -> list[dict]:
    """One clamp recorded in the paired set's protocol at installation and twice later, against its baseline."""
    from ..fmu import ClampPipe
    from ..generate.spec import load_spec
    from ..predict_baseline import predict_with_baseline
    from ..rig.csv_io import write_csv
    from ..rig.synthesize import synthesize_recording

    stages.start("a clamp against its own baseline: installation, unchanged, after a loss (CSV recordings)")
    proto = load_spec(out / "pairs.toml").protocol
    rec_dir = out / "recordings"
    rec_dir.mkdir(exist_ok=True)
    sessions = {}
    with ClampPipe(2) as fmu:
        for k, (name, torque) in enumerate(BASELINE_CLAMP.items()):
            sessions[name] = []
            for level in (1.0, 2.0):
                rec = synthesize_recording({"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up", sample_rate=2000.0,
                                           f_low=proto.swept[0], f_high=proto.swept[1], rate=proto.rate_hz_per_s, noise=0.002,
                                           seed=100 + 10 * k + int(level), fmu=fmu)
                path = rec_dir / f"baseline_clamp_{name.replace(' ', '_')}_{level:g}g_up.csv"
                write_csv(rec, path)
                sessions[name].append(path)
    results = []
    for name in ("unchanged", "after a loss"):
        r = predict_with_baseline(sessions["installation"], sessions[name], baseline_path)
        r.update(session=name, true_torque_now_nm=BASELINE_CLAMP[name],
                 true_preload_loss_nm=BASELINE_CLAMP["installation"] - BASELINE_CLAMP[name],
                 command=baseline_command(baseline_path, sessions["installation"], sessions[name]))
        results.append(r)
    stages.done()
    return results


def _recordings_and_predictions(out: Path, model_path: Path, stages: _Stages) -> list[dict]:
    from ..fmu import ClampPipe
    from ..predict import predict_files
    from ..rig.csv_io import write_csv
    from ..rig.synthesize import synthesize_recording

    stages.start("sample rig recordings (CSV, 5 kHz, noise and offsets) and their prediction")
    rec_dir = out / "recordings"
    rec_dir.mkdir(exist_ok=True)
    results = []
    with ClampPipe(2) as fmu:
        for torque in TORQUES:
            files = []
            for level in (1.0, 2.0):
                rec = synthesize_recording({"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up", sample_rate=5000.0,
                                           noise=0.002, dc_offset=(0.01, -0.02), seed=int(10 * torque + level),
                                           fmu=fmu)
                path = rec_dir / f"clamp_{torque:g}Nm_{level:g}g_up.csv"
                write_csv(rec, path)
                files.append(path)
            r = predict_files(files, model_path).to_dict()
            r["true_torque_nm"] = torque
            results.append(r)
    stages.done()
    return results


def baseline_command(model: Path, baseline_files, today_files) -> str:
    """The ``clamp predict`` line that answers ``today_files`` against ``baseline_files`` with ``model``."""
    return (f"clamp predict --baseline-model {model} --baseline {' '.join(map(str, baseline_files))} -- "
            f"{' '.join(map(str, today_files))}")


def _baseline_summary(baseline_results: list[dict], metrics: dict) -> list[str]:
    """The baseline stage in the summary: the clamp's two answers (each with the command that gives it),
    the report's section pointer."""
    commands = [f"`{r['command']}`" for r in baseline_results if r.get("command")]
    lines = ["", "## Against the clamp's own baseline (a small paired set)", "",
             "One clamp installed at 10 N m (the law's nominal assembly), recorded at installation and later in "
             "the paired set's protocol, answered by the baseline model trained on 120 pairs "
             "(`demo.clamp-baseline`; without `--baseline-model`, `clamp predict --baseline` uses the shipped "
             "baseline model instead, trained on 2,500 pairs, and answers differently). The same answers from "
             "the command line:", "", *[f"    {c.strip('`')}" for c in commands], "",
             "| today | true preload lost (N m) | change beyond repeatability | preload lost (N m), 90 % interval | "
             "severity now (90 % set) |", "|---|---|---|---|---|"]
    for r in baseline_results:
        lo, hi = r["preload_loss_interval_nm"]
        lines.append(f"| {r['session']} ({r['true_torque_now_nm']:g} N m) | {r['true_preload_loss_nm']:g} | "
                     f"{'yes' if r['change_exceeds_repeatability'] else 'no'} | {r['preload_loss_nm']:.2f} "
                     f"({lo:.2f} - {hi:.2f}) | {' or '.join(r['severity_set']) or 'not given'} |")
    section = metrics.get("baseline_mode", {})
    fig = section.get("figures", {}).get("model")
    if fig:
        lines += ["", f"Cross-validated on the {section['n_train']} complete pairs: loosened balanced accuracy "
                  f"{fig['loosened_balanced_accuracy']:.3f}, preload-loss MAE {fig['loss_mae_nm']:.2f} N m, false "
                  f"alarms {fig['false_alarm_rate']:.3f}; the report's baseline section puts them beside the "
                  "targets and the ceilings. The shipped baseline model (2,500 pairs) and its held-out figures are in "
                  "docs/default-model/report.md."]
    return lines


def _summary(out: Path, rows, backbone, training, predictions, baseline_results, stages: _Stages) -> str:
    from ..fmu import fmu_identity, fmu_path

    lines = ["# clamp demo", "", "## The rig protocol through the FMU (calibrated clamp law) beside Tables 3-5", "",
             "| torque (N m) | level | f FMU (Hz) | f paper | T FMU | T paper |", "|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] == "ok":
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['frequency_hz']:.2f} | "
                         f"{r['paper_frequency_hz']:.1f} | {r['transmissibility']:.2f} | {r['paper_transmissibility']:.2f} |")
        else:
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['status']}: {r['message']} | | | |")
    lines += ["", "![curves](transmissibility_per_torque.png) ![backbone](backbone.png)", "",
              "## Predictions from the sample recordings (model trained on the demo dataset)", "",
              "| clamp | severity (90 % set) | probabilities (severe/loose/tight) | torque (N m) | 90 % interval | "
              "in domain | physics torque (identified parameters under the law's scatter) |",
              "|---|---|---|---|---|---|---|"]
    for p in predictions:
        pr = p["probabilities"]
        lo, hi = p["torque_interval_nm"]
        ph = p.get("physics") or {}
        phys = (f"{ph['torque_nm']:.2f} ({ph['interval_nm'][0]:.2f} - {ph['interval_nm'][1]:.2f}), {ph['severity']}"
                if ph else "-")
        members = " or ".join(p["severity_set"]) or "not given"
        lines.append(f"| {p['true_torque_nm']:g} N m | {members} | "
                     f"{pr.get('severe', 0):.2f} / {pr.get('loose', 0):.2f} / {pr.get('tight', 0):.2f} | "
                     f"{p['torque_nm']:.2f} | {lo:.2f} - {hi:.2f} | {'yes' if p['in_training_domain'] else 'no'} | {phys} |")
    from ..training_report.report import metrics_markdown

    m = training.get("metrics", {})
    lines += ["", "## Training", "", f"dataset: {training['generate'].get('samples')} samples "
              f"({training['generate'].get('status_counts')}) in {training['generate'].get('seconds', 0):.0f} s; "
              "report, metrics and pictures in `report/` (report.md).", ""]
    for name, rec in (m.get("info", {}).get("metrics", {}) or {}).items():
        lines += [metrics_markdown(rec["cv"], f"grouped cross-validation, feature set {name} ({rec['family']}, "
                                              f"{rec['n_rows']} rows)"), ""]
        break                                       # the richest set: the one the recordings use
    lines += ["![confusion](confusion_matrix.png) ![calibration](report/" +
              next((q.name for q in sorted((out / "report").glob("calibration_*.png"))), "") + ")", "",
              "The demo trains on 600 assemblies to show the steps; the shipped model (10,000 assemblies) and its "
              "held-out figures beside the ceiling are in docs/default-model/."]
    lines += _baseline_summary(baseline_results, m)
    lines += ["", "Stage times (s): " + ", ".join(f"{k}: {v}" for k, v in stages.times.items()), ""]
    text = "\n".join(lines)
    (out / "summary.md").write_text(text)
    (out / "summary.json").write_text(json.dumps(
        {"fmu": fmu_identity(fmu_path(2)), "rig_protocol": rows, "backbone": backbone,
         "predictions": predictions, "baseline_predictions": baseline_results, "training": training,
         "stage_seconds": stages.times}, indent=2, default=str))
    return text


def run_demo(out: Path) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..fmu import ClampPipe, fmu_path

    out.mkdir(parents=True, exist_ok=True)
    stages = _Stages()
    stages.start("building / locating the ClampPipe FMU")
    path = fmu_path(2)
    stages.done()
    with ClampPipe(2, path) as fmu:
        rows = _rig_protocol(fmu, out, stages, plt)
        backbone = _backbone(fmu, out, stages, plt)
    model, model_path, training = _train(out, stages)
    baseline, pairs, baseline_path, training["generate_pairs"] = _train_baseline(out, stages)
    training["metrics"] = _report(out, model, baseline, pairs, stages)
    predictions = _recordings_and_predictions(out, model_path, stages)
    baseline_results = _baseline_predictions(out, baseline_path, stages)
    text = _summary(out, rows, backbone, training, predictions, baseline_results, stages)
    print(text.split("## Training")[0])
    print("\n".join(_baseline_summary(baseline_results, training["metrics"])).strip() + "\n")
    print(f"pictures and summary in {out}/ ({time.time() - stages.t0:.0f} s)")
    return OK if all(r["status"] == "ok" for r in rows) else FLAGGED


def run(args) -> int:
    return run_demo(Path(args.out))


def add_parser(sub):
    d = sub.add_parser("demo", help="the main job: the paper's rig protocol through the FMU, end to end",
                       description="Build the FMU, run the paper's rig protocol at 1, 5 and 10 N m beside Tables 3-5, "
                                   "draw the backbone, generate a small dataset, train on it and predict three clamps "
                                   "from sample rig recordings; pictures and summary.md go to DIR.")
    d.add_argument("--out", default="out/demo", metavar="DIR", help="output folder (default out/demo)")
    d.set_defaults(func=run, _parser=d)
    return d
