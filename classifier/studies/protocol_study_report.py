"""The protocol study's recommendation and its Markdown report (``docs/protocol-study.md``).

:func:`recommend` applies one stated rule: a candidate qualifies when, on none of the criteria
(:data:`CRITERIA`: the baseline model's loosened balanced accuracy and preload-loss MAE, the single-session
3-class balanced accuracy), it is significantly worse than the best candidate on that criterion (the 90 %
bootstrap interval of the paired difference on the same clamps excludes zero on the wrong side); the
recommended protocol is the qualifying one with the fewest rig minutes. :func:`write_markdown` writes the
tables (per candidate against rig minutes, the ceilings beside every figure, the paired differences to the
reference) and the recommendation with its numbers.
"""
from __future__ import annotations

import math
from pathlib import Path

from ..model.baseline_figures import TARGETS
from .protocol_study_stats import paired_difference

#: (mode, figure, +1 higher is better / -1 lower is better, label)
CRITERIA = (("pairs", "loosened_balanced_accuracy", +1, "baseline loosened BA"),
            ("pairs", "loss_mae_nm", -1, "baseline preload-loss MAE"),
            ("single", "balanced_accuracy", +1, "single-session 3-class BA"))


def point(study: dict, name: str, mode: str, figure: str) -> float:
    """The model's held-out value of ``figure`` for candidate ``name`` in ``mode`` (single / pairs)."""
    c = study["candidates"][name]
    return c["single"][figure]["model"] if mode == "single" else c["pairs"]["measured"][figure]


def recommend(study: dict, rows: dict, n_boot: int) -> dict:
    """The recommendation (see the module docstring): {"name", "qualifying", "criteria", "targets",
    "any_reaches_targets"}; ``rows`` are the per-row answers {name: {"single": ..., "pairs": ...}}."""
    names = list(study["candidates"])
    qualifying = set(names)
    criteria = []
    for mode, fig, sign, label in CRITERIA:
        best = max(names, key=lambda n: sign * point(study, n, mode, fig))
        verdict = {}
        for n in names:
            if n == best:
                continue
            d = paired_difference(rows[best][mode], rows[n][mode], n_boot)[fig]
            worse = d["high"] < 0 if sign > 0 else d["low"] > 0
            verdict[n] = {"diff": d["diff"], "low": d["low"], "high": d["high"], "worse": bool(worse)}
            if worse:
                qualifying.discard(n)
        criteria.append({"mode": mode, "figure": fig, "label": label, "best": best, "vs_best": verdict})
    mins = {n: study["candidates"][n]["rig_minutes"] for n in names}
    pick = min(sorted(qualifying), key=lambda n: (mins[n], -point(study, n, "pairs", "loosened_balanced_accuracy")))
    targets = {}
    for n in names:
        m = study["candidates"][n]["pairs"]["measured"]
        targets[n] = {"loosened_balanced_accuracy": m["loosened_balanced_accuracy"] >= TARGETS["loosened_balanced_accuracy"],
                      "loss_mae_nm": m["loss_mae_nm"] <= TARGETS["loss_mae_nm"],
                      "false_alarm_rate": m["false_alarm_rate"] <= TARGETS["false_alarm_rate"]}
    return {"name": pick, "qualifying": sorted(qualifying, key=lambda n: mins[n]), "criteria": criteria,
            "targets": targets, "any_reaches_targets": any(all(t.values()) for t in targets.values())}


def _f(v, digits: int = 3) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{digits}f}"


def _ci(v, ci, digits: int = 3) -> str:
    return f"{_f(v, digits)} [{_f(ci[0], digits)}, {_f(ci[1], digits)}]"


def _single_table(study: dict) -> list[str]:
    out = ["| candidate | protocol | rig min / session | test rows (not ok) | 3-class BA [90 % CI] | noise-free / Bayes "
           "| loosened BA [CI] | noise-free / Bayes | torque MAE N m [CI] | noise-free / Bayes |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for n, c in study["candidates"].items():
        s, ci = c["single"], c["single_ci"]
        cells = []
        for key, d in (("balanced_accuracy", 3), ("loosened_balanced_accuracy", 3), ("torque_mae_nm", 2)):
            cells += [_ci(s[key]["model"], ci[key], d), f"{_f(s[key]['noise_free'], d)} / {_f(s[key]['parameters'], d)}"]
        bad = sum(s["dropped"]["test"].values())
        out.append(f"| {n} | {c['protocol']} | {c['rig_minutes']:.2f} | {s['n_test']} ({bad}) | " + " | ".join(cells) + " |")
    return out


def _pairs_table(study: dict) -> list[str]:
    out = ["| candidate | rig min / session | test pairs (not ok) | loosened BA [CI] (>= 0.97) | noise-free / true param. "
           "| loss MAE N m [CI] (<= 1) | noise-free / true param. | false alarms [CI] (<= 0.02) | noise-free / true param. "
           "| loosened BA above chance per rig minute |", "|---|---|---|---|---|---|---|---|---|---|"]
    for n, c in study["candidates"].items():
        p, ci = c["pairs"], c["pairs_ci"]
        cells = []
        for key, d in (("loosened_balanced_accuracy", 3), ("loss_mae_nm", 2), ("false_alarm_rate", 3)):
            cells += [_ci(p["measured"][key], ci[key], d),
                      f"{_f(p['noise_free'][key], d)} / {_f(p['true_parameters'][key], d)}"]
        per_min = (p["measured"]["loosened_balanced_accuracy"] - 0.5) / c["rig_minutes"]
        out.append(f"| {n} | {c['rig_minutes']:.2f} | {p['measured']['n']} ({p['dropped']['test']}) | "
                   + " | ".join(cells) + f" | {per_min:.3f} |")
    return out


def _diff_table(study: dict) -> list[str]:
    ref = study["settings"]["reference"]
    out = [f"| candidate minus {ref} | rig min | single 3-class BA | single loosened BA | single torque MAE N m | "
           "baseline loosened BA | baseline loss MAE N m | baseline false alarms |", "|---|---|---|---|---|---|---|---|"]
    for n, d in study["differences"].items():
        dm = study["candidates"][n]["rig_minutes"] - study["candidates"][ref]["rig_minutes"]
        cells = [f"{d['single'][k]['diff']:+.3f} [{d['single'][k]['low']:+.3f}, {d['single'][k]['high']:+.3f}]"
                 for k in ("balanced_accuracy", "loosened_balanced_accuracy", "torque_mae_nm")]
        cells += [f"{d['pairs'][k]['diff']:+.3f} [{d['pairs'][k]['low']:+.3f}, {d['pairs'][k]['high']:+.3f}]"
                  for k in ("loosened_balanced_accuracy", "loss_mae_nm", "false_alarm_rate")]
        out.append(f"| {n} | {dm:+.2f} | " + " | ".join(cells) + " |")
    return out


def _recommendation_text(study: dict) -> list[str]:
    r = study["recommendation"]
    pick = r["name"]
    c = study["candidates"][pick]
    m = c["pairs"]["measured"]
    out = [f"**Recommended: `{pick}`, {c['protocol']}: {c['rig_minutes']:.2f} rig minutes per session.**", "",
           "Rule: a candidate qualifies when it is not significantly worse (90 % bootstrap interval of the paired "
           "difference on the same clamps) than the best candidate on any of: "
           + "; ".join(f"{k['label']} (best: `{k['best']}`)" for k in r["criteria"])
           + ". The recommendation is the qualifying candidate with the fewest rig minutes.", "",
           "Qualifying, fewest minutes first: " + ", ".join(
               f"`{n}` ({study['candidates'][n]['rig_minutes']:.2f} min)" for n in r["qualifying"]) + ".", ""]
    for k in r["criteria"]:
        worse = [f"`{n}` ({v['diff']:+.3f} [{v['low']:+.3f}, {v['high']:+.3f}])" for n, v in k["vs_best"].items()
                 if v["worse"]]
        out.append(f"- {k['label']}: best `{k['best']}`; significantly worse: {', '.join(worse) or 'none'}.")
    out.append("")
    if r["any_reaches_targets"]:
        hit = [n for n, t in r["targets"].items() if all(t.values())]
        out.append("Candidates reaching all three targets of the baseline mode: " + ", ".join(f"`{n}`" for n in hit) + ".")
    else:
        out.append(f"**No candidate reaches the issue's targets** (loosened BA >= 0.97, loss MAE <= 1 N m, false "
                   f"alarms <= 0.02). The recommended one gives loosened BA {m['loosened_balanced_accuracy']:.3f}, "
                   f"loss MAE {m['loss_mae_nm']:.2f} N m, false alarms {m['false_alarm_rate']:.3f}; its ceilings "
                   f"(true parameters): {c['pairs']['true_parameters']['loosened_balanced_accuracy']:.3f}, "
                   f"{c['pairs']['true_parameters']['loss_mae_nm']:.2f} N m, "
                   f"{c['pairs']['true_parameters']['false_alarm_rate']:.3f}.")
    return out


def _significant(study: dict, mode: str, figure: str, sign: int) -> tuple[list[str], list[str]]:
    """Candidates significantly better / worse than the reference on ``figure`` (paired 90 % interval)."""
    better, worse = [], []
    for n, d in study["differences"].items():
        x = d[mode][figure]
        lo, hi = sign * x["low"], sign * x["high"]
        if min(lo, hi) > 0:
            better.append(f"`{n}` ({x['diff']:+.3f})")
        elif max(lo, hi) < 0:
            worse.append(f"`{n}` ({x['diff']:+.3f})")
    return better, worse


def _reading(study: dict) -> list[str]:
    """Data-driven sentences: what the tables say, figure by figure."""
    ref = study["settings"]["reference"]
    c = study["candidates"]
    out = []
    for mode, fig, sign, label in (("single", "balanced_accuracy", +1, "single-session 3-class BA"),
                                   ("single", "loosened_balanced_accuracy", +1, "single-session loosened BA"),
                                   ("pairs", "loosened_balanced_accuracy", +1, "baseline loosened BA"),
                                   ("pairs", "loss_mae_nm", -1, "baseline preload-loss MAE"),
                                   ("pairs", "false_alarm_rate", -1, "baseline false alarms")):
        better, worse = _significant(study, mode, fig, sign)
        vals = [point(study, n, mode, fig) for n in c]
        out.append(f"- {label}: {min(vals):.3f} to {max(vals):.3f} over the candidates; significantly better than "
                   f"`{ref}`: {', '.join(better) or 'none'}; significantly worse: {', '.join(worse) or 'none'}.")
    bayes = [v["single"]["balanced_accuracy"]["parameters"] for v in c.values()]
    tp = [v["pairs"]["true_parameters"]["loosened_balanced_accuracy"] for v in c.values()]
    nf = [v["pairs"]["noise_free"]["loosened_balanced_accuracy"] for v in c.values()]
    out.append(f"- Ceilings: the single-session Bayes 3-class BA on the true parameters is {min(bayes):.3f}-"
               f"{max(bayes):.3f} (the same clamps in every candidate: no protocol can lift it); the baseline "
               f"mode's true-parameter ceiling of the loosened BA is {min(tp):.3f}-{max(tp):.3f}, its noise-free "
               f"ceiling {min(nf):.3f}-{max(nf):.3f}.")
    return out


_NOTES = ["- The false-alarm rate is the change detector's calibration (its threshold flags at most 2 % of the "
          "unchanged training pairs, about 120 here), not a property of the protocol: with about 120 unchanged test "
          "pairs one false alarm is 0.8 %, so 0.000-0.031 is binomial scatter around the calibrated 2 %.",
          "- The intervals are wide beside the differences: 400 test rows give about +-0.03 on a balanced accuracy. "
          "The paired differences (the same clamps under each protocol) are tighter; a figure is called better or "
          "worse only when that interval excludes zero. The ceilings are estimated on the same rows (with the "
          "same uncertainty), the noise-free one by a model trained on the same 400 rows."]


def write_markdown(study: dict, path) -> str:
    """Write the report to ``path``; returns its text."""
    s = study["settings"]
    z = s["sizes"]
    spent = sum(c["seconds"]["data"] + c["seconds"]["models"] for c in study["candidates"].values())
    lines = ["# Protocol study: which rig protocol carries the most information per minute", "",
             f"Generated by `{s.get('command', 'python -m classifier.studies.protocol_study')}` "
             f"({s.get('seconds', float('nan')):.0f} s for this run; generating the data and training the models "
             f"took {spent / 60:.0f} min on 2 shared cores when they were made, then cached in `{s['root']}/`); do "
             "not edit by hand.", "",
             f"Per candidate: {z['train']} single-session training and {z['test']} test assemblies, {z['pairs_train']} "
             f"training and {z['pairs_test']} test pairs (seeds "
             f"{', '.join(f'{k} {v}' for k, v in s['seeds'].items())}: the same clamps in every candidate). "
             f"Rig minutes: the sum of the sweep durations (band / rate) or stepped-sine points x dwell, plus "
             f"{s['settling_s']:g} s settling per curve (an assumption: level set, start-up transient); the baseline "
             f"mode costs this at installation and again at each inspection. Intervals: 90 % bootstrap "
             f"({s['n_boot']} resamples of the test rows). Ceilings: noise-free = the same pipeline on the curves "
             "before sensor noise; Bayes / true param. = the best answer given the true drawn parameters.", "",
             "## Recommendation", "", *_recommendation_text(study), "", "## Reading", "", *_reading(study), *_NOTES,
             "",
             "## Single session (an unknown clamp measured once)", "", *_single_table(study), "",
             "## Baseline mode (the clamp's own installation session, then today's)", "", *_pairs_table(study), "",
             f"## Paired differences to `{s['reference']}` on the same clamps (90 % bootstrap intervals)", "",
             *_diff_table(study), "", "## Candidates", ""]
    lines += [f"- `{n}`: {c['protocol']}; {c['why']}." for n, c in study["candidates"].items()]
    text = "\n".join(lines) + "\n"
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(text, encoding="utf-8")
    return text
