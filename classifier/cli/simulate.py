"""``clamp simulate``: run the ClampPipe FMU once and write its outputs (CSV).

    clamp simulate [--set NAME=VALUE ...] [--stop-time T] [--step DT] [--outputs NAME ...] [--fmi 2|3]
                   [--tolerance RTOL] [--out CSV]

The variables ``--set`` and ``--outputs`` accept are read from the model description's template in
``fmu_src/ClampPipe/`` (:mod:`classifier.fmu.model_variables`; the text ``clamp simulate --help`` lists), so
the help needs no FMU build.
"""
from __future__ import annotations

import sys
from pathlib import Path

from .errors import FLAGGED, OK, UserError
from .parser import did_you_mean

CSV_FORMAT = "%.10g"   # ten significant digits: far below the integrator's tolerance, far fewer than repr


def _help_table() -> str:
    import textwrap  # stdlib, small

    from ..fmu.model_variables import recordable_names, settable_names, template_variables

    def row(head: str, text: str) -> str:
        return textwrap.fill(text, width=110, initial_indent=head, subsequent_indent=" " * len(head))

    rows = ["settable with --set NAME=VALUE (SI units; amp_g in g; spring and excitation as integers):"]
    for name in settable_names():
        v = template_variables()[name]
        rows.append(row(f"  {name:11s} {v['unit'] or '-':6s} default {v['start'] or '-':9s} ", v["description"]))
    rows.append("")
    rows.append("recordable with --outputs NAME ... (default x v a_abs F_support):")
    for name in recordable_names():
        v = template_variables()[name]
        rows.append(row(f"  {name:17s} {v['unit'] or '-':6s} ", v["description"]))
    return "\n".join(rows)


def _parse_assignment(text: str) -> tuple[str, float]:
    if "=" not in text:
        raise UserError(f"--set {text!r}: expected NAME=VALUE")
    name, value = text.split("=", 1)
    try:
        return name.strip(), float(value)
    except ValueError:
        raise UserError(f"--set {text!r}: {value!r} is not a number") from None


def _check_names(params: dict, outputs: list[str], known) -> None:
    unknown = [n for n in list(params) + outputs if n not in known]
    if unknown:
        hints = "".join(did_you_mean(n, known) for n in unknown[:3])
        raise UserError(f"unknown variable(s): {', '.join(unknown)}{hints or '; clamp simulate --help lists them'}")


def run(args) -> int:
    """The ``simulate`` command: 0, or 1 when the FMU stopped the run early (written up to there)."""
    import numpy as np  # heavy: only when a simulation runs

    from ..fmu import ClampPipe
    from ..fmu.model_variables import template_variables

    params = dict(_parse_assignment(s) for s in args.set or [])
    if not (args.stop_time > 0 and args.step > 0):
        raise UserError("--stop-time and --step must be positive")
    if args.step > args.stop_time:
        raise UserError(f"--step {args.step:g} is longer than --stop-time {args.stop_time:g}")
    if args.out:
        out = Path(args.out)
        if not out.parent.is_dir():
            raise UserError(f"--out {args.out}: folder {out.parent} does not exist")
    _check_names(params, args.outputs, template_variables())
    with ClampPipe(args.fmi) as fmu:
        _check_names(params, args.outputs, fmu.variables)
        r = fmu.run(params, stop_time=args.stop_time, output_interval=args.step, outputs=args.outputs,
                    tolerance=args.tolerance)
    if r.status == "error":
        raise UserError(f"the FMU rejected the run: {r.message}")
    table = np.column_stack([r.time] + [r.values[n] for n in args.outputs])
    header = ",".join(["time_s"] + args.outputs)
    if args.out:
        tmp = out.with_name(out.name + ".part")
        try:
            np.savetxt(tmp, table, delimiter=",", header=header, comments="", fmt=CSV_FORMAT)
            tmp.replace(out)
        except OSError as exc:
            tmp.unlink(missing_ok=True)
            raise UserError(f"--out {args.out}: {exc.strerror or exc}") from None
        print(f"wrote {len(r.time)} rows to {out}")
    else:
        for name in args.outputs:
            print(f"{name}: max |.| = {np.nanmax(np.abs(r.values[name])):.6g}")
    if r.status == "escape":
        print(f"stopped at t = {r.last_time:.6g} s: {r.message}", file=sys.stderr)
        return FLAGGED
    return OK


def add_parser(sub):
    import argparse

    s = sub.add_parser("simulate", help="run the FMU once and write its outputs",
                       description="Run the ClampPipe FMU (Co-Simulation) from rest and write the outputs at "
                                   "every communication step.",
                       epilog=_help_table(), formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter or input (SI; amp_g in g); repeat")
    s.add_argument("--stop-time", type=float, default=0.3, help="s (default 0.3)")
    s.add_argument("--step", type=float, default=1e-4, help="communication step, s (default 1e-4)")
    s.add_argument("--outputs", nargs="+", default=["x", "v", "a_abs", "F_support"], metavar="NAME")
    s.add_argument("--tolerance", type=float, default=None, help="integrator relative tolerance (default 1e-9)")
    s.add_argument("--fmi", type=int, choices=(2, 3), default=2)
    s.add_argument("--out", metavar="CSV", help="CSV file to write (time_s and the outputs, 10 significant digits)")
    s.set_defaults(func=run, _parser=s)
    return s
