"""The model's held-out figures beside what any model could reach on the same assemblies.

Three references, all on the same held-out set:

* **trivial baselines**: always the training set's majority class; the constant median torque;
* **noise-free curves**: the same training pipeline (the same family per feature set) trained and tested on
  the features of the curves before sensor noise (the generator stores them as ``clean_feat_*``): what the
  curves themselves carry;
* **true parameters**: the Bayes-optimal answer given each assembly's true drawn parameters (per unit mass:
  k/m, c/m, b/m, F_c/m) under the generator's own scatter model
  (:func:`classifier.model.ceiling.ceiling_from_parameters`): no feature can know more.

:func:`compare` returns the rows of that table (and the gaps, model minus ceiling); :func:`markdown`
writes it for ``report.md``.

Example
-------
>>> rows = compare(model, train_data, test_data)                               # doctest: +SKIP
>>> print(markdown(rows))                                                      # doctest: +SKIP
"""
from __future__ import annotations

import numpy as np

from ..features import FEATURE_NAMES
from ..generate.spec import SpecError, parse_spec
from .ceiling import ceiling_from_parameters
from .dataset import Dataset, dataset_from_frame
from .evaluate import evaluate_model, trivial_baselines
from .train import train as train_model

#: (key, label, higher is better) of the compared figures.
FIGURES = (
    ("balanced_accuracy", "3-class balanced accuracy", True),
    ("loosened_balanced_accuracy", "loosened / tight at 7.5 N m, balanced accuracy", True),
    ("torque_mae_nm", "torque MAE (N m)", False),
    ("interval_coverage", "90 % torque interval coverage", None),
    ("interval_mean_width_nm", "90 % torque interval mean width (N m)", False),
    ("set_coverage", "90 % severity set coverage", None),
    ("set_mean_size", "severity set mean size (classes)", False),
    ("confident_wrong_fraction", "single-class sets that are wrong", False),
)


def _flat(m: dict) -> dict:
    out = {k: m.get(k) for k, _, _ in FIGURES}
    if "loosened" in m:
        out["loosened_balanced_accuracy"] = m["loosened"]["balanced_accuracy"]
    return out


def clean_dataset(data: Dataset) -> Dataset | None:
    """The dataset with its features replaced by the noise-free ones (None if the file has none)."""
    cols = [f"clean_feat_{n}" for n in FEATURE_NAMES]
    if not all(c in data.frame.columns for c in cols) or data.frame[cols].isna().all().all():
        return None
    frame = data.frame.drop(columns=list(FEATURE_NAMES)).rename(columns=dict(zip(cols, FEATURE_NAMES)))
    return dataset_from_frame(frame)


def noise_free_figures(model, train: Dataset, test: Dataset, log=None) -> dict | None:
    """Held-out figures of the same pipeline on noise-free features (None without them)."""

    ctr, cte = clean_dataset(train), clean_dataset(test)
    if ctr is None or cte is None:
        return None
    fams = sorted({s.family for s in model.set_models})
    settings = model.info.get("settings", {})
    clean = train_model(data=ctr, feature_sets=model.feature_sets, families=fams,
                        n_splits=settings.get("n_splits", 5), coverage=model.coverage, keep_oof=False, log=log)
    m, _ = evaluate_model(clean, cte)
    return _flat(m)


def _spec_of(data: Dataset):
    """The generator spec the data were made with (from the first file's metadata), or None."""

    for src in data.sources:
        text = src.get("metadata", {}).get("spec")
        if text:
            try:
                return parse_spec(text, src.get("path", "<spec>"))
            except SpecError:
                return None
    return None


def parameter_figures(test: Dataset) -> dict | None:
    """The Bayes figures from the true drawn parameters, under the generative model (prior, scatter and
    clamp law) of the spec the test set was made with; None when the frame lacks the parameters."""

    need = ("m", "k", "c", "b", "F_c")
    if not all(c in test.frame.columns for c in need):
        return None
    spec = _spec_of(test)
    c = ceiling_from_parameters(test.frame, spec=spec, law=spec.law_module() if spec is not None else None)
    c["loosened_balanced_accuracy"] = c.get("below_7.5_balanced_accuracy")
    return c


def compare(model, train: Dataset, test: Dataset, held_out: dict | None = None, log=None) -> dict:
    """Rows figure -> {model, noise_free, parameters, baseline, gap}: the model's held-out figures beside
    the ceilings and the trivial baselines (``held_out``: the model's metrics if already computed)."""
    if held_out is None:
        held_out, _ = evaluate_model(model, test)
    mine = _flat(held_out)
    base = trivial_baselines(test.rank, test.torque, train.rank, train.torque)
    baseline = {"balanced_accuracy": base["majority_balanced_accuracy"], "loosened_balanced_accuracy": 0.5,
                "torque_mae_nm": base["median_torque_mae_nm"]}
    nf = noise_free_figures(model, train, test, log=log) or {}
    par = parameter_figures(test) or {}
    rows = {}
    for key, label, higher in FIGURES:
        ceiling = [v for v in (nf.get(key), par.get(key)) if v is not None and np.isfinite(v)]
        best = None if higher is None or not ceiling else (max(ceiling) if higher else min(ceiling))
        rows[key] = {"label": label, "model": mine.get(key), "noise_free": nf.get(key),
                     "parameters": par.get(key), "baseline": baseline.get(key),
                     "gap_to_ceiling": None if best is None or mine.get(key) is None else mine[key] - best}
    rows["_baselines"] = base
    rows["_parameters_raw"] = par
    return rows


def _fmt(v) -> str:
    return "-" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f"{v:.3f}"


def markdown(rows: dict) -> str:
    """The comparison as a Markdown table."""
    lines = ["| figure (held-out) | model | ceiling: noise-free curves | ceiling: true parameters (Bayes) "
             "| trivial baseline | model minus best ceiling |", "|---|---|---|---|---|---|"]
    for key, label, _ in FIGURES:
        r = rows[key]
        lines.append(f"| {label} | {_fmt(r['model'])} | {_fmt(r['noise_free'])} | {_fmt(r['parameters'])} | "
                     f"{_fmt(r['baseline'])} | {_fmt(r['gap_to_ceiling'])} |")
    b = rows["_baselines"]
    lines += ["", f"Trivial baselines: always '{b['majority_class']}' (the training majority) is right "
                  f"{b['majority_accuracy']:.3f} of the time (balanced accuracy 1/3); the constant median "
                  f"{b['median_torque_nm']:.2f} N m has a torque MAE of {b['median_torque_mae_nm']:.2f} N m."]
    return "\n".join(lines)
