"""False alarms and detection of the baseline model's change detectors against session drift (issue 22).

Held-out paired sets that differ only in the drift of damping, cubic stiffness (softening) and friction
between the sessions (``damping_sigma``, ``cubic_sigma``, ``friction_sigma`` of a ``[pairs]`` spec,
:mod:`classifier.generate.pairs`) show how each detector's false-alarm rate (unchanged clamps flagged)
and detection rate (changed clamps flagged) move with the drift. Models: any baseline model files
(e.g. the shipped one, trained without drift) and models trained here on a paired set, one per detector.

Usage
-----
``python -m classifier.studies.baseline_drift --train pairs.parquet --detectors loss frequency
--models old=classifier/shipped/baseline.clamp-baseline --heldout none=drift_none.parquet
damping=drift_damping.parquet ... --out table.md [--save-dir DIR]``
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ..model.baseline_data import load_pairs


def rates(model, frame) -> dict:
    """The detector's false-alarm and detection rates, and the answer's figures as ``clamp predict --baseline``
    prints them (the joint distribution, :mod:`classifier.model.baseline_answer`): loosened balanced
    accuracy and preload-loss MAE with the installation torque unknown (the training law assumed) and
    known, of ``model`` on a paired frame (complete rows with status ok)."""
    from ..model.baseline_answer import installation_law, joint_answer
    from ..model.baseline_figures import baseline_metrics
    from ..model.evaluate import binary_metrics

    ok = frame["status"].eq("ok").to_numpy()
    f = frame[ok].reset_index(drop=True)
    answer = model.answer(f)
    met = baseline_metrics(f, answer, model.prior_loosened_)
    keep = answer["complete"]
    g = f[keep]
    X = model.inputs(g)
    dist = model.distribution_.predict_distribution(X)
    law = installation_law(model)
    tau, loss = g["torque_now"].to_numpy(float), g["preload_loss"].to_numpy(float)
    out = {}
    for name, t0s in (("unknown", [None] * len(g)), ("known", g["torque_install"].to_numpy(float))):
        rows = [joint_answer(type(dist)(dist.p[i:i + 1]), model.calibration_, t0, law) for i, t0 in enumerate(t0s)]
        p = np.array([r["p_loosened"] for r in rows])
        lm = np.array([r["preload_loss_nm"] for r in rows])
        out[f"loosened_balanced_accuracy_{name}_install"] = binary_metrics(tau, p, model.prior_loosened_,
                                                                           7.5)["balanced_accuracy"]
        out[f"loss_mae_nm_{name}_install"] = float(np.mean(np.abs(lm - loss)))
        li = np.array([r["preload_loss_interval_nm"] for r in rows])
        ti = np.array([r["torque_now_interval_nm"] for r in rows])
        out[f"loss_interval_coverage_{name}_install"] = float(np.mean((li[:, 0] <= loss + 1e-9) & (loss <= li[:, 1] + 1e-9)))
        out[f"loss_interval_mean_width_nm_{name}_install"] = float(np.mean(li[:, 1] - li[:, 0]))
        out[f"torque_interval_coverage_{name}_install"] = float(np.mean((ti[:, 0] <= tau + 1e-9) & (tau <= ti[:, 1] + 1e-9)))
        sets = np.array([r["set"] for r in rows])
        rank = np.searchsorted([3.0, 7.5], tau, side="right")
        out[f"set_coverage_{name}_install"] = float(np.mean(sets[np.arange(len(rank)), rank]))
    n_u = met["n_unchanged"]
    return {"n": met["n"], "n_unchanged": n_u, "false_alarm_rate": met["false_alarm_rate"],
            "false_alarms": int(round(met["false_alarm_rate"] * n_u)), "detection_rate": met["detection_rate_by_loss"][">0%"],
            "detection_rate_loss_gt_20pct": met["detection_rate_by_loss"][">20%"],
            "loss_mae_nm_regression": met["loss_mae_nm"], **out}


def table(results: dict, heldout_names) -> str:
    """Markdown: one row per model, per held-out set 'false alarms (k of n) / detection'; then one row per
    model of the answer's figures on each set."""
    head = "| model | " + " | ".join(f"drift: {h}" for h in heldout_names) + " |"
    sep = "|---|" + "---|" * len(heldout_names)
    lines = ["False alarms (unchanged clamps flagged, k of n) / detection (changed clamps flagged):", "", head, sep]
    for name, per in results.items():
        cells = [f"{per[h]['false_alarm_rate']:.3f} ({per[h]['false_alarms']} of {per[h]['n_unchanged']}) / "
                 f"{per[h]['detection_rate']:.2f}" for h in heldout_names]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "The answer as printed (joint distribution): loosened balanced accuracy / preload-loss MAE (N m), "
              "installation torque unknown; then known:", "", head, sep]
    for name, per in results.items():
        cells = [f"{per[h]['loosened_balanced_accuracy_unknown_install']:.3f} / "
                 f"{per[h]['loss_mae_nm_unknown_install']:.2f}; {per[h]['loosened_balanced_accuracy_known_install']:.3f}"
                 f" / {per[h]['loss_mae_nm_known_install']:.2f}" for h in heldout_names]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _pairs_arg(values) -> dict:
    out = {}
    for v in values or []:
        name, _, path = v.partition("=")
        out[name] = path
    return out


def main(argv=None) -> int:
    from threadpoolctl import threadpool_limits

    from ..model.baseline_file import load_baseline_model, save_baseline_model
    from ..model.train import train_baseline

    ap = argparse.ArgumentParser(prog="python -m classifier.studies.baseline_drift", description=__doc__.splitlines()[0])
    ap.add_argument("--train", nargs="*", default=[], help="paired training files (models trained here)")
    ap.add_argument("--detectors", nargs="*", default=["loss", "frequency"])
    ap.add_argument("--install-view", action="store_true", help="also train the measured+install view")
    ap.add_argument("--models", nargs="*", default=[], help="NAME=FILE baseline model files to evaluate too")
    ap.add_argument("--heldout", nargs="+", required=True, help="NAME=FILE held-out paired sets")
    ap.add_argument("--out", required=True, help="markdown table (a .json beside it holds every figure)")
    ap.add_argument("--save-dir", help="save each model trained here as DIR/<detector>.clamp-baseline")
    args = ap.parse_args(argv)
    models = {n: load_baseline_model(p) for n, p in _pairs_arg(args.models).items()}
    if args.train:
        pairs = load_pairs(args.train)
        for d in args.detectors:
            with threadpool_limits(1):
                m = train_baseline(pairs, detector=d, log=print)
            models[f"trained with drift, detector {d}"] = m
            if args.save_dir:
                path = Path(args.save_dir) / f"{d}.clamp-baseline"
                save_baseline_model(m, path, info=getattr(m, "info", None))
                print(f"saved {path}")
    if args.train and args.install_view:
        from ..model.baseline import BaselineModel

        with threadpool_limits(1):
            m = BaselineModel(view="measured+install", families=["logistic"], detector=args.detectors[-1]).fit(
                pairs.frame, log=print)
        m.info = {"data": {"files": [s["path"] for s in pairs.sources], "sources": pairs.sources}}
        models[f"measured+install, detector {args.detectors[-1]}"] = m
        if args.save_dir:
            save_baseline_model(m, Path(args.save_dir) / "install.clamp-baseline", info=m.info)
    held = {n: load_pairs(p).frame for n, p in _pairs_arg(args.heldout).items()}
    results = {name: {h: rates(m, f) for h, f in held.items()} for name, m in models.items()}
    Path(args.out).write_text(table(results, list(held)) + "\n")
    Path(args.out).with_suffix(".json").write_text(json.dumps(results, indent=1))
    print(table(results, list(held)))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
