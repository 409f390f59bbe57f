"""Predict a clamp against its own healthy baseline: the installation session's rig files and today's.

:func:`predict_with_baseline` reads both sessions' files (:func:`classifier.rig.dispatch.load_curves`), turns
each session's curves into features (:func:`classifier.features.compute_features`), the two into the pair
features (:func:`classifier.generate.pairs.pair_features`), and asks a
:class:`~classifier.model.baseline.BaselineModel` for the preload lost (interval), the severity now
(conformal set) and whether the change exceeds the rig's repeatability. Both sessions must be measured the
same way (same levels and sweep directions); otherwise the pair's changes mean nothing and it refuses.

Example
-------
>>> r = predict_with_baseline(["install_1g.csv", "install_2g.csv"], ["today_1g.csv", "today_2g.csv"],
...                           "out/baseline.clamp-baseline")                         # doctest: +SKIP
>>> r["preload_loss_interval_nm"], r["severity_set"], r["change_exceeds_repeatability"]   # doctest: +SKIP
([4.1, 8.9], ['severe', 'loose'], True)
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd

from threadpoolctl import threadpool_limits

from .errors import ClampError
from .features import compute_features
from .generate.pairs import pair_features
from .generate.spec import spec_protocol
from .model.baseline import BaselineModel
from .model.baseline_data import BASELINE_SESSION_FEATURES
from .model.baseline_file import load_baseline_model
from .model.baseline_answer import change_note, installation_law, joint_answer, training_spec
from .model.baseline_words import reason_in_words
from .model.dataset import SEVERITIES
from .model.predictive import TORQUE_RANGE_NM
from .model.protocol_domain import assess_protocol, crop_to_band
from .predict import refuse_repeated
from .rig.dispatch import load_curves
from .severity import SEVERITY_THRESHOLDS_NM


class BaselineInputError(ClampError, ValueError):
    """The two sessions cannot be compared (one line naming the files and what differs)."""


def _protocol_of(curves) -> tuple[tuple[float, ...], tuple[str, ...]]:
    return (tuple(sorted({round(float(c.level_g), 2) for c in curves})),
            tuple(sorted({c.direction for c in curves})))


def _r(v, digits=4):
    v = float(v)
    return None if not math.isfinite(v) else round(v, digits)


def predict_with_baseline(baseline_paths: Sequence, current_paths: Sequence, model,
                          installation_torque_nm: float | None = None, **overrides) -> dict:
    """The clamp's preload lost since its baseline, its severity now, and whether it changed at all.

    Parameters
    ----------
    baseline_paths : rig files (recordings or curve tables) of the installation / healthy session.
    current_paths : rig files of today's session, measured the same way (same levels, directions).
    model : a fitted :class:`~classifier.model.baseline.BaselineModel` or the path of a file written by
        :func:`~classifier.model.baseline_file.save_baseline_model`.
    installation_torque_nm : the torque the clamp was installed with (N m, the torque-wrench setting). A model
        trained with it (view ``...+install``) needs it as an input; for the others it is the installation
        side of the joint distribution (torque now = installation - loss, :mod:`classifier.model.baseline_answer`).
        Unknown, the training pairs' installation law is assumed, and ``assumption`` says so.
    overrides : reader options for :func:`classifier.rig.dispatch.load_curves` (``base_channel`` ...).

    Returns
    -------
    JSON-ready dict, every figure from one joint distribution of (installation torque, torque now):
    ``torque_now_nm`` (median) and ``torque_now_interval_nm`` (conformal, at ``coverage``);
    ``preload_loss_nm`` and ``preload_loss_interval_nm`` (N m of torque: installation - torque now);
    ``severity_set`` (a contiguous range of classes), ``severity`` (the one class when the set has one and
    the pair is in the training domain, else None; out of domain the set is empty and no class is named),
    ``probabilities``, ``p_loosened`` (P(torque now < 7.5 N m)); ``assumption`` (what the installation
    torque was taken to be); ``change_exceeds_repeatability`` (the detector: at most ``false_alarm`` of
    unchanged clamps re-measured are flagged), ``change_statistic`` and ``change_threshold`` (of
    ``change_detector``), ``change_note`` (why the detector and the loss interval seem to disagree, or None);
    ``in_training_domain`` and ``out_of_domain_reasons`` (in words); ``protocol``; ``basis``; ``inputs``.

    Raises
    ------
    BaselineInputError : the sessions differ in levels or directions, their protocol is not the model's, the
    installation torque is out of range, or an input cannot be computed;
    classifier.rig.errors.RigDataError : unreadable files; ModelFileError : a bad model file.
    """
    if not isinstance(model, BaselineModel):
        model = load_baseline_model(model)
    a_curves, b_curves = _read(baseline_paths, "baseline", overrides), _read(current_paths, "current", overrides)
    protocol = _same_protocol(baseline_paths, current_paths, a_curves, b_curves)
    a_curves, b_curves, protocol_check = _checked_protocol(model, a_curves, b_curves)
    a_feat, b_feat = compute_features(a_curves), compute_features(b_curves)
    t0 = _installation(model, installation_torque_nm)
    X = _pair_inputs(model, a_feat, b_feat, a_curves, b_curves, t0)
    cv = model.cv_ or {}
    return {
        "baseline_files": [str(p) for p in baseline_paths], "current_files": [str(p) for p in current_paths],
        "levels_g": list(protocol[0]), "directions": list(protocol[1]),
        **answer_from_inputs(model, X, t0),
        "protocol": protocol_check,
        "basis": {"text": _basis(model, protocol, t0), "inputs": len(model.input_names),
                  "training_pairs": model.n_,
                  "cv": {k: cv.get(k) for k in ("loss_mae_nm", "false_alarm_rate")} if cv else {}},
        "inputs": {n: _r(v, 6) for n, v in zip(model.input_names, X[0])},
        "session_features": {"baseline": {n: _r(a_feat.get(n, math.nan)) for n in BASELINE_SESSION_FEATURES},
                             "current": {n: _r(b_feat.get(n, math.nan)) for n in BASELINE_SESSION_FEATURES}},
    }


def answer_from_inputs(model, X: np.ndarray, t0: float | None) -> dict:
    """The answer's figures for one pair's inputs X (1, p) and installation torque ``t0`` (N m or None): one
    joint distribution (:func:`classifier.model.baseline_answer.joint_answer`), the detector, the domain
    check (reasons in words; out of the domain the set is empty and no class is named)."""
    with threadpool_limits(1):
        raw = model.answer_matrix(X)
        dist = model.distribution_.predict_distribution(X)
    law = installation_law(model)
    joint = joint_answer(dist, model.calibration_, t0, law)
    reasons = [reason_in_words(r, model.input_names) for r in model.guard_.check(X[0])]
    reasons += _install_reasons(t0, law, joint)
    in_set = [] if reasons else [c for c, m in zip(SEVERITIES, joint["set"]) if m]
    changed = bool(raw["change"][0])
    return {
        "thresholds_nm": {"severe_below": SEVERITY_THRESHOLDS_NM[0], "tight_from": SEVERITY_THRESHOLDS_NM[1]},
        "installation_torque_nm": t0, "assumption": joint["assumption"],
        "preload_loss_nm": _r(joint["preload_loss_nm"]),
        "preload_loss_interval_nm": [_r(v) for v in joint["preload_loss_interval_nm"]],
        "torque_now_nm": _r(joint["torque_now_nm"]),
        "torque_now_interval_nm": [_r(v) for v in joint["torque_now_interval_nm"]],
        "coverage": model.coverage,
        "severity_set": in_set,
        "severity": in_set[0] if len(in_set) == 1 else None,
        "probabilities": {c: _r(p) for c, p in zip(SEVERITIES, joint["probabilities"])},
        "p_loosened": _r(joint["p_loosened"]),
        "change_exceeds_repeatability": changed,
        "change_statistic": _r(raw["change_statistic"][0]),
        "change_threshold": _r(model.change_threshold_),
        "change_detector": model.detector + {
            "loss": ": the preload loss the curves' changes indicate (a regression of the pair's changes, N m), a "
                    "separate estimate from the loss above",
            "frequency": ": the preload loss the resonance-frequency changes indicate (a regression, N m; blind to "
                         "session drift of damping, friction and softening), a separate estimate from the loss above",
        }.get(model.detector, ": log-odds of changed against unchanged"),
        "change_note": change_note(changed, joint["preload_loss_interval_nm"], model.coverage, model.false_alarm,
                                   float(raw["change_statistic"][0]) if model.detector != "classifier" else None),
        **_false_alarm(model),
        "in_training_domain": not reasons, "out_of_domain_reasons": reasons,
    }


def _false_alarm(model) -> dict:
    """The stated false-alarm rate, and for a rig's model (clamp calibrate --train) the rig calibration it rests
    on with the check of its threshold against the campaign's measured unchanged pairs (None: withdrawn)."""
    rig = ((getattr(model, "info_", None) or getattr(model, "info", None)) or {}).get("rig_calibration")
    if not rig:
        return {"false_alarm_rate_stated": model.false_alarm, "rig_calibration": None}
    check = rig.get("false_alarm_check") or {}
    return {"false_alarm_rate_stated": check.get("false_alarm_stated", model.false_alarm),
            "rig_calibration": {"name": rig.get("name"), "campaign_sha256": rig.get("campaign_sha256"),
                                "bundle": rig.get("bundle"), "false_alarm_check": check.get("statement")}}


def _read(paths, label, overrides):
    if not paths:
        raise BaselineInputError(f"no {label} files given")
    refuse_repeated(paths, f"in the {label} session", BaselineInputError)
    return [c for p in paths for c in load_curves(p, **overrides)]


def _checked_protocol(model, a_curves, b_curves):
    """Both sessions checked against the protocol of the model's training pairs, as single-session
    ``predict`` does; BaselineInputError naming what differs. A model that records none: a warning."""
    spec = training_spec(model)
    if spec is None:
        return a_curves, b_curves, {"ok": None, "reasons": [], "warnings": [
            "the recordings' protocol is not checked: the baseline model records no training spec"]}
    trained = spec_protocol(spec).without_run_settings()
    check = assess_protocol(list(a_curves) + list(b_curves), trained)
    if not check.ok:
        raise BaselineInputError(
            "outside the baseline model's training protocol (" + trained.describe() + "): " + "; ".join(check.reasons)
            + "; a baseline model for this protocol comes from clamp generate with a [pairs] spec of that protocol, "
              "then clamp train --pairs")
    return crop_to_band(a_curves, trained), crop_to_band(b_curves, trained), check.as_dict()


def _installation(model, installation_torque_nm):
    """The installation torque (N m) or None; BaselineInputError when out of range or needed and missing."""
    if installation_torque_nm is None:
        if _needs_install(model):
            raise BaselineInputError(f"this baseline model ({model.view}) needs the installation torque: "
                                     f"--installation-torque NM (0.5-12 N m)")
        return None
    t0 = float(installation_torque_nm)
    if not (TORQUE_RANGE_NM[0] <= t0 <= TORQUE_RANGE_NM[1]):
        raise BaselineInputError(f"installation torque {installation_torque_nm!r} N m is outside the clamp law's "
                                 f"range {TORQUE_RANGE_NM[0]:g}-{TORQUE_RANGE_NM[1]:g} N m")
    return t0


def _install_reasons(t0, law, joint) -> list[str]:
    """Domain reasons from the installation side of the joint (in words)."""
    out = []
    if t0 is not None and law is not None and not (law[1] - 1e-9 <= t0 <= law[2] + 1e-9):
        out.append(f"the installation torque {t0:g} N m is outside the training pairs' installation range "
                   f"{law[1]:g}-{law[2]:g} N m")
    if t0 is not None and joint["mass_below_installation"] < 0.01:
        out.append(f"the sessions put the torque now above the installation torque {t0:g} N m (under 1 % of the "
                   f"model's torque distribution is at or below it): they contradict it")
    return out


def _same_protocol(baseline_paths, current_paths, a_curves, b_curves):
    """The sessions' common (levels, directions); BaselineInputError when they were measured differently."""
    pa, pb = _protocol_of(a_curves), _protocol_of(b_curves)
    if pa != pb:
        raise BaselineInputError(
            f"the baseline ({', '.join(map(str, baseline_paths))}: {_levels(pa[0])}, {'/'.join(pa[1])}-sweep) and "
            f"the current session ({', '.join(map(str, current_paths))}: {_levels(pb[0])}, {'/'.join(pb[1])}-sweep) "
            f"were measured differently; measure both the same way")
    return pa


def _levels(levels) -> str:
    """'levels 1 and 2 g' / 'level 1 g' (never a Python tuple)."""
    words = [f"{v:g}" for v in levels]
    return (f"level {words[0]} g" if len(words) == 1 else
            f"levels {', '.join(words[:-1])} and {words[-1]} g") if words else "no level"


def _needs_install(model) -> bool:
    return model.view.endswith("+install") and model.columns is None


def _pair_inputs(model, a_feat, b_feat, a_curves, b_curves, installation_torque_nm) -> np.ndarray:
    """(1, p) inputs of ``model`` from the two sessions; BaselineInputError when one cannot be computed."""
    row = dict(pair_features(a_feat, b_feat, a_curves, b_curves))
    for sess, feats in (("a", a_feat), ("b", b_feat)):
        row.update({f"{sess}_feat_{k}": v for k, v in feats.items()})
    if _needs_install(model):
        row["torque_install"] = float(installation_torque_nm)
    X = _floor_similarity(model, model.inputs(pd.DataFrame([row])))
    missing = [n for n, v in zip(model.input_names, X[0]) if not np.isfinite(v)]
    if missing:
        raise BaselineInputError(
            f"the sessions do not give {', '.join(missing[:5])}{'...' if len(missing) > 5 else ''} (a resonance "
            f"at a band edge, or one level only?): the baseline model needs every one of its inputs")
    return X


def _floor_similarity(model, X: np.ndarray) -> np.ndarray:
    """The FRAC gaps (log10 of 1 - FRAC) floored at the training pairs' lowest: a pair more alike than any
    training pair (the same session twice, a quieter rig) is as unchanged as the most alike of them, not
    outside the domain (the gap only measures dissimilarity; below the floor it carries no more information)."""
    X = X.copy()
    low = getattr(model.guard_, "low_", None)
    for j, name in enumerate(model.input_names):
        if name.startswith("pair_log10_frac_gap_") and low is not None and np.isfinite(X[0, j]):
            X[:, j] = np.maximum(X[:, j], low[j])
    return X


def _basis(model, protocol, installation_torque_nm) -> str:
    """What the answer rests on, in words."""
    levels, directions = protocol
    cv = model.cv_ or {}
    basis = (f"two sessions of the same clamp, {len(levels)} level(s) ({', '.join(f'{v:g} g' for v in levels)}), "
             f"{'/'.join(directions)}-sweep; {len(model.input_names)} inputs: the changes between the sessions "
             f"(resonance, peak, damping, nonlinearity indices, identified parameters, FRAC) and the baseline's "
             f"own two-level features; trained on {model.n_} simulated pairs ({model.n_unchanged_} unchanged)")
    if _needs_install(model):
        basis += f"; the installation torque {float(installation_torque_nm):g} N m is an input"
    elif installation_torque_nm is not None:
        basis += (f"; the installation torque given ({float(installation_torque_nm):g} N m) bounds the torque now "
                  f"(a clamp only loses preload) and gives the loss as installation - torque now; the model's "
                  f"inputs do not include it")
    if cv:
        basis += (f"; cross-validated: loosened balanced accuracy {cv['loosened']['balanced_accuracy']:.3f}, "
                  f"false alarms of the change detector ({model.detector}) {cv['false_alarm_rate']:.3f}")
    return basis
