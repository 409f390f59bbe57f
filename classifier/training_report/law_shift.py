"""Which inputs travel between clamp laws: curve features against the identified physical parameters.

A model trained on assemblies of one clamp law meets clamps that follow another (another rig, another
liner). :func:`physical_vs_curves` trains a second model on the ``two_level_physical`` set of
:data:`classifier.features.EXTRA_FEATURE_SETS` (the clamp's parameters as two levels identify them, and the
paper's loosening signature: resonance shift, transmissibility rise, damping change), with the family the
main model chose, and reports both models' figures on every test set, so the two kinds of input can be
compared on data from a law neither was trained on.

Example
-------
>>> rows = physical_vs_curves(model, train, {"held_out": test, "alternative_law": alt})   # doctest: +SKIP
>>> print(markdown(rows))                                                                 # doctest: +SKIP
"""
from __future__ import annotations

from ..model.dataset import Dataset
from ..model.evaluate import evaluate_model

#: (key, label) of the compared figures.
FIGURES = (("balanced_accuracy", "3-class balanced accuracy"),
           ("loosened", "loosened / tight balanced accuracy"),
           ("set_coverage", "90 % set coverage"),
           ("set_mean_size", "set mean size"),
           ("confident_wrong_fraction", "single-class sets that are wrong"),
           ("interval_coverage", "90 % interval coverage"),
           ("torque_mae_nm", "torque MAE (N m)"),
           ("ood_fraction", "flagged out of domain"))


def _pick(m: dict, key: str):
    return m["loosened"]["balanced_accuracy"] if key == "loosened" else m.get(key)


def physical_vs_curves(model, train: Dataset, tests: dict[str, Dataset], log=None) -> dict:
    """{test name: {"curves": figures, "physical": figures}} for the main model and a physical-input one."""
    from ..model.train import train as train_model

    settings = model.info.get("settings", {})
    physical = train_model(data=train, feature_sets=["two_level_physical"], families=[model.set_models[0].family],
                           n_splits=settings.get("n_splits", 5), coverage=model.coverage, keep_oof=False, log=log)
    out = {}
    for name, t in tests.items():
        mc, _ = evaluate_model(model, t)
        mp, _ = evaluate_model(physical, t)
        out[name] = {"curves": {k: _pick(mc, k) for k, _ in FIGURES},
                     "physical": {k: _pick(mp, k) for k, _ in FIGURES}}
    return out


def markdown(rows: dict) -> str:
    """The comparison as a Markdown table: one column pair per test set."""
    names = list(rows)
    head = "| figure | " + " | ".join(f"{n.replace('_', ' ')}: curve features | {n.replace('_', ' ')}: physical"
                                       for n in names) + " |"
    lines = [head, "|---|" + "---|" * (2 * len(names))]
    for key, label in FIGURES:
        cells = []
        for n in names:
            for kind in ("curves", "physical"):
                v = rows[n][kind][key]
                cells.append("-" if v is None else f"{v:.3f}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
