"""``clamp predict FILE... [--model MODEL] [--json] [--plot PNG]``: how loose is this clamp?

The files are the recordings of one clamp (one sweep per file, two or more levels; one level is
allowed with a warning and fewer features) or processed curve tables. Each is turned into a
transmissibility curve by :mod:`classifier.rig`, the curves into features by
:mod:`classifier.features`, and the features into a severity, class probabilities and a torque
with its interval by the model; a feature vector outside the training domain is reported as such
and given no confident class.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path


def physics_estimate(curves, classifier_interval) -> dict:
    """The calibrated clamp law's best-fitting torque (FMU sweeps, :func:`classifier.identify.torque.fit_torque`)
    and whether it disagrees with the classifier beyond both intervals."""
    from .identify.torque import fit_torque

    fit = fit_torque(curves, method="fmu")
    lo, hi = (float(v) for v in fit.interval)
    c_lo, c_hi = classifier_interval
    disagree = c_lo is not None and c_hi is not None and (hi < c_lo or lo > c_hi)
    return {"torque_nm": round(fit.torque, 3), "interval_nm": [round(lo, 3), round(hi, 3)],
            "interval_level": 0.95, "severity": fit.severity, "rms_relative": round(fit.rms_relative, 5),
            "method": "law fitted by FMU sweeps", "disagrees_with_classifier": bool(disagree)}


def predict_files(paths, model_path=None, physics=True, **overrides) -> dict:
    """Predict one clamp from its rig files; returns a JSON-ready dict.

    Parameters
    ----------
    paths : rig recordings (CSV, TDMS, UFF 58, MAT) or curve tables of one clamp.
    model_path : a model file (default: :func:`classifier.default_model.default_model_path`).
    physics : also fit the calibrated clamp law's torque to the curves (two or more levels; a few s).
    overrides : reader options (``base_channel``, ``response_channel``, ``units``).

    Raises
    ------
    classifier.rig.errors.RigDataError for unreadable or unusable files;
    classifier.model.persistence.ModelFileError for a bad model file.
    """
    from .default_model import default_model_path
    from .features import compute_features, feature_set
    from .model.persistence import load_model
    from .rig.dispatch import load_curves

    curves = []
    for p in paths:
        curves.extend(load_curves(p, **overrides))
    model_file = Path(model_path) if model_path else default_model_path()
    model = load_model(model_file)
    features = compute_features(curves)
    fs = feature_set(curves)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):          # one sample: threads only add start-up cost
        p = model.predict(features)
    levels = sorted({round(c.level_g, 3) for c in curves})
    used = {n: features[n] for n in model.set_models[0].features if n in features}
    for s in model.set_models:
        if s.name == p.feature_set:
            used = {n: features[n] for n in s.features}
    result = {
        "files": [str(x) for x in paths],
        "curves": [{"source": c.source, "level_g": round(float(c.level_g), 4), "direction": c.direction,
                    "resonance_hz": round(c.peak()[0], 3), "peak_transmissibility": round(c.peak()[1], 3)}
                   for c in curves],
        "levels_g": levels,
        "single_level": len(levels) < 2,
        "severity": p.severity,
        "best_guess": p.best_guess,
        "probabilities": {k: round(v, 4) for k, v in p.probabilities.items()},
        "torque_nm": _r(p.torque_nm),
        "torque_interval_nm": [_r(p.torque_interval_nm[0]), _r(p.torque_interval_nm[1])],
        "interval_level": p.interval_level,
        "in_training_domain": not p.ood,
        "out_of_domain_reasons": list(p.reasons),
        "confident": p.confident,
        "feature_set": p.feature_set,
        "curves_support": fs.name,
        "features": {k: _r(v) for k, v in used.items()},
        "feature_units": {k: model.feature_units().get(k, "") for k in used},
        "model": str(model_file),
    }
    if physics and len(levels) >= 2:
        result["physics"] = physics_estimate(curves, result["torque_interval_nm"])
    return result


def _r(v, digits=4):
    v = float(v)
    return None if not math.isfinite(v) else round(v, digits)


def _text(result: dict) -> str:
    lines = ["clamp: " + ", ".join(f"{c['source']} ({c['level_g']:g} g, {c['direction']}: "
                                   f"{c['resonance_hz']:.2f} Hz, T {c['peak_transmissibility']:.2f})"
                                   for c in result["curves"])]
    probs = ", ".join(f"{k} {v:.2f}" for k, v in result["probabilities"].items())
    if result["severity"] is None:
        lines.append(f"severity: not given (outside the training domain; most probable {result['best_guess']})")
    else:
        conf = "" if result["confident"] else " (not confident)"
        lines.append(f"severity: {result['severity']}{conf}")
    lines.append(f"probabilities: {probs}")
    lo, hi = result["torque_interval_nm"]
    if result["torque_nm"] is not None:
        lines.append(f"torque: {result['torque_nm']:.2f} N m ({100 * result['interval_level']:.0f} % interval "
                     f"{lo:.2f} - {hi:.2f} N m)")
    ph = result.get("physics")
    if ph:
        lines.append(f"physics (clamp law fitted by FMU sweeps): {ph['torque_nm']:.2f} N m "
                     f"(95 % interval {ph['interval_nm'][0]:.2f} - {ph['interval_nm'][1]:.2f} N m), {ph['severity']}"
                     + ("; DISAGREES with the classifier beyond both intervals" if ph["disagrees_with_classifier"]
                        else "; consistent with the classifier"))
    lines.append("in training domain: " + ("yes" if result["in_training_domain"] else
                                           "no: " + "; ".join(result["out_of_domain_reasons"])))
    lines.append(f"features ({result['feature_set']}):")
    for k, v in result["features"].items():
        unit = result["feature_units"].get(k, "")
        lines.append(f"  {k:28s} {v if v is not None else float('nan'):>12.5g} {unit}")
    return "\n".join(lines)


def _training_curves(model_file: Path, torque: float, curves, n: int = 5):
    """Stored curves of the training assemblies nearest in torque, per measured (level, direction):
    {(level, direction): [(torque, frequency, transmissibility), ...]}; empty if the data are not here."""
    import json as _json

    import numpy as np
    import pyarrow.parquet as pq

    from .model.persistence import read_manifest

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
        grid = np.asarray(_json.loads(meta.get(b"clamp.frequency_grid_hz", b"[]")), float)
        if grid.size == 0:
            continue
        for c in curves:
            col = f"T_{c.direction}_{c.level_g:g}g"
            try:
                frame = pq.read_table(src, columns=["torque", "status", col]).to_pandas()
            except Exception:
                continue
            frame = frame[frame.status == "ok"]
            near = frame.iloc[np.argsort(np.abs(np.log(frame.torque.to_numpy() / torque)))[:n]]
            out[(c.level_g, c.direction)] = [(float(tq), grid, np.asarray(T, float))
                                             for tq, T in zip(near["torque"], near[col])]
        if out:
            return out
    return out


def _plot(result: dict, paths, png: Path, overrides) -> None:
    """The measured curves over the training data's curves for the nearest torques (or, when the
    training data are not at hand, the calibrated law's curves at the estimate and its interval ends)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .rig.dispatch import load_curves

    fig, ax = plt.subplots(figsize=(8, 5))
    curves = [c for p in paths for c in load_curves(p, **overrides)]
    torque = result["torque_nm"] if result["torque_nm"] is not None else 5.0
    torque = min(max(torque, 0.5), 12.0)
    training = _training_curves(Path(result["model"]), torque, curves)
    for i, c in enumerate(curves):
        color = f"C{i}"
        for j, (tq, f, T) in enumerate(training.get((c.level_g, c.direction), [])):
            ax.plot(f, T, "-", color=color, lw=0.6, alpha=0.5,
                    label=f"training, {c.level_g:g} g, nearest torques" if j == 0 else None)
        ax.plot(c.frequency, c.transmissibility, lw=2.2, color=color, label=f"measured {c.level_g:g} g ({c.source})")
    if not training:
        from .fmu import ClampPipe
        from .generate.protocol import SweepProtocol, run_sweep

        f_lo = min(float(c.frequency.min()) for c in curves)
        f_hi = max(float(c.frequency.max()) for c in curves)
        with ClampPipe(2) as fmu:
            for c in curves:
                ref, _, _ = run_sweep(fmu, {"spring": 3, "torque": torque}, c.level_g, c.direction,
                                      SweepProtocol(f_low=f_lo, f_high=f_hi, tolerance=3e-6))
                if ref is not None:
                    ax.plot(ref.frequency, ref.transmissibility, "--", lw=1,
                            label=f"clamp law at {torque:.1f} N m, {c.level_g:g} g (training data not found)")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("transmissibility (-)")
    est = "n/a" if result["torque_nm"] is None else f"{result['torque_nm']:.2f}"
    ax.set_title(f"severity {result['severity'] or 'not given'}, torque {est} N m")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    tmp = png.with_name(png.name + ".part.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(png)
