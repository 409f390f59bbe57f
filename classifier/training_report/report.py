"""Training report: metrics JSON and figures (confusion matrix, calibration, permutation importance,
features against torque), written to a directory.

Files written by :func:`write_report`::

    metrics.json                 provenance, chosen families, grouped-CV metrics per feature set, held-out
                                 metrics (if test data were given) beside the ceilings and trivial baselines,
                                 the paper's Tables 3-5 classified
    report.md                    the held-out figures beside the ceilings, and the pictures; with paired
                                 data, the baseline mode's section (:mod:`classifier.training_report.baseline_report`)
    confusion_<set>.png          grouped-CV (out-of-fold) confusion matrix of the richest feature set
    calibration_<set>.png        reliability curves, one per class (out-of-fold probabilities)
    importance_<set>.png         permutation importance (rise of the ranked probability score), grouped CV
    features_vs_torque.png       the most important features against torque, coloured by severity

Example
-------
>>> write_report(model, "report/", test=load_dataset("test.parquet"))      # doctest: +SKIP
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from ..units import G_PAPER
from ..features import features_of_peak_table
from ..generate.progress import ProgressLines
from ..paper_data import rig_tables
from ..severity import SEVERITIES, severity_of
from ..model.against_ceiling import compare, markdown as ceiling_markdown
from .baseline_report import baseline_markdown, baseline_section
from ..model.dataset import Dataset, shared_assemblies
from ..model.evaluate import evaluate_model
from .law_shift import markdown as shift_markdown, physical_vs_curves
from .figures import plot_calibration, plot_confusion, plot_features_vs_torque, plot_importance, set_label
from ..model.torque_model import TorqueBinClassifier
from ..model.errors import DatasetError


def paper_predictions(model) -> list[dict]:
    """The paper's Tables 3-5 (1, 5, 10 N m; peaks at 1 g and 2 g, g = 9.8 m/s^2) through ``model``."""
    out = []
    for torque, x in features_of_peak_table(rig_tables(), g_n=G_PAPER).items():
        p = model.predict(x)
        d = p.to_dict()
        d["torque_true_nm"] = torque
        d["severity_true"] = str(severity_of([torque])[0])
        out.append(d)
    return out


def permutation_importance_oof(set_model, oof, n_repeats: int = 3, random_state: int = 0) -> dict[str, float]:
    """Mean rise of the ranked probability score (the score the family was chosen by) when one feature is
    permuted, over the CV folds (the chosen family refitted per fold, scored on that fold's held-out
    assemblies). Larger: the feature carries more of what the model knows about the torque."""
    X, torque = oof["X"], oof["torque"]
    rng = np.random.default_rng(random_state)
    rise = np.zeros(X.shape[1])
    for tr, te in oof["folds"]:
        est = TorqueBinClassifier(set_model.distribution.estimator).fit(X[tr], torque[tr])
        base = np.mean(est.predict_distribution(X[te]).crps_log(torque[te]))
        for j in range(X.shape[1]):
            for _ in range(n_repeats):
                Xp = X[te].copy()
                Xp[:, j] = rng.permutation(Xp[:, j])
                rise[j] += np.mean(est.predict_distribution(Xp).crps_log(torque[te])) - base
    return {n: float(d / (len(oof["folds"]) * n_repeats)) for n, d in zip(set_model.features, rise)}


def write_report(model, out_dir: str | os.PathLike, train_data: Dataset | None = None,
                 test: Dataset | None = None, importance_repeats: int = 3, extra_tests: dict | None = None,
                 log=None, pairs=None) -> dict:
    """Write metrics.json, report.md and the figures for ``model`` (trained with ``keep_oof``) into ``out_dir``.

    Parameters
    ----------
    model : TrainedModel from :func:`~classifier.model.train.train` (needs ``model.oof``).
    out_dir : directory (created).
    train_data : the training Dataset (features-vs-torque plot; the noise-free ceiling retrains on it).
    test : held-out Dataset; its metrics go into ``metrics.json["held_out"]``, beside the ceilings and
        trivial baselines on the same assemblies (:mod:`classifier.model.against_ceiling`).
    importance_repeats : permutation repeats per fold.
    extra_tests : name -> Dataset, other held-out sets (e.g. from another clamp law) reported beside it.
    log : progress lines.
    pairs : a :class:`~classifier.training_report.baseline_report.BaselinePairs` (the fitted baseline model, its
        training and held-out pairs): adds the baseline mode's section (``metrics.json["baseline_mode"]``).

    Raises ValueError when a test set shares assemblies with the training data (the figures would leak).
    Returns the metrics dict written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    metrics = {"info": model.info, "feature_sets": model.feature_sets}
    tests = dict({"held_out": test} if test is not None else {}, **(extra_tests or {}))
    _refuse_leaks(train_data, tests)
    steps = _steps(model, train_data, tests, pairs, log)
    md = ["# Training report", ""]
    md += _held_out_sections(model, train_data, tests, out, metrics, log, steps)
    md += _law_shift_section(model, train_data, tests, metrics, log)
    steps.done("curve features against physical parameters", len(tests) >= 2 and train_data is not None)
    metrics["paper_tables"] = paper_predictions(model)
    cv_md, top = _cross_validation_section(model, out, metrics, importance_repeats, steps)
    md += cv_md
    if train_data is not None:
        paper = features_of_peak_table(rig_tables(), g_n=G_PAPER)
        plot_features_vs_torque(train_data.frame, top, out / "features_vs_torque.png", paper)
        md += ["![features against torque](features_vs_torque.png)", ""]
        steps.done("features against torque")
    if pairs is not None:
        section = baseline_section(pairs, single=model, single_held_out=metrics.get("held_out"), log=log)
        metrics["baseline_mode"] = section
        md += [baseline_markdown(section), ""]
        steps.done("the baseline mode beside its ceilings")
    steps.close()
    with open(out / "metrics.json", "w") as f:
        json.dump(metrics, f, indent=1, default=lambda o: o.item() if hasattr(o, "item") else str(o))
    (out / "report.md").write_text("\n".join(md))
    return metrics


def _refuse_leaks(train_data: Dataset | None, tests: dict) -> None:
    if train_data is None:
        return
    for name, t in tests.items():
        shared = shared_assemblies(train_data, t)
        if shared:
            raise DatasetError(f"test set {name} shares {len(shared)} assemblies with the training data (e.g. "
                             f"{shared[0]}): made with the same seed; generate it with another seed")


class _Steps:
    """The report's steps as progress lines (count, time so far, about how long is left) through ``log``."""

    def __init__(self, n: int, log):
        self.lines = ProgressLines(n, "clamp train: report", "steps", every_fraction=0.0, every_s=0.0,
                                   emit=log) if log is not None and n > 0 else None

    def done(self, what: str, happened: bool = True) -> None:
        if self.lines is not None and happened:
            self.lines.what = f"clamp train: report ({what} done)"
            self.lines.update(1)

    def close(self) -> None:
        if self.lines is not None:
            self.lines.what = "clamp train: report"
            self.lines.close()


def _steps(model, train_data, tests: dict, pairs, log) -> _Steps:
    """How many steps :func:`write_report` will take: per test set its figures and (with the training
    data) its ceilings; the law-shift comparison (two or more test sets); the cross-validation pictures
    and the permutation importance (with out-of-fold predictions); features against torque (with the
    training data); the baseline mode."""
    with_data = train_data is not None
    oof = getattr(model, "oof", None)
    n = len(tests) * (2 if with_data else 1) + (len(tests) >= 2 and with_data) + with_data + (pairs is not None)
    return _Steps(n + 2 * bool(oof and model.set_models[0].name in oof), log)


def _held_out_sections(model, train_data, tests: dict, out: Path, metrics: dict, log, steps=None) -> list[str]:
    """Per test set: its figures (into ``metrics``), predictions CSV, confusion picture, and the table
    beside the ceilings (with the training data)."""
    md = []
    steps = steps or _Steps(0, None)
    for name, t in tests.items():
        held, frame = evaluate_model(model, t)
        steps.done(f"{name}: figures")
        metrics[name] = held
        frame.to_csv(out / f"{name}_predictions.csv", index=False)
        plot_confusion(held["confusion"], f"{name.replace('_', ' ')}: {held['n']} assemblies the model never saw; "
                       f"balanced accuracy {held['balanced_accuracy']:.3f} (0.333 by chance)",
                       out / f"confusion_{name}.png")
        md += [f"## {name.replace('_', ' ')}: {held['n']} assemblies", ""]
        if train_data is not None:
            rows = compare(model, train_data, t, held_out=held, log=log)
            steps.done(f"{name}: beside the ceilings")
            metrics[f"{name}_against_ceiling"] = rows
            md += [ceiling_markdown(rows), ""]
        md += [f"![confusion](confusion_{name}.png)", ""]
    return md


def _law_shift_section(model, train_data, tests: dict, metrics: dict, log) -> list[str]:
    """With two or more test sets: the curve features beside the physical parameters on each."""
    if train_data is None or len(tests) < 2:
        return []
    try:
        shift = physical_vs_curves(model, train_data, tests, log=log)
    except ValueError as exc:          # e.g. too few rows with both levels
        shift = {"skipped": str(exc)}
    metrics["curves_vs_physical"] = shift
    if "skipped" in shift:
        return []
    return ["## Curve features against physical parameters, on every test set", "",
            "The main model (curve features) beside one trained on the two-level physical parameters "
            "and the paper's loosening signature (`two_level_physical`): which inputs travel to a clamp "
            "law neither was trained on.", "", shift_markdown(shift), ""]


def _cross_validation_section(model, out: Path, metrics: dict, importance_repeats: int,
                              steps=None) -> tuple[list[str], list]:
    """The richest feature set's out-of-fold confusion, calibration and permutation importance (with
    ``model.oof``). Returns the Markdown and the features to plot against torque (the most important)."""
    oof = getattr(model, "oof", None)
    top_set = model.set_models[0]
    if not (oof and top_set.name in oof):
        return [], top_set.features[:9]
    label = set_label(top_set.name)
    o = oof[top_set.name]
    cv = top_set.cv["cv"] if "cv" in top_set.cv else top_set.cv
    plot_confusion(cv["confusion"], f"{label}: cross-validation grouped by assembly (each clamp answered by a "
                   f"{top_set.family} model that never saw it); balanced accuracy {cv['balanced_accuracy']:.3f} "
                   "(0.333 by chance)", out / f"confusion_{top_set.name}.png")
    plot_calibration(o["rank"], o["proba"], f"{label}: are the class probabilities right? (out of fold, "
                     "cross-validation grouped by assembly)",
                     out / f"calibration_{top_set.name}.png")
    steps = steps or _Steps(0, None)
    steps.done("confusion and calibration pictures")
    imp = permutation_importance_oof(top_set, o, n_repeats=importance_repeats)
    metrics["permutation_importance"] = {top_set.name: imp}
    plot_importance(imp, f"{label}: the features the model relies on (permutation importance, cross-validation "
                         "grouped by assembly)", out / f"importance_{top_set.name}.png")
    steps.done("permutation importance")
    top = [n for n, _ in sorted(imp.items(), key=lambda kv: -kv[1])[:9]]
    return [f"## Grouped cross-validation ({label})", "",
            f"![confusion](confusion_{top_set.name}.png) ![calibration](calibration_{top_set.name}.png) "
            f"![importance](importance_{top_set.name}.png)", ""], top


def metrics_markdown(m: dict, title: str = "") -> str:
    """One set of metrics (:func:`~classifier.model.evaluate.prediction_metrics` keys) as a Markdown table:
    balanced accuracy, per-class recall, the loosened / tight decision, torque MAE, interval and set
    coverage, set size, with the trivial baselines where the metrics carry them."""
    base = m.get("baselines", {})
    rows = [("3-class balanced accuracy", f"{m['balanced_accuracy']:.3f}", "0.333 (any constant answer)"),
            ("accuracy", f"{m['accuracy']:.3f}",
             f"{base['majority_accuracy']:.3f} (always '{base['majority_class']}')" if base else "")]
    rows += [(f"recall, {c}", f"{m['recall'][c]:.3f}", "") for c in SEVERITIES]
    if "loosened" in m:
        rows.append((f"loosened / tight at {m['loosened']['threshold_nm']:g} N m, balanced accuracy",
                     f"{m['loosened']['balanced_accuracy']:.3f}", "0.500"))
    rows.append(("torque MAE (N m)", f"{m['torque_mae_nm']:.2f}",
                 f"{base['median_torque_mae_nm']:.2f} (constant median)" if base else ""))
    rows.append(("torque interval coverage (stated 90 %)", f"{m['interval_coverage']:.3f}", ""))
    rows.append(("torque interval mean width (N m)", f"{m['interval_mean_width_nm']:.2f}", ""))
    if "set_coverage" in m:
        rows.append(("severity set coverage (stated 90 %)", f"{m['set_coverage']:.3f}", ""))
        rows.append(("severity set mean size (classes)", f"{m['set_mean_size']:.2f}", ""))
    lines = ([f"**{title}**", ""] if title else []) + ["| figure | value | trivial baseline |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines)
