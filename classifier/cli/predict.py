"""``clamp predict FILE... [--model MODEL] [--json] [--plot PNG] [--no-physics]``: how loose is this clamp?

The command line of :func:`classifier.predict.predict_files`. A bad rig file or model file
(``RigDataError``, ``ModelFileError``: :class:`classifier.errors.ClampError`) reaches the common
handler of :mod:`classifier.cli.main` and becomes one line and exit status 2.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from .errors import OK, UserError


def cmd_predict(args) -> int:
    # the readers, features and model (numpy, scipy, sklearn, skops): only when predicting
    from ..predict import _plot, _text, predict_files

    overrides = {k: v for k, v in (("base_channel", args.base_channel), ("response_channel", args.response_channel),
                                   ("units", args.units)) if v is not None}
    if args.model and not Path(args.model).is_file():
        raise UserError(f"{args.model}: no such model file")
    if args.plot and not Path(args.plot).resolve().parent.is_dir():
        raise UserError(f"--plot {args.plot}: folder {Path(args.plot).resolve().parent} does not exist")
    result = predict_files(args.files, args.model, physics=not args.no_physics, build_model=args.build_model,
                           **overrides)
    for w in result.get("protocol", {}).get("warnings", []):
        print(f"clamp predict: warning: {w}", file=sys.stderr)
    if result["single_level"]:
        print("clamp predict: warning: only one excitation level; the level-to-level features are missing and "
              "the prediction rests on fewer features", file=sys.stderr)
    if args.plot:
        _plot(result, args.files, Path(args.plot), overrides)
    print(json.dumps(result, indent=2) if args.json else _text(result))
    return OK


def add_predict_parser(subparsers):
    p = subparsers.add_parser("predict", help="severity and torque of a clamp from its rig recordings",
                              description="Predict the loosening of one clamp from its recordings (two or more "
                                          "levels) or curve tables; formats: datasets/rig_samples/README.md.")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--model", help="model file (default: the one shipped with the package)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="draw the measured curves beside the identified model's and the "
                                                 "nearest training assemblies' (labelled with their torques)")
    p.add_argument("--no-physics", action="store_true",
                   help="skip the physics-based torque estimate (the clamp law fitted by FMU sweeps)")
    p.add_argument("--build-model", action="store_true",
                   help="when the recordings were swept otherwise than the model's training data (rate, direction, "
                        "band, levels), generate and train a model for their protocol (a few minutes, cached in "
                        "$CLAMP_CACHE) instead of refusing")
    p.add_argument("--base-channel", help="name of the base (shaker control) channel")
    p.add_argument("--response-channel", help="name of the response channel")
    p.add_argument("--units", choices=("g", "m/s2"), help="units of both channels, if the file does not say")
    p.set_defaults(func=cmd_predict, _parser=p)
    return p


add_parser = add_predict_parser
