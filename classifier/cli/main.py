"""The ``clamp`` command line.

    clamp fmu build --out DIR [--casing]   build ClampPipe-fmi2/-fmi3.fmu (with --casing also EngineCasing-*)
    clamp simulate [--set NAME=VALUE ...] --stop-time T --step DT [--out CSV]
    clamp generate --spec SPEC --out FILE [--workers N] [--scheduler ADDRESS] [--resume]   (SPEC: a file or
                                     the name of a bundled spec, e.g. default, demo, small)
    clamp train --data FILE... [--out MODEL] [--report DIR]   (MODEL default out/clamp.clamp-model)
    clamp predict FILE... [--model MODEL] [--json] [--plot PNG]
    clamp identify FILE... [--out FMU] [--plot PNG] [--json]
    clamp calibrate MANIFEST --out RIG   calibrate to your rig from a campaign of recordings
    clamp paper [--out DIR]          regenerate docs/paper-reproduction.md and its figures
    clamp demo [--out DIR]           the main job
    clamp examples --out DIR         copy the sample rig recordings that ship with the package into DIR

Exit statuses: :mod:`classifier.cli.errors` (0 success, 1 flagged result, 2 bad input with a one-line
reason, 3 internal failure with the path of its log, 130 interrupted). Every command module imports its
heavy dependencies inside its command function, so that building the parser (and ``clamp --help``)
imports nothing but the standard library.
"""
from __future__ import annotations

import os
import sys

from ..errors import ClampError
from . import calibrate, demo, examples, fmu_build, generate, identify, paper, predict, simulate, train
from .errors import INTERRUPTED, UserError, report_internal, report_user_error
from .parser import ClampParser, parse

#: The sub-command modules, in the order ``clamp --help`` lists them; each has ``add_parser(subparsers)``.
COMMANDS = (fmu_build, simulate, generate, train, predict, identify, calibrate, paper, demo, examples)

EPILOG = ("exit status: 0 success; 1 the result is flagged (simulate stopped early, a demo run failed); "
          "2 bad input (one line naming the file, variable or value); 3 internal failure (one line with "
          "the path of the full log); 130 interrupted")


def build_parser() -> ClampParser:
    p = ClampParser(prog="clamp", description="ClampPipe FMU, dataset generator and clamp-loosening classifier",
                    epilog=EPILOG)
    from .. import __version__

    p.add_argument("--version", action="version", version=f"clamp-classifier {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in COMMANDS:
        module.add_parser(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run ``clamp`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parse(build_parser(), argv)          # argparse exits with status 2 on a bad argument
    try:
        return args.func(args)
    except ClampError as exc:                   # UserError and every library error about the input
        return report_user_error(exc, argv)
    except KeyboardInterrupt:
        print("clamp: interrupted", file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:                     # output piped into head & co.
        sys.stdout = open(os.devnull, "w")
        return 0
    except OSError as exc:
        if exc.filename is not None and exc.strerror:   # a path the user gave cannot be read or written
            return report_user_error(UserError(f"{exc.filename}: {exc.strerror}"), argv)
        return report_internal(exc, argv)
    except Exception as exc:                    # a bug: one line here, the traceback in a log file
        return report_internal(exc, argv)


__all__ = ["UserError", "build_parser", "main"]
