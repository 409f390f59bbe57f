"""The rig's clamp law: the mean of each identified parameter against torque, fitted to the campaign's labelled
clamps as a departure from the shipped law and shrunk toward it where the campaign is thin.

Per parameter, in its fit scale (:mod:`.identified`)::

    y_i = shipped(tau_i) + d(tau_i) + u_i + e_i

d is the departure, piecewise linear in ln(tau) between the :data:`KNOTS` (constant beyond them), its values at
the knots with a Gaussian-process prior about 0: standard deviation ``a`` :data:`PRIOR_SD` (departures a rig may
plausibly show, ``a`` the amplitude the campaign's own data support: :func:`departure_amplitude`, empirical Bayes)
and correlation ``exp(-(ln t_k - ln t_l)^2 / (2 LENGTH^2))``, so that a departure the campaign sees at 2 and 5 N m
carries smoothly to 3 N m, and a torque range no labelled clamp covers stays near the shipped law with the prior's
width. Where the campaign does not refute the shipped law (:func:`departure_amplitude`), the law is the shipped one,
its band the uncertainty the campaign leaves about it.
u_i is the clamp's scatter at that torque (variance from :mod:`.scatter`: the rig's own where the campaign
estimates it, else the default world's), e_i the identification error. The
posterior mean and covariance of the knot values give the law and its uncertainty at every torque.

Example
-------
>>> law = fit_law([], {})                    # no labelled clamp: the shipped law, with the prior's uncertainty
>>> from classifier.campaign.shipped_world import law_value
>>> bool(abs(law.mean("f_n", 5.0) - law_value("f_n", 5.0)) < 1e-9), law.n_clamps
(True, 0)
>>> round(float(law.sd_scale("f_n", 5.0)), 3)
0.02
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..physics.rig_law import KNOTS, PARAMETERS, RigLaw, from_scale, hat_basis
from .identified import IdentifiedSession
from .random_effects import gls
from .scatter import ScatterFit, first_sessions, predictive_sd
from .shipped_world import law_scale, scatter_sd

__all__ = ["KNOTS", "LENGTH", "PRIOR_SD", "LawFit", "fit_law", "basis"]

#: correlation length of the prior in ln(torque) (0.8: a factor 2.2 in torque)
LENGTH = 0.8
#: prior standard deviation of the departure per parameter in its fit scale: f_n 2 % (~3 Hz; Tables 3-5 sit
#: within 1 Hz of the shipped law), zeta 30 % (another liner's damping), alpha 3e10 m^-2 s^-2 (the shipped
#: softening is 3.4e10 tight ... 7.6e10 loose), F_c 0.1 N (the shipped 0 ... 0.15 N).
PRIOR_SD = {"f_n": 0.02, "zeta": 0.3, "alpha": 3.0, "F_c": 0.1}


#: the departure's basis: hat functions in ln(torque) at the knots (:func:`classifier.physics.rig_law.hat_basis`)
basis = hat_basis


def prior_cov(name: str) -> np.ndarray:
    """The prior covariance of the departure's knot values for parameter ``name``."""
    d = np.log(KNOTS)[:, None] - np.log(KNOTS)[None, :]
    return PRIOR_SD[name] ** 2 * np.exp(-d ** 2 / (2 * LENGTH ** 2)) + 1e-12 * np.eye(len(KNOTS))


@dataclass
class LawFit:
    """The fitted law: per parameter the departure's knot values ``beta`` and their covariance ``cov``."""

    beta: dict
    cov: dict
    n_clamps: int
    torques: list = field(default_factory=list)
    amplitude: dict = field(default_factory=dict)     # per parameter, the departure prior's fitted amplitude
    refuted: dict = field(default_factory=dict)       # per parameter, whether the campaign refutes the shipped law

    def mean_scale(self, name: str, torque) -> np.ndarray:
        """The rig law's mean of ``name`` at ``torque`` in the fit scale."""
        return law_scale(name, torque) + (basis(np.ravel(torque)) @ self.beta[name]).reshape(np.shape(torque))

    def sd_scale(self, name: str, torque) -> np.ndarray:
        """Standard deviation of that mean (the law's own uncertainty, not the clamps' scatter)."""
        B = basis(np.ravel(torque))
        return np.sqrt(np.einsum("ij,jk,ik->i", B, self.cov[name], B)).reshape(np.shape(torque))

    def mean(self, name: str, torque):
        """The rig law's mean of ``name`` at ``torque`` (f_n Hz, zeta -, alpha m^-2 s^-2, F_c N)."""
        return from_scale(name, self.mean_scale(name, torque))

    def interval(self, name: str, torque, z: float = 1.645):
        """The law's interval at ``torque`` (default 90 %), in the parameter's unit."""
        m, s = self.mean_scale(name, torque), self.sd_scale(name, torque)
        return from_scale(name, m - z * s), from_scale(name, m + z * s)

    def world_scales(self, scatter: dict[str, ScatterFit]) -> dict[str, float]:
        """Per parameter, the scatter of the rig's world as a multiple of the default world's: the spread of a
        new clamp of the rig at a torque drawn from the training prior, given the campaign,
        ``sqrt(s_new^2 + mean(u^2))`` (``u = 0`` where the campaign does not refute the shipped law). ``s_new`` is
        the predictive spread of a new clamp about the law (:func:`.scatter.predictive_sd`: the estimate,
        inflated by its degrees of freedom; 1, the default world's, where the campaign could not estimate it or
        its interval holds 1: the shipped world stands unless the campaign refutes it); ``u`` the law's own
        uncertainty as a multiple of the default
        scatter (``sd_scale / scatter_sd``), averaged in square over the log-uniform torque range. A world drawn at
        the upper ends of the intervals instead (the campaign's first design) was wider than the rig: its sets
        covered 0.995 of a rig's new clamps at a stated 0.90, and on the default world it lost accuracy the shipped
        model has (``docs/rig-calibration-no-harm.md``)."""
        grid = np.geomspace(KNOTS[0], KNOTS[-1], 25)
        out = {}
        for p in PARAMETERS:
            fit = scatter.get(p)
            s_new = None if fit is None else predictive_sd(fit.scale, fit.interval, fit.df)
            if fit is not None and fit.interval is not None and fit.interval[0] <= 1.0 <= fit.interval[1]:
                s_new = 1.0           # the campaign does not refute the default world's scatter: it stands
            u2 = float(np.mean((self.sd_scale(p, grid) / scatter_sd(p, grid)) ** 2))
            if self.n_clamps and not self.refuted.get(p, True):
                u2 = 0.0              # the shipped law stands (not refuted): so does the shipped world's width
            out[p] = float(np.sqrt((1.0 if s_new is None else s_new) ** 2 + u2))
        return out

    def rig_law(self, scatter: dict[str, ScatterFit], name: str = "rig law", scales: dict | None = None) -> RigLaw:
        """The fitted law as a :class:`~classifier.physics.rig_law.RigLaw` for the generator: the posterior mean
        departures, with the scatter :meth:`world_scales` (or ``scales``: a cross-conformal fold keeps the full
        campaign's, :mod:`.cross_conformal`)."""
        scales = self.world_scales(scatter) if scales is None else dict(scales)
        return RigLaw({p: np.asarray(self.beta[p], float) for p in PARAMETERS}, scales, name)

    def as_dict(self) -> dict:
        return {"departure": "piecewise linear in ln(torque) between the knots, Gaussian-process prior",
                "knots_nm": KNOTS.tolist(), "length_ln_torque": LENGTH, "prior_sd": dict(PRIOR_SD),
                "n_clamps": self.n_clamps, "torques_nm": self.torques, "amplitude": dict(self.amplitude),
                "shipped_law_refuted": dict(self.refuted),
                "beta": {p: self.beta[p].tolist() for p in PARAMETERS},
                "cov": {p: self.cov[p].tolist() for p in PARAMETERS}}


#: twice the log-likelihood ratio (best amplitude against none) below which the campaign does not refute the shipped
#: law: 2.71, the 5 % point of the boundary test's half chi-square(1) (measured: 0-1.0 on a campaign of the default
#: world, 27-243 on the development, third and fourth study rigs)
DEPARTURE_LR = 2.71
#: largest departure amplitude the campaign may claim, as a multiple of :data:`PRIOR_SD`
AMPLITUDE_MAX = 3.0
_AMPLITUDES = np.linspace(0.0, AMPLITUDE_MAX, 61)


def departure_amplitude(y, B, var, name: str) -> tuple[float, bool]:
    """How far this rig's law departs from the shipped one, as the campaign's data say: the amplitude ``a`` of the
    departure's prior (its covariance ``a^2`` times :func:`prior_cov`), from the marginal likelihood of the
    residuals ``y`` (identified minus shipped, fit scale) with the basis ``B`` and the clamps' variances ``var``:
    ``sqrt(E[a^2])`` under a flat prior on ``a`` over 0 to :data:`AMPLITUDE_MAX` (hierarchical Bayes on a grid; the
    likelihood's maximum alone is often 0 and would leave the law no uncertainty), and whether the campaign
    refutes the shipped law: the likelihood ratio of the best amplitude against none reaches :data:`DEPARTURE_LR`.
    Where it does not, :func:`fit_law` keeps the shipped law (measured on the default world, a law let follow its
    24 clamps cost the rig model 0.17 N m of torque MAE against the same pipeline on the true world,
    ``docs/rig-calibration-no-harm.md``). Returns ``(amplitude, refuted)``."""
    K = B @ prior_cov(name) @ B.T
    ll = np.empty(len(_AMPLITUDES))
    for i, a in enumerate(_AMPLITUDES):
        V = a * a * K + np.diag(var)
        ll[i] = -0.5 * (np.linalg.slogdet(V)[1] + float(y @ np.linalg.solve(V, y)))
    w = np.exp(ll - ll.max())
    return float(np.sqrt(np.sum(w * _AMPLITUDES ** 2) / np.sum(w))), bool(2.0 * (ll.max() - ll[0]) >= DEPARTURE_LR)


def fit_law(rows: list[IdentifiedSession], scatter: dict[str, ScatterFit]) -> LawFit:
    """Fit the rig's law to the labelled clamps of ``rows`` (module docstring); ``scatter`` from
    :func:`.scatter.fit_scatter` (an entry without a scale uses the default world's scatter). The prior's amplitude
    is the campaign's own (:func:`departure_amplitude`); without labelled clamps the prior as stated."""
    use = first_sessions(rows)
    tau = np.array([r.torque_nm for r in use], float)
    beta, cov, amp, refuted = {}, {}, {}, {}
    for p in PARAMETERS:
        if not use:
            beta[p], cov[p], amp[p], refuted[p] = np.zeros(len(KNOTS)), prior_cov(p), 1.0, False
            continue
        fit = scatter.get(p)
        s = 1.0 if fit is None or fit.scale is None else max(fit.scale, 0.05)
        y = np.array([r.y(p) for r in use]) - law_scale(p, tau)
        var = np.array([r.y_se(p) for r in use]) ** 2 + (s * scatter_sd(p, tau)) ** 2
        B = basis(tau)
        amp[p], refuted[p] = departure_amplitude(y, B, var, p)
        beta[p], cov[p] = gls(y, B, var, prior_cov=amp[p] ** 2 * prior_cov(p) + 1e-12 * np.eye(len(KNOTS)))
        if not refuted[p]:       # the shipped law stands, with the uncertainty the campaign leaves about it
            beta[p] = np.zeros(len(KNOTS))
    return LawFit(beta, cov, len(use), sorted({float(t) for t in tau}), amp, refuted)
