"""``clamp train``: argparse registration and the command's function.

    clamp train --data FILE [FILE ...] --out MODEL [--report DIR] [--test FILE ...]
                [--extra-test NAME=FILE ...] [--feature-sets NAME ...] [--families NAME ...]
                [--splits N] [--coverage P] [--jobs N] [--quiet]

Wire it with ``add_train_parser(subparsers)``; the parser's ``func`` returns the exit status (0), and a
user's mistake raises :class:`classifier.cli.errors.UserError` with one line (exit status 2 from the CLI).
The training itself is :func:`classifier.model.train`; it is imported only when the command runs.

Example
-------
>>> import argparse
>>> p = argparse.ArgumentParser(); sub = p.add_subparsers()
>>> _ = add_train_parser(sub)
>>> a = p.parse_args(["train", "--data", "a.parquet", "--out", "m.clamp-model"])
>>> a.data, a.out, a.splits
(['a.parquet'], 'm.clamp-model', 5)
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


from .errors import OK, UserError
from .parser import did_you_mean


def _user_error(msg: str) -> UserError:
    return UserError(msg)


def cmd_train(args) -> int:
    """Run ``clamp train`` from parsed arguments; returns 0, raises UserError on bad input."""
    # sklearn, pandas and matplotlib behind these: imported only when training
    from ..model.dataset import load_dataset, shared_assemblies
    from ..model.persistence import save_model
    from ..model.report import write_report
    from ..model.torque_model import distribution_families
    from ..model.train import MIN_ROWS, train

    extra = {}
    for item in args.extra_test or []:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise _user_error(f"--extra-test {item!r}: expected NAME=FILE, e.g. alternative_law=alt.parquet")
        extra[name] = path
    for p in list(args.data) + list(args.test or []) + list(extra.values()):
        if not Path(p).is_file():
            raise _user_error(f"no such data file: {p}")
    if args.splits < 2:
        raise _user_error("--splits must be at least 2")
    if not 0 < args.coverage < 1:
        raise _user_error(f"--coverage {args.coverage:g}: must be between 0 and 1 (e.g. 0.9)")
    if extra and not args.report:
        raise _user_error("--extra-test needs --report DIR (its figures go into the report)")
    out = Path(args.out)
    if out.is_dir():
        raise _user_error(f"--out {out} is a directory; give a file name, e.g. {out / 'clamp.clamp-model'}")
    known = distribution_families()
    bad = [n for n in args.families or [] if n not in known]
    if bad:
        raise _user_error(f"--families: unknown family {', '.join(bad)}{did_you_mean(bad[0], known)} "
                          f"(choose from {', '.join(known)})")
    log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    try:
        data = load_dataset(args.data)
        test = load_dataset(args.test) if args.test else None
        extra_sets = {k: load_dataset(v) for k, v in extra.items()}
        for name, t in ([("held_out", test)] if test is not None else []) + list(extra_sets.items()):
            shared = shared_assemblies(data, t)
            if shared:             # checked before training: the figures would leak
                raise _user_error(f"test set {name} shares {len(shared)} assemblies with the training data "
                                  f"(e.g. {shared[0]}): made with the same seed; generate it with another seed")
        model = train(data=data, feature_sets=args.feature_sets, families=args.families, n_splits=args.splits,
                      coverage=args.coverage, n_jobs=args.jobs, log=log)
        model.info["data"]["files"] = [str(p) for p in args.data]
        if args.report:
            log("report: held-out figures, ceilings (noise-free curves retrained, true parameters), pictures")
            metrics = write_report(model, args.report, train_data=data, test=test, extra_tests=extra_sets, log=log)
            for name in ["held_out", *extra_sets]:
                if name in metrics:
                    model.info[name] = metrics[name]
    except (ValueError, FileNotFoundError) as exc:
        msg = str(exc).splitlines()[0]
        if "usable rows" in msg or "no feature set could be trained" in msg:
            msg += f" (clamp train needs at least {MIN_ROWS} complete rows from {args.splits} assemblies)"
        raise _user_error(msg) from None
    out.parent.mkdir(parents=True, exist_ok=True)
    save_model(model, out)      # ModelFileError (a ClampError): exit 2 from the CLI
    top = model.set_models[0]
    cv = top.cv["cv"]
    print(f"wrote {out}: feature sets {', '.join(model.feature_sets)}")
    print(f"{top.name}: family {top.family}; grouped CV: balanced accuracy {cv['balanced_accuracy']:.3f}, "
          f"torque MAE {cv['torque_mae_nm']:.2f} N m, {100 * model.coverage:.0f} % sets of "
          f"{cv['set_mean_size']:.2f} classes on average")
    if args.report:
        print(f"report in {args.report} (report.md, metrics.json, pictures)")
    return OK


def add_train_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``train`` on an argparse subparsers object; returns the new parser (func = cmd_train)."""
    p = subparsers.add_parser(
        "train", help="train the torque-distribution model (severity sets, torque intervals) on generated data",
        description="Train on generator Parquet files (one row per simulated assembly): a torque distribution per "
                    "feature set, its family chosen by cross-validation grouped by assembly, conformal severity "
                    "sets and torque intervals; save a checked model file. Needs at least 30 complete rows "
                    "from as many assemblies as --splits (datasets/specs/small.toml's 12 are too few; demo.toml "
                    "trains in about a minute).")
    p.add_argument("--data", nargs="+", required=True, metavar="FILE", help="training Parquet file(s)")
    p.add_argument("--out", required=True, metavar="MODEL", help="model file to write (e.g. clamp.clamp-model)")
    p.add_argument("--report", metavar="DIR", help="write metrics.json and figures here")
    p.add_argument("--test", nargs="+", metavar="FILE", help="held-out Parquet file(s) evaluated in the report, "
                                                              "beside the ceilings on the same assemblies")
    p.add_argument("--extra-test", nargs="+", metavar="NAME=FILE",
                   help="further held-out sets reported beside it, e.g. alternative_law=heldout_altlaw.parquet")
    p.add_argument("--feature-sets", nargs="+", metavar="NAME",
                   help="feature sets to train (default: all the data supports; see classifier.features)")
    p.add_argument("--families", nargs="+", metavar="NAME",
                   help="families to compare (default: logistic knn; also hist_gb, slower)")
    p.add_argument("--splits", type=int, default=5, help="GroupKFold folds (default 5)")
    p.add_argument("--coverage", type=float, default=0.9,
                   help="stated coverage of the severity sets and torque intervals (default 0.9)")
    p.add_argument("--jobs", type=int, default=1, help="threads for the estimators (default 1; more is slower on a busy machine)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=cmd_train, _parser=p)
    return p


add_parser = add_train_parser
