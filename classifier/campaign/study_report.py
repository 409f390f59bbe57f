"""The rig-calibration study's document (``docs/rig-calibration.md``) from the figures of :func:`.study.run`: the
single-session models on new clamps of the rig beside the oracle and the ceiling, the baseline models on new pairs
of the rig, the targets of issue 21, and the learning curve.

Example
-------
>>> _fmt(None), _fmt(0.12345), _rate({"rate": 0.02, "k": 3, "n": 150, "interval": [0.006, 0.05]})
('-', '0.123', '0.020 (3 of 150; 0.006-0.050)')
"""
from __future__ import annotations

__all__ = ["report"]

_ROWS = (("severity-set coverage (stated 0.90)", "set_coverage"), ("mean set size (classes)", "set_mean_size"),
         ("torque MAE (N m)", "torque_mae_nm"), ("torque interval coverage (stated 0.90)", "interval_coverage"),
         ("loosened (< 7.5 N m) balanced accuracy", "loosened_balanced_accuracy"),
         ("3-class balanced accuracy", "balanced_accuracy"))


def _fmt(v, d=3):
    return "-" if v is None else f"{v:.{d}f}"


def _rate(r: dict) -> str:
    if not r or r.get("rate") is None:
        return "-"
    return f"{r['rate']:.3f} ({r['k']} of {r['n']}; {r['interval'][0]:.3f}-{r['interval'][1]:.3f})"


def _single(r: dict) -> list[str]:
    lines = ["| figure (new clamps of the rig) | shipped model | rig model (levels of its simulated world) | "
             "rig model (levels set again on the campaign) | oracle: the same model trained on the rig's TRUE world | "
             "ceiling: Bayes on the true parameters |", "|---|---|---|---|---|---|"]
    for label, key in _ROWS:
        lines.append(f"| {label} | {_fmt(r['shipped model'][key])} | {_fmt(r['rig model'][key])} | "
                     f"{_fmt(r['rig model, recalibrated'][key])} | {_fmt(r['oracle'][key])} | "
                     f"{_fmt(r['ceiling'].get(key))} |")
    return lines


def _baseline(r: dict) -> list[str]:
    b = r["baseline"]
    lines = ["| figure (new pairs of the rig, 90 % Clopper-Pearson intervals) | " + " | ".join(b) + " |",
             "|---|" + "---|" * len(b)]
    for label, key in (("false alarms: unchanged clamps flagged (stated 0.02)", "false_alarm"),
                       ("losses over 30 % of the preload detected", "detected_loss_gt_30pct"),
                       ("any loss detected", "detected_any_loss")):
        lines.append(f"| {label} | " + " | ".join(_rate(v[key]) for v in b.values()) + " |")
    return lines


def _targets(r: dict) -> list[str]:
    rig, cal, orc = r["rig model, recalibrated"], r["ceiling"], r["oracle"]
    fa = r["baseline"]["rig baseline model"]["false_alarm"]
    det = r["baseline"]["rig baseline model"]["detected_loss_gt_30pct"]
    cov, size, mae = rig["set_coverage"], rig["set_mean_size"], rig["torque_mae_nm"]

    def met(ok):
        return "met" if ok else "not met"
    ci = r.get("ceiling_identified")
    true_bayes = (f"Bayes on the true parameters {cal['torque_mae_nm']:.3f} ({100 * (mae / cal['torque_mae_nm'] - 1):+.0f} %)"
                  if cal.get("torque_mae_nm") is not None else "no Bayes on the true parameters ("
                  + r.get("ceiling_note", "") + ")")
    against = f"{true_bayes}; the oracle {orc['torque_mae_nm']:.3f} ({100 * (mae / orc['torque_mae_nm'] - 1):+.0f} %)"
    if ci:
        c_mae, m_mae = ci["figures"]["ceiling"]["torque_mae_nm"], ci["figures"]["rig model, recalibrated"]["torque_mae_nm"]
        d = ci["paired"]["rig model, recalibrated - ceiling"]
        mae_row = (f"on {ci['identified']} of the new clamps: {m_mae:.3f} N m against the issue's ceiling (Bayes on "
                   f"their identified parameters under the fitted world) {c_mae:.3f} ({100 * (m_mae / c_mae - 1):+.0f} %, "
                   f"paired se {d['se_nm']:.3f} N m); on all: {mae:.3f} N m against {against}")
        mae_met = (f"{met(m_mae <= 1.1 * c_mae)} (the issue's ceiling); "
                   f"{met(mae <= 1.1 * orc['torque_mae_nm'])} (the oracle)")
    else:
        mae_row, mae_met = f"{mae:.3f} N m against {against}", met(mae <= 1.1 * orc["torque_mae_nm"]) + " (the oracle)"
    rows = [("severity sets cover 0.88-0.92 of new clamps", _fmt(cov), met(0.88 <= cov <= 0.92)),
            ("mean set size <= 1.5 classes", _fmt(size, 2), met(size <= 1.5)),
            ("torque MAE within 10 % of the rig's ceiling", mae_row, mae_met),
            ("baseline false alarms within 2 points of 2 %", _rate(fa), met(abs(fa["rate"] - 0.02) <= 0.02)),
            ("losses over 30 % detected >= 95 %", _rate(det), met(det["rate"] >= 0.95)),
            ("calibrate a 32-session campaign in <= 10 min", f"identification {_fmt(r.get('identify_seconds'), 0)} s "
             f"(every session, 2 workers), fits and both models {r['calibrate_seconds']:.0f} s (2 cores; other jobs "
             "beside it are named in the page that quotes it)",
             met((r.get('identify_seconds') or 0) + r['calibrate_seconds'] <= 600))]
    return ["| target (issue 21) | measured | |", "|---|---|---|"] + [f"| {a} | {b} | {c} |" for a, b, c in rows]


def _learning(r: dict) -> list[str]:
    lc = r["learning_curve"]
    st, dr = r.get("scatter_truth", {}), r.get("truth_drift", {})
    lines = ["| part of the campaign | law error, RMS in default-scatter sd (f_n, zeta, alpha, F_c) | knots whose 90 % "
             f"band holds the truth | scatter of f_n (truth {_fmt(st.get('f_n'), 2)}) | damping drift (truth "
             f"{_fmt(dr.get('damping_sigma'), 2)}) | friction drift (truth {_fmt(dr.get('friction_sigma'), 2)}) | "
             "false-alarm interval, n pairs none flagged |", "|---|---|---|---|---|---|---|"]
    for part in lc["labelled"] + lc["pairs"]:
        law = part["law"]
        sc = part["scatter_f_n"]
        fa = part["false_alarm_interval_none_flagged"]
        lines.append(
            f"| {part['labelled']} labelled, {part['pairs']} pairs | "
            + ", ".join(f"{law[p]['rms_in_scatter_sd']:.2f}" for p in law) + " | "
            + ", ".join(f"{law[p]['band_holds']:.2f}" for p in law) + " | "
            + ("n/a" if sc["scale"] is None else f"{sc['scale']:.2f} ({sc['interval'][0]:.2f}-{sc['interval'][1]:.2f})")
            + f" | {part['drift']['damping_sigma']:.3f} | {part['drift']['friction_sigma']:.3f} | "
            + ("-" if fa is None else f"0-{fa[1]:.2f}") + " |")
    return lines


def _ceiling_identified(r: dict) -> list[str]:
    """The issue's ceiling on new clamps (:mod:`.study_ceiling`) beside the models on the same clamps."""
    ci = r.get("ceiling_identified")
    if not ci:
        return []
    f = ci["figures"]
    lines = [f"The rig's ceiling as issue 21 defines it, on {ci['identified']} of the new clamps (the first "
             f"{ci['asked']} of the test set, each identified from its stored curves): Bayes on the identified "
             "parameters under the calibration's fitted world (`classifier/campaign/study_ceiling.py`). Torque MAE "
             "(N m) on those clamps: ceiling " + f"{f['ceiling']['torque_mae_nm']:.3f}, " +
             ", ".join(f"{k} {v['torque_mae_nm']:.3f} ({ci['paired'][k + ' - ceiling']['difference_nm']:+.3f}, paired "
                       f"se {ci['paired'][k + ' - ceiling']['se_nm']:.3f})" for k, v in f.items() if k != "ceiling")
             + ". Where a model beats it, the four identified parameters carry less than the model's features (the "
             "identification's errors are many times the errors it states, see above): the issue's ceiling is then "
             "no bound, and the oracle and Bayes on the true parameters are the references.", ""]
    return lines


def _differences(r: dict, key: str = "differences", reference: str = "shipped model") -> list[str]:
    lines = [f"| figure | {reference} | rig model | difference | its standard error (paired) | within one se |",
             "|---|---|---|---|---|---|"]
    for k, d in r.get(key, {}).items():
        lines.append(f"| {k} | {d['a']:.3f} | {d['b']:.3f} | {d['difference']:+.3f} | {d['se']:.3f} | "
                     f"{'yes' if d['within_se'] else 'no'} |")
    return lines


def no_harm_report(r: dict) -> str:
    """The default world's check: a campaign drawn from it should change no figure beyond its standard error."""
    lines = [f"# A campaign of the default world, no harm: the {r.get('design', 'second')} design", "",
             "Generated by `python -m classifier.campaign.study --rig default`: the same campaign design as the rig "
             "study (24 labelled clamps, 8 repeat pairs, TDMS and CSV files), drawn from the default world itself "
             "(the shipped law, the default scatter and session drift), calibrated with `clamp calibrate --train`; "
             f"then {r['test_clamps']} new clamps and new pairs of that world. The rig model the campaign made "
             "against the same pipeline trained on this world's truth (the oracle: the rig model's family, "
             f"{r['samples']} simulated clamps), on the same clamps: what the campaign's calibration costs.", ""]
    lines += _differences(r, "differences_oracle", "oracle")
    lines += ["", "And against the shipped model (trained on 10000 clamps of this world, three families to choose "
              "from: a difference in training as well as in the world):", ""]
    lines += _differences(r)
    lines += ["", "All figures:", ""] + _single(r) + ["", "Baseline models on new pairs:", ""] + _baseline(r)
    lines += ["", "Scatter the campaign found, beside the truth for one session per clamp (the default scatter and "
              "one session's drift): " +
              ", ".join((f"{p} {_fmt(s, 2)} ({_fmt(ci[0], 2)}-{_fmt(ci[1], 2)})" if ci else f"{p} n/a")
                        + f" against {_fmt(r.get('scatter_truth', {}).get(p), 2)}"
                        for p, (s, ci) in r["scatter"].items()) + ".", ""] + _ceiling_identified(r)
    lines += ["Warnings of the calibration: " + ("; ".join(r["warnings"]) or "none") + ".", ""]
    return "\n".join(lines)


def report(r: dict) -> str:
    """The study's markdown (module docstring)."""
    if r.get("rig") == "default":
        return no_harm_report(r)
    bb = r["baseline_bundle"]
    chk = bb["false_alarm_check"]
    title = {"final": "The development rig (seed 2026)", "fresh": "The fresh rig (seed 2027)",
             "third": "The third rig (seed 2028)",
             "fourth": "Calibrated to a rig unlike the default world: the fourth rig (seed 2029)"}
    design = r.get("design", "second")
    lines = [f"# {title.get(r.get('rig'), 'Calibrated to a rig unlike the default world')}, {design} design", "",
             "Pages of this study: [rig-calibration.md](rig-calibration.md) (the fourth rig, seed 2029: the figures "
             "of the third design, which no choice saw), [rig-calibration-no-harm.md](rig-calibration-no-harm.md) "
             "(the default world), [rig-calibration-second-design.md](rig-calibration-second-design.md) (the "
             "second design on the third rig, seed 2028), [rig-calibration-development.md]"
             "(rig-calibration-development.md) (the development rig, seed 2026), "
             "[rig-calibration-first-design.md](rig-calibration-first-design.md) (the first design on the fresh "
             "rig, seed 2027).", "",
             "Generated by `python -m classifier.campaign.study` (module docstring: the rig, never used to choose "
             "anything in `classifier/campaign/`). The rig: its own clamp law (a Gaussian-process departure from the "
             "shipped one), a third of the default assembly scatter, and session drift between a clamp's sessions "
             "(lognormal sigmas: " + ", ".join(f"{k.split('_')[0]} {v:g}" for k, v in r["truth_drift"].items()) +
             "). A campaign of 24 labelled clamps (6 torques x 4) and 8 repeat pairs (the 9 and 12 N m clamps "
             "measured again), written as TDMS and CSV files by the FMU, calibrated with `clamp calibrate --train` "
             f"({r['samples']} simulated clamps and 2500 simulated pairs of the fitted world); then "
             f"{r['test_clamps']} new clamps and new pairs of the rig.", "", "## Against the issue's targets", ""]
    lines += _targets(r)
    lines += ["", "## One session: new clamps of the rig", ""]
    lines += _single(r)
    rc = next(iter(r["recalibration"]["sets"].values()), {})
    lines += ["", f"Recalibration on the campaign (the first feature set): interval level "
              f"{_fmt(rc.get('old', {}).get('interval_level'))} -> {_fmt(rc.get('new', {}).get('interval_level'))} "
              f"({rc.get('interval_clamps')} clamps inside the law's range), set levels {rc.get('set_coverage')} "
              f"({', '.join(rc.get('thin_classes', [])) or 'no class'} too thin for a level of its own at 24 clamps); "
              f"method: {r['recalibration'].get('method', 'widen only')}; for one campaign of this size the "
              f"coverage lies in {rc.get('spread', ['-', '-'])[0]}-{rc.get('spread', ['-', '-'])[1]} (90 % of campaigns).",
              "",
              "Scatter the campaign found (multiple of the default world's; in brackets its 90 % interval) beside "
              "the rig's truth for one session per clamp (a third of the default assembly scatter and one "
              "session's drift, `effective_scatter`): " +
              ", ".join((f"{p} {_fmt(s, 2)} ({_fmt(ci[0], 2)}-{_fmt(ci[1], 2)})" if ci else f"{p} n/a")
                        + f" against {_fmt(r.get('scatter_truth', {}).get(p), 2)}"
                        for p, (s, ci) in r["scatter"].items()) + ".", ""]
    ic = r.get("identification_check")
    if ic:
        lines += ["The identification against each campaign session's true parameters (fit scales; z = error / "
                  "stated standard error, sd 1 when the stated errors are right): " +
                  "; ".join(f"{p} RMS error {v['rms_error']:.3g}, stated {v['rms_stated']:.3g}, sd(z) {v['z_sd']:.2f}"
                            for p, v in ic.items()) + ".", ""]
    lines += _ceiling_identified(r)
    lines += ["Shipped model against the rig model on the same new clamps (paired standard errors):", ""]
    lines += _differences(r)
    lines += ["", "## Against its own baseline: new pairs of the rig", ""]
    lines += _baseline(r)
    lines += ["", f"The rig's baseline model kept the `{bb['detector']}` detector (out-of-fold detection of losses over "
              "30 % in its simulated world: " + ", ".join(f"{d} {_fmt(v)}" for d, v in bb["detectors_compared"].items())
              + f"). Its threshold against the campaign's measured unchanged pairs: {chk['statement']}.", "",
              "Drift the repeat pairs gave the rig's paired world (the predictive spread of a new session given the pairs): " +
              ", ".join(f"{k.split('_')[0]} {v:.3f}" for k, v in bb.get("drift", {}).items()) + ".", ""]
    lines += ["## What the campaign's size buys (learning curve)", "",
              "The fits repeated on parts of the identified campaign (labelled parts: the same number of clamps at "
              "every torque, with their repeat sessions; pair parts: all 24 labelled clamps and 4, 8 or 16 repeat "
              "sessions, the 16 adding a third session of the 8 re-measured clamps); no model retrained.", ""]
    lines += _learning(r)
    lines += ["", "Warnings of the calibration: " + ("; ".join(r["warnings"]) or "none") + ".", ""]
    return "\n".join(lines)
