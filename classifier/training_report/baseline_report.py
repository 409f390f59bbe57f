"""The training report's section on the baseline mode (``clamp train --pairs``): issue 17's targets, the
baseline model's figures, its own ceilings beside them, and one session alone for comparison.

Columns of the table (:func:`baseline_markdown`), all on the same pairs (the held-out pairs of
``--pairs-test``; without them the grouped cross-validated figures of the training pairs):

* **baseline model**: the ``measured`` view (what ``clamp predict --baseline`` uses);
* **ceiling: noise-free pairs**: the same pipeline (every torque-distribution family compared) on the
  features of the curves before sensor gain and noise (the generator's ``clean_*`` columns): what the two
  sessions' curves carry;
* **ceiling: true parameters**: the same pipeline (every family compared) on the true drawn parameters of
  both sessions (log ratios and the baseline's logs): what the physics carries under the repeatability
  assumptions;
* **today's session alone**: the same pipeline (the model's families) on today's session only
  (``current_only``): what the baseline adds;
* **single-session model on today's session**: the single-session model of the same ``clamp train`` fed
  today's session of each pair; "flagged" = its balanced loosened decision, the preload lost = the
  installation torque (recorded) minus its torque now;
* **trivial**: a constant answer (balanced accuracy 0.5; the training pairs' median loss; never flag).

Example
-------
>>> section = baseline_section(BaselinePairs(model, train_pairs, test_pairs), single=trained)  # doctest: +SKIP
>>> print(baseline_markdown(section))                                                           # doctest: +SKIP
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..features import FEATURE_NAMES
from ..generate.pairs import LOOSENED_BELOW_NM
from ..generate.spec import SpecError, parse_spec
from ..severity import SEVERITIES, severity_index
from ..model.baseline import BaselineModel
from ..model.baseline_data import PairData, complete_rows
from ..model.baseline_figures import HEADLINE, TARGETS, baseline_metrics, headline, meets_targets
from ..model.evaluate import below_decision, binary_metrics

#: the views trained beside the model: its two ceilings and the session alone
CEILING_VIEWS = ("noise_free", "true_parameters", "current_only")
#: the two ceilings (every family compared); ``current_only`` keeps the model's families (like for like)
CEILINGS = ("noise_free", "true_parameters")
COLUMNS = (("model", "baseline model"), ("noise_free", "ceiling: noise-free pairs"),
           ("true_parameters", "ceiling: true parameters"), ("current_only", "today's session alone"),
           ("single_session", "single-session model on today's session"), ("trivial", "trivial"))


@dataclass
class BaselinePairs:
    """What the section needs: the fitted baseline model, its training pairs, the held-out pairs (or None)."""

    model: BaselineModel
    train: PairData
    test: PairData | None = None


def _ok(frame):
    return frame[frame["status"].eq("ok").to_numpy()]


def _figures(m: BaselineModel, pairs: BaselinePairs) -> dict:
    """Every figure of ``m`` on the held-out pairs (or its cross-validated ones without them)."""
    if pairs.test is None:
        return m.cv_
    train = pairs.train.frame
    train_loss = train.loc[complete_rows(train, m.view), "preload_loss"].to_numpy(float)
    test = _ok(pairs.test.frame)
    return baseline_metrics(test, m.answer(test), m.prior_loosened_, train_loss)


def _ceiling_models(pairs: BaselinePairs, log) -> dict:
    """The pipeline of ``pairs.model`` retrained on each of :data:`CEILING_VIEWS` (same settings; the
    ceilings compare every torque-distribution family, the best the pipeline reaches on their inputs).
    Returns (view -> model, view -> why it could not be trained)."""
    m = pairs.model
    out, skipped = {}, {}
    for view in CEILING_VIEWS:
        log(f"baseline mode: {view} view (same pipeline, other inputs)")
        try:
            families = None if view in CEILINGS else m.families
            out[view] = BaselineModel(view=view, coverage=m.coverage, false_alarm=m.false_alarm,
                                      families=families, n_splits=m.n_splits, random_state=m.random_state,
                                      detector=m.detector).fit(pairs.train.frame, log=log)
        except ValueError as exc:          # e.g. pairs without the noise-free columns, or too few complete
            skipped[view] = str(exc).splitlines()[0]
            log(f"baseline mode: {view} skipped: {skipped[view]}")
    return out, skipped


def single_session_on_pairs(single, frame) -> dict | None:
    """The headline figures (:data:`~classifier.model.baseline_figures.HEADLINE` keys) of a single-session
    TrainedModel fed today's session (``b_feat_*``) of each ok pair with a complete feature set; None when
    no pair has one. Flagged = the balanced loosened decision; preload lost = torque_install - torque now."""
    f = _ok(frame)
    cols = {n: f[f"b_feat_{n}"].to_numpy(float) for n in FEATURE_NAMES if f"b_feat_{n}" in f}
    pred = single.predict_frame(pd.DataFrame(cols))
    p = pred["p_loosened"].to_numpy(float)
    ok = np.isfinite(p)
    if not ok.any():
        return None
    tau, ti = f["torque_now"].to_numpy(float)[ok], f["torque_install"].to_numpy(float)[ok]
    loss, frac = f["preload_loss"].to_numpy(float)[ok], f["loss_fraction"].to_numpy(float)[ok]
    unchanged = f["unchanged"].to_numpy(int).astype(bool)[ok]
    prior = float(single.set_models[0].class_prior[:2].sum())
    flagged = below_decision(p[ok], prior)
    med, lo, hi = (pred[c].to_numpy(float)[ok] for c in ("torque_nm", "torque_low_nm", "torque_high_nm"))
    loss_lo, loss_hi = np.maximum(ti - hi, 0.0), np.maximum(ti - lo, 0.0)
    rank = severity_index(tau)
    sets = pred[[f"in_set_{c}" for c in SEVERITIES]].to_numpy(bool)[ok]
    over20 = (frac > 0.2) & ~unchanged
    return {"n": int(ok.sum()),
            "loosened_balanced_accuracy": binary_metrics(tau, p[ok], prior, LOOSENED_BELOW_NM)["balanced_accuracy"],
            "loss_mae_nm": float(np.mean(np.abs(np.maximum(ti - med, 0.0) - loss))),
            "false_alarm_rate": float(np.mean(flagged[unchanged])) if unchanged.any() else None,
            "detected_changed": float(np.mean(flagged[~unchanged])) if (~unchanged).any() else None,
            "detected_over_20": float(np.mean(flagged[over20])) if over20.any() else None,
            "loss_interval_coverage": float(np.mean((loss >= loss_lo) & (loss <= loss_hi))),
            "loss_interval_mean_width_nm": float(np.mean(loss_hi - loss_lo)),
            "torque_now_mae_nm": float(np.mean(np.abs(med - tau))),
            "set_coverage": float(np.mean(sets[np.arange(len(rank)), rank])),
            "set_mean_size": float(np.mean(sets.sum(axis=1)))}


def _measured_as(sources) -> tuple | None:
    """(protocol, excitation) of the spec the first source file was made with; None when unknown."""
    for src in sources or []:
        text = src.get("metadata", {}).get("spec")
        if text:
            try:
                spec = parse_spec(text, src.get("path", "<spec>"))
            except SpecError:
                return None
            return spec.protocol, spec.excitation
    return None


def _other_protocol(single, pairs: PairData) -> str | None:
    """Why the single-session model cannot be fed today's sessions (measured another way), or None."""
    a = _measured_as(single.info.get("data", {}).get("sources"))
    b = _measured_as(pairs.sources)
    if a is None or b is None or a == b:
        return None
    def words(m):
        return (f"{m[0].kind} {m[0].swept[0]:g}-{m[0].swept[1]:g} Hz {'/'.join(m[0].directions)} at {m[0].rate_hz_per_s:g} Hz/s, "
                f"{' and '.join(f'{v:g}' for v in m[1].levels_g)} g")

    return (f"the single-session model was trained on another protocol ({words(a)}) than the pairs were "
            f"measured with ({words(b)})")


def _trivial(model_metrics: dict) -> dict:
    b = model_metrics["baselines"]
    return {"loosened_balanced_accuracy": 0.5, "loss_mae_nm": b["loss_mae_constant_median_nm"],
            "false_alarm_rate": 0.0, "detected_changed": 0.0, "detected_over_20": 0.0}


def baseline_section(pairs: BaselinePairs, single=None, single_held_out: dict | None = None, log=None) -> dict:
    """The section's figures (JSON-ready): ``figures`` (column -> headline figures), ``metrics`` (the
    baseline model's full held-out or cross-validated figures), ``meets_targets``, ``evaluated_on``, sizes,
    the views' families and change thresholds, and the single-session model's own held-out figures."""
    log = log or (lambda s: None)
    m = pairs.model
    full = _figures(m, pairs)
    figures = {"model": headline(full)}
    models, skipped = _ceiling_models(pairs, log)
    for view, vm in models.items():
        figures[view] = headline(_figures(vm, pairs))
    evaluated = pairs.test if pairs.test is not None else pairs.train
    if single is not None and _other_protocol(single, evaluated):
        skipped["single_session"] = _other_protocol(single, evaluated)
    elif single is not None:
        figures["single_session"] = single_session_on_pairs(single, evaluated.frame)
    figures["trivial"] = _trivial(full)
    out = {"evaluated_on": "held_out" if pairs.test is not None else "cross_validated",
           "n_train": m.n_, "n_train_unchanged": m.n_unchanged_, "n_evaluated": full["n"],
           "n_evaluated_unchanged": full["n_unchanged"],
           "train_files": [s["path"] for s in pairs.train.sources],
           "test_files": [s["path"] for s in pairs.test.sources] if pairs.test is not None else [],
           "targets": dict(TARGETS), "figures": figures, "metrics": full, "meets_targets": meets_targets(figures["model"]),
           "views": {"model": {"view": m.view, "family": m.family_, "change_threshold": m.change_threshold_}},
           "skipped_views": skipped}
    out["views"].update({v: {"view": v, "family": vm.family_, "change_threshold": vm.change_threshold_}
                         for v, vm in models.items()})
    if single_held_out:
        out["single_session_held_out"] = {"n": single_held_out.get("n"),
                                          "loosened_balanced_accuracy": single_held_out["loosened"]["balanced_accuracy"],
                                          "torque_mae_nm": single_held_out["torque_mae_nm"]}
    return out


def _cell(v, key) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return f"{v:.2f}" if key.endswith("_nm") or key == "set_mean_size" else f"{v:.3f}"


def _target_cell(key) -> str:
    if key == "loosened_balanced_accuracy":
        return f">= {TARGETS[key]:g}"
    return f"<= {TARGETS[key]:g}" if key in TARGETS else ""


def _table(section: dict) -> list[str]:
    fig = section["figures"]
    cols = [(k, label) for k, label in COLUMNS if fig.get(k) is not None]
    lines = ["| figure | target (issue 17) | " + " | ".join(label for _, label in cols) + " |",
             "|---|---|" + "---|" * len(cols)]
    for key, label, _, _ in HEADLINE:
        lines.append(f"| {label} | {_target_cell(key)} | "
                     + " | ".join(_cell(fig[k].get(key), key) for k, _ in cols) + " |")
    return lines


def _reading(section: dict) -> list[str]:
    fig, met = section["figures"], section["meets_targets"]
    model = fig["model"]
    said = []
    for key, label, higher, _ in HEADLINE:
        if key not in met:
            continue
        text = f"{label} {_cell(model[key], key)} against {_target_cell(key)}: {'met' if met[key] else 'not met'}"
        best = [fig[v][key] for v in ("noise_free", "true_parameters") if fig.get(v) and fig[v][key] is not None]
        if best and key != "false_alarm_rate":       # false alarms are set by the threshold, not a ceiling
            text += f" (best ceiling {_cell(max(best) if higher else min(best), key)})"
        said.append(text)
    a, n_u = TARGETS["false_alarm_rate"], max(section["n_evaluated_unchanged"], 1)
    lines = ["Targets: " + "; ".join(said) + f". The change threshold is calibrated to flag at most {100 * a:g} % "
             f"of unchanged clamps (in expectation over training sets); on {n_u} unchanged pairs a true rate of "
             f"{100 * a:g} % is measured to +- {math.sqrt(a * (1 - a) / n_u):.3f} (one standard error)."]
    held = section.get("single_session_held_out")
    if held:
        lines += ["", f"The single-session model on its own {held['n']} held-out assemblies (installation torques "
                  f"0.5-12 N m): loosened balanced accuracy {held['loosened_balanced_accuracy']:.3f}, torque MAE "
                  f"{held['torque_mae_nm']:.2f} N m (the sections above)."]
    return lines


def baseline_markdown(section: dict) -> str:
    """The section as Markdown: what was trained on what, the table, whether each target is met."""
    v = section["views"]["model"]
    where = (f"{section['n_evaluated']} held-out pairs ({section['n_evaluated_unchanged']} unchanged; "
             f"{', '.join(section['test_files'])})" if section["evaluated_on"] == "held_out" else
             "the training pairs, cross-validated (grouped by pair; no --pairs-test given)")
    lines = ["## Baseline mode: against the clamp's own installation session", "",
             f"The baseline model (`clamp predict --baseline`) trained on {section['n_train']} pairs "
             f"({section['n_train_unchanged']} unchanged; {', '.join(section['train_files'])}): torque-now family "
             f"{v['family']}, change threshold {v['change_threshold']:.3f} N m of predicted loss (at most "
             f"{100 * TARGETS['false_alarm_rate']:g} % of unchanged training pairs above it). Figures on {where}, "
             "beside its own ceilings (the same pipeline, every family compared, on noise-free pairs and on the "
             "true drawn parameters of both sessions), today's session alone and the single-session model "
             "(`classifier/training_report/baseline_report.py` says how each column is made).", ""]
    skipped = [f"{name}: {why}" for name, why in section.get("skipped_views", {}).items()]
    notes = ["", "Not shown: " + "; ".join(skipped) + "."] if skipped else []
    return "\n".join(lines + _table(section) + [""] + _reading(section) + notes)
