"""False alarms and detection of the baseline model's change detectors against session drift (issue 22).

Held-out paired sets that differ only in the drift of damping, cubic stiffness (softening) and friction
between the sessions (``damping_sigma``, ``cubic_sigma``, ``friction_sigma`` of a ``[pairs]`` spec,
:mod:`classifier.generate.pairs`) show how each detector's false-alarm rate (unchanged clamps flagged)
and detection rate (changed clamps flagged) move with the drift. Models: any baseline model files
(e.g. the shipped one, trained without drift) and models trained here on a paired set, one per detector.

Usage
-----
``python -m classifier.model.baseline_drift --train pairs.parquet --detectors loss frequency
--models old=classifier/shipped/baseline.clamp-baseline --heldout none=drift_none.parquet
damping=drift_damping.parquet ... --out table.md [--save-detector frequency --save out.clamp-baseline]``
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from .baseline_data import load_pairs


def rates(model, frame) -> dict:
    """False-alarm rate, detection rate (changed; and of losses > 20 %), loosened balanced accuracy and the
    counts, of ``model`` on a paired frame (complete rows with status ok)."""
    ok = frame["status"].eq("ok").to_numpy()
    out = model.predict(frame)
    keep = ok & out["complete"]
    flag = out["change"][keep].astype(bool)
    unchanged = frame["unchanged"].to_numpy(int)[keep].astype(bool)
    frac = frame["loss_fraction"].to_numpy(float)[keep]
    now = frame["torque_now"].to_numpy(float)[keep]
    loosened_true = now < 7.5
    loosened_pred = out["p_loosened"][keep] >= 0.5
    bal = 0.5 * (np.mean(loosened_pred[loosened_true]) + np.mean(~loosened_pred[~loosened_true]))
    n_u = int(unchanged.sum())
    fa = float(flag[unchanged].mean()) if n_u else float("nan")
    return {"n": int(keep.sum()), "n_unchanged": n_u, "false_alarms": int(flag[unchanged].sum()),
            "false_alarm_rate": fa, "detection_rate": float(flag[~unchanged].mean()),
            "detection_rate_loss_gt_20pct": float(flag[~unchanged & (frac > 0.2)].mean()),
            "loosened_balanced_accuracy": float(bal)}


def table(results: dict, heldout_names) -> str:
    """Markdown: one row per model, per held-out set 'false alarms (k of n) / detection'."""
    head = "| model | " + " | ".join(f"drift: {h}" for h in heldout_names) + " |"
    lines = [head, "|---|" + "---|" * len(heldout_names)]
    for name, per in results.items():
        cells = [f"{per[h]['false_alarm_rate']:.3f} ({per[h]['false_alarms']} of {per[h]['n_unchanged']}) / "
                 f"{per[h]['detection_rate']:.2f}" for h in heldout_names]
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

    from .baseline_file import load_baseline_model, save_baseline_model
    from .train import train_baseline

    ap = argparse.ArgumentParser(prog="python -m classifier.model.baseline_drift", description=__doc__.splitlines()[0])
    ap.add_argument("--train", nargs="*", default=[], help="paired training files (models trained here)")
    ap.add_argument("--detectors", nargs="*", default=["loss", "frequency"])
    ap.add_argument("--models", nargs="*", default=[], help="NAME=FILE baseline model files to evaluate too")
    ap.add_argument("--heldout", nargs="+", required=True, help="NAME=FILE held-out paired sets")
    ap.add_argument("--out", required=True, help="markdown table (a .json beside it holds every figure)")
    ap.add_argument("--save-detector", help="save the model trained here with this detector ...")
    ap.add_argument("--save", help="... to this baseline model file")
    args = ap.parse_args(argv)
    models = {n: load_baseline_model(p) for n, p in _pairs_arg(args.models).items()}
    if args.train:
        pairs = load_pairs(args.train)
        for d in args.detectors:
            with threadpool_limits(1):
                m = train_baseline(pairs, detector=d, log=print)
            models[f"trained with drift, detector {d}"] = m
            if args.save and args.save_detector == d:
                save_baseline_model(m, args.save, info=getattr(m, "info", None))
                print(f"saved {args.save}")
    held = {n: load_pairs(p).frame for n, p in _pairs_arg(args.heldout).items()}
    results = {name: {h: rates(m, f) for h, f in held.items()} for name, m in models.items()}
    Path(args.out).write_text(table(results, list(held)) + "\n")
    Path(args.out).with_suffix(".json").write_text(json.dumps(results, indent=1))
    print(table(results, list(held)))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
