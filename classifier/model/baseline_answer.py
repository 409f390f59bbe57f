"""The baseline answer from one joint distribution of (installation torque, torque now).

The baseline model gives the torque now as one distribution ``D`` (:class:`~classifier.model.predictive.
TorqueDistribution`, conformally calibrated). The installation torque is either known (the torque-wrench
setting, ``--installation-torque``) or, unknown, assumed to follow the training pairs' installation law (e.g.
log-uniform 7.5-12 N m), independent of ``D`` given the pair. A clamp only loses preload, so the joint is
``D x installation`` restricted to ``torque now <= installation``, and the loss is ``installation - torque
now``. Everything the answer states comes from it:

* known installation torque ``t0``: ``D`` truncated to ``<= t0``. The torque interval is the calibrated one
  cut at ``t0`` (the true torque is never above it, so its coverage is kept), widened to hold the truncated
  median; the set is the calibrated ordinal range without the classes wholly above ``t0`` (never the true
  one), with the median's class; the class probabilities and P(loosened) are the truncated masses; the loss
  is ``t0 -`` the torque (median and interval), exactly;
* unknown: the torque now, set and P(loosened) are ``D``'s (the model learned them under that law); the
  loss median is the joint's, its interval the losses from any installation torque in the law's range
  to any torque in the interval (``max(0, low_install - high) .. high_install - low``), so it covers the
  loss whenever the torque interval covers the torque now.

The change detector is a separate statistic (calibrated on unchanged training pairs): :func:`change_note`
says in words when it and the loss interval seem to disagree and why they can.

Example
-------
>>> import numpy as np
>>> from classifier.model.predictive import PredictiveCalibration, TORQUE_EDGES_NM
>>> d = TorqueDistribution(np.diff(np.log(TORQUE_EDGES_NM))[None, :])     # "anything in 0.5-12 N m"
>>> cal = PredictiveCalibration.from_levels(0.9, 0.9, [0.9, 0.9, 0.9])
>>> a = joint_answer(d, cal, installation_nm=10.0)
>>> round(a["torque_now_nm"] + a["preload_loss_nm"], 6), a["torque_now_interval_nm"][1] <= 10.0
(10.0, True)
"""
from __future__ import annotations

import numpy as np

from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_index
from .predictive import TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution, ordinal_range
from ..errors import InvalidArgumentError

#: N m: a clamp is loosened when its torque now is below this (the tight class's lower edge)
LOOSENED_BELOW_NM = SEVERITY_THRESHOLDS_NM[1]
#: class edges (N m), SEVERITIES order: severe [0, 3), loose [3, 7.5), tight [7.5, inf)
_EDGES = (0.0,) + tuple(SEVERITY_THRESHOLDS_NM) + (np.inf,)


def _quantiles_of_law(law, n: int = 801) -> np.ndarray:
    """``n`` stratified quantiles (N m) of an installation law ``(distribution, low, high)``."""
    kind, lo, hi = law
    u = (np.arange(n) + 0.5) / n
    if kind == "log-uniform":
        return np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo)))
    return lo + u * (hi - lo)


def _class_masses(dist: TorqueDistribution, cap: float) -> np.ndarray:
    """(3,) the mass of each class band below ``cap`` (N m), one-row ``dist``."""
    f = [float(dist.cdf(min(e, cap))[0]) if np.isfinite(min(e, cap)) else 1.0 for e in _EDGES]
    return np.maximum(np.diff(f), 0.0)


def _known(dist: TorqueDistribution, cal: PredictiveCalibration, t0: float) -> dict:
    f0 = float(dist.cdf(t0)[0])
    lo, hi = (float(v[0]) for v in cal.interval(dist))
    mass = _class_masses(dist, t0)
    if f0 <= 1e-9:      # the model puts no torque at or below the installation torque
        med = float(min(t0, lo))
        proba = np.eye(3)[int(severity_index(med))]
    else:
        med = float(dist.quantile(0.5 * f0)[0])
        proba = mass / mass.sum()
    t_lo, t_hi = min(lo, med), max(min(hi, t0), med)
    reachable = np.array([_EDGES[k] < t0 for k in range(3)])
    raw = cal.sets(dist)[0] & reachable
    mclass = int(severity_index(med))
    sets = ordinal_range(raw[None, :], [mclass])[0]
    return {"torque_now_nm": med, "torque_now_interval_nm": [t_lo, t_hi], "probabilities": proba,
            "set": sets, "p_loosened": float(proba[0] + proba[1]),
            "preload_loss_nm": t0 - med, "preload_loss_interval_nm": [t0 - t_hi, t0 - t_lo],
            "mass_below_installation": f0}


def _assumed(dist: TorqueDistribution, cal: PredictiveCalibration, law) -> dict:
    lo, hi = (float(v[0]) for v in cal.interval(dist))
    med = float(dist.median()[0])
    proba = dist.class_probabilities()[0]
    sets = cal.sets(dist)[0]
    inst = _quantiles_of_law(law)
    u = (np.arange(801) + 0.5) / 801
    # one row's quantiles at many levels: the cdf is piecewise linear in ln(torque) (log-uniform bins)
    now = np.exp(np.interp(u, dist._cum[0], np.log(TORQUE_EDGES_NM)))
    loss = inst[:, None] - now[None, :]
    feasible = loss >= 0
    loss_med = float(np.median(loss[feasible])) if feasible.any() else 0.0
    loss_lo, loss_hi = max(0.0, law[1] - hi), max(0.0, law[2] - lo)
    loss_med = min(max(loss_med, loss_lo), loss_hi)
    return {"torque_now_nm": med, "torque_now_interval_nm": [lo, hi], "probabilities": proba, "set": sets,
            "p_loosened": float(dist.cdf(LOOSENED_BELOW_NM)[0]), "preload_loss_nm": loss_med,
            "preload_loss_interval_nm": [loss_lo, loss_hi],
            "mass_below_installation": float(feasible.mean())}


def joint_answer(dist: TorqueDistribution, cal: PredictiveCalibration, installation_nm: float | None = None,
                 law: tuple[str, float, float] | None = None) -> dict:
    """The answer for one pair (see the module docstring).

    Parameters
    ----------
    dist : the torque-now distribution of the pair (one row).
    cal : its conformal calibration (interval level, per-class set levels).
    installation_nm : the installation torque (N m), or None when unknown.
    law : the training pairs' installation law ``(distribution, low, high)`` (N m), used when
        ``installation_nm`` is None.

    Returns a dict: ``torque_now_nm``, ``torque_now_interval_nm``, ``probabilities`` (3,), ``set`` (3,
    booleans, a contiguous range), ``p_loosened``, ``preload_loss_nm``, ``preload_loss_interval_nm``,
    ``mass_below_installation`` (the share of the model's torque distribution a clamp could have, i.e. at or
    below the installation torque; near 0: the pair contradicts the installation torque), ``assumption``
    (words).
    """
    if installation_nm is not None:
        out = _known(dist, cal, float(installation_nm))
        out["assumption"] = (f"installation torque {float(installation_nm):g} N m (given): torque now = "
                             f"installation - loss; the model's torque distribution is cut at it (a clamp "
                             f"only loses preload)")
    elif law is not None:
        out = _assumed(dist, cal, law)
        out["assumption"] = (f"installation torque not given: assumed {law[0]} {law[1]:g}-{law[2]:g} N m (the "
                             f"training pairs' installation law); the loss interval spans every installation "
                             f"torque in that range, so it is wider than with --installation-torque")
    else:
        raise InvalidArgumentError("joint_answer needs the installation torque or the training's installation law")
    return out


def training_spec(model):
    """The spec of the model's training pairs (from its file's manifest), or None."""
    from ..generate.spec import parse_spec

    for src in (getattr(model, "info_", None) or {}).get("data", {}).get("sources", []):
        text = (src.get("metadata") or {}).get("spec") if isinstance(src, dict) else None
        if text:
            try:
                return parse_spec(text)
            except Exception:  # noqa: BLE001 - an unreadable spec: treated as unrecorded
                return None
    return None


def installation_law(model) -> tuple[str, float, float] | None:
    """The training pairs' installation-torque law ``(distribution, low, high)`` (N m): the spec the model
    file records, else the range the fitted model saw (``install_range_``), else None."""
    spec = training_spec(model)
    if spec is not None and spec.torque.distribution in ("uniform", "log-uniform"):
        return spec.torque.distribution, float(spec.torque.low), float(spec.torque.high)
    rng = getattr(model, "install_range_", None)
    return ("uniform", float(rng[0]), float(rng[1])) if rng is not None else None


def median_in_set(answer: dict) -> bool:
    """The median's class is in the set (an identity every answer satisfies)."""
    k = int(severity_index(answer["torque_now_nm"]))
    return bool(answer["set"][k])


def change_note(changed: bool, loss_interval, coverage: float, false_alarm: float,
                statistic_nm: float | None = None) -> str | None:
    """Why the change detector and the loss interval seem to disagree, or None when they do not.
    ``statistic_nm``: the detector's statistic when it is itself a loss estimate (N m)."""
    lo, hi = loss_interval
    notes = []
    if changed and lo <= 0.05:
        notes.append(f"the detector and the loss interval are two statements: the detector says the curves changed "
                     f"more than {100 * (1 - false_alarm):.0f} % of unchanged clamps' do; the {100 * coverage:.0f} % "
                     f"interval says how much preload that change may be, and a small loss cannot be excluded")
    if not changed and lo > 0.05:
        notes.append(f"the detector sees no change beyond the rig's repeatability, yet the {100 * coverage:.0f} % loss "
                     f"interval excludes 0: the torque-now distribution alone puts the clamp below its installation "
                     f"torque; treat the loss as unconfirmed")
    if statistic_nm is not None and not (lo - 1e-9 <= statistic_nm <= hi + 1e-9):
        notes.append(f"the detector's statistic ({statistic_nm:.1f} N m, a regression of the curves' changes on the "
                     f"loss) lies outside the loss interval, which comes from the torque-now distribution and the "
                     f"installation torque: the two estimates disagree, so the loss is uncertain beyond its interval")
    return "; ".join(notes) or None


__all__ = ["joint_answer", "change_note", "median_in_set", "installation_law", "training_spec", "SEVERITIES"]
