"""``clamp train``: argparse registration and the command's function.

    clamp train --data FILE [FILE ...] --out MODEL [--report DIR] [--test FILE ...]
                [--extra-test NAME=FILE ...] [--feature-sets NAME ...] [--families NAME ...]
                [--pairs FILE ...] [--pairs-test FILE ...] [--baseline-out FILE] [--pairs-families NAME ...]
                [--splits N] [--coverage P] [--jobs N] [--quiet]

With ``--pairs`` (paired files, :mod:`classifier.generate.pairs`) the baseline model
(:mod:`classifier.model.baseline`) is trained beside the single-session one and the report gets its section
(:mod:`classifier.training_report.baseline_report`). Nothing is written until everything is: the report, the model
and the baseline model are written under temporary names and renamed at the end.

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
import os
import shutil
import sys
import tempfile
from pathlib import Path


from ..errors import ClampError
from .errors import OK, UserError
from .parser import did_you_mean


def _user_error(msg: str) -> UserError:
    return UserError(msg)


def _baseline_out(args) -> Path:
    """Where the baseline model goes: --baseline-out, else beside --out with the suffix .clamp-baseline."""
    return Path(args.baseline_out) if args.baseline_out else Path(args.out).with_suffix(".clamp-baseline")


def _check_arguments(args, known_families) -> dict[str, str]:
    """Every mistake visible in the arguments alone, before any file is read. Returns --extra-test as a dict."""
    extra = {}
    for item in args.extra_test or []:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise _user_error(f"--extra-test {item!r}: expected NAME=FILE, e.g. alternative_law=alt.parquet")
        extra[name] = path
    for p in list(args.data) + list(args.test or []) + list(extra.values()) + list(args.pairs or []) \
            + list(args.pairs_test or []):
        if not Path(p).is_file():
            raise _user_error(f"no such data file: {p}")
    if args.splits < 2:
        raise _user_error("--splits must be at least 2")
    if not 0 < args.coverage < 1:
        raise _user_error(f"--coverage {args.coverage:g}: must be between 0 and 1 (e.g. 0.9)")
    if extra and not args.report:
        raise _user_error("--extra-test needs --report DIR (its figures go into the report)")
    if (args.pairs_test or args.baseline_out or args.pairs_families) and not args.pairs:
        raise _user_error("--pairs-test, --baseline-out and --pairs-families need --pairs FILE (paired training data)")
    if args.pairs_test and not args.report:
        raise _user_error("--pairs-test needs --report DIR (its figures go into the report)")
    out = Path(args.out)
    if out.is_dir():
        raise _user_error(f"--out {out} is a directory; give a file name, e.g. {out / 'clamp.clamp-model'}")
    if args.pairs and (_baseline_out(args).is_dir() or _baseline_out(args).resolve() == out.resolve()):
        raise _user_error(f"--baseline-out {_baseline_out(args)}: give a file name other than --out, e.g. "
                          f"{out.with_suffix('.clamp-baseline')}")
    for option, names in (("--families", args.families), ("--pairs-families", args.pairs_families)):
        bad = [n for n in names or [] if n not in known_families]
        if bad:
            raise _user_error(f"{option}: unknown family {', '.join(bad)}{did_you_mean(bad[0], known_families)} "
                              f"(choose from {', '.join(known_families)})")
    return extra


def _load_single(args, extra: dict):
    """The single-session training and test sets; a paired file given here, or a shared assembly, refused."""
    from ..model.baseline_data import is_paired_file
    from ..model.dataset import load_dataset, shared_assemblies

    for p in list(args.data) + list(args.test or []) + list(extra.values()):
        if is_paired_file(p):
            raise _user_error(f"{p}: a paired dataset (made by a [pairs] spec): give it with --pairs (training) or "
                              f"--pairs-test (held out)")
    data = load_dataset(args.data)
    test = load_dataset(args.test) if args.test else None
    extra_sets = {k: load_dataset(v) for k, v in extra.items()}
    for name, t in ([("held_out", test)] if test is not None else []) + list(extra_sets.items()):
        shared = shared_assemblies(data, t)
        if shared:             # checked before training: the figures would leak
            raise _user_error(f"test set {name} shares {len(shared)} assemblies with the training data "
                              f"(e.g. {shared[0]}): made with the same seed; generate it with another seed")
    return data, test, extra_sets


def _load_pairs(args, data):
    """The paired training and held-out sets (None, None without --pairs); refused when a file is not
    paired, the pairs are too few, or the held-out pairs share assemblies with a training set."""
    from ..model.baseline_data import load_pairs, pairs_shortfall, shared_pairs

    if not args.pairs:
        return None, None
    pairs = load_pairs(args.pairs)
    short = pairs_shortfall(pairs.frame, n_splits=args.splits)
    if short:
        raise _user_error(f"--pairs {' '.join(args.pairs)}: {short}")
    test = load_pairs(args.pairs_test) if args.pairs_test else None
    if test is not None:
        for what, other in (("the training pairs (--pairs)", pairs), ("the single-session training data (--data)",
                                                                       data)):
            shared = shared_pairs(test, other)
            if shared:
                raise _user_error(f"--pairs-test shares {len(shared)} assemblies with {what} (e.g. {shared[0]}): "
                                  f"made with the same seed; generate it with another seed")
    return pairs, test


def _fit_models(args, data, pairs, log):
    """The single-session model and, with pairs, the baseline model."""
    from ..model.train import BASELINE_FAMILIES, train, train_baseline

    model = train(data=data, feature_sets=args.feature_sets, families=args.families, n_splits=args.splits,
                  coverage=args.coverage, n_jobs=args.jobs, log=log)
    model.info["data"]["files"] = [str(p) for p in args.data]
    baseline = None
    if pairs is not None:
        log(f"baseline model: {len(pairs.frame)} pairs from {', '.join(args.pairs)}")
        baseline = train_baseline(pairs, families=args.pairs_families or BASELINE_FAMILIES, n_splits=args.splits,
                                  coverage=args.coverage, n_jobs=args.jobs, log=log)
    return model, baseline


def _write_all(args, model, baseline, data, test, extra_sets, pairs, pairs_test, log) -> None:
    """Report, model file and baseline model file, each first written beside its target under a temporary
    name and renamed only when everything is written: a failure leaves no file half made."""
    from ..model.baseline_file import save_baseline_model
    from ..training_report.baseline_report import BaselinePairs
    from ..model.persistence import save_model
    from ..training_report.report import write_report

    staging = Staging()
    try:
        if args.report:
            log("report: held-out figures, ceilings (noise-free curves retrained, true parameters), pictures"
                + ("; the baseline mode beside its ceilings" if baseline is not None else ""))
            bp = BaselinePairs(baseline, pairs, pairs_test) if baseline is not None else None
            metrics = write_report(model, staging.folder(args.report), train_data=data, test=test,
                                   extra_tests=extra_sets, log=log, pairs=bp)
            for name in ["held_out", *extra_sets]:
                if name in metrics:
                    model.info[name] = metrics[name]
            if bp is not None:
                baseline.info["held_out" if pairs_test is not None else "cross_validated"] = \
                    metrics["baseline_mode"]["metrics"]
        save_model(model, staging.file(args.out))      # ModelFileError (a ClampError): exit 2 from the CLI
        if baseline is not None:
            save_baseline_model(baseline, staging.file(_baseline_out(args)), info=baseline.info)
    except BaseException:
        staging.discard()
        raise
    staging.commit()


class Staging:
    """Files and folders written under temporary names beside their targets, then renamed together."""

    def __init__(self):
        self.files: list[tuple[Path, Path]] = []
        self.folders: list[tuple[Path, Path]] = []

    def file(self, target) -> Path:
        target = Path(target)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.{os.getpid()}.part")
        self.files.append((tmp, target))
        return tmp

    def folder(self, target) -> Path:
        target = Path(target)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent))
        self.folders.append((tmp, target))
        return tmp

    def discard(self) -> None:
        for tmp, _ in self.files:
            tmp.unlink(missing_ok=True)
        for tmp, _ in self.folders:
            shutil.rmtree(tmp, ignore_errors=True)

    def commit(self) -> None:
        """Rename everything into place: the model files first (each one rename, so each is whole), then the
        report's files (others already in its folder are kept)."""
        for tmp, target in self.files:
            os.replace(tmp, target)
        for tmp, target in self.folders:
            target.mkdir(parents=True, exist_ok=True)
            for f in sorted(tmp.iterdir()):
                os.replace(f, target / f.name)
            tmp.rmdir()


def _print_summary(args, model, baseline) -> None:
    top = model.set_models[0]
    cv = top.cv["cv"]
    print(f"wrote {args.out}: feature sets {', '.join(model.feature_sets)}")
    print(f"{top.name}: family {top.family}; grouped CV: balanced accuracy {cv['balanced_accuracy']:.3f}, "
          f"torque MAE {cv['torque_mae_nm']:.2f} N m, {100 * model.coverage:.0f} % sets of "
          f"{cv['set_mean_size']:.2f} classes on average")
    if baseline is not None:
        c = baseline.cv_
        print(f"wrote {_baseline_out(args)}: baseline model on {baseline.n_} pairs ({baseline.n_unchanged_} "
              f"unchanged), family {baseline.family_}; grouped CV: loosened balanced accuracy "
              f"{c['loosened']['balanced_accuracy']:.3f}, preload-loss MAE {c['loss_mae_nm']:.2f} N m, false alarms "
              f"{c['false_alarm_rate']:.3f}")
    if args.report:
        print(f"report in {args.report} (report.md, metrics.json, pictures)")


def cmd_train(args) -> int:
    """Run ``clamp train`` from parsed arguments; returns 0, raises UserError on bad input."""
    # sklearn, pandas and matplotlib behind these: imported only when training
    from ..model.torque_model import distribution_families
    from ..model.train import MIN_ROWS

    extra = _check_arguments(args, distribution_families())
    log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    try:
        data, test, extra_sets = _load_single(args, extra)
        pairs, pairs_test = _load_pairs(args, data)
        model, baseline = _fit_models(args, data, pairs, log)
        _write_all(args, model, baseline, data, test, extra_sets, pairs, pairs_test, log)
    except ClampError as exc:   # the data's or the options' fault (exit 2); anything else is a bug (exit 3)
        msg = str(exc).splitlines()[0]
        if "usable rows" in msg or "no feature set could be trained" in msg:
            msg += f" (clamp train needs at least {MIN_ROWS} complete rows from {args.splits} assemblies)"
        raise _user_error(msg) from None
    _print_summary(args, model, baseline)
    return OK


#: where ``clamp train`` writes its model without --out: under out/, which git ignores.
DEFAULT_OUT = "out/clamp.clamp-model"


def add_train_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``train`` on an argparse subparsers object; returns the new parser (func = cmd_train)."""
    p = subparsers.add_parser(
        "train", help="train the torque-distribution model (severity sets, torque intervals) on generated data",
        description="Train on generator Parquet files (one row per simulated assembly): a torque distribution per "
                    "feature set, its family chosen by cross-validation grouped by assembly, conformal severity "
                    "sets and torque intervals; save a checked model file. Needs at least 30 complete rows "
                    "from as many assemblies as --splits (datasets/specs/small.toml's 12 are too few; demo.toml "
                    "trains in about a minute). With --pairs, the baseline model (a clamp against its own "
                    "installation session) is trained beside it, written to --baseline-out, and the report gets "
                    "its section: issue 17's targets, its figures, its ceilings and the single-session figures.")
    p.add_argument("--data", nargs="+", required=True, metavar="FILE", help="training Parquet file(s)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="MODEL",
                   help=f"model file to write (default {DEFAULT_OUT}, under the git-ignored out/)")
    p.add_argument("--report", metavar="DIR", help="write metrics.json, report.md and the figures here "
                                                   "(e.g. out/report)")
    p.add_argument("--test", nargs="+", metavar="FILE", help="held-out Parquet file(s) evaluated in the report, "
                                                              "beside the ceilings on the same assemblies")
    p.add_argument("--extra-test", nargs="+", metavar="NAME=FILE",
                   help="further held-out sets reported beside it, e.g. alternative_law=heldout_altlaw.parquet")
    p.add_argument("--pairs", nargs="+", metavar="FILE",
                   help="paired Parquet file(s) (a spec with [pairs], e.g. datasets/specs/pairs.toml): also train the "
                        "baseline model (clamp predict --baseline) and add its section to the report")
    p.add_argument("--pairs-test", nargs="+", metavar="FILE",
                   help="held-out paired file(s): the baseline section's figures, beside its ceilings on the same "
                        "pairs (without: cross-validated)")
    p.add_argument("--baseline-out", metavar="FILE",
                   help="baseline model file to write (default: --out with the suffix .clamp-baseline)")
    p.add_argument("--pairs-families", nargs="+", metavar="NAME",
                   help="families the baseline model compares (default: logistic)")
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
