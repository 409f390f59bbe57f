"""The rig's baseline model: paired sessions of the rig's world (its fitted law and scatter, its measured session
drift, :mod:`.rig_drift`) generated through the FMU, the baseline-referenced model trained on them, and its change
threshold held against the campaign's own unchanged pairs (:mod:`.false_alarm`).

Two change detectors are trained (``loss``: the predicted preload loss from every change between the sessions;
``frequency``: from the resonance-frequency changes alone, blind to damping and friction drift) and the one that
detects more of the simulated pairs that lost over 30 % of their preload, out of fold at the stated false-alarm
rate, is kept: in a world whose drift is the rig's own, the detector that reads every change can be the better
one; in the default world, with its assumed drift, it was not.

The measured unchanged pairs are the campaign's re-measured clamps (first session against each later one) whose
torque lies in the model's installation range (the paired world installs at 7.5-12 N m, the tight class); each
is answered by :func:`classifier.predict_baseline.predict_with_baseline` as a user's pair would be.

Example
-------
>>> from classifier.campaign.calibrate import calibrate_rows
>>> cal = calibrate_rows([])
>>> text, drift, notes = rig_pairs_spec_text(cal, name="rig x", samples=500, seed=1)
>>> "law = \\"rig\\"" in text and f"damping_sigma = {drift['damping_sigma']:g}" in text
True
>>> notes[0].startswith("no repeat session")
True
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable

from ..generate.run import generate
from ..generate.spec import parse_spec
from ..generate.storage import parts_dir
from ..physics.rig_law import RigLaw
from .false_alarm import check_threshold
from .rig_drift import pair_drift
from .rig_model import rig_spec_text

__all__ = ["rig_pairs_spec_text", "train_rig_baseline", "measured_unchanged", "DETECTORS", "DETECT_LOSS"]

#: the change detectors trained for a rig (the better one is kept: module docstring)
DETECTORS = ("loss", "frequency")
#: the share of the preload whose loss the detectors are compared at (the issue's "losses over 30 %")
DETECT_LOSS = ">30%"


def rig_pairs_spec_text(cal, *, name: str, samples: int, seed: int) -> tuple[str, dict, list[str]]:
    """The paired spec of the rig's world, its drift sigmas and their notes (:func:`.rig_drift.pair_drift`)."""
    law: RigLaw = cal.law.rig_law(cal.scatter, name=f"rig law of {name}")
    drift, notes = pair_drift(cal.repeatability, cal.rows)
    return rig_spec_text(law, name=f"{name} pairs", samples=samples, seed=seed, pairs=drift), drift, notes


def measured_unchanged(cal, model, install_range_nm: tuple[float, float]) -> tuple[list[dict], list[str]]:
    """The campaign's re-measured clamps as unchanged pairs answered by ``model``: per pair the clamp, the
    sessions and the change statistic; and why a pair was left out (a torque outside ``install_range_nm``, the
    paired world's installation torques, N m)."""
    from ..errors import ClampError
    from ..predict_baseline import predict_with_baseline

    lo, hi = install_range_nm
    by_clamp: dict = {}
    for r in cal.rows:
        by_clamp.setdefault(r.clamp, []).append(r)
    pairs, skipped = [], []
    for clamp, sessions in by_clamp.items():
        first = sessions[0]
        for later in sessions[1:]:
            t = first.torque_nm
            if t is not None and not (lo - 1e-9 <= t <= hi + 1e-9):
                skipped.append(f"{clamp} ({first.session}/{later.session}): {t:g} N m, outside the installation "
                               f"range {lo:g}-{hi:g} N m")
                continue
            try:
                a = predict_with_baseline(list(first.files), list(later.files), model, installation_torque_nm=t)
            except ClampError as exc:
                skipped.append(f"{clamp} ({first.session}/{later.session}): {exc}")
                continue
            pairs.append({"clamp": clamp, "sessions": [first.session, later.session], "torque_nm": t,
                          "change_statistic": a["change_statistic"]})
    return pairs, skipped


def _choose(models: dict):
    """The detector whose out-of-fold detection of losses over 30 % is highest (ties: the first)."""
    def detected(m):
        return float(((m.cv_ or {}).get("detection_rate_by_loss") or {}).get(DETECT_LOSS) or 0.0)
    return max(models.items(), key=lambda kv: detected(kv[1]))


def train_rig_baseline(cal, spec_text: str, work: Path, model_path: Path, *, rig: dict | None = None,
                       workers: int | None = None, scheduler=None, log: Callable[[str], None] | None = None) -> dict:
    """Generate the rig's pairs from ``spec_text`` in ``work`` (resumed after an interruption), train a
    baseline model per detector, keep the better (module docstring), hold its threshold against the campaign's
    unchanged pairs and save it to ``model_path``. Returns a summary for the bundle's rig.json."""
    from threadpoolctl import threadpool_limits

    from ..model.baseline_data import load_pairs
    from ..model.baseline_file import save_baseline_model
    from ..model.train import train_baseline

    log = log or (lambda s: None)
    spec, data = work / "pairs_spec.toml", work / "pairs.parquet"
    if spec.exists() and spec.read_text(encoding="utf-8") != spec_text:   # another campaign's pairs: anew
        data.unlink(missing_ok=True)
        shutil.rmtree(parts_dir(data), ignore_errors=True)
    spec.write_text(spec_text, encoding="utf-8")
    resume = parts_dir(data).exists() or data.exists()
    summary = generate(spec, data, workers=workers, scheduler=scheduler, resume=resume, progress=False,
                       on_chunk=lambda i0, i1: log(f"generated pairs {i0}-{i1}"))
    pairs = load_pairs(data)
    models = {}
    for d in DETECTORS:
        with threadpool_limits(1):
            models[d] = train_baseline(pairs, detector=d, log=log)
    detector, model = _choose(models)
    torque = parse_spec(spec_text, str(spec)).torque
    measured, skipped = measured_unchanged(cal, model, (float(torque.low), float(torque.high)))
    check = check_threshold([p["change_statistic"] for p in measured], model.change_threshold_, model.false_alarm)
    model.change_threshold_ = float(check["threshold"])
    compared = {d: ((m.cv_ or {}).get("detection_rate_by_loss") or {}).get(DETECT_LOSS) for d, m in models.items()}
    info = {**model.info, "rig_calibration": {**(rig or {}), "false_alarm_check": check,
                                              "measured_unchanged": measured, "skipped": skipped,
                                              "detectors_compared": compared}}
    model.info = info
    save_baseline_model(model, model_path, info=info)
    log(f"baseline model ({detector} detector): {check['statement']}")
    return {"model": str(model_path), "detector": detector, "detectors_compared": compared,
            "dataset": {k: summary[k] for k in ("samples", "status_counts", "seconds")},
            "false_alarm_check": check, "measured_unchanged": measured, "skipped": skipped}
