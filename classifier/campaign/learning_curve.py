"""What a campaign's size buys: the calibration fitted again on parts of an identified campaign (6, 12, 24
labelled clamps; 4, 8, 16 repeat pairs) and each fit held against the rig's truth where a study knows it
(:mod:`.study`), else against the whole campaign's fit (the bundle's report: how far a smaller campaign would have
landed from what this one found, and how sure it would have been). Only the fits are repeated
(:func:`.calibrate.calibrate_rows`, seconds), not the identification, nor a model.

Per part:

* the law's error: per parameter, the RMS over the law's knots inside the labelled torques of (fitted mean -
  true mean) in units of the default world's scatter at that torque, the share of knots whose 90 % band holds
  the truth, and the law's own uncertainty there (RMS of its standard deviation, same unit);
* the scatter of f_n as a multiple of the default world's, with its interval (the truth's multiple beside it);
* the session drift the baseline's world would get (:func:`.rig_drift.pair_drift`: damping and friction sigmas);
* the false-alarm interval that n measured unchanged pairs, none flagged, leave (:func:`.false_alarm.clopper_pearson`).

Example
-------
>>> [len(s) for s in labelled_subsets([("t1-0", 1.0), ("t1-1", 1.0), ("t2-0", 2.0), ("t2-1", 2.0)], (2, 4))]
[2, 4]
"""
from __future__ import annotations

import numpy as np

from ..physics.rig_law import KNOTS, PARAMETERS
from .calibrate import calibrate_rows
from .false_alarm import clopper_pearson
from .rig_drift import pair_drift
from .scatter import first_sessions
from .shipped_world import scatter_sd

__all__ = ["labelled_subsets", "law_error", "learning_curve"]


def labelled_subsets(clamps: list[tuple[str, float]], sizes) -> list[set[str]]:
    """Per size, the clamp ids of a part of ``clamps`` (id, torque) with the same number of clamps at every
    torque (the first ones of each torque), so a part spans the campaign's torques."""
    by_torque: dict[float, list[str]] = {}
    for cid, t in clamps:
        by_torque.setdefault(t, []).append(cid)
    out = []
    for n in sizes:
        per = max(1, n // len(by_torque))
        out.append({c for ids in by_torque.values() for c in ids[:per]})
    return out


def law_error(fit, truth, torques) -> dict:
    """Per parameter: RMS of (fit - truth) / default scatter over the knots inside ``torques``' span, and the
    share of those knots whose 90 % band holds the truth."""
    t = KNOTS[(KNOTS >= min(torques) - 1e-9) & (KNOTS <= max(torques) + 1e-9)]
    out = {}
    for p in PARAMETERS:
        err = (fit.mean_scale(p, t) - truth.mean_scale(p, t)) / scatter_sd(p, t)
        held = np.abs(fit.mean_scale(p, t) - truth.mean_scale(p, t)) <= 1.645 * fit.sd_scale(p, t)
        out[p] = {"rms_in_scatter_sd": float(np.sqrt(np.mean(err ** 2))), "band_holds": float(np.mean(held)),
                  "sd_in_scatter_sd": float(np.sqrt(np.mean((fit.sd_scale(p, t) / scatter_sd(p, t)) ** 2)))}
    return out


def _figures(rows, truth) -> dict:
    cal = calibrate_rows(rows)
    labelled = first_sessions(rows)
    drift, _ = pair_drift(cal.repeatability, rows)
    f = cal.scatter["f_n"]
    pairs = len(rows) - len({r.clamp for r in rows})          # sessions beyond each clamp's first
    return {"labelled": len(labelled), "pairs": int(pairs),
            "law": law_error(cal.law, truth, [r.torque_nm for r in labelled]),
            "scatter_f_n": {"scale": f.scale, "interval": f.interval},
            "drift": {k: drift[k] for k in ("damping_sigma", "friction_sigma", "stiffness_sigma")},
            "false_alarm_interval_none_flagged": [round(v, 3) for v in clopper_pearson(0, max(int(pairs), 1))]
            if pairs else None}


def learning_curve(rows, truth=None, *, labelled_sizes=(6, 12, 24), pair_sizes=(4, 8, 16)) -> dict:
    """The fits on parts of the identified ``rows`` (module docstring): ``{"labelled": [...], "pairs": [...],
    "reference": "truth" | "campaign"}``; ``truth``: the rig's true law (anything with ``mean_scale``), else the
    whole campaign's fitted law is the reference.

    The labelled parts keep every repeat session of their clamps; the pair parts keep every labelled clamp's
    first session and add repeat sessions (every clamp's second session before any third one) until ``n`` pairs."""
    firsts = first_sessions(rows)
    out = {"labelled": [], "pairs": [], "reference": "truth" if truth is not None else "campaign"}
    truth = calibrate_rows(rows).law if truth is None else truth
    for ids in labelled_subsets([(r.clamp, r.torque_nm) for r in firsts], labelled_sizes):
        out["labelled"].append(_figures([r for r in rows if r.clamp in ids], truth))
    first_of = {r.clamp: r for r in firsts}
    rank = {}
    for i, r in enumerate(rows):          # the second sessions of every clamp first, then the third ones...
        rank[id(r)] = (sum(x.clamp == r.clamp for x in rows[:i]), i)
    repeats = sorted((r for r in rows if first_of.get(r.clamp) is not r and r.clamp in first_of),
                     key=lambda r: rank[id(r)])
    for n in pair_sizes:
        if n > len(repeats):
            continue
        out["pairs"].append(_figures(list(firsts) + repeats[:n], truth))
    return out
