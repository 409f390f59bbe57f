"""``clamp identify FILE... [--out FMU] [--fmi 2|3] [--plot PNG] [--json] [--mass KG]``.

Fits the clamp model to the curves in FILE... (curve-table CSVs with columns frequency_hz,
transmissibility, level_g[, direction]; or rig recordings through classifier.rig), prints the parameters
with standard errors, goodness of fit and the best-fitting torque of the calibrated law, and optionally
writes a calibrated ClampPipe FMU, a figure and/or JSON (``--json`` prints JSON instead of the text).

Example
-------
    clamp identify curves_1g.csv curves_2g.csv --out clamp.fmu --fmi 3 --plot fit.png
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from ..errors import ClampError
from .errors import OK, UserError

__all__ = ["add_identify_parser", "cmd_identify"]


def add_identify_parser(subparsers):
    """Add the ``identify`` sub-command to an argparse sub-parsers object."""
    p = subparsers.add_parser("identify", help="fit the clamp model to transmissibility curves; calibrated FMU",
                              description=__doc__.split("\n\n")[1])
    p.add_argument("files", nargs="+", metavar="FILE", help="curve tables (CSV) or rig recordings")
    p.add_argument("--out", metavar="FMU", help="write a calibrated ClampPipe FMU")
    p.add_argument("--fmi", type=int, choices=(2, 3), default=2, help="FMI version of --out (default 2)")
    p.add_argument("--plot", metavar="PNG", help="write a figure of data, fit and residuals")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--mass", type=float, default=0.162, metavar="KG", help="modal mass, kg (default 0.162)")
    p.add_argument("--method", choices=("fmu", "hb1"), default="fmu",
                   help="final numbers from the FMU-refined fit (default) or from HB1 alone (the torque fit always uses the FMU)")
    p.add_argument("--sweep-rate", type=float, metavar="HZ_PER_S",
                   help="sweep rate of curves that do not record one (default 1 Hz/s)")
    p.add_argument("--g-n", type=float, metavar="M_PER_S2", help="m/s^2 per g if the files do not say (default 9.80665)")
    p.add_argument("--no-torque", action="store_true",
                   help="skip the torque (the identified parameters' posterior under the calibrated law)")
    p.set_defaults(func=cmd_identify, _parser=p)
    return p


def _text(ident, torque) -> str:
    e = ident.estimates
    lines = [f"method: {ident.method}   curves: " + ", ".join(f"{c['level_g']:g} g {c['direction']} ({c['n_points']} pts)"
                                                           for c in ident.curves)]
    for name in ("f_n", "zeta", "alpha", "b", "k", "c", "F_c"):
        lines.append(f"  {name:6s} = {e[name].value: .6g} +- {e[name].sigma:.3g} {e[name].unit}")
    lines.append(f"  m      = {e['m'].value:g} kg (fixed), v_eps = {e['v_eps'].value:g} m/s (fixed)")
    lines.append(f"goodness: RMS relative residual {ident.rms_relative:.4f}, R^2 {ident.r2:.5f}; "
                 f"FMU vs data {ident.fmu_rms_relative:.4f}; eps_max {ident.eps_max:.3f}"
                 f"{'' if ident.hb1_valid else ' (HB1 out of range)'}")
    if torque is not None:
        lo, hi = torque.interval
        probs = ", ".join(f"{k} {v:.2f}" for k, v in torque.probabilities.items())
        lines.append(f"torque under the calibrated law and its assembly scatter: {torque.torque:.1f} N m, "
                     f"{100 * torque.level:.0f} % interval {lo:.1f} - {hi:.1f} N m "
                     f"({' or '.join(torque.classes_in_interval)}); {probs}")
        mis = torque.law_misfit
        if mis.get("flag"):
            lines.append("  WARNING: the clamp law does not describe this clamp: " + "; ".join(mis.get("reasons", [])))
        else:
            lines.append(f"  law misfit: p = {mis.get('p_value', float('nan')):.2f} (the law can describe this clamp)")
    lines += [f"note: {m}" for m in ident.messages]
    return "\n".join(lines)


def cmd_identify(args) -> int:
    """Run ``clamp identify``; returns the exit code (user mistakes raise UserError)."""
    # imported here, not at the top: classifier.identify (scipy, pandas, fmpy) takes ~2.5-3.9 s to import
    # (python -X importtime, shared 2-core machine) against ~0.09-0.19 s for the whole command line, which
    # every other command would pay
    from ..fmu import FmuBuildError
    from ..identify import identify_files
    from ..identify.export import export_fmu
    from ..identify.fmu_sweep import FmuSweeper
    from ..identify.identification import check_curves
    from ..identify.torque import physics_torque

    if not (math.isfinite(args.mass) and args.mass > 0):
        raise UserError(f"--mass {args.mass}: must be a positive number of kg")
    for flag, v in (("--sweep-rate", args.sweep_rate), ("--g-n", args.g_n)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise UserError(f"{flag} {v}: must be a positive number")
    for flag, target in (("--out", args.out), ("--plot", args.plot)):
        if target and not Path(target).resolve().parent.is_dir():
            raise UserError(f"{flag} {target}: folder {Path(target).resolve().parent} does not exist")
    try:
        ident, curves = identify_files(args.files, mass=args.mass, method=args.method, fmi_version=args.fmi,
                                       g_n=args.g_n, rate=args.sweep_rate)
    except ClampError as exc:  # RigDataError, too few levels ...: the input; any other error is a bug (exit 3)
        raise UserError(str(exc).splitlines()[0]) from None
    torque = None
    if not args.no_torque:
        # the same physics torque clamp predict prints: this identification, then the law's posterior
        torque = physics_torque(check_curves(list(curves)), identification=ident, fmi_version=args.fmi,
                                rate=args.sweep_rate, g_n=args.g_n)
    written = {}
    if args.out:
        try:
            written["fmu"] = str(export_fmu(ident, args.out, args.fmi, data_files=args.files))
        except FmuBuildError as exc:
            raise UserError(f"--out {args.out}: {str(exc).splitlines()[0]}") from None
    if args.plot:
        from ..identify.plot import plot_identification  # matplotlib (~1-1.5 s more): only with --plot

        trimmed = check_curves(curves)
        with FmuSweeper(args.fmi) as sim:
            fmu_T = sim.transmissibility(ident.model, trimmed)
        written["plot"] = str(plot_identification(trimmed, ident, args.plot, fmu_T))
    if args.json:
        out = ident.as_dict()
        out["files"] = [str(f) for f in args.files]
        out["torque"] = torque.as_dict() if torque is not None else None
        out["written"] = written
        json.dump(out, sys.stdout, indent=2)
        print()
    else:
        print(_text(ident, torque))
        for kind, path in written.items():
            print(f"wrote {kind}: {path}")
    return OK


add_parser = add_identify_parser
