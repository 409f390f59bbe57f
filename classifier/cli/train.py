"""``clamp train``: argparse registration and the command's function.

    clamp train --data FILE [FILE ...] --out MODEL [--report DIR] [--test FILE ...]
                [--feature-sets NAME ...] [--classifiers NAME ...] [--regressors NAME ...]
                [--splits N] [--interval-level P] [--jobs N] [--quiet]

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
    from ..model.dataset import load_dataset
    from ..model.families import classifier_families, regressor_families
    from ..model.persistence import save_model
    from ..model.report import write_report
    from ..model.train import train

    for p in list(args.data) + list(args.test or []):
        if not Path(p).is_file():
            raise _user_error(f"no such data file: {p}")
    if args.splits < 2:
        raise _user_error("--splits must be at least 2")
    if not 0 < args.interval_level < 1:
        raise _user_error("--interval-level must be between 0 and 1 (e.g. 0.9)")
    out = Path(args.out)
    if out.is_dir():
        raise _user_error(f"--out {out} is a directory; give a file name, e.g. {out / 'clamp.clamp-model'}")
    known_c, known_r = classifier_families(), regressor_families()
    for opt, names, known in (("--classifiers", args.classifiers, known_c), ("--regressors", args.regressors, known_r)):
        bad = [n for n in names or [] if n not in known]
        if bad:
            raise _user_error(f"{opt}: unknown family {', '.join(bad)}{did_you_mean(bad[0], known)} "
                              f"(choose from {', '.join(known)})")
    log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr))
    try:
        data = load_dataset(args.data)
        test = load_dataset(args.test) if args.test else None
        model = train(data=data, feature_sets=args.feature_sets, classifier_names=args.classifiers,
                      regressor_names=args.regressors, n_splits=args.splits, interval_level=args.interval_level,
                      n_jobs=args.jobs, log=log)
    except (ValueError, FileNotFoundError) as exc:
        raise _user_error(str(exc).splitlines()[0]) from None
    model.info["data"]["files"] = [str(p) for p in args.data]
    if args.report:
        metrics = write_report(model, args.report, train_data=data, test=test)
        if test is not None:
            model.info["held_out"] = metrics["held_out"]
    out.parent.mkdir(parents=True, exist_ok=True)
    save_model(model, out)      # ModelFileError (a ClampError): exit 2 from the CLI
    top = model.set_models[0]
    cv = top.cv["cv"]
    print(f"wrote {out}: feature sets {', '.join(model.feature_sets)}")
    print(f"{top.name}: severity {top.classifier_family}, grouped-CV balanced accuracy {cv['balanced_accuracy']:.3f}; "
          f"torque {top.regressor_family}, MAE {cv['torque_mae_nm']:.2f} N m")
    if args.report:
        print(f"report in {args.report}")
    return OK


def add_train_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``train`` on an argparse subparsers object; returns the new parser (func = cmd_train)."""
    p = subparsers.add_parser(
        "train", help="train the severity classifier and torque regressor on generated data",
        description="Train on generator Parquet files (one row per simulated assembly); compare model families "
                    "with cross-validation grouped by assembly; save a checked model file.")
    p.add_argument("--data", nargs="+", required=True, metavar="FILE", help="training Parquet file(s)")
    p.add_argument("--out", required=True, metavar="MODEL", help="model file to write (e.g. clamp.clamp-model)")
    p.add_argument("--report", metavar="DIR", help="write metrics.json and figures here")
    p.add_argument("--test", nargs="+", metavar="FILE", help="held-out Parquet file(s) evaluated in the report")
    p.add_argument("--feature-sets", nargs="+", metavar="NAME",
                   help="feature sets to train (default: all the data supports; see classifier.features)")
    p.add_argument("--classifiers", nargs="+", metavar="NAME", help="severity families to compare (default: all)")
    p.add_argument("--regressors", nargs="+", metavar="NAME", help="torque families to compare (default: all)")
    p.add_argument("--splits", type=int, default=5, help="GroupKFold folds (default 5)")
    p.add_argument("--interval-level", type=float, default=0.9, help="torque interval coverage (default 0.9)")
    p.add_argument("--jobs", type=int, default=1, help="threads for the estimators (default 1; more is slower on a busy machine)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=cmd_train, _parser=p)
    return p


add_parser = add_train_parser
