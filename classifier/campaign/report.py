"""The rig calibration's report (``RIG/report.md``) and its picture (``RIG/law.png``): the fitted law beside the
shipped one with the campaign's identified clamps, the scatter and the repeatability with their intervals, the
prior, and the warnings of what the campaign cannot support.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .calibrate import RigCalibration
from .identified import PARAMETERS, SCALES
from .law_fit import KNOTS
from .scatter import LEVEL, first_sessions
from .shipped_world import law_value

__all__ = ["write_report", "plot_law"]

_UNITS = {"f_n": "Hz", "zeta": "-", "alpha": "m^-2 s^-2", "F_c": "N"}
_TABLE_TORQUES = (1.0, 3.0, 5.0, 7.5, 10.0, 12.0)


def _g(x, digits=4) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{digits}g}"


def plot_law(cal: RigCalibration, png: Path) -> None:
    """Four panels (f_n, zeta, alpha, F_c against torque): the shipped law, the rig's fitted law with its 90 %
    band, and every identified clamp session with its standard error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.geomspace(KNOTS[0], KNOTS[-1], 120)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, p in zip(axes.flat, PARAMETERS):
        lo, hi = cal.law.interval(p, t)
        ax.fill_between(t, lo, hi, color="tab:blue", alpha=0.2, label="rig law, 90 % band")
        ax.plot(t, cal.law.mean(p, t), color="tab:blue", label="rig law (fitted)")
        ax.plot(t, law_value(p, t), color="k", ls="--", label="shipped law")
        rows = [r for r in cal.rows if r.torque_nm is not None]
        if rows:
            ax.errorbar([r.torque_nm for r in rows], [r.value[p] for r in rows],
                        yerr=[1.645 * r.sigma[p] for r in rows], fmt="o", ms=3, color="tab:red", alpha=0.7,
                        label="identified clamp sessions")
        ax.set_xscale("log")
        ax.set_ylabel(f"{p} ({_UNITS[p]})")
        for thr in (3.0, 7.5):
            ax.axvline(thr, color="0.7", lw=0.8)
    for ax in axes[1]:
        ax.set_xlabel("tightening torque (N m); grey: the 3 and 7.5 N m thresholds")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("The rig's clamp law fitted to the campaign, beside the shipped law")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def _law_table(cal: RigCalibration) -> list[str]:
    lines = ["| parameter | torque (N m) | shipped law | rig law | rig law 90 % interval |", "|---|---|---|---|---|"]
    for p in PARAMETERS:
        for t in _TABLE_TORQUES:
            lo, hi = cal.law.interval(p, t)
            lines.append(f"| {p} ({_UNITS[p]}) | {t:g} | {_g(float(law_value(p, t)))} | "
                         f"{_g(float(cal.law.mean(p, t)))} | {_g(float(lo))} - {_g(float(hi))} |")
    return lines


def _scatter_table(cal: RigCalibration) -> list[str]:
    lines = [f"| parameter (fit scale) | scatter x default | {LEVEL:.0%} interval | clamps beyond one per torque |",
             "|---|---|---|---|"]
    for p, f in cal.scatter.items():
        ci = "cannot be estimated" if f.interval is None else f"{f.interval[0]:.3g} - {f.interval[1]:.3g}"
        lines.append(f"| {p} ({SCALES[p][0]}) | {_g(f.scale, 3)} | {ci} | {f.df} |")
    return lines


def _repeat_table(cal: RigCalibration) -> list[str]:
    rep = cal.repeatability
    lines = [f"Clamps measured in two or more sessions: {rep['n_clamps']}.", "",
             f"| quantity | session-to-session SD | {LEVEL:.0%} interval | repeat pairs (df) |", "|---|---|---|---|"]
    for kind in ("parameters", "features"):
        for name, r in rep[kind].items():
            ci = "n/a" if r.interval is None else f"{r.interval[0]:.3g} - {r.interval[1]:.3g}"
            label = f"{name} ({SCALES[name][0]})" if kind == "parameters" else name
            lines.append(f"| {label} | {_g(r.sd, 3)} | {ci} | {r.df} |")
    return lines


def _identified_table(cal: RigCalibration) -> list[str]:
    lines = ["| clamp | session | torque (N m) | f_n (Hz) | zeta | alpha (m^-2 s^-2) | F_c (N) | RMS rel. residual |",
             "|---|---|---|---|---|---|---|---|"]
    for r in cal.rows:
        vals = " | ".join(f"{_g(r.value[p])} +- {_g(r.sigma[p], 2)}" for p in PARAMETERS)
        lines.append(f"| {r.clamp} | {r.session} | {_g(r.torque_nm)} | {vals} | {r.rms_relative:.4f} |")
    return lines


def _baseline_section(b: dict | None) -> list[str]:
    """The rig's baseline model: its paired world's drift, the detectors compared, the threshold's check."""
    if not b:
        return []
    ds, chk = b["dataset"], b["false_alarm_check"]
    lines = ["## The rig's baseline model", "",
             f"`baseline.clamp-baseline`: the baseline-referenced model trained on `pairs.parquet`, {ds['samples']} "
             f"pairs of the rig's world (`pairs_spec.toml`: installation 7.5-12 N m, the session drift the repeat "
             f"sessions measured, each as the predictive spread of a new session) run through the FMU ({ds['seconds']:.0f} s); "
             "use it with `clamp predict --baseline-model RIG --baseline B1 B2 -- C1 C2`.", ""]
    lines += [f"- drift: {n}" for n in b.get("drift_notes", [])]
    lines += [f"- change detector kept: {b['detector']} (detection of losses over 30 % out of fold: " +
              ", ".join(f"{d} {_g(v, 3)}" for d, v in b["detectors_compared"].items()) + ")",
              f"- threshold: {_g(chk['threshold_simulated'], 4)} from the simulated unchanged pairs"
              + ("" if chk["threshold"] == chk["threshold_simulated"] else f", now {_g(chk['threshold'], 4)}"),
              f"- against the campaign's measured unchanged pairs: {chk['statement']}"]
    lines += [f"- left out: {s}" for s in b.get("skipped", [])]
    return lines + [""]


def _left_out_section(lo: dict | None) -> list[str]:
    """Before and after on the campaign's own clamps, each left out (:mod:`.left_out`)."""
    if not lo or not lo.get("figures"):
        return []
    figs = lo["figures"]
    names = [n for n in ("shipped model", "rig model", "ceiling") if n in figs]
    label = {"shipped model": "shipped model (its levels)", "rig model": "rig model of the clamp's fold (its levels)",
             "ceiling": "ceiling: Bayes on the identified parameters, fitted world"}
    n = next(iter(figs.values()))["clamps"]
    lines = ["## Before and after, on the campaign's clamps left out", "",
             f"Each of the {n} labelled clamps judged by models and a law that never saw its torque: the rig model "
             "of its cross-conformal fold (the law fitted without the fold's torques), the shipped model, and the "
             "ceiling, Bayes on the clamp's identified parameters under the fold's fitted world (what no model of "
             "that world's recordings beats on average; a law the campaign got wrong is wrong for it too). The "
             "training prior for all three. With so few clamps each figure is rough (a coverage near 0.9 from "
             f"{n} clamps has a standard error of about {np.sqrt(0.09 / max(n, 1)):.2f}).", "",
             "| figure | " + " | ".join(label[k] for k in names) + " |", "|---|" + "---|" * len(names)]
    for key, text in (("torque_mae_nm", "torque MAE (N m)"), ("loosened_balanced_accuracy", "loosened balanced accuracy"),
                      ("balanced_accuracy", "3-class balanced accuracy"), ("set_coverage", "severity-set coverage"),
                      ("set_mean_size", "mean set size"), ("interval_coverage", "torque interval coverage")):
        lines.append(f"| {text} | " + " | ".join(_g(figs[k].get(key), 3) for k in names) + " |")
    for k, d in lo.get("paired", {}).items():
        lines.append("")
        lines.append(f"- MAE, {k}: {d['difference_nm']:+.3f} N m (paired standard error {d['se_nm']:.3f})")
    return lines + [""]


def _learning_section(cal: RigCalibration) -> list[str]:
    """What parts of this campaign would have found (:mod:`.learning_curve`, against the whole campaign)."""
    from .learning_curve import learning_curve

    lc = learning_curve(cal.rows)
    parts = lc["labelled"] + lc["pairs"]
    if len(parts) < 2:
        return []
    lines = ["## What the campaign's size buys", "",
             "The fits repeated on parts of this campaign (the same number of clamps at every torque; then all "
             "labelled clamps with 4, 8, 16 repeat sessions where there are so many): how far each part's law lands "
             "from the whole campaign's and how sure it is, in default-scatter standard deviations (mean over f_n, "
             "zeta, alpha, F_c), the scatter of f_n it finds, the drift the baseline's world would get, and the "
             "false-alarm interval its unchanged pairs leave if none is flagged.", "",
             "| part | law: distance to the whole campaign's | law: its own sd | scatter of f_n | damping drift | "
             "friction drift | false-alarm interval |", "|---|---|---|---|---|---|---|"]
    for part in parts:
        law = part["law"]
        sc, fa = part["scatter_f_n"], part["false_alarm_interval_none_flagged"]
        lines.append(f"| {part['labelled']} labelled, {part['pairs']} pairs | "
                     f"{np.mean([v['rms_in_scatter_sd'] for v in law.values()]):.2f} | "
                     f"{np.mean([v['sd_in_scatter_sd'] for v in law.values()]):.2f} | "
                     + ("n/a" if sc["scale"] is None else f"{sc['scale']:.2f} ({sc['interval'][0]:.2f}-"
                        f"{sc['interval'][1]:.2f})")
                     + f" | {part['drift']['damping_sigma']:.3f} | {part['drift']['friction_sigma']:.3f} | "
                     + ("-" if fa is None else f"0-{fa[1]:.2f}") + " |")
    return lines + [""]


def write_report(cal: RigCalibration, out_dir: Path, identity: dict, models: dict | None = None) -> Path:
    """Write ``report.md`` and ``law.png`` into ``out_dir``; returns the report's path."""
    plot_law(cal, out_dir / "law.png")
    c = identity["campaign"]
    labelled = first_sessions(cal.rows)
    lines = [f"# Rig calibration: {c['name']}", "",
             f"Campaign `{c['manifest']}` (sha256 `{c['sha256'][:12]}`), {len(c['files'])} recordings, "
             f"{len(cal.rows)} clamp sessions identified, {len(labelled)} labelled clamps at "
             f"{len({r.torque_nm for r in labelled})} torques; clamp-classifier {identity['software']['clamp-classifier']}, "
             f"FMU {identity['fmu'].get('guid', '?')}.", ""]
    lines += ["## What the campaign cannot support", ""]
    lines += [f"- {w}" for w in cal.warnings] or ["- nothing flagged"]
    lines += ["", "## The rig's law beside the shipped one", "",
              "The mean of each identified parameter against torque, fitted as a departure from the shipped law "
              "(piecewise linear in ln torque, Gaussian-process prior: where the campaign has no labelled clamp the "
              "law stays near the shipped one with the prior's width).", "",
              "Where the campaign's clamps refute the shipped law (likelihood ratio of the departure's best "
              "amplitude against none, `law_fit.py: DEPARTURE_LR`): " +
              ", ".join(f"{p} {'refuted' if cal.law.refuted.get(p) else 'not refuted (the shipped law stands)'}"
                        f" (amplitude {cal.law.amplitude.get(p, 1.0):.2f} x the prior's)" for p in PARAMETERS) + ".",
              "", "![law](law.png)", ""]
    lines += _law_table(cal)
    lines += ["", "## Assembly scatter at a fixed torque", "",
              "Spread across clamps of the same torque beyond the identification error, as a multiple of the default "
              "training world's (1 = the default, 0.3 = a third of it); REML with a profile-likelihood interval.", ""]
    lines += _scatter_table(cal)
    lines += ["", "## Session repeatability", "",
              "Spread between sessions of an untouched clamp (sensors remounted, another day) beyond the "
              "identification error; parameters in their fit scale (log f_n and log zeta are relative), features in "
              "their own units (exact chi-square interval).", ""]
    lines += _repeat_table(cal)
    lines += ["", "## The prior of every answer", "", f"{cal.prior.name}; its classes: " +
              ", ".join(f"{k} {v:.2f}" for k, v in cal.prior.classes().items()) +
              f"; P(torque < 7.5 N m) before any measurement: {cal.prior.p_below(7.5):.2f}.", ""]
    lines += ["## The identified clamp sessions", "",
              "The +- are the identification's statistical standard errors (white residuals about the fitted "
              "model). They understate its errors: on simulated rigs (`python -m classifier.campaign.study`) the "
              "identified parameters lay 8 to 33 times their stated errors from each session's truth (a session's "
              "sensor gain passes for damping, the friction is the hardest to tell). The fits above take the excess "
              "for scatter or drift: their worlds err wide, never narrow.", ""]
    lines += _identified_table(cal)
    lines += ["", "## The rig's model", ""]
    if models:
        ds = models["dataset"]
        lines += [f"`model.clamp-model`: the single-session model ({', '.join(models['families'])}) trained on "
                  f"`train.parquet`, {ds['samples']} clamps drawn from the rig's world (`spec.toml`) and run through the "
                  f"FMU ({ds['seconds']:.0f} s); use it with `clamp predict --model RIG/model.clamp-model FILE...`.", ""]
        recal = models.get("recalibration", {})
        cross = recal.get("cross_conformal") or {}
        how = (f"each scored by the model of a world fitted without it ({cross['folds']} cross-conformal folds of "
               f"{cross['samples']} simulated clamps each); a simulated level their count refutes (two-sided "
               "binomial test, p < 0.10) is set from them, up or down, one they do not refute stays"
               if cross.get("folds") else
               f"the rig law was fitted to the same clamps, so the levels may only widen ({cross.get('note', '')})")
        lines += [f"Its conformal levels were set again on the campaign's {recal.get('clamps', 0)} labelled clamps "
                  f"(coverage {recal.get('coverage', 0):.0%}; {how}). For one campaign the coverage is spread: the "
                  "last column gives where it lies for 90 % of campaigns of that size.", "",
                  "| feature set | clamps | interval level: simulated -> campaign | set levels: simulated -> campaign "
                  "| set coverage | classes too thin for their own level | interval coverage bounds | spread |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, e in recal.get("sets", {}).items():
            if "new" not in e:
                lines.append(f"| {name} | {e['clamps']} | kept | kept | | {e.get('note', '')} | | |")
                continue
            old, new = e["old"], e["new"]
            lines.append(f"| {name} | {e['clamps']} | {old['interval_level']:.3f} -> {new['interval_level']:.3f} | "
                         f"{', '.join(f'{v:.2f}' for v in old['set_levels'])} -> "
                         f"{', '.join(f'{v:.2f}' for v in new['set_levels'])} | "
                         f"{e['set_coverage']} | {', '.join(e['thin_classes']) or 'none'} | "
                         f"{e['bounds'][0]:.2f}-{e['bounds'][1]:.2f} ({e['interval_clamps']} clamps inside the range) | "
                         f"{e['spread'][0]:.2f}-{e['spread'][1]:.2f} |")
        lines.append("")
    else:
        lines += ["No model trained (`clamp calibrate --train` trains one); `spec.toml` is the generator spec of the "
                  "rig's world (`clamp generate --spec RIG/spec.toml`).", ""]
    lines += _left_out_section((models or {}).get("left_out"))
    lines += _baseline_section((models or {}).get("baseline"))
    lines += _learning_section(cal)
    lines += ["## Not in this bundle", "",
              "Figures on NEW clamps of this rig (not the campaign's) need clamps the campaign did not calibrate on; "
              "the rig study (`python -m classifier.campaign.study`, docs/rig-calibration.md) measures them on "
              "simulated rigs, against each rig's truth.", ""]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path
