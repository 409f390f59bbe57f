"""How long `clamp calibrate` takes on the campaign issue 21 names: 24 labelled clamps (6 torques x 4) and 8 of
them measured again (8 repeat pairs), 32 clamp sessions, written as TDMS and CSV files by the FMU
(`classifier/campaign/synthetic.py`, size "day": the alternative law at a third of the default scatter).

Prints the time of each stage and its ratio to the baseline measured in the same process: one clamp session
identified alone (the unit of the campaign's work). Target (issue 21): the whole campaign, identification and
fits (and with --train the rig's datasets and models: the cross-conformal folds, the single-session model, the
paired world and the baseline model), in <= 10 min on 2 cores.

    python benchmarks/bench_calibrate.py [--workers 2] [--train --samples 3000 --pairs 2500 --folds 6] [--keep DIR]
"""
from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import time
from pathlib import Path

from classifier.campaign.bundle import write_bundle
from classifier.campaign.calibrate import calibrate_rows
from classifier.campaign.identified import identify_campaign, identify_session
from classifier.campaign.manifest import read_manifest
from classifier.campaign.synthetic import campaign_clamps, write_campaign


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--train", action="store_true")
    ap.add_argument("--samples", type=int, default=3000)
    ap.add_argument("--pairs", type=int, default=2500)
    ap.add_argument("--folds", type=int, default=6)                 # clamp calibrate's default
    ap.add_argument("--keep", metavar="DIR", help="write the campaign here and keep it (reused when there)")
    args = ap.parse_args()
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bench-calibrate-"))
    t0 = time.perf_counter()
    manifest = folder / "campaign.toml"
    if not manifest.exists():
        manifest, _ = write_campaign(folder, campaign_clamps("day"), seed=1)
    t_write = time.perf_counter() - t0
    campaign = read_manifest(manifest)
    t0 = time.perf_counter()
    identify_session(campaign.sessions[0])
    unit = time.perf_counter() - t0
    t0 = time.perf_counter()
    rows = identify_campaign(campaign, workers=args.workers)
    t_ident = time.perf_counter() - t0
    t0 = time.perf_counter()
    cal = calibrate_rows(rows, campaign)
    t_fit = time.perf_counter() - t0
    t0 = time.perf_counter()
    train = ({"samples": args.samples, "pairs": args.pairs, "folds": args.folds, "workers": args.workers}
             if args.train else None)
    out = write_bundle(cal, folder / "rig", overwrite=True, train=train)
    t_bundle = time.perf_counter() - t0
    total = t_ident + t_fit + t_bundle
    print(f"campaign: {len(campaign.sessions)} clamp sessions ({len(cal.law.torques)} torques, "
          f"{cal.repeatability['n_clamps']} repeat pairs), written in {t_write:.0f} s (not counted)")
    print(f"{'baseline: one clamp session identified alone':45s} {unit:7.1f} s   1.00")
    for name, t in (("identification, all sessions", t_ident), ("fits (law, scatter, repeatability)", t_fit),
                    ("bundle" + (" with datasets and models" if args.train else ""), t_bundle),
                    ("calibrate in all", total)):
        print(f"{name:45s} {t:7.1f} s  {t / unit:5.1f}")
    print(f"target <= 600 s on 2 cores: {'met' if total <= 600 else 'NOT met'} ({total:.0f} s, {args.workers} workers)")
    print(f"bundle: {out}")
    if not args.keep:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
