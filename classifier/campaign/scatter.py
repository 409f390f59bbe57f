"""The assembly scatter of a rig at a fixed torque, and the session repeatability of its clamps, from the
identified campaign (:mod:`.identified`), each with its interval.

**Scatter.** Clamps tightened to the same torque differ: per parameter, in its fit scale, the spread across
clamps of one torque beyond the identification's own error. Model: a mean per torque (free), a random clamp
effect of variance ``(s * sd_shipped(torque))^2`` and the identification error; s, the rig's scatter as a
multiple of the default world's (:func:`.shipped_world.scatter_sd`), is fitted by REML
(:func:`.random_effects.fit_random_effects`) with a profile-likelihood interval. One session per clamp is used (a
repeat session is not another assembly). A campaign with no torque of two or more clamps cannot estimate it, and
says so.

**Repeatability.** A clamp measured in two or more sessions, untouched between them: per parameter the
session-to-session standard deviation beyond the identification error (REML, a mean per clamp), and per
feature the same without identification error (then the exact chi-square interval).

Example
-------
>>> from classifier.campaign.identified import IdentifiedSession
>>> def row(c, s, t, f):
...     return IdentifiedSession(c, s, t, (), {"f_n": f, "zeta": .02, "alpha": -4e10, "F_c": .1},
...                              {"f_n": .01, "zeta": 1e-4, "alpha": 1e8, "F_c": 1e-3}, {"f_peak_1g_hz": f}, .01)
>>> rows = [row("a", "1", 5.0, 135.0), row("b", "1", 5.0, 137.0), row("a", "2", 5.0, 135.2)]
>>> fit_scatter(rows)["f_n"].df, fit_repeatability(rows)["parameters"]["f_n"].df
(1, 1)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .identified import PARAMETERS, IdentifiedSession
from .random_effects import RandomEffectsFit, fit_random_effects
from .shipped_world import scatter_sd

__all__ = ["ScatterFit", "fit_scatter", "fit_repeatability", "first_sessions", "predictive_sd", "LEVEL"]

#: coverage of every interval of the campaign
LEVEL = 0.9


@dataclass(frozen=True)
class ScatterFit:
    """The rig's scatter of one parameter: ``scale`` (multiple of the default world's; None if not estimable),
    its interval, the clamps and torques it rests on, and ``df`` (clamps beyond one per torque)."""

    parameter: str
    scale: float | None
    interval: tuple[float, float] | None
    df: int
    n_clamps: int
    n_torques: int

    def sd(self, torque) -> np.ndarray | None:
        """The rig's standard deviation across clamps at ``torque`` in the parameter's fit scale."""
        return None if self.scale is None else self.scale * scatter_sd(self.parameter, torque)


def predictive_sd(sd: float | None, interval: tuple[float, float] | None, df: int) -> float | None:
    """The standard deviation a NEW clamp (or session) is drawn with, given a spread estimated as ``sd`` from
    ``df`` degrees of freedom: ``sd * sqrt(df / (df - 2))``, the spread of the predictive (Student t) of a new
    draw, whose variance is the estimate's times ``df / (df - 2)`` (an estimate from few clamps is as likely too
    small as too large, and a world drawn too narrow is the confidently wrong one); with ``df <= 2`` that
    variance is infinite, so the upper end of the interval; None when nothing was estimated.

    >>> round(predictive_sd(0.3, (0.2, 0.5), 18), 4), predictive_sd(0.3, (0.2, 0.5), 2), predictive_sd(None, None, 0)
    (0.3182, 0.5, None)
    """
    if sd is None:
        return None
    if df > 2:
        return float(sd) * float(np.sqrt(df / (df - 2.0)))
    return float(interval[1]) if interval is not None else float(sd)


def first_sessions(rows: list[IdentifiedSession]) -> list[IdentifiedSession]:
    """One row per clamp (its first session in the manifest's order), labelled clamps only."""
    seen, out = set(), []
    for r in rows:
        if r.torque_nm is not None and r.clamp not in seen:
            seen.add(r.clamp)
            out.append(r)
    return out


def _one_hot(keys) -> np.ndarray:
    levels = sorted(set(keys))
    return np.array([[k == lv for lv in levels] for k in keys], float)


def fit_scatter(rows: list[IdentifiedSession], level: float = LEVEL) -> dict[str, ScatterFit]:
    """Per parameter, the rig's scatter at fixed torque (module docstring)."""
    use = first_sessions(rows)
    out = {}
    for p in PARAMETERS:
        if not use:
            out[p] = ScatterFit(p, None, None, 0, 0, 0)
            continue
        tau = np.array([r.torque_nm for r in use])
        y = np.array([r.y(p) for r in use])
        se = np.array([r.y_se(p) for r in use])
        fit = fit_random_effects(y, _one_hot(np.round(tau, 6)), se, scatter_sd(p, tau) ** 2, level=level)
        out[p] = ScatterFit(p, fit.s, fit.s_interval, fit.df, len(use), len(set(np.round(tau, 6))))
    return out


@dataclass(frozen=True)
class Repeatability:
    """Session-to-session standard deviation of one quantity (fit scale for parameters, the feature's unit for
    features), its interval, and ``df`` (sessions beyond one per clamp)."""

    name: str
    sd: float | None
    interval: tuple[float, float] | None
    df: int
    n_clamps: int


def _repeat(name: str, groups: list[list], value, se) -> Repeatability:
    rows = [(i, r) for i, g in enumerate(groups) for r in g if np.isfinite(value(r))]
    if not rows:
        return Repeatability(name, None, None, 0, 0)
    keys = [i for i, _ in rows]
    fit: RandomEffectsFit = fit_random_effects(np.array([value(r) for _, r in rows]), _one_hot(keys),
                                               np.array([se(r) for _, r in rows]), np.ones(len(rows)), level=LEVEL)
    return Repeatability(name, fit.s, fit.s_interval, fit.df, len(set(keys)))


def fit_repeatability(rows: list[IdentifiedSession]) -> dict:
    """Per parameter and per feature, the session repeatability from the clamps measured two or more times.

    Returns ``{"parameters": {name: Repeatability}, "features": {name: Repeatability}, "n_clamps": int}``.
    """
    by_clamp: dict[str, list[IdentifiedSession]] = {}
    for r in rows:
        by_clamp.setdefault(r.clamp, []).append(r)
    groups = [g for g in by_clamp.values() if len(g) >= 2]
    params = {p: _repeat(p, groups, lambda r, p=p: r.y(p), lambda r, p=p: r.y_se(p)) for p in PARAMETERS}
    names = sorted({k for g in groups for r in g for k in r.features})
    feats = {f: _repeat(f, groups, lambda r, f=f: r.features.get(f, np.nan), lambda r: 0.0) for f in names}
    return {"parameters": params, "features": feats, "n_clamps": len(groups)}
