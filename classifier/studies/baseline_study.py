"""Every view of the baseline model trained and compared: ``python -m classifier.studies.baseline_study``
(also ``python -m classifier.model.baseline``).

    python -m classifier.studies.baseline_study --train pairs.parquet --test pairs_heldout.parquet \
        [--views measured noise_free ...] [--families logistic] [--detector loss] [--json OUT]
    python -m classifier.studies.baseline_study --cv A.parquet B.parquet ...

The first prints the held-out figures of each view (:data:`~classifier.model.baseline_data.VIEWS`) as a
Markdown table with issue 17's targets; the second the cross-validated figures of each paired file alone
(e.g. specs differing in one repeatability assumption). ``clamp train --pairs`` puts the same comparison
into the training report (:mod:`classifier.training_report.baseline_report`).
"""
from __future__ import annotations

import argparse
import json
import time
from typing import Sequence

import numpy as np
import pandas as pd

from ..model.baseline import DETECTORS, BaselineModel
from ..model.baseline_data import KNOWN_INSTALL, VIEWS, view_matrix
from ..model.baseline_figures import baseline_metrics, markdown_table, summary_line


def evaluate_views(train: pd.DataFrame, test: pd.DataFrame, views: Sequence[str] = VIEWS, log=None,
                   **kw) -> dict:
    """Train one :class:`BaselineModel` per view on ``train``; its held-out figures on ``test`` and its
    cross-validated ones. Returns ``{view: {"test": ..., "cv": ..., "family": ..., "threshold_nm": ...}}``."""
    log = log or (lambda s: None)
    out = {}
    for v in views:
        t0 = time.perf_counter()
        m = BaselineModel(view=v, **kw).fit(train, log=log)
        ok = train["status"].eq("ok").to_numpy()
        tr = train[ok & np.all(np.isfinite(view_matrix(train, v)), axis=1)]
        test_ok = test[test["status"].eq("ok").to_numpy()]
        out[v] = {"test": baseline_metrics(test_ok, m.answer(test_ok), m.prior_loosened_,
                                           tr["preload_loss"].to_numpy(float)),
                  "cv": m.cv_,
                  "family": m.family_, "change_threshold": m.change_threshold_, "detector": m.detector,
                  "loss_widen_nm": m.loss_widen_nm_, "dropped_train": m.dropped_,
                  "seconds": round(time.perf_counter() - t0, 1)}
        log(f"{v}: {summary_line(out[v]['test'])}")
    return out


def cv_table(paths: Sequence[str], views: Sequence[str], log=None, **kw) -> str:
    """Cross-validated headline figures of each paired file alone (e.g. specs differing in one assumption),
    one Markdown row per (file, view)."""
    rows = ["| file | view | loosened BA | loss MAE N m | false alarms | detected: changed / >20 % | "
            "detector BA loosened vs unchanged | torque-now MAE N m |", "|---|---|---|---|---|---|---|---|"]
    for p in paths:
        df = pd.read_parquet(p)
        for v in views:
            c = BaselineModel(view=v, **kw).fit(df, log=log).cv_
            d = c["detection_rate_by_loss"]
            rows.append(f"| {p} | {v} | {c['loosened']['balanced_accuracy']:.3f} | {c['loss_mae_nm']:.2f} | "
                        f"{c['false_alarm_rate']:.3f} | {d['>0%']:.3f} / {d['>20%']:.3f} | "
                        f"{c['change_balanced_accuracy_loosened_vs_unchanged']:.3f} | "
                        f"{c['torque_now']['torque_mae_nm']:.2f} |")
            if log:
                log(rows[-1])
    return "\n".join(rows)


def main(argv=None) -> int:
    """``--train A.parquet --test B.parquet [--views ...] [--json OUT]``: the held-out figures of every view,
    as a Markdown table (and JSON); or ``--cv A.parquet B.parquet ...``: the cross-validated figures of each
    file alone (the sensitivity to a spec's assumptions)."""
    ap = argparse.ArgumentParser(prog="python -m classifier.studies.baseline_study", description=main.__doc__)
    ap.add_argument("--train", nargs="+")
    ap.add_argument("--test", nargs="+")
    ap.add_argument("--cv", nargs="+", help="paired files, each cross-validated alone")
    ap.add_argument("--views", nargs="+", default=list(VIEWS),
                    choices=list(VIEWS) + [v + KNOWN_INSTALL for v in VIEWS])
    ap.add_argument("--families", nargs="+", default=None)
    ap.add_argument("--detector", default="loss", choices=DETECTORS)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    if args.cv:
        print(cv_table(args.cv, args.views, families=args.families, detector=args.detector))
        return 0
    if not (args.train and args.test):
        ap.error("give --train and --test, or --cv")
    train = pd.concat([pd.read_parquet(p) for p in args.train], ignore_index=True)
    test = pd.concat([pd.read_parquet(p) for p in args.test], ignore_index=True)
    res = evaluate_views(train, test, args.views, log=print, families=args.families, detector=args.detector)
    print(markdown_table(res))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1, default=float)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
