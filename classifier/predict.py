"""How loose is this clamp? Prediction from rig files (``clamp predict``; the command line is
:mod:`classifier.cli.predict`).

The files are the recordings of one clamp (one sweep per file, two or more levels; one level is allowed,
and the answer says it rests on fewer features) or processed curve tables. Each becomes a transmissibility
curve (:mod:`classifier.rig`), with the protocol it was measured with; a protocol other than the model's is
refused with the reasons (or a model for it is built, ``build_model``). The curves give features
(:mod:`classifier.features`), the features a torque distribution, and from it the severity set, the class
probabilities and the torque with its interval (:mod:`classifier.model.trained`); a feature vector outside
the training domain is reported as such and given no class. The physics torque (the clamp's identified
parameters under the law's scatter) is printed beside it.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .default_model import default_model
from .errors import ClampError
from .features import compute_features, feature_set
from .generate.spec import SpecError
from .model.persistence import load_predictor, read_manifest
from .model.protocol_domain import assess_protocol, crop_to_band, trained_protocol
from .rig.dispatch import load_curves
from .severity import SEVERITY_THRESHOLDS_NM

#: how ``best_guess`` is chosen (printed in the JSON beside it)
BEST_GUESS_RULE = ("within the set, the class most probable relative to its share of the training data (the rule "
                   "that maximises balanced accuracy over the three classes); it can differ from the most probable "
                   "class and from the median torque's class, which follow the training data's torque prior")


def physics_estimate(curves, classifier_interval) -> dict:
    """The physics torque (:func:`classifier.identify.torque.physics_torque`: the clamp's own parameters
    identified from the curves, then the posterior over torque under the law and its assembly scatter), its
    law-misfit check, and whether it disagrees with the classifier beyond both intervals."""
    from .identify.torque import physics_torque     # the FMU and the identification: only when asked for

    ph = physics_torque(curves)
    d = ph.as_dict()
    lo, hi = ph.interval
    c_lo, c_hi = classifier_interval
    d["disagrees_with_classifier"] = bool(c_lo is not None and c_hi is not None and (hi < c_lo or lo > c_hi))
    return d


def basis_of(curves, feature_set_name: str, model) -> dict:
    """What an answer rests on: the levels and sweep directions measured, the feature set used, and that set's
    grouped-CV figures (how much such data told about the torque in training)."""
    levels = sorted({round(float(c.level_g), 3) for c in curves})
    directions = sorted({c.direction for c in curves})
    cv = next((s.cv.get("cv", {}) for s in model.set_models if s.name == feature_set_name), {})
    if len(levels) >= 2:
        text = (f"{len(levels)} levels ({', '.join(f'{v:g} g' for v in levels)}), {'/'.join(directions)}-sweep: "
                "the level-to-level changes (resonance shift, transmissibility rise, damping change) are used")
    else:
        repeat = " (several recordings at the same level count as one level)" if len(curves) > 1 else ""
        text = (f"one level only ({levels[0]:g} g){repeat}: no level-to-level features, so the answer rests on "
                "the resonance and curve shape at that level, which carry less about the torque")
    if not feature_set_name:
        text += "; no feature set the model was trained on is complete for these data"
    elif cv:
        text += (f"; with this feature set the training data's grouped CV gave balanced accuracy "
                 f"{cv.get('balanced_accuracy', float('nan')):.2f} (3 classes) and torque MAE "
                 f"{cv.get('torque_mae_nm', float('nan')):.1f} N m")
    return {"levels_g": levels, "directions": directions, "feature_set": feature_set_name,
            "cv_balanced_accuracy": _r(cv.get("balanced_accuracy", float("nan"))),
            "cv_torque_mae_nm": _r(cv.get("torque_mae_nm", float("nan"))), "text": text}


class ProtocolMismatch(ClampError):
    """The recordings were not measured the way the model's training data were (rate, direction, band,
    level or kind): the model would answer for another protocol, so it does not answer."""


def checked_protocol(curves, model_file: Path, build_model: bool = False):
    """The protocol half of the domain (:mod:`classifier.model.protocol_domain`): returns (curves cropped to
    the model's band, model file, protocol record). A mismatch raises :class:`ProtocolMismatch` naming the
    files and values, unless ``build_model``: then a model for the recordings' own protocol is generated,
    trained and cached (:func:`classifier.model.on_demand.model_for_protocol`, a few minutes once) and used.
    A model that records no training protocol is used with a warning."""
    try:
        trained = trained_protocol(model_file)
    except (ValueError, SpecError) as exc:
        return curves, model_file, {"ok": None, "reasons": [], "notes": [],
                                    "warnings": [f"the recordings' protocol is not checked: {exc}"]}
    check = assess_protocol(curves, trained)
    if not check.ok and build_model and check.measured is not None:
        from .model.on_demand import model_for_protocol     # generation and training: only when asked for

        model_file = Path(model_for_protocol(check.measured))
        trained = trained_protocol(model_file)
        check = assess_protocol(curves, trained)
    if not check.ok:
        hint = ("; clamp predict --build-model trains a model for the recordings' own protocol (a few minutes, "
                "cached)" if not build_model else "")
        raise ProtocolMismatch("outside the model's training protocol (" + trained.describe() + "): "
                               + "; ".join(check.reasons) + hint)
    return crop_to_band(curves, trained), model_file, check.as_dict()


@dataclass
class CurveSummary:
    """One measured curve as the answer lists it.

    source : the file (or table) it came from; level_g : base level in g (at the rig boundary);
    direction : "up" or "down" sweep; resonance_hz : frequency of the peak (Hz);
    peak_transmissibility : transmissibility at the peak (-).
    """

    source: str
    level_g: float
    direction: str
    resonance_hz: float
    peak_transmissibility: float


@dataclass
class PredictResult:
    """The answer of :func:`predict_files` for one clamp (``to_dict()``: the JSON of ``clamp predict --json``).

    files : the files given.
    curves : one :class:`CurveSummary` per curve read.
    levels_g : the distinct base levels (g, at the rig boundary).
    single_level : fewer than two levels (the answer rests on fewer features).
    severity_set : the classes that cannot be excluded at ``coverage`` (a conformal set, a contiguous range),
        e.g. ["severe", "loose"]; empty out of the training domain (no class is named there).
    severity : the one class when the set has one and the data are in the training domain, else None.
    best_guess : within the set, the class most probable relative to its training frequency ("" when nothing
        could be predicted).
    probabilities : class -> probability (-), under the training data's torque prior.
    p_loosened : P(torque < 7.5 N m) (-).
    torque_nm : median of the torque distribution (N m; None when nothing could be predicted).
    torque_interval_nm : [low, high] (N m) at ``coverage``, inside the law's range 0.5-12 N m.
    coverage : the stated coverage of the set and the interval (-, e.g. 0.9).
    in_training_domain : the features lie in the training domain.
    out_of_domain_reasons : why not, one line each (which feature, how far).
    confident : a single class and in domain.
    basis : what the answer rests on (:func:`basis_of`: levels, directions, feature set, its CV figures, text).
    protocol : the check of the recordings' protocol against the model's (``ok``, ``reasons``, ``notes``,
        ``warnings``).
    feature_set : the model's feature set used.
    curves_support : the richest feature set the curves support.
    features : the inputs used, name -> value (in ``feature_units``; None where not finite).
    feature_units : name -> unit of each input used.
    model : the model file used.
    prediction_path : "numpy" (the model file's plain arrays) or "skops (scikit-learn): <why>".
    physics : the physics torque (:func:`physics_estimate`; with ``physics`` and two levels or more), else None.
    p_loosened_prior : P(torque < 7.5 N m) before the measurement (the training data's share of loosened
        clamps: what the prior alone says).
    likelihood_ratio_loosened : the factor by which the measurement multiplies the prior odds of loosened
        (posterior odds / prior odds; > 1: the curves speak for loosened).
    fleet_prior : with ``prior=``: {"name", "p_loosened_prior", "p_loosened"}: the fleet's P(torque < 7.5 N m)
        before the measurement and after it (the same likelihood ratio applied to the fleet's prior odds); the
        sets and intervals keep the model's calibration (under its training prior).
    rig_calibration : the rig calibration the model was trained for (``clamp calibrate --train``: its name and
        campaign sha256), None for a model of the default world.
    thresholds_nm : the class thresholds (severe < 3 N m <= loose < 7.5 N m <= tight).
    best_guess_rule : how ``best_guess`` is chosen, in words.
    """

    files: list[str]
    curves: list[CurveSummary]
    levels_g: list[float]
    single_level: bool
    severity_set: list[str]
    severity: str | None
    best_guess: str
    probabilities: dict[str, float]
    p_loosened: float | None
    torque_nm: float | None
    torque_interval_nm: list[float | None]
    coverage: float
    in_training_domain: bool
    out_of_domain_reasons: list[str]
    confident: bool
    basis: dict
    protocol: dict
    feature_set: str
    curves_support: str
    features: dict[str, float | None]
    feature_units: dict[str, str]
    model: str
    prediction_path: str
    physics: dict | None = None
    p_loosened_prior: float | None = None
    likelihood_ratio_loosened: float | None = None
    fleet_prior: dict | None = None
    rig_calibration: dict | None = None
    thresholds_nm: dict = field(default_factory=lambda: {"severe_below": SEVERITY_THRESHOLDS_NM[0],
                                                         "tight_from": SEVERITY_THRESHOLDS_NM[1]})
    best_guess_rule: str = BEST_GUESS_RULE

    def to_dict(self) -> dict:
        """JSON-ready dict (``physics`` left out when not computed)."""
        d = asdict(self)
        if d["physics"] is None:
            del d["physics"]
        return d


def _curve_summary(c) -> CurveSummary:
    f, t = c.peak()
    return CurveSummary(c.source, round(float(c.level_g), 4), c.direction, round(f, 3), round(t, 3))


def model_file_for(model_path=None, build_model: bool = False) -> Path:
    """The model file to use: ``model_path``, else the default one (:func:`classifier.default_model.default_model`;
    made only with ``build_model``)."""
    return Path(model_path) if model_path else default_model(build=build_model)


def predict_files(paths, model_path=None, physics=True, build_model=False, prior: dict | None = None,
                  **overrides) -> PredictResult:
    """Predict one clamp from its rig files.

    Parameters
    ----------
    paths : rig recordings (CSV, TDMS, UFF 58, MAT) or curve tables of one clamp.
    model_path : a model file (default: the shipped model, :func:`classifier.default_model.default_model`).
    physics : also compute the physics torque (identified parameters, posterior under the law; a few s).
    build_model : when the recordings' protocol is not the model's, build (once, cached) and use a model for
        their protocol instead of refusing; when no default model is installed, build that (explicitly only).
    prior : the fleet's prior, {"name": text, "p_loosened": P(torque < 7.5 N m) before any measurement} (e.g. a
        rig bundle's, ``clamp predict --prior RIG``): the answer adds P(loosened) under it (``fleet_prior``).
    overrides : reader options (``base_channel``, ``response_channel``, ``units``).

    Returns
    -------
    :class:`PredictResult` (``.to_dict()`` for JSON).

    Raises
    ------
    classifier.rig.errors.RigDataError for unreadable or unusable files;
    classifier.model.persistence.ModelFileError for a bad model file; MissingDefaultModel when no model is
    given and none is installed (and not ``build_model``);
    ProtocolMismatch when the recordings' protocol is not the model's (and not ``build_model``).
    """
    refuse_repeated(paths)
    curves = [c for p in paths for c in load_curves(p, **overrides)]
    model_curves, model_file, protocol = checked_protocol(curves, model_file_for(model_path, build_model),
                                                          build_model)
    model = load_predictor(model_file)
    features = compute_features(model_curves)
    p = _predict_one(model, features)
    levels = sorted({round(c.level_g, 3) for c in curves})
    chosen = next((s for s in model.set_models if s.name == p.feature_set), model.set_models[0])
    used = {n: features[n] for n in chosen.features if n in features}
    units = model.feature_units()
    result = PredictResult(
        files=[str(x) for x in paths], curves=[_curve_summary(c) for c in curves], levels_g=levels,
        single_level=len(levels) < 2, severity_set=list(named_classes(p)[0]), severity=named_classes(p)[1],
        best_guess=named_classes(p)[2], probabilities={k: _r(v) for k, v in p.probabilities.items()},
        p_loosened=_r(p.p_loosened), torque_nm=_r(p.torque_nm),
        torque_interval_nm=[_r(p.torque_interval_nm[0]), _r(p.torque_interval_nm[1])], coverage=p.coverage,
        in_training_domain=not p.ood, out_of_domain_reasons=list(p.reasons), confident=p.confident,
        basis=basis_of(curves, p.feature_set, model), protocol=protocol, feature_set=p.feature_set,
        curves_support=feature_set(model_curves).name, features={k: _r(v) for k, v in used.items()},
        feature_units={k: units.get(k, "") for k in used}, model=str(model_file),
        prediction_path=model.prediction_path)
    result.p_loosened_prior, result.likelihood_ratio_loosened = _prior_and_ratio(chosen, p.p_loosened)
    result.fleet_prior = fleet_answer(prior, result.likelihood_ratio_loosened)
    rig = (getattr(model, "info", None) or {}).get("rig_calibration")
    result.rig_calibration = {k: rig.get(k) for k in ("name", "campaign_sha256", "bundle")} if rig else None
    if physics and len(levels) >= 2:
        result.physics = physics_estimate(curves, result.torque_interval_nm)
    return result


def named_classes(p) -> tuple[tuple[str, ...], str | None, str]:
    """(severity set, severity, best guess) an answer names for a model Prediction ``p``: none at all out of
    the training domain (the set empty, no class, no best guess), as the README promises."""
    if p.ood:
        return (), None, ""
    return tuple(p.severity_set), p.severity, p.best_guess


def _prior_and_ratio(set_model, p_loosened):
    """(P(loosened) before the measurement, the likelihood ratio of loosened) for one sub-model's answer."""
    prior = getattr(set_model, "class_prior", None)
    if prior is None or p_loosened is None or not math.isfinite(float(p_loosened)):
        return None, None
    p0 = float(np.sum(np.asarray(prior, float)[:2]))
    p1 = min(max(float(p_loosened), 1e-6), 1 - 1e-6)
    ratio = (p1 / (1 - p1)) / (p0 / (1 - p0))
    return _r(p0), _r(ratio, 3)


def fleet_answer(prior: dict | None, likelihood_ratio: float | None) -> dict | None:
    """P(loosened) under the fleet's prior: posterior odds = the measurement's likelihood ratio x the fleet's
    prior odds. None without a prior; the ratio None (nothing predicted) leaves the prior alone, said so.

    >>> fleet_answer({"name": "fleet", "p_loosened": 0.1}, 9.0)["p_loosened"]
    0.5
    """
    if prior is None:
        return None
    p0 = min(max(float(prior["p_loosened"]), 1e-9), 1 - 1e-9)
    out = {"name": str(prior.get("name", "fleet prior")), "p_loosened_prior": _r(p0)}
    if likelihood_ratio is None:
        return {**out, "p_loosened": None}
    odds = float(likelihood_ratio) * p0 / (1 - p0)
    return {**out, "p_loosened": _r(odds / (1 + odds))}


class RepeatedFile(ClampError):
    """One file given twice: its sweep would count as two measurements."""


def refuse_repeated(paths, where: str = "", error: type[ClampError] = RepeatedFile) -> None:
    """``error`` when one file appears twice in ``paths`` (the same sweep counted twice would pass for a second
    measurement); ``where`` names the group in the message (e.g. "in the baseline session")."""
    import os

    seen = {}
    for p in paths:
        key = os.path.realpath(os.fspath(p))
        if key in seen:
            raise error(f"{p}: given twice{' ' + where if where else ''} (also as {seen[key]}); give each "
                        "recording once")
        seen[key] = p


def _predict_one(model, features):
    """The model's Prediction for one feature dict. Through scikit-learn (the skops fallback) its threads
    are limited to one: one sample, threads would only add start-up cost."""
    if model.prediction_path == "numpy":
        return model.predict(features)
    from threadpoolctl import threadpool_limits     # only on the skops path (its import scans the libraries)

    with threadpool_limits(1):
        return model.predict(features)


def _r(v, digits=4):
    v = float(v)
    return None if not math.isfinite(v) else round(v, digits)


def _fmt(v, digits=2) -> str:
    """A figure for the text answer: ``n/a`` when there is none (no feature set complete, no interval)."""
    return "n/a" if v is None else f"{v:.{digits}f}"


def prediction_text(result: PredictResult) -> str:
    """The answer in words: the decision first (P(loosened), the thresholds, what the prior alone says), then
    the set, the torque and its interval, then the curves, the basis, the physics torque and the features."""
    cov = 100 * result.coverage
    t1, t2 = result.thresholds_nm["severe_below"], result.thresholds_nm["tight_from"]
    decision = (f"P(torque < {t2:g} N m) = {_fmt(result.p_loosened)}   (severe < {t1:g} N m <= loose < {t2:g} N m "
                f"<= tight)")
    if result.p_loosened_prior is not None:
        decision += (f"; before the measurement (training prior) {_fmt(result.p_loosened_prior)}: the curves "
                     f"multiply the odds of loosened by {result.likelihood_ratio_loosened:.3g}")
    lines = [decision]
    fp = result.fleet_prior
    if fp is not None:
        lines.append(f"under the {fp['name']}: P(torque < {t2:g} N m) = {_fmt(fp['p_loosened'])} "
                     f"(before the measurement {_fmt(fp['p_loosened_prior'])}); the set and interval below keep the "
                     "model's calibration")
    if result.rig_calibration:
        lines.append(f"model of rig calibration {result.rig_calibration['name']!r} "
                     f"(campaign {str(result.rig_calibration.get('campaign_sha256') or '')[:12]})")
    members = result.severity_set
    if not result.in_training_domain:
        lines.append("severity: not given: the data lie outside the training domain ("
                     + "; ".join(result.out_of_domain_reasons) + ")")
    elif len(members) == 1:
        lines.append(f"severity: {members[0]} ({cov:.0f} % set: only {members[0]} is consistent with the data)")
    elif members:
        lines.append(f"severity: {' or '.join(members)}: these data cannot tell them apart at {cov:.0f} %")
    lo, hi = result.torque_interval_nm
    if result.torque_nm is not None:
        lines.append(f"torque: {result.torque_nm:.1f} N m, {cov:.0f} % interval {lo:.1f} - {hi:.1f} N m "
                     f"(the law's range is 0.5 - 12 N m)")
    probs = ", ".join(f"{k} {_fmt(v)}" for k, v in result.probabilities.items())
    lines.append(f"probabilities: {probs}" + (f"; best guess {result.best_guess} ({result.best_guess_rule})"
                                              if result.best_guess and len(members) > 1 else ""))
    lines.append("clamp: " + ", ".join(f"{c.source} ({c.level_g:g} g, {c.direction}: "
                                       f"{c.resonance_hz:.2f} Hz, T {c.peak_transmissibility:.2f})"
                                       for c in result.curves))
    lines.append(f"based on: {result.basis['text']}")
    ph = result.physics
    if ph:
        mis = ph["law_misfit"]
        lines.append(f"physics (identified parameters, posterior under the clamp law's scatter): "
                     f"{ph['torque_nm']:.1f} N m, {100 * ph['interval_level']:.0f} % interval "
                     f"{ph['interval_nm'][0]:.1f} - {ph['interval_nm'][1]:.1f} N m ("
                     + " or ".join(ph["classes_in_interval"]) + ")"
                     + ("; DISAGREES with the classifier beyond both intervals" if ph["disagrees_with_classifier"]
                        else "; consistent with the classifier"))
        if mis.get("flag"):
            lines.append("  WARNING: the clamp law does not describe this clamp (" + "; ".join(mis.get("reasons", []))
                         + "): both torque estimates rest on a law this clamp does not follow")
    lines.append("in training domain: " + ("yes" if result.in_training_domain else
                                           "no: " + "; ".join(result.out_of_domain_reasons)))
    lines.append(f"features ({result.feature_set}):")
    for k, v in result.features.items():
        unit = result.feature_units.get(k, "")
        lines.append(f"  {k:28s} {v if v is not None else float('nan'):>12.5g} {unit}")
    return "\n".join(lines)


#: training assemblies nearest to each of the answer's torques whose curves make its band in ``--plot``
NEAREST_FOR_BAND = 25


def _training_curves(model_file: Path, torques, curves):
    """The spread of the stored training curves at each of ``torques`` (N m), per measured (level, direction):
    {(level, direction): [(torque, lowest, highest torque used, frequency, T 10 %, 50 %, 90 %), ...]} from
    the :data:`NEAREST_FOR_BAND` training assemblies nearest in log torque; empty if the data are not here."""

    import pyarrow.parquet as pq          # only for --plot

    try:
        sources = read_manifest(model_file).get("info", {}).get("data", {}).get("sources", [])
    except Exception:
        return {}
    # a sample of the training curves may ship beside the model (<model>.curves.parquet)
    beside = model_file.with_name(model_file.name.split(".")[0] + ".curves.parquet")
    sources = list(sources) + ([{"path": str(beside)}] if beside.is_file() else [])
    out = {}
    for entry in sources:
        src = entry.get("path") if isinstance(entry, dict) else entry
        if not src or not Path(src).is_file():
            continue
        meta = pq.read_metadata(src).metadata or {}
        grid = np.asarray(json.loads(meta.get(b"clamp.frequency_grid_hz", b"[]")), float)
        if grid.size == 0:
            continue
        for c in curves:
            col = f"T_{c.direction}_{c.level_g:g}g"
            try:
                frame = pq.read_table(src, columns=["torque", "status", col]).to_pandas()
            except Exception:
                continue
            frame = frame[frame.status == "ok"]
            logs = np.log(frame.torque.to_numpy())
            T_all = np.vstack([np.asarray(T, float) for T in frame[col]])
            bands = []
            for t in torques:       # the training assemblies nearest in log torque: their spread, not one curve
                near = np.argsort(np.abs(logs - np.log(t)))[:min(NEAREST_FOR_BAND, len(logs))]
                q10, q50, q90 = np.nanquantile(T_all[near], [0.1, 0.5, 0.9], axis=0)
                tq = np.exp(logs[near])
                bands.append((float(t), float(tq.min()), float(tq.max()), grid, q10, q50, q90))
            out[(c.level_g, c.direction)] = bands
        if out:
            return out
    return out


def _fitted_curves(curves):
    """The identified clamp model's curves along the measured sweeps (FMU) as (frequency, T) per curve, or
    None (one level, or the fit failed): what a model with the clamp's own fitted f_n, zeta, b, F_c gives."""
    from .identify.identification import check_curves, identify     # only for --plot (FMU, identification)
    from .identify.fmu_sweep import FmuSweeper

    if len({round(c.level_g, 3) for c in curves}) < 2:
        return None
    try:
        ident = identify(curves, method="hb1")
        used = check_curves(curves)
        with FmuSweeper(2) as sim:
            return [(c.frequency, T) for c, T in zip(used, sim.transmissibility(ident.model, used))]
    except Exception:  # noqa: BLE001 - the picture is drawn without the fit, and says so
        return None


def plot_prediction(result: PredictResult, paths, png: Path, overrides, physics: bool = True) -> None:
    """One panel per measured level and direction: the measured curve, the spread (10-90 % band and median)
    of the training assemblies' curves at the answer's low end, median and high end torques (so the picture
    shows why the answer is what it is: the measured curve lies in the bands of the torques the answer
    allows), and with ``physics`` the identified model's curve along the same sweep (no identification
    without it); the title gives the decision and the answer (P(loosened), set, median torque, interval)."""
    import matplotlib  # ~1 s: only for --plot

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = [c for p in paths for c in load_curves(p, **overrides)]
    lo, hi = result.torque_interval_nm
    marks = [v for v in (lo, result.torque_nm, hi) if v is not None] or [5.0]
    training = _training_curves(Path(result.model), marks, curves)
    fitted = _fitted_curves(curves) if physics else None
    fig, axes = plt.subplots(1, len(curves), figsize=(4.6 * len(curves), 4.8), squeeze=False, sharey=True)
    for i, (ax, c) in enumerate(zip(axes[0], curves)):
        for j, (tq, t_min, t_max, f, q10, q50, q90) in enumerate(training.get((c.level_g, c.direction), [])):
            what = ("interval's low end", "median", "interval's high end")[j] if len(marks) == 3 else "estimate"
            ax.fill_between(f, q10, q90, color=f"C{j + 2}", alpha=0.18, lw=0)
            ax.plot(f, q50, "-", color=f"C{j + 2}", lw=0.9,
                    label=f"training at {tq:.1f} N m ({what}): 10-90 % of {NEAREST_FOR_BAND} assemblies, "
                          f"{t_min:.1f}-{t_max:.1f} N m")
        if fitted is not None:
            ax.plot(*fitted[i], "k--", lw=1.2, label="identified model (own f_n, zeta, b, F_c)")
        ax.plot(c.frequency, c.transmissibility, lw=2.2, color="C0", label="measured")
        f_lo, f_hi = float(np.min(c.frequency)), float(np.max(c.frequency))
        ax.set_xlim(f_lo, f_hi)
        ax.set_title(f"{c.level_g:g} g, {c.direction}-sweep ({Path(c.source).name or c.source})", fontsize=9)
        ax.set_xlabel("frequency (Hz)")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("transmissibility (-)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    members = " or ".join(result.severity_set) or "not given"
    est = "n/a" if result.torque_nm is None else f"{result.torque_nm:.1f} N m"
    cov = 100 * result.coverage
    fig.suptitle(f"P(torque < 7.5 N m) = {_fmt(result.p_loosened)}; severity {members} ({cov:.0f} % set); torque {est}, {cov:.0f} % interval "
                 f"{_fmt(lo, 1)} - {_fmt(hi, 1)} N m" + ("" if result.in_training_domain else "; OUTSIDE the training domain"),
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    tmp = png.with_name(png.name + ".part.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(png)
