"""Before and after on the campaign's own clamps, each left out: the shipped model, the rig's model and the rig's
ceiling on the labelled clamps of the campaign, every clamp judged by a model (and a law) that never saw its torque.

* **rig model**: the model of the clamp's cross-conformal fold (:mod:`.cross_conformal`: the law fitted without
  the fold's torques, the full campaign's scatter), at that fold model's own (simulated) levels;
* **shipped model**: the product's model (it never saw the campaign), at its levels;
* **ceiling**: Bayes on the clamp's identified parameters under the fold's fitted world (:func:`bayes_distribution`:
  the fold's law with its uncertainty, the campaign's scatter, the parameters' correlation across clamps, the
  clamp's own identification errors, the answer's prior). It knows the fitted world exactly, so no model trained
  on that world's recordings does better on average; it is the rig's own ceiling *as the campaign sees it*, not
  the truth's (a law the campaign got wrong is wrong for it too).

Figures (:func:`figures`): torque MAE (N m), loosened (< 7.5 N m) and 3-class balanced accuracy, and for the
models the coverage and size of their sets and intervals at their own levels; the rig model's MAE against the
shipped model's and the ceiling's with paired standard errors. With 24 clamps each figure is rough (a coverage of
0.9 has a standard error of 0.06), which the report says.

Example
-------
>>> import numpy as np
>>> d = TorqueDistribution(np.eye(14)[[3, 12]])
>>> f = figures(d, np.array([1.0, 9.0]))
>>> f["clamps"], round(f["torque_mae_nm"], 2), f["loosened_balanced_accuracy"]
(2, 0.33, 1.0)
"""
from __future__ import annotations

import numpy as np
from sklearn.metrics import balanced_accuracy_score

from ..model.predictive import TORQUE_EDGES_NM, TORQUE_RANGE_NM, TorqueDistribution
from ..severity import SEVERITY_THRESHOLDS_NM, severity_index
from .identified import PARAMETERS, IdentifiedSession
from .scatter import ScatterFit, first_sessions
from .shipped_world import scatter_sd

__all__ = ["bayes_distribution", "residual_correlation", "records", "pool", "summary", "figures", "set_model_for",
           "predict", "paired_mae", "FINE_CELLS"]

#: cells of the ceiling's torque grid (log-uniform over the law's range; 16 per torque bin and more)
FINE_CELLS = 280


def set_model_for(model, clamps: list[IdentifiedSession]):
    """The first feature set of ``model`` whose features every clamp of ``clamps`` has (None if none does)."""
    for sm in model.set_models:
        if all(all(np.isfinite(r.features.get(f, np.nan)) for f in sm.features) for r in clamps):
            return sm
    return None


def predict(set_model, clamps: list[IdentifiedSession]) -> TorqueDistribution:
    """The torque distributions of ``set_model`` for ``clamps`` (each has its features)."""
    X = np.array([[r.features[f] for f in set_model.features] for r in clamps], float)
    return set_model.distribution.predict_distribution(X)


def _scatter_scale(fit: ScatterFit | None) -> float:
    return 1.0 if fit is None or fit.scale is None else float(fit.scale)


def residual_correlation(rows: list[IdentifiedSession], scatter: dict[str, ScatterFit]) -> np.ndarray:
    """(4, 4) correlation of the labelled clamps' parameters across clamps of one torque (PARAMETERS order): the
    residuals about each torque's mean, scaled by their scatter; the identity when fewer than 6 residual degrees
    of freedom are left (a correlation of 4 parameters from fewer is noise)."""
    use = first_sessions(rows)
    torques = np.round([r.torque_nm for r in use], 6)
    groups = [np.flatnonzero(torques == t) for t in np.unique(torques)]
    df = len(use) - len(groups)
    if df < 6:
        return np.eye(len(PARAMETERS))
    res = np.zeros((len(use), len(PARAMETERS)))
    for j, p in enumerate(PARAMETERS):
        y = np.array([r.y(p) for r in use])
        s = _scatter_scale(scatter.get(p)) * scatter_sd(p, np.array([r.torque_nm for r in use]))
        for g in groups:
            res[g, j] = (y[g] - y[g].mean()) / np.maximum(s[g], 1e-300)
    c = res.T @ res / df
    d = np.sqrt(np.maximum(np.diag(c), 1e-300))
    corr = c / d[:, None] / d[None, :]
    np.fill_diagonal(corr, 1.0)
    return corr


def bayes_distribution(clamps: list[IdentifiedSession], law, scatter: dict[str, ScatterFit], prior,
                       corr: np.ndarray | None = None) -> TorqueDistribution:
    """The torque posterior of each clamp from its identified parameters under a fitted world (module docstring).

    Per torque t of a fine log grid over the law's range, the clamp's parameters in their fit scales are Gaussian:
    mean ``law.mean_scale(p, t)``, covariance ``S R S + diag(law.sd_scale(p, t)^2 + se_p^2)`` with ``S`` the
    campaign's scatter at t (``scale_p * scatter_sd(p, t)``), ``R`` = ``corr`` (:func:`residual_correlation`;
    default identity) and se the identification's standard errors; times ``prior``'s mass of the cell
    (:class:`.prior.TorquePrior`), summed into the 14 torque bins of the models' distributions.
    """
    corr = np.eye(len(PARAMETERS)) if corr is None else np.asarray(corr, float)
    edges = np.geomspace(*TORQUE_RANGE_NM, FINE_CELLS + 1)
    t = np.sqrt(edges[:-1] * edges[1:])
    mu = np.stack([law.mean_scale(p, t) for p in PARAMETERS], axis=1)                   # (cells, 4)
    s = np.stack([_scatter_scale(scatter.get(p)) * scatter_sd(p, t) for p in PARAMETERS], axis=1)
    u2 = np.stack([law.sd_scale(p, t) ** 2 for p in PARAMETERS], axis=1)
    log_prior = np.log(np.maximum(np.diff(prior.cdf(edges)), 1e-300))
    cell_bin = np.clip(np.searchsorted(TORQUE_EDGES_NM, t, side="right") - 1, 0, len(TORQUE_EDGES_NM) - 2)
    world = s[:, :, None] * corr[None] * s[:, None, :]                                 # (cells, 4, 4)
    world[:, range(4), range(4)] += u2
    out = np.zeros((len(clamps), len(TORQUE_EDGES_NM) - 1))
    for i, r in enumerate(clamps):
        y = np.array([r.y(p) for p in PARAMETERS])
        cov = world.copy()
        cov[:, range(4), range(4)] += np.array([r.y_se(p) for p in PARAMETERS]) ** 2
        resid = y[None, :] - mu
        sol = np.linalg.solve(cov, resid[..., None])[..., 0]
        logl = -0.5 * (np.einsum("ij,ij->i", resid, sol) + np.linalg.slogdet(cov)[1]) + log_prior
        w = np.exp(logl - logl.max())
        out[i] = np.bincount(cell_bin, weights=w, minlength=out.shape[1])
    return TorqueDistribution(out)


def records(dist: TorqueDistribution, torque, clamps=None, calibration=None) -> dict:
    """Per clamp, what the figures are made of: the true torque (N m), the median, whether P(< 7.5 N m) > 0.5,
    the most probable class; with ``calibration`` (a :class:`~classifier.model.predictive.PredictiveCalibration`)
    whether the interval and the set hold the truth and the set's size. ``clamps``: their ids (to pair them)."""
    torque = np.asarray(torque, float)
    rec = {"clamp": np.asarray([str(c) for c in clamps] if clamps is not None else [""] * len(torque)),
           "torque": torque, "median": dist.median(), "loosened": dist.cdf(SEVERITY_THRESHOLDS_NM[1]) > 0.5,
           "rank": np.argmax(dist.class_probabilities(), axis=1)}
    if calibration is not None:
        lo, hi = calibration.interval(dist)
        sets = calibration.sets(dist)
        rec.update(interval_hit=(lo <= torque) & (torque <= hi),
                   set_hit=sets[np.arange(len(torque)), severity_index(torque)], set_size=sets.sum(axis=1))
    return rec


def pool(parts: list[dict]) -> dict:
    """The records of several folds as one, ordered by clamp id (so that two models' records pair up)."""
    keys = set.intersection(*(set(p) for p in parts)) if parts else set()
    rec = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    order = np.argsort(rec["clamp"], kind="stable") if rec else []
    return {k: v[order] for k, v in rec.items()}


def summary(rec: dict) -> dict:
    """The figures of :func:`records` (module docstring); interval coverage over clamps inside the law's range."""
    torque = rec["torque"]
    err = np.abs(rec["median"] - torque)
    loose = torque < SEVERITY_THRESHOLDS_NM[1]
    out = {"clamps": int(len(torque)), "torque_mae_nm": float(np.mean(err)), "abs_errors_nm": err.tolist(),
           "loosened_balanced_accuracy": float(balanced_accuracy_score(loose, rec["loosened"]))
           if 0 < loose.sum() < len(torque) else None,
           "balanced_accuracy": float(balanced_accuracy_score(severity_index(torque), rec["rank"]))}
    if "set_hit" in rec:
        inside = (torque > TORQUE_RANGE_NM[0]) & (torque < TORQUE_RANGE_NM[1])
        out.update(interval_coverage=float(np.mean(rec["interval_hit"][inside])) if inside.any() else None,
                   set_coverage=float(np.mean(rec["set_hit"])), set_mean_size=float(np.mean(rec["set_size"])))
    return out


def figures(dist: TorqueDistribution, torque, calibration=None) -> dict:
    """The figures of distributions ``dist`` on clamps of true ``torque`` (N m); with ``calibration`` also its
    sets' and intervals' coverage and size (:func:`summary` of :func:`records`)."""
    return summary(records(dist, torque, calibration=calibration))


def paired_mae(a: dict, b: dict) -> dict:
    """``b``'s MAE minus ``a``'s on the same clamps, with the paired standard error of that difference."""
    d = np.asarray(b["abs_errors_nm"]) - np.asarray(a["abs_errors_nm"])
    se = float(np.std(d, ddof=1) / np.sqrt(len(d))) if len(d) > 1 else float("nan")
    return {"difference_nm": float(d.mean()), "se_nm": se}


def shipped_records(clamps: list[IdentifiedSession]) -> dict | None:
    """The shipped model's :func:`records` on ``clamps`` (at its own levels); None when it has no feature set
    whose features the clamps all have."""
    from ..model.persistence import load_model       # scikit-learn and skops: only when models are compared
    from ..resources import installed_model

    model = load_model(installed_model())
    sm = set_model_for(model, clamps)
    if sm is None:
        return None
    return records(predict(sm, clamps), [r.torque_nm for r in clamps], [r.clamp for r in clamps], sm.calibration)


def before_after(recs: dict[str, dict]) -> dict:
    """The summaries of each model's records on the same clamps (``{"rig model": ..., "ceiling": ...,
    "shipped model": ...}``, any present) and the rig model's MAE against the others' (paired)."""
    out = {"figures": {}, "paired": {}}
    names = [n for n in recs if recs[n] is not None]
    common = set.intersection(*(set(recs[n]["clamp"]) for n in names)) if names else set()
    for n in names:
        keep = np.isin(recs[n]["clamp"], sorted(common))
        out["figures"][n] = summary({k: v[keep] for k, v in recs[n].items()})
    rig = out["figures"].get("rig model")
    for other in ("shipped model", "ceiling"):
        if rig is not None and other in out["figures"]:
            out["paired"][f"rig model - {other}"] = paired_mae(out["figures"][other], rig)
    return out
