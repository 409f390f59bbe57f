"""``clamp generate --spec SPEC --out FILE [--workers N] [--scheduler ADDRESS] [--resume] [--chunk-size N]``

The command line of :func:`classifier.generate.run.generate` (the folder of FILE is created if missing).

Example
-------
    clamp generate --spec datasets/specs/small.toml --out out/small.parquet --workers 2
"""
from __future__ import annotations

import sys

from .errors import INTERRUPTED, OK, UserError


def run(args) -> int:
    """The ``generate`` subcommand; exit status 0, 130 when interrupted (the run can be resumed)."""
    from ..generate.run import generate  # pulls in numpy, pyarrow, the FMU tooling: only when generating

    if args.scheduler and args.workers is not None:
        raise UserError("--workers and --scheduler exclude each other (the cluster has its own workers)")
    try:
        s = generate(args.spec, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                     chunk_size=args.chunk_size)
    except KeyboardInterrupt:
        print(f"clamp generate: interrupted; finished chunks are kept in {args.out}.parts; "
              f"run the same command with --resume to complete it", file=sys.stderr)
        return INTERRUPTED
    counts = ", ".join(f"{k} {v}" for k, v in sorted(s["status_counts"].items()))
    if s["resumed_from"] == s["samples"] and s["seconds"] == 0.0:
        print(f"{s['out']} is already complete ({counts})")
    else:
        print(f"wrote {s['samples']} samples ({counts}) to {s['out']} in {s['seconds']:.1f} s "
              f"({s['samples_per_s']:.1f} samples/s{'; resumed at ' + str(s['resumed_from']) if s['resumed_from'] else ''})")
    return OK


def add_parser(subparsers):
    """Register ``generate`` on an argparse subparsers object; returns its parser."""
    g = subparsers.add_parser("generate", help="make a dataset: clamps sampled from a spec, run through the FMU",
                              description="Make a Parquet dataset from a spec (datasets/specs/README.md).")
    g.add_argument("--spec", required=True, help="spec file (TOML), e.g. datasets/specs/default.toml, or the name "
                                                 "of a bundled spec: default, demo, small, heldout, pairs, ...")
    g.add_argument("--out", required=True, help="Parquet file to write (its folder is created if missing)")
    g.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on the Dask cluster at ADDRESS (e.g. tcp://host:8786) instead of locally")
    g.add_argument("--resume", action="store_true", help="complete an interrupted run of the same spec")
    g.add_argument("--chunk-size", type=int, default=None, help="samples per saved chunk (default: ~1/64 of the run, <= 50)")
    g.set_defaults(func=run, _parser=g)
    return g


add_generate_parser = add_parser
