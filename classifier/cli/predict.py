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
    # the readers, features and model (numpy, scipy; sklearn and skops only for a model without a numpy
    # part): only when predicting
    from ..predict import plot_prediction, predict_files, prediction_text

    overrides = {k: v for k, v in (("base_channel", args.base_channel), ("response_channel", args.response_channel),
                                   ("units", args.units)) if v is not None}
    args.model = _in_bundle(args.model, "model.clamp-model")
    if args.model and not Path(args.model).is_file():
        raise UserError(f"{args.model}: no such model file")
    if args.plot and not Path(args.plot).resolve().parent.is_dir():
        raise UserError(f"--plot {args.plot}: folder {Path(args.plot).resolve().parent} does not exist")
    if args.baseline:
        return _cmd_baseline(args, overrides)
    result = predict_files(args.files, args.model, physics=not args.no_physics, build_model=args.build_model,
                           prior=_prior(args), **overrides)
    for w in result.protocol.get("warnings", []):
        print(f"clamp predict: warning: {w}", file=sys.stderr)
    if result.single_level:
        print("clamp predict: warning: only one excitation level; the level-to-level features are missing and "
              "the prediction rests on fewer features", file=sys.stderr)
    if result.prediction_path != "numpy":
        print(f"clamp predict: note: the model predicts through {result.prediction_path} (a slower start; "
              f"python -m classifier.model.persistence MODEL adds the numpy part when its families allow)",
              file=sys.stderr)
    if args.plot:
        plot_prediction(result, args.files, Path(args.plot), overrides, physics=not args.no_physics)
    print(json.dumps(result.to_dict(), indent=2) if args.json else prediction_text(result))
    return OK


def _prior(args) -> dict | None:
    """The fleet prior of ``--prior``: a rig bundle (its folder or rig.json, written by clamp calibrate) or a
    number, the share of clamps expected loosened (torque < 7.5 N m) at inspection."""
    if args.prior is None:
        return None
    try:
        share = float(args.prior)
    except ValueError:
        share = None
    if share is not None:
        if not 0.0 < share < 1.0:
            raise UserError(f"--prior {args.prior}: a share of loosened clamps must lie between 0 and 1")
        return {"name": f"fleet prior ({share:.0%} loosened)", "p_loosened": share}
    path = Path(args.prior)
    path = path / "rig.json" if path.is_dir() else path
    if not path.is_file():
        raise UserError(f"--prior {args.prior}: neither a share of loosened clamps nor a rig bundle (RIG/rig.json)")
    from .. import limits

    try:
        limits.check_file_size(path, limits.MODEL_META_BYTES, "the rig bundle's rig.json")
        data = json.loads(path.read_text(encoding="utf-8"))
        prior = data["prior"]
        classes = prior["classes"]
        return {"name": str(prior["name"]), "p_loosened": float(classes["severe"]) + float(classes["loose"])}
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
        raise UserError(f"--prior {path}: not a rig bundle's rig.json (no prior with its classes)") from None


def _cmd_baseline(args, overrides) -> int:
    """``clamp predict --baseline B1 B2 -- C1 C2``: today's sessions against the clamp's own baseline."""
    from ..resources import SHIPPED_BASELINE
    from ..predict_baseline import predict_with_baseline

    model = _in_bundle(args.baseline_model, "baseline.clamp-baseline") or str(SHIPPED_BASELINE)
    if not Path(model).is_file():
        raise UserError(f"{model}: no such baseline model file")
    r = predict_with_baseline(args.baseline, args.files, model, installation_torque_nm=args.installation_torque,
                              **overrides)
    print(json.dumps(r, indent=2) if args.json else baseline_text(r))
    return OK


def _in_bundle(path: str | None, name: str) -> str | None:
    """A rig bundle's folder (clamp calibrate --train) stands for its model file ``name``."""
    if path and Path(path).is_dir():
        inside = Path(path) / name
        if not inside.is_file():
            raise UserError(f"{path}: a folder without {name} (a rig bundle written by clamp calibrate --train?)")
        return str(inside)
    return path


def _false_alarm_words(r: dict) -> str:
    rate = r.get("false_alarm_rate_stated")
    return ("the rate of unchanged clamps flagged is unknown: the rig's measured unchanged pairs differ more than its "
            "world" if rate is None else f"at most {100 * rate:.0f} % of unchanged clamps are flagged")


def baseline_text(r: dict) -> str:
    """The baseline answer in words: the decision first (P(loosened) with the class thresholds), then the set,
    the torque now and the loss (one joint distribution, with what it assumed), then the change detector."""
    cov = 100 * r["coverage"]
    t1, t2 = r["thresholds_nm"]["severe_below"], r["thresholds_nm"]["tight_from"]
    lines = [f"P(torque now < {t2:g} N m) = {_f(r['p_loosened'])}   (severe < {t1:g} N m <= loose < {t2:g} N m "
             f"<= tight)"]
    if not r["in_training_domain"]:
        lines.append("severity: not given: the pair lies outside the training domain ("
                     + "; ".join(r["out_of_domain_reasons"]) + ")")
    else:
        lines.append("severity: " + " or ".join(r["severity_set"]) + f" ({cov:.0f} % set)")
    t_lo, t_hi = r["torque_now_interval_nm"]
    lo, hi = r["preload_loss_interval_nm"]
    lines += [f"torque now: {_f(r['torque_now_nm'], 1)} N m, {cov:.0f} % interval {_f(t_lo, 1)} - {_f(t_hi, 1)} N m",
              f"preload lost: {_f(r['preload_loss_nm'], 1)} N m of torque, {cov:.0f} % interval {_f(lo, 1)} - "
              f"{_f(hi, 1)} N m",
              f"assumed: {r['assumption']}"]
    changed = r["change_exceeds_repeatability"]
    lines.append(f"change since the baseline: {'YES, beyond' if changed else 'no, within'} the rig's repeatability "
                 f"(the curves' changes indicate {_f(r['change_statistic'])} N m against a threshold of "
                 f"{_f(r['change_threshold'])} N m; {_false_alarm_words(r)})" if r["change_detector"].startswith(("loss", "frequency")) else
                 f"change since the baseline: {'YES, beyond' if changed else 'no, within'} the rig's repeatability "
                 f"(statistic {_f(r['change_statistic'])} against {_f(r['change_threshold'])}; {_false_alarm_words(r)})")
    if r.get("change_note"):
        lines.append(f"  note: {r['change_note']}")
    lines.append(f"based on: {r['basis']['text']}")
    rig = r.get("rig_calibration")
    if rig:
        lines.append(f"rig calibration {rig['name']!r} (campaign {str(rig.get('campaign_sha256') or '')[:12]}): "
                     f"{rig.get('false_alarm_check')}")
    for w in (r.get("protocol") or {}).get("warnings", []):
        lines.append(f"warning: {w}")
    return "\n".join(lines)


def _f(v, digits=2) -> str:
    return "n/a" if v is None else f"{v:.{digits}f}"


def add_predict_parser(subparsers):
    p = subparsers.add_parser("predict", help="severity and torque of a clamp from its rig recordings",
                              description="Predict the loosening of one clamp from its recordings (two or more "
                                          "levels) or curve tables; formats: datasets/rig_samples/README.md.")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--model", help="model file (default: the one shipped with the package)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="draw the measured curves beside the identified model's and "
                                                 "training assemblies' at the answer's torques (labelled)")
    p.add_argument("--no-physics", action="store_true",
                   help="skip the physics torque (the clamp's identified parameters, posterior under the "
                        "clamp law's scatter; a few seconds)")
    p.add_argument("--build-model", action="store_true",
                   help="when the recordings were swept otherwise than the model's training data (rate, direction, "
                        "band, levels), generate and train a model for their protocol (a few minutes, cached in "
                        "$CLAMP_CACHE) instead of refusing")
    p.add_argument("--baseline", nargs="+", metavar="B",
                   help="the clamp's own baseline recordings (installation or last healthy inspection); then FILE... "
                        "are today's, measured the same way: clamp predict --baseline B1 B2 -- C1 C2")
    p.add_argument("--baseline-model", metavar="MODEL", help="baseline model file (default: the shipped one)")
    p.add_argument("--installation-torque", type=float, metavar="NM",
                   help="the torque the clamp was installed with (N m): torque now = installation - loss (without it the "
                        "training pairs' installation law is assumed, and the answer says so)")
    p.add_argument("--prior", metavar="RIG|SHARE",
                   help="the fleet's prior: a rig bundle (clamp calibrate --out RIG) or the share of clamps expected "
                        "loosened at inspection (e.g. 0.1); the answer adds P(torque < 7.5 N m) under it")
    p.add_argument("--base-channel", help="name of the base (shaker control) channel")
    p.add_argument("--response-channel", help="name of the response channel")
    p.add_argument("--units", choices=("g", "m/s2"), help="units of both channels, if the file does not say")
    p.set_defaults(func=cmd_predict, _parser=p)
    return p


add_parser = add_predict_parser
