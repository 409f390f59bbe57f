"""The ``clamp`` command line.

    clamp fmu build --out DIR        build ClampPipe-fmi2/-fmi3.fmu and EngineCasing-fmi2/-fmi3.fmu
    clamp simulate [--set NAME=VALUE ...] --stop-time T --step DT [--out CSV]
    clamp generate --spec SPEC --out FILE [--workers N] [--scheduler ADDRESS] [--resume]
    clamp train --data FILE... --out MODEL [--report DIR]
    clamp predict FILE... [--model MODEL] [--json] [--plot PNG]
    clamp identify FILE... [--out FMU] [--plot PNG] [--json]
    clamp paper [--out DIR]          regenerate docs/paper-reproduction.md and its figures
    clamp demo [--out DIR]           the main job

Exit status 0 on success, 2 on bad input with a one-line reason (never a traceback for a
user's mistake).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


class UserError(Exception):
    """A mistake in what the user asked for: reported in one line, exit status 2."""


def _parse_assignment(text: str) -> tuple[str, float]:
    if "=" not in text:
        raise UserError(f"--set {text!r}: expected NAME=VALUE")
    name, value = text.split("=", 1)
    try:
        return name.strip(), float(value)
    except ValueError:
        raise UserError(f"--set {text!r}: {value!r} is not a number") from None


def cmd_fmu_build(args) -> int:
    from .fmu import FmuBuildError, build_fmus

    try:
        paths = build_fmus(args.out, quiet=not args.verbose)
    except FmuBuildError as exc:
        raise UserError(str(exc).splitlines()[0]) from None
    except OSError as exc:
        raise UserError(f"--out {args.out}: {exc.strerror or exc}") from None
    for v, p in paths.items():
        print(f"FMI {v}.0: {p}")
    for v, p in paths.items():
        casing = p.with_name(f"EngineCasing-fmi{v}.fmu")
        print(f"FMI {v}.0: {casing} (engine-casing excitation)")
    return 0


def cmd_simulate(args) -> int:
    import numpy as np

    from .fmu import ClampPipe

    params = dict(_parse_assignment(s) for s in args.set or [])
    with ClampPipe(args.fmi) as fmu:
        unknown = [n for n in list(params) + args.outputs if n not in fmu.variables]
        if unknown:
            raise UserError(f"unknown variable(s): {', '.join(unknown)}; see the FMU's modelDescription.xml")
        if args.stop_time <= 0 or args.step <= 0:
            raise UserError("--stop-time and --step must be positive")
        r = fmu.run(params, stop_time=args.stop_time, output_interval=args.step, outputs=args.outputs,
                    tolerance=args.tolerance)
    if r.status == "error":
        raise UserError(f"the FMU rejected the run: {r.message}")
    table = np.column_stack([r.time] + [r.values[n] for n in args.outputs])
    header = ",".join(["time_s"] + args.outputs)
    if args.out:
        out = Path(args.out)
        tmp = out.with_name(out.name + ".part")
        try:
            np.savetxt(tmp, table, delimiter=",", header=header, comments="")
            tmp.replace(out)
        except OSError as exc:
            tmp.unlink(missing_ok=True) if tmp.parent.is_dir() else None
            raise UserError(f"--out {args.out}: {exc.strerror or exc}") from None
        print(f"wrote {len(r.time)} rows to {out}")
    else:
        for name in args.outputs:
            print(f"{name}: max |.| = {np.nanmax(np.abs(r.values[name])):.6g}")
    if r.status == "escape":
        print(f"stopped at t = {r.last_time:.6g} s: {r.message}", file=sys.stderr)
        return 1
    return 0


def cmd_paper(args) -> int:
    from .physics.paper_report import write_report

    path = write_report(args.out)
    print(f"wrote {path} and its figures")
    return 0


def cmd_demo(args) -> int:
    from .demo import run_demo

    return run_demo(Path(args.out))


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="clamp", description="ClampPipe FMU, dataset generator and clamp-loosening classifier")
    sub = p.add_subparsers(dest="command", required=True)

    fmu = sub.add_parser("fmu", help="build the ClampPipe and EngineCasing FMUs")
    fsub = fmu.add_subparsers(dest="fmu_command", required=True)
    b = fsub.add_parser("build", help="build ClampPipe-fmi2.fmu, ClampPipe-fmi3.fmu and the engine-casing "
                                      "excitation EngineCasing-fmi2.fmu, EngineCasing-fmi3.fmu")
    b.add_argument("--out", required=True, help="output folder")
    b.add_argument("--verbose", action="store_true", help="show the compiler's output")
    b.set_defaults(func=cmd_fmu_build)

    s = sub.add_parser("simulate", help="run the FMU once and write its outputs")
    s.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter (SI units; amp_g in g)")
    s.add_argument("--stop-time", type=float, default=0.3, help="s (default 0.3)")
    s.add_argument("--step", type=float, default=1e-4, help="communication step, s (default 1e-4)")
    s.add_argument("--outputs", nargs="+", default=["x", "v", "a_abs", "F_support"])
    s.add_argument("--tolerance", type=float, default=None, help="integrator relative tolerance")
    s.add_argument("--fmi", type=int, choices=(2, 3), default=2)
    s.add_argument("--out", help="CSV file to write")
    s.set_defaults(func=cmd_simulate)

    from .generate.command import add_generate_parser
    from .model.command import add_train_parser
    from .identify.command import add_identify_parser
    from .predict import add_predict_parser

    add_generate_parser(sub)
    add_train_parser(sub)
    add_predict_parser(sub)
    add_identify_parser(sub)

    r = sub.add_parser("paper", help="regenerate the paper-reproduction document and figures")
    r.add_argument("--out", default="docs", help="output folder (default docs)")
    r.set_defaults(func=cmd_paper)

    d = sub.add_parser("demo", help="the main job: the paper's rig protocol through the FMU")
    d.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    d.set_defaults(func=cmd_demo)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UserError as exc:
        print(f"clamp: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("clamp: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:          # output piped into head & co.
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":
    sys.exit(main())
