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
from .model.baseline import BASELINE_SESSION_FEATURES, BaselineModel
from .model.baseline_file import load_baseline_model
from .model.dataset import SEVERITIES
from .rig.dispatch import load_curves


class BaselineInputError(ClampError, ValueError):
    """The two sessions cannot be compared (one line naming the files and what differs)."""


def _session(paths, label, overrides):
    if not paths:
        raise BaselineInputError(f"no {label} files given")
    curves = []
    for p in paths:
        curves.extend(load_curves(p, **overrides))
    return curves, compute_features(curves)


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
    installation_torque_nm : the torque the clamp was installed with (N m, the torque-wrench setting); needed
        by a model trained with it (view ``...+install``), ignored (and said so in ``basis``) by the others.
    overrides : reader options for :func:`classifier.rig.dispatch.load_curves` (``base_channel`` ...).

    Returns
    -------
    JSON-ready dict: ``preload_loss_nm`` (median, N m of torque at the installation's nut factor) and
    ``preload_loss_interval_nm`` (conformal, at ``coverage``); ``torque_now_nm`` and
    ``torque_now_interval_nm``; ``severity_set`` (conformal set), ``severity`` (the one class when the set
    has one and the pair is in the training domain, else None), ``probabilities``, ``p_loosened``
    (P(torque now < 7.5 N m)); ``change_exceeds_repeatability`` (the detector: at most ``false_alarm`` of
    unchanged clamps re-measured are flagged), ``change_statistic`` and ``change_threshold`` (of
    ``change_detector``);
    ``in_training_domain`` and ``out_of_domain_reasons``; ``basis`` (what the answer rests on); ``inputs``.

    Raises
    ------
    BaselineInputError : the sessions differ in levels or directions, or an input cannot be computed;
    classifier.rig.errors.RigDataError : unreadable files; ModelFileError : a bad model file.
    """
    if not isinstance(model, BaselineModel):
        model = load_baseline_model(model)
    a_curves, a_feat = _session(baseline_paths, "baseline", overrides)
    b_curves, b_feat = _session(current_paths, "current", overrides)
    protocol = _same_protocol(baseline_paths, current_paths, a_curves, b_curves)
    X = _pair_inputs(model, a_feat, b_feat, a_curves, b_curves, installation_torque_nm)
    with threadpool_limits(1):
        a = model.predict_matrix(X)
    reasons = model.guard_.check(X[0])
    in_set = [c for c, m in zip(SEVERITIES, a["sets"][0]) if m]
    cv = model.cv_ or {}
    return {
        "baseline_files": [str(p) for p in baseline_paths], "current_files": [str(p) for p in current_paths],
        "levels_g": list(protocol[0]), "directions": list(protocol[1]),
        "preload_loss_nm": _r(a["loss_nm"][0]),
        "preload_loss_interval_nm": [_r(a["loss_low_nm"][0]), _r(a["loss_high_nm"][0])],
        "torque_now_nm": _r(a["torque_now_nm"][0]),
        "torque_now_interval_nm": [_r(a["torque_now_low_nm"][0]), _r(a["torque_now_high_nm"][0])],
        "coverage": model.coverage,
        "severity_set": in_set,
        "severity": in_set[0] if len(in_set) == 1 and not reasons else None,
        "probabilities": {c: _r(p) for c, p in zip(SEVERITIES, a["proba"][0])},
        "p_loosened": _r(a["p_loosened"][0]),
        "change_exceeds_repeatability": bool(a["change"][0]),
        "change_statistic": _r(a["change_statistic"][0]),
        "change_threshold": _r(model.change_threshold_),
        "change_detector": (model.detector + (": the predicted median preload loss, N m" if model.detector == "loss"
                                              else ": log-odds of changed against unchanged")),
        "false_alarm_rate_stated": model.false_alarm,
        "in_training_domain": not reasons, "out_of_domain_reasons": reasons,
        "basis": {"text": _basis(model, protocol, installation_torque_nm), "inputs": len(model.input_names),
                  "training_pairs": model.n_,
                  "cv": {k: cv.get(k) for k in ("loss_mae_nm", "false_alarm_rate")} if cv else {}},
        "inputs": {n: _r(v, 6) for n, v in zip(model.input_names, X[0])},
        "session_features": {"baseline": {n: _r(a_feat.get(n, math.nan)) for n in BASELINE_SESSION_FEATURES},
                             "current": {n: _r(b_feat.get(n, math.nan)) for n in BASELINE_SESSION_FEATURES}},
    }


def _same_protocol(baseline_paths, current_paths, a_curves, b_curves):
    """The sessions' common (levels, directions); BaselineInputError when they were measured differently."""
    pa, pb = _protocol_of(a_curves), _protocol_of(b_curves)
    if pa != pb:
        raise BaselineInputError(
            f"the baseline ({', '.join(map(str, baseline_paths))}: levels {pa[0]} g, {'/'.join(pa[1])}-sweep) and "
            f"the current session ({', '.join(map(str, current_paths))}: levels {pb[0]} g, {'/'.join(pb[1])}-sweep) "
            f"were measured differently; measure both the same way")
    return pa


def _needs_install(model) -> bool:
    return model.view.endswith("+install") and model.columns is None


def _pair_inputs(model, a_feat, b_feat, a_curves, b_curves, installation_torque_nm) -> np.ndarray:
    """(1, p) inputs of ``model`` from the two sessions; BaselineInputError when one cannot be computed."""
    row = dict(pair_features(a_feat, b_feat, a_curves, b_curves))
    for sess, feats in (("a", a_feat), ("b", b_feat)):
        row.update({f"{sess}_feat_{k}": v for k, v in feats.items()})
    if _needs_install(model):
        if installation_torque_nm is None or not (0.5 <= float(installation_torque_nm) <= 12.0):
            raise BaselineInputError(f"this baseline model ({model.view}) needs the installation torque: "
                                     f"installation_torque_nm = {installation_torque_nm!r} (0.5-12 N m)")
        row["torque_install"] = float(installation_torque_nm)
    X = model.inputs(pd.DataFrame([row]))
    missing = [n for n, v in zip(model.input_names, X[0]) if not np.isfinite(v)]
    if missing:
        raise BaselineInputError(
            f"the sessions do not give {', '.join(missing[:5])}{'...' if len(missing) > 5 else ''} (a resonance "
            f"at a band edge, or one level only?): the baseline model needs every one of its inputs")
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
        basis += (f"; the installation torque given ({float(installation_torque_nm):g} N m) is not used: this "
                  f"model was trained without it")
    if cv:
        basis += (f"; cross-validated: loosened balanced accuracy {cv['loosened']['balanced_accuracy']:.3f}, "
                  f"preload-loss MAE {cv['loss_mae_nm']:.2f} N m, false alarms {cv['false_alarm_rate']:.3f}")
    return basis
