"""``clamp fmu build --out DIR [--casing] [--verbose]``: build the FMUs into DIR.

DIR receives ``ClampPipe-fmi2.fmu`` and ``ClampPipe-fmi3.fmu``, and with ``--casing`` also
``EngineCasing-fmi2.fmu`` and ``EngineCasing-fmi3.fmu`` (the engine-casing excitation for
co-simulation); nothing else: CMake builds in a temporary folder that is removed.
"""
from __future__ import annotations

from .errors import OK, UserError


def run(args) -> int:
    from ..fmu.build import MODELS, build_fmus  # CMake, fmpy's headers: only when building

    models = MODELS if args.casing else ("ClampPipe",)
    try:
        paths = build_fmus(args.out, quiet=not args.verbose, models=models)
    except OSError as exc:
        raise UserError(f"--out {args.out}: {exc.strerror or exc}") from None
    for v, p in paths.items():
        print(f"FMI {v}.0: {p}")
    if args.casing:
        for v, p in paths.items():
            print(f"FMI {v}.0: {p.with_name(f'EngineCasing-fmi{v}.fmu')} (engine-casing excitation)")
    return OK


def add_parser(sub):
    fmu = sub.add_parser("fmu", help="build the ClampPipe FMUs (and on request the EngineCasing FMUs)")
    fsub = fmu.add_subparsers(dest="fmu_command", required=True, metavar="build")
    b = fsub.add_parser("build", help="build ClampPipe-fmi2.fmu and ClampPipe-fmi3.fmu into --out",
                        description="Build ClampPipe-fmi2.fmu and ClampPipe-fmi3.fmu (FMI 2.0 and 3.0, Co-Simulation "
                                    "and Model Exchange, binary and sources) into DIR; nothing else is left there.")
    b.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    b.add_argument("--casing", action="store_true",
                   help="also EngineCasing-fmi2.fmu and EngineCasing-fmi3.fmu (the engine-casing excitation)")
    b.add_argument("--verbose", action="store_true", help="show the compiler's output")
    b.set_defaults(func=run, _parser=b)
    return fmu
