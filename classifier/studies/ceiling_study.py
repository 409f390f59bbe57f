"""The ceiling against the scatter: ``python -m classifier.studies.ceiling_study --out docs/ceiling.md``.

For every scatter of the generator's model (nut factor, k, c, b, F_c, m) at 0, 0.5, 1, 2 x its default with
the others at 1, and for all of them together at 0, 0.5, 1, 2 x, draws ``--samples`` assemblies (the
generator's draw, vectorised: :meth:`classifier.physics.torque_posterior.TorquePosterior.draw`; the same
random numbers for every row, so differences between rows are sharper than each row's standard error) and
computes the Bayes ceiling given the true per-unit-mass parameters (:func:`classifier.model.ceiling.
ceiling_from_posterior`): 3-class balanced accuracy, the loosened / tight decision at 7.5 N m, the torque MAE;
for labels by installation torque and by remaining preload (as the torque at the nominal nut factor). Then the
binary decision's ceiling against its threshold at the default scatter. Writes Markdown (tables + reading).

Runtime: about 2-4 minutes on one core at the default 6000 samples per row.
"""
from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from ..physics import clamp_law as law
from ..physics.torque_posterior import TorquePosterior, observation

from ..model.ceiling import ceiling_from_posterior

SCATTER_NAMES = ("nut_factor", "k", "c", "b", "F_c", "m")
SCALES = (0.0, 0.5, 1.0, 2.0)
BINARY_THRESHOLDS = (2.0, 3.0, 4.0, 5.0, 6.0, 7.5, 9.0, 10.0, 11.0)
LABELS = ("torque", "preload")


def _run(scatter_scale, scales, n, seed, label, thresholds=(7.5,)):

    tp = TorquePosterior(scatter_scale=scatter_scale, scales=scales, label=label)
    d = tp.draw(n, np.random.default_rng(seed))

    y = observation(d["m"], d["k"], d["c"], d["b"], d["F_c"])
    truth = d["torque"] if label == "torque" else d["torque_eff"]
    res = tp.posterior(y, misfit=False)
    return ceiling_from_posterior(res, truth, tp.prior_class_probabilities(), tp.prior_cdf, 0.9, thresholds)


def run_study(n: int = 6000, seed: int = 20210407, progress=None) -> dict:
    """All rows of the study: {"scatter": {(name, scale, label): figures}, "threshold": {label: figures},
    "seconds": wall time, "n": n}."""
    t0 = time.perf_counter()
    rows = {}
    default = {lab: _run(1.0, None, n, seed, lab, BINARY_THRESHOLDS) for lab in LABELS}
    for name in SCATTER_NAMES + ("all",):
        for s in SCALES:
            for lab in LABELS:
                if s == 1.0:
                    rows[(name, s, lab)] = default[lab]
                    continue
                if progress:
                    progress(f"{name} x {s:g} ({lab})")
                if name == "all":
                    rows[(name, s, lab)] = _run(s, None, n, seed, lab)
                else:
                    rows[(name, s, lab)] = _run(1.0, {name: s}, n, seed, lab)
    return {"scatter": rows, "threshold": default, "seconds": time.perf_counter() - t0, "n": n, "seed": seed}


def _law_sigma_rows() -> list[str]:

    out = ["| quantity | sigma tight | sigma loose | where the value comes from (docs/clamp-law.md, clamp_law.py) |",
           "|---|---|---|---|"]
    src = {
        "nut_factor": ("SIGMA_NUT_FACTOR", "literature K = 0.10-0.25 read as a log-uniform spread; the quoted "
                       "+-25-30 % preload band of torque-controlled tightening used as ONE sigma"),
        "k": ("SIGMA_K", "tight: the order of the paper's unexplained 10 N m shift; loose 3x (Guo et al. 2020: "
              "more stiffness dispersion at low torque)"),
        "c": ("SIGMA_C", "Table 2's single-point zeta 0.037 against the sweeps' ~0.019 (an identification "
              "discrepancy)"),
        "b": ("SIGMA_B", "the paper's 1 g -> 2 g shift known to +-0.5 Hz per row (a fit residual)"),
        "F_c": ("SIGMA_FRICTION", "friction coefficient 0.15-0.3 plus residual-load uncertainty (literature "
                "range)"),
        "m": ("SIGMA_M", "tube wall-thickness tolerance"),
    }
    for name, (attr, why) in src.items():
        v = getattr(law, attr, None)
        if v is None:
            continue
        t, l = (v, v) if np.isscalar(v) else v
        out.append(f"| {name} | {t:g} | {l:g} | {why} |")
    return out


def write_markdown(study: dict, path) -> str:
    """The study as Markdown (tables + a short reading); written to ``path``; returns the text."""
    L = _introduction(study) + _default_table(study) + _scatter_tables(study) + _threshold_table(study)
    L += _scatter_sources() + _reading(study)
    text = "\n".join(L) + "\n"
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(text)
    return text


def _introduction(study: dict) -> list[str]:
    """Title, provenance, what the ceiling is and how it is checked, the standard errors."""
    d_t = study["threshold"]["torque"]
    se3, se75 = d_t["balanced_accuracy_se"], d_t["below_7.5_balanced_accuracy_se"]
    return ["# The ceiling: what the parameters can tell about the torque", "",
            "Generated by `python -m classifier.studies.ceiling_study --out docs/ceiling.md` "
            f"({study['n']} simulated assemblies per row, seed {study['seed']}, {study['seconds']:.0f} s on one "
            "core). Do not edit by hand.", "",
            "The ceiling is the best any model can do given a simulated assembly's **true** drawn parameters. "
            "Base excitation only reveals the per-unit-mass quantities k/m, c/m, b/m, F_c/m; given them, the "
            "Bayes posterior over torque under the generator's own scatter model "
            "(`classifier/physics/torque_posterior.py`) gives the best answers: for balanced accuracy the rule "
            "argmax p(class|x)/prior(class), for the torque MAE the posterior median. A model fed curves cannot "
            "beat it (the curves carry no more than the parameters, less with noise). It is checked against "
            "gradient boosting and kNN trained on the true parameters (`tests/model/test_ceiling.py`), and its "
            "posterior against rejection sampling from the generator and a closed form "
            "(`tests/physics/test_torque_posterior.py`).", "",
            f"Standard errors per row: about {se3:.3f} (3-class balanced accuracy), {se75:.3f} (7.5 N m decision), "
            f"{d_t['torque_mae_se_nm']:.3f} N m (MAE); rows share their random numbers, so differences between "
            "rows are known better than that.", ""]


def _default_table(study: dict) -> list[str]:
    """The ceiling at the default scatter, by installation torque and by remaining preload."""
    d_t, d_p = study["threshold"]["torque"], study["threshold"]["preload"]
    L = ["## Default scatter (the `default` spec: log-uniform 0.5-12 N m, the law's scatter)", "",
         "| label | 3-class BA | accuracy | below 3 | below 5 | below 7.5 | below 9 | below 11 | MAE N m | "
         "90 % coverage | mean width N m |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for lab, d in (("installation torque", d_t), ("remaining preload", d_p)):
        L.append(f"| {lab} | {d['balanced_accuracy']:.3f} | {d['accuracy']:.3f} | "
                 + " | ".join(f"{d[f'below_{T:g}_balanced_accuracy']:.3f}" for T in (3, 5, 7.5, 9, 11))
                 + f" | {d['torque_mae_nm']:.2f} | {d['interval_coverage']:.3f} | {d['interval_mean_width_nm']:.2f} |")
    L.append(f"| trivial baseline | {d_t['baseline_majority_balanced_accuracy']:.3f} | "
             f"{d_t['baseline_majority_accuracy']:.3f} (always severe) | 0.5 | 0.5 | 0.5 | 0.5 | 0.5 | "
             f"{d_t['baseline_median_mae_nm']:.2f} (constant median) | | |")
    return L + ["", "'below T' = balanced accuracy of the decision 'torque < T N m'; BA = balanced accuracy.", ""]


def _scatter_tables(study: dict) -> list[str]:
    """The ceiling against each scatter's scale, for both labels."""
    rows = study["scatter"]
    L = ["## The ceiling against each scatter's scale", "",
         "Each scatter at 0, 0.5, 1, 2 x its default with the others at 1 (`all`: every one together). "
         "Figures: 3-class balanced accuracy / loosened-tight decision at 7.5 N m / torque MAE (N m).", ""]
    for lab, title in (("torque", "labels by installation torque"), ("preload", "labels by remaining preload "
                                                                                  "(as the torque at K = 0.2)")):
        L += [f"### {title}", "", "| scatter | x0 | x0.5 | x1 | x2 |", "|---|---|---|---|---|"]
        for name in SCATTER_NAMES + ("all",):
            cells = []
            for s in SCALES:
                r = rows[(name, s, lab)]
                cells.append(f"{r['balanced_accuracy']:.3f} / {r['below_7.5_balanced_accuracy']:.3f} / "
                             f"{r['torque_mae_nm']:.2f}")
            L.append(f"| {name} | " + " | ".join(cells) + " |")
        L.append("")
    return L


def _threshold_table(study: dict) -> list[str]:
    """The binary decision's balanced accuracy and AUC against its threshold (default scatter)."""
    d_t, d_p = study["threshold"]["torque"], study["threshold"]["preload"]
    L = ["## The binary decision against its threshold (default scatter)", "",
         "| threshold T N m | " + " | ".join(f"{T:g}" for T in BINARY_THRESHOLDS) + " |",
         "|---|" + "---|" * len(BINARY_THRESHOLDS)]
    for lab, d in (("BA, torque label", d_t), ("AUC, torque label", d_t), ("BA, preload label", d_p),
                   ("AUC, preload label", d_p)):
        key = "auc" if "AUC" in lab else "balanced_accuracy"
        L.append(f"| {lab} | " + " | ".join(f"{d[f'below_{T:g}_{key}']:.3f}" for T in BINARY_THRESHOLDS) + " |")
    return L + ["", "The law's seating curve lam = 1 / (1 + (P / 10 kN)^4) is half seated at 10 N m (nominal nut "
                "factor) and flat below about 5 N m (1 - lam < 0.07): the parameters change little with torque "
                "there, so a decision between two low torques is hard whatever the model.", ""]


def _scatter_sources() -> list[str]:
    """Where the default scatter comes from (an assumption), with the law's sigmas."""
    return ["## Where the default scatter comes from", "",
            "The scatter is an assumption, not a measurement: the values below are calibration discrepancies, "
            "fit residuals and literature ranges, not repeat-assembly measurements of one clamp design. "
            "sigma(tau) = tight + (loose - tight) lam(tau). Set your own in a spec's `[scatter]` "
            "(datasets/specs/README.md), or `TorquePosterior(sigmas=..., scales=...)`.", ""] \
        + _law_sigma_rows() + [""]


def _reading(study) -> list[str]:
    rows = study["scatter"]
    d = rows[("all", 1.0, "torque")]
    gain = {name: rows[(name, 0.0, "torque")]["balanced_accuracy"] - d["balanced_accuracy"] for name in SCATTER_NAMES}
    order = sorted(gain, key=gain.get, reverse=True)
    dp = rows[("all", 1.0, "preload")]
    half, double = rows[("all", 0.5, "torque")], rows[("all", 2.0, "torque")]
    L = ["## Reading", ""]
    L.append(f"- **What limits the answer.** At the default scatter the best possible 3-class balanced accuracy "
             f"is {d['balanced_accuracy']:.2f} and the loosened / tight decision at 7.5 N m "
             f"{d['below_7.5_balanced_accuracy']:.2f}; the torque is known to {d['torque_mae_nm']:.1f} N m (MAE) "
             f"with 90 % intervals {d['interval_mean_width_nm']:.1f} N m wide on average. Removing one scatter "
             "at a time, the gain in 3-class balanced accuracy is "
             + ", ".join(f"{n} {gain[n]:+.3f}" for n in order)
             + f": the clamp's own parameter scatter at fixed preload (above all {order[0]} and {order[1]}) hides "
             "the torque, not the nut factor. Only removing every scatter lifts the ceiling to "
             f"{rows[('all', 0.0, 'torque')]['balanced_accuracy']:.2f}.")
    L.append(f"- **Scale.** With all scatter halved the ceiling is {half['balanced_accuracy']:.2f} / "
             f"{half['below_7.5_balanced_accuracy']:.2f} (3-class / 7.5 N m), doubled "
             f"{double['balanced_accuracy']:.2f} / {double['below_7.5_balanced_accuracy']:.2f}. A user who has "
             "measured the scatter of their own clamps (repeat assemblies at one torque: the spread of f_n, "
             "damping, softening and friction) should read their row off the tables above: that is the best any "
             "detector can do for them, and a detector's figures should be quoted as the gap to it.")
    diff = dp["balanced_accuracy"] - d["balanced_accuracy"]
    diff75 = dp["below_7.5_balanced_accuracy"] - d["below_7.5_balanced_accuracy"]
    L.append(f"- **Installation torque or remaining preload.** Labelling by remaining preload (expressed as the "
             f"torque at the nominal nut factor) changes the ceiling by {diff:+.3f} (3-class) and {diff75:+.3f} "
             "(7.5 N m): the parameters depend on the preload, so the nut factor's scatter stops counting against "
             "the answer; but the nut-factor row above shows that scatter costs little, because the clamp's own "
             "scatter dominates. Choice: keep **installation torque** as the label (it is what a rig engineer "
             "sets and audits with a torque wrench; the remaining preload is not measurable on an installed "
             "clamp), and report the preload-labelled ceiling beside it. With the nut factor's sigma doubled the "
             f"two differ by {rows[('nut_factor', 2.0, 'preload')]['balanced_accuracy'] - rows[('nut_factor', 2.0, 'torque')]['balanced_accuracy']:+.3f}, "
             "so the choice matters only where the tightening is much less controlled than assumed.")
    z = rows[("all", 0.0, "torque")]
    L.append(f"- **No scatter at all** (`all` x0): the parameters give the class (balanced accuracy "
             f"{z['balanced_accuracy']:.3f}); the MAE left, {z['torque_mae_nm']:.2f} N m, is all below about "
             "2.5 N m, where the law is flat (1 - lam < 4e-3) to better than the posterior's 0.1 % resolution "
             "floor: no measurement distinguishes 0.5 from 2 N m under this law.")
    L.append("- **The threshold.** The decision is easiest near the law's seating (10 N m at the nominal nut "
             "factor) and hardest at the low thresholds where the law is flat; the 3 N m boundary of the severe "
             "class is the hardest to place.")
    return L


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m classifier.studies.ceiling_study", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="docs/ceiling.md", help="Markdown file to write (default docs/ceiling.md)")
    ap.add_argument("--samples", type=int, default=6000, help="assemblies per row (default 6000)")
    ap.add_argument("--seed", type=int, default=20210407)
    a = ap.parse_args(argv)
    if a.samples < 100:
        print(f"--samples {a.samples}: needs at least 100", file=sys.stderr)
        return 2

    with threadpool_limits(1):
        study = run_study(a.samples, a.seed, progress=lambda s: print(s, file=sys.stderr, flush=True))
    write_markdown(study, a.out)
    print(f"wrote {a.out} ({study['seconds']:.0f} s, {platform.python_implementation()})")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
