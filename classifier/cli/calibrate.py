"""``clamp calibrate MANIFEST --out RIG [--train [--samples N] [--pairs P] [--folds K] [--scheduler ADDRESS]] [--workers N] [--fmi 2|3]
[--overwrite] [--json]``.

Calibrates the product to your rig from a campaign (a day of measurements; the manifest format:
``datasets/campaigns/example.toml``): identifies every clamp session of the manifest, fits the rig's clamp law
(shrunk toward the shipped one where the campaign is thin), its assembly scatter at fixed torque, the session
repeatability per parameter and per feature and the fleet's torque prior, and writes the rig bundle RIG/
(rig.json, identified.csv, report.md with law.png, spec.toml: the generator spec of the rig's world); with
--train also generates the rig's datasets through the FMU and trains its single-session model
(RIG/model.clamp-model) and its baseline model (RIG/baseline.clamp-baseline, its change threshold held against the
campaign's re-measured clamps). Progress lines go to stderr.

Example
-------
    python -m classifier.campaign.synthetic --out out/campaign     # or your own manifest
    clamp calibrate out/campaign/campaign.toml --out out/rig --workers 2
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from .errors import OK, UserError

__all__ = ["add_parser", "cmd_calibrate"]


def add_parser(subparsers):
    p = subparsers.add_parser("calibrate", help="calibrate to your rig from a campaign of recordings",
                              description=__doc__.split("\n\n")[1])
    p.add_argument("manifest", metavar="MANIFEST", help="campaign manifest (TOML; datasets/campaigns/example.toml)")
    p.add_argument("--out", required=True, metavar="RIG", help="folder of the rig bundle to write")
    p.add_argument("--workers", type=int, default=1, metavar="N", help="identify N clamp sessions at once (default 1)")
    p.add_argument("--fmi", type=int, choices=(2, 3), default=2, help="FMI version used by the identification")
    p.add_argument("--overwrite", action="store_true", help="replace an existing RIG folder")
    p.add_argument("--train", action="store_true",
                   help="also generate the rig's datasets through the FMU and train its single-session and "
                        "baseline models (RIG/model.clamp-model, RIG/baseline.clamp-baseline; resumed in RIG.work/ "
                        "after an interruption)")
    p.add_argument("--samples", type=int, default=3000, metavar="N", help="samples of the rig's dataset (default 3000)")
    p.add_argument("--pairs", type=int, default=2500, metavar="P",
                   help="pairs of the rig's paired dataset for its baseline model (default 2500)")
    p.add_argument("--folds", type=int, default=6, metavar="K",
                   help="cross-conformal folds by torque: each leaves its torques' clamps out of the law fit, "
                        "generates that world and trains a model to score them (default 6; 0: none, the campaign "
                        "only widens the levels)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="generate on a Dask cluster (e.g. tcp://host:8786)")
    p.add_argument("--json", action="store_true", help="print the bundle's rig.json instead of the summary")
    p.set_defaults(func=cmd_calibrate, _parser=p)
    return p


def cmd_calibrate(args) -> int:
    # imported here: the identification (scipy, fmpy) is seconds of imports every other command would pay
    from ..campaign.bundle import write_bundle
    from ..campaign.calibrate import calibrate
    from ..campaign.manifest import read_manifest

    if args.workers < 1:
        raise UserError(f"--workers {args.workers}: must be 1 or more")
    if args.samples < 100:
        raise UserError(f"--samples {args.samples}: the rig's model needs 100 or more")
    if args.folds < 0 or args.folds == 1:
        raise UserError(f"--folds {args.folds}: 0 (none) or 2 or more")
    if args.pairs < 100:
        raise UserError(f"--pairs {args.pairs}: the rig's baseline model needs 100 or more")
    if Path(args.out).exists() and not args.overwrite:     # before minutes of identification, not after
        raise UserError(f"--out {args.out}: exists; choose another --out or pass --overwrite")
    campaign = read_manifest(args.manifest)
    start = time.monotonic()

    def progress(done, total, row):
        spent = time.monotonic() - start
        left = spent / done * (total - done)
        print(f"clamp calibrate: identified {done}/{total} clamp sessions ({row.clamp}, {row.session}); "
              f"{spent:.0f} s, about {left:.0f} s left", file=sys.stderr, flush=True)

    cal = calibrate(campaign, fmi_version=args.fmi, workers=args.workers, progress=progress)
    train = ({"samples": args.samples, "pairs": args.pairs, "folds": args.folds, "workers": args.workers,
              "scheduler": args.scheduler} if args.train else None)

    def log(line):
        print(f"clamp calibrate: {line}", file=sys.stderr, flush=True)

    out = write_bundle(cal, args.out, overwrite=args.overwrite, fmi_version=args.fmi, train=train, log=log)
    if args.json:
        print((out / "rig.json").read_text())
        return OK
    print(f"rig bundle: {out} ({len(cal.rows)} clamp sessions; report {out / 'report.md'})")
    if args.train:
        print(f"  rig model: {out / 'model.clamp-model'} (clamp predict --model {out} FILE...)")
        chk = json.loads((out / "rig.json").read_text())["models"]["baseline"]["false_alarm_check"]
        print(f"  rig baseline model: {out / 'baseline.clamp-baseline'} (clamp predict --baseline-model {out} "
              f"--baseline B... -- FILE...); {chk['statement']}")
    for p, f in cal.scatter.items():
        s = "cannot be estimated" if f.scale is None else f"{f.scale:.2f} x default ({f.interval[0]:.2f}-{f.interval[1]:.2f})"
        print(f"  scatter of {p}: {s}")
    print(f"  prior: {cal.prior.name}")
    for w in cal.warnings:
        print(f"  warning: {w}")
    return OK
