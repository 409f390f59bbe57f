"""The demo's summary: ``summary.md`` (the tables the console shows) and ``summary.json`` (every number)."""
from __future__ import annotations

import json
from pathlib import Path

from .stages import Stages


def baseline_summary(baseline_results: list[dict], metrics: dict) -> list[str]:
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


def _rig_lines(rows) -> list[str]:
    lines = ["# clamp demo", "", "## The rig protocol through the FMU (calibrated clamp law) beside Tables 3-5", "",
             "| torque (N m) | level | f FMU (Hz) | f paper | T FMU | T paper |", "|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] == "ok":
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['frequency_hz']:.2f} | "
                         f"{r['paper_frequency_hz']:.1f} | {r['transmissibility']:.2f} | {r['paper_transmissibility']:.2f} |")
        else:
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['status']}: {r['message']} | | | |")
    return lines


def _prediction_lines(predictions) -> list[str]:
    lines = ["", "![curves](transmissibility_per_torque.png) ![backbone](backbone.png)", "",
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
    return lines


def _training_lines(out: Path, training: dict) -> list[str]:
    from ..training_report.report import metrics_markdown

    m = training.get("metrics", {})
    lines = ["", "## Training", "", f"dataset: {training['generate'].get('samples')} samples "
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
    return lines


def write_summary(out: Path, rows, backbone, training, predictions, baseline_results, stages: Stages) -> str:
    """Write ``out/summary.md`` and ``out/summary.json``; returns the markdown."""
    from ..fmu import fmu_identity, fmu_path

    lines = _rig_lines(rows) + _prediction_lines(predictions) + _training_lines(out, training)
    lines += baseline_summary(baseline_results, training.get("metrics", {}))
    lines += ["", "Stage times (s): " + ", ".join(f"{k}: {v}" for k, v in stages.times.items()), ""]
    text = "\n".join(lines)
    (out / "summary.md").write_text(text)
    (out / "summary.json").write_text(json.dumps(
        {"fmu": fmu_identity(fmu_path(2)), "rig_protocol": rows, "backbone": backbone,
         "predictions": predictions, "baseline_predictions": baseline_results, "training": training,
         "stage_seconds": stages.times}, indent=2, default=str))
    return text
