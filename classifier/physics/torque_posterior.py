"""The posterior over a clamp's torque given its per-unit-mass parameters, under the generator's own model.

Generative model (the one of ``classifier.generate.sampling.draw_assembly``)::

    tau ~ prior on [tau_lo, tau_hi]          (default log-uniform 0.5-12 N m)
    K   = K_NUT exp(sigma_K z_K)              nut factor, lognormal
    X   = X_law(tau, K) exp(sigma_X(tau) z_X) for X in m, k, c, b, F_c (independent z's)

Under base excitation only per-unit-mass quantities are observable, so the observation is the log vector

    y = (log k/m, log c/m, log(-b/m), log F_c/m)      (k/m = omega_n^2 in s^-2, c/m in s^-1,
                                                       -b/m in m^-2 s^-2, F_c/m in m s^-2)

Given (tau, K), y is Gaussian: mean = the law's nominal values, covariance
``diag(sigma_k^2, sigma_c^2, sigma_b^2, sigma_Fc^2) + sigma_m^2 * ones`` (the mass scatter is shared),
plus the observation's own measurement covariance R (log space) when the parameters come from an
identification. Any subset of the four may be observed.

The posterior over tau integrates K out on a grid: log tau in cells of width h_t over the prior's range, and
for each cell the log of the *effective torque* tau_eff = tau K_NUT / K (the remaining preload P expressed as
the torque that gives it at the nominal nut factor, P = tau / (K D) = tau_eff / (K_NUT D)) on a finer grid of
step h_P covering +-z_max sigma_K. The law is evaluated at every (tau, K) pair of that grid (no assumption
that it depends on the preload only). The likelihood is exact Gaussian algebra on the grid; the grid steps are
chosen from the smallest standard deviation and the largest slope of the law (resolution ~1/3 of a standard
deviation, h_P <= 0.02).

Two labels: ``"torque"`` (installation torque, the default; support = the prior's range) and ``"preload"``
(remaining preload expressed as the torque at the nominal nut factor; support = the prior's range widened by
z_max sigma_K either side).

Law misfit: the statistic is the smallest augmented Mahalanobis distance squared over the grid,
``min over (tau, K) of (y - mu)^T Sigma^-1 (y - mu) + z_K^2``; its p-value is calibrated by simulating
observations from the same model (same subset, same R), :meth:`TorquePosterior.misfit_pvalue`.

Example
-------
>>> tp = TorquePosterior()
>>> from classifier.physics.clamp_law import clamp_parameters
>>> p = clamp_parameters(10.0)
>>> r = tp.posterior(observation(p.m, p.k, p.c, p.b, p.F_c))
>>> bool(r.class_probabilities()[0, 2] > 0.3), bool(0.5 <= r.interval(0.9)[0, 0] < r.median()[0] <= 12.0)
(True, True)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import ModuleType

import numpy as np
from scipy.special import logsumexp

from ..severity import SEVERITY_THRESHOLDS_NM
from . import clamp_law
from ..errors import InvalidArgumentError, UnusableDataError

__all__ = ["OBSERVABLES", "LABELS", "TorquePosterior", "PosteriorResult", "observation", "severity_thresholds",
           "observation_from_modal"]

#: The observed per-unit-mass quantities, in the order of the observation vector.
OBSERVABLES = ("k", "c", "b", "F_c")
#: Scattered quantities of the generator that enter the observation (m is shared by all four).
SCATTERED = ("nut_factor", "k", "c", "b", "F_c", "m")
#: label -> what the posterior is over.
LABELS = {"torque": "installation torque",
          "preload": "remaining preload expressed as the torque at the nominal nut factor"}
_VAR_FLOOR = 1e-6       # (log-space) variance floor: sd 0.001 when every scatter of a component is zero
_H_MAX, _H_MIN = 0.02, 0.001


def severity_thresholds() -> tuple[float, float]:
    """The class boundaries in N m, severe < t0 <= loose < t1 <= tight (``classifier.model.dataset``)."""
    return tuple(float(t) for t in SEVERITY_THRESHOLDS_NM)


def observation(m, k, c, b, F_c) -> np.ndarray:
    """Log per-unit-mass observation y (n, 4) of parameters m (kg), k (N/m), c (N s/m), b (N/m^3, < 0),
    F_c (N); NaN where a value cannot be logged (b >= 0, F_c <= 0, k or c <= 0)."""
    m, k, c, b, F_c = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (m, k, c, b, F_c))
    with np.errstate(divide="ignore", invalid="ignore"):
        cols = [k / m, c / m, -b / m, F_c / m]
        y = np.column_stack([np.where(v > 0, np.log(np.where(v > 0, v, 1.0)), np.nan) for v in cols])
    return y


def observation_from_modal(theta, cov, mass: float, max_relative_se: float = 0.3):
    """Observation from an identification's theta = (f_n Hz, zeta, alpha = b/m 1/(m^2 s^2), F_c N), its 4x4
    covariance and the fixed mass (kg).

    Returns (y (4,), R (4, 4) log-space measurement covariance by the delta method, mask (4,) bool, notes).
    A quantity is left out (mask False) when it cannot be logged (alpha >= 0, F_c <= 0) or its relative
    standard error exceeds ``max_relative_se`` (the lognormal approximation would not hold); notes say why.
    """
    f_n, zeta, alpha, F_c = (float(v) for v in theta)
    cov = np.asarray(cov, dtype=float)
    w = 2.0 * math.pi * f_n
    values = np.array([w * w, 2.0 * zeta * w, -alpha, F_c / mass])
    # d y / d theta for y = (log w^2, log 2 zeta w, log(-alpha), log(F_c / m))
    J = np.zeros((4, 4))
    J[0, 0] = 2.0 / f_n
    J[1, 0], J[1, 1] = 1.0 / f_n, 1.0 / zeta if zeta > 0 else np.inf
    J[2, 2] = 1.0 / alpha if alpha != 0 else np.inf
    J[3, 3] = 1.0 / F_c if F_c != 0 else np.inf
    sd_theta = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    rel = np.abs(np.array([2 * sd_theta[0] / f_n, np.hypot(sd_theta[1] / zeta if zeta > 0 else np.inf,
                                                           sd_theta[0] / f_n),
                           sd_theta[2] / abs(alpha) if alpha != 0 else np.inf,
                           sd_theta[3] / abs(F_c) if F_c != 0 else np.inf]))
    mask = (values > 0) & np.isfinite(values) & (rel <= max_relative_se)
    notes = []
    for i, name in enumerate(("omega_n^2 = k/m", "c/m", "-b/m", "F_c/m")):
        if not mask[i]:
            why = ("its sign is outside the law (the law softens, b < 0, and rubs, F_c > 0)" if not values[i] > 0
                   else f"its relative standard error {rel[i]:.2f} exceeds {max_relative_se}")
            notes.append(f"{name} left out of the torque posterior: {why}")
    Jm = np.where(np.isfinite(J), J, 0.0)
    R = Jm @ cov @ Jm.T
    y = np.where(mask, np.log(np.where(values > 0, values, 1.0)), np.nan)
    return y, R, mask, notes


def _nominal_nut_factor(law) -> float | None:
    """The law's nominal nut factor ``K_NUT`` (the default of its ``clamp_parameters(..., nut_factor=)``), or
    None when the law has no nut factor."""
    k = getattr(law, "K_NUT", None)
    return None if k is None else float(k)


@dataclass
class PosteriorResult:
    """Posterior over the label quantity (N m) for n observations, piecewise constant in log tau.

    edges_nm : (n_cells + 1,) cell edges, N m. prob : (n, n_cells) cell probabilities (rows sum to 1).
    misfit : (n,) the law-misfit statistic (augmented Mahalanobis distance squared at the best grid point).
    label : ``"torque"`` or ``"preload"``; quantity : its description.
    """

    edges_nm: np.ndarray
    prob: np.ndarray
    misfit: np.ndarray
    label: str
    thresholds: tuple
    quantity: str = ""
    _cdf_edges: np.ndarray = field(default=None, repr=False)

    def __post_init__(self):
        c = np.cumsum(self.prob, axis=1)
        self._cdf_edges = np.concatenate([np.zeros((c.shape[0], 1)), c / c[:, -1:]], axis=1)

    @property
    def support(self) -> tuple[float, float]:
        """(low, high) N m: the quantity's support on the grid."""
        return float(self.edges_nm[0]), float(self.edges_nm[-1])

    def cdf(self, torque) -> np.ndarray:
        """P(quantity < torque) for every observation (n,); torque in N m (scalar; 0 below, 1 above the
        support)."""
        le = np.log(self.edges_nm)
        x = math.log(float(torque))
        if x <= le[0]:
            return np.zeros(self.prob.shape[0])
        if x >= le[-1]:
            return np.ones(self.prob.shape[0])
        j = int(np.searchsorted(le, x, side="right"))
        t = (x - le[j - 1]) / (le[j] - le[j - 1])
        return self._cdf_edges[:, j - 1] + t * (self._cdf_edges[:, j] - self._cdf_edges[:, j - 1])

    def class_probabilities(self) -> np.ndarray:
        """(n, 3) probabilities of severe < t0 <= loose < t1 <= tight."""
        lo, hi = self.cdf(self.thresholds[0]), self.cdf(self.thresholds[1])
        return np.column_stack([lo, hi - lo, 1.0 - hi])

    def quantile(self, q) -> np.ndarray:
        """(n,) the q-quantile, N m (inside the support; linear in log within a cell)."""
        le = np.log(self.edges_nm)
        C = self._cdf_edges
        j = np.clip((C < q).sum(axis=1), 1, C.shape[1] - 1)
        rows = np.arange(C.shape[0])
        c0, c1 = C[rows, j - 1], C[rows, j]
        t = np.clip(np.where(c1 > c0, (q - c0) / np.where(c1 > c0, c1 - c0, 1.0), 0.0), 0.0, 1.0)
        return np.exp(le[j - 1] + t * (le[j] - le[j - 1]))

    def median(self) -> np.ndarray:
        """(n,) posterior median, N m."""
        return self.quantile(0.5)

    def interval(self, level: float = 0.9) -> np.ndarray:
        """(n, 2) equal-tailed interval at ``level``, N m (inside the support)."""
        a = 0.5 * (1.0 - float(level))
        return np.column_stack([self.quantile(a), self.quantile(1.0 - a)])

    def mean_log(self) -> np.ndarray:
        """(n,) posterior mean of log(quantity / 1 N m)."""
        c = np.log(np.sqrt(self.edges_nm[:-1] * self.edges_nm[1:]))
        return self.prob @ c / self.prob.sum(axis=1)


class TorquePosterior:
    """Posterior over torque (or remaining preload) given per-unit-mass clamp parameters (module doc).

    Parameters
    ----------
    law : a clamp-law module (default ``classifier.physics.clamp_law``) with ``clamp_parameters(torque,
        nut_factor=)``, ``scatter_parameters(torque)`` and its nominal nut factor ``K_NUT`` (-; a law without
        ``K_NUT`` has no nut-factor scatter); another law with the same names works.
    torque_range : (low, high) N m of the prior (default (0.5, 12)).
    prior : ``"log-uniform"`` (default) or ``"uniform"`` on ``torque_range``.
    scatter_scale : multiplies every law sigma (the spec's ``[scatter] scale``).
    scales : per-quantity multipliers on top, e.g. ``{"F_c": 0.5, "nut_factor": 2}`` (keys of SCATTERED).
    sigmas : absolute lognormal sigmas replacing the law's (not multiplied by ``scatter_scale``, like a
        number in a spec's ``[scatter]``; still multiplied by ``scales``).
    nut_sigma : absolute sigma of the nut factor (same as ``sigmas={"nut_factor": ...}``).
    label : ``"torque"`` or ``"preload"`` (see :data:`LABELS`).
    z_max : the nut factor is integrated over +-z_max sigma_K.
    law_discrepancy : extra log-space sigma per observed quantity (dict keyed by OBSERVABLES, or one float for
        all), added to the covariance at every torque: the law's own calibration uncertainty (it was fitted to
        three torques), for data not made by this law. Default 0 (the generator's model exactly). Not part of
        :meth:`draw`.
    """

    def __init__(self, law: ModuleType | None = None, torque_range=(0.5, 12.0), prior: str = "log-uniform",
                 scatter_scale: float = 1.0, scales: dict | None = None, sigmas: dict | None = None,
                 nut_sigma: float | None = None, label: str = "torque", z_max: float = 4.0,
                 law_discrepancy: dict | float | None = None):
        self.law = law if law is not None else clamp_law
        lo, hi = (float(v) for v in torque_range)
        if not (0.0 < lo < hi and math.isfinite(hi)):
            raise InvalidArgumentError(f"torque_range must be 0 < low < high N m, got {torque_range!r}")
        if prior not in ("log-uniform", "uniform"):
            raise InvalidArgumentError(f"prior must be 'log-uniform' or 'uniform', not {prior!r}")
        if label not in LABELS:
            raise InvalidArgumentError(f"label must be one of {', '.join(LABELS)}, not {label!r}")
        if not (math.isfinite(scatter_scale) and scatter_scale >= 0):
            raise InvalidArgumentError(f"scatter_scale must be >= 0, got {scatter_scale!r}")
        self.scales = {n: 1.0 for n in SCATTERED}
        for n, v in (scales or {}).items():
            if n not in self.scales or not (math.isfinite(float(v)) and float(v) >= 0):
                raise InvalidArgumentError(f"scales: {n!r}={v!r}: expected a key of {SCATTERED} and a factor >= 0")
            self.scales[n] = float(v)
        self.sigmas = dict(sigmas or {})
        if nut_sigma is not None:
            self.sigmas["nut_factor"] = float(nut_sigma)
        for n, v in self.sigmas.items():
            if n not in self.scales or not (math.isfinite(float(v)) and float(v) >= 0):
                raise InvalidArgumentError(f"sigmas: {n!r}={v!r}: expected a key of {SCATTERED} and a sigma >= 0")
        self.torque_range, self.prior, self.scatter_scale, self.label = (lo, hi), prior, float(scatter_scale), label
        self.thresholds = severity_thresholds()
        self.k_nominal = _nominal_nut_factor(self.law)
        self.z_max = float(z_max)
        if law_discrepancy is None or isinstance(law_discrepancy, (int, float)):
            disc = {n: float(law_discrepancy or 0.0) for n in OBSERVABLES}
        else:
            disc = {n: float(law_discrepancy.get(n, 0.0)) for n in OBSERVABLES}
            extra = set(law_discrepancy) - set(OBSERVABLES)
            if extra:
                raise InvalidArgumentError(f"law_discrepancy: unknown quantity {sorted(extra)[0]!r}; expected {OBSERVABLES}")
        if not all(math.isfinite(v) and v >= 0 for v in disc.values()):
            raise InvalidArgumentError(f"law_discrepancy must be sigmas >= 0, got {law_discrepancy!r}")
        self.law_discrepancy = np.array([disc[n] for n in OBSERVABLES])
        self._null: dict = {}
        self._build_grid()

    # ---------------------------------------------------------------------------------------- scatter
    def sigma(self, name: str, torque) -> np.ndarray:
        """Lognormal sigma of ``name`` (a key of SCATTERED) at ``torque`` (N m, array)."""
        tau = np.asarray(torque, dtype=float)
        if name == "nut_factor" and self.k_nominal is None:
            return np.zeros_like(tau)
        if name in self.sigmas:
            s = float(self.sigmas[name]) * np.ones_like(tau)
        else:
            law_s = self.law.scatter_parameters(tau)
            s = np.asarray(getattr(law_s, name, 0.0 * tau), dtype=float) * self.scatter_scale
        return s * self.scales[name] * np.ones_like(tau)

    def _law_mean(self, torque, nut):
        """(…, 4) log per-unit-mass nominal values at torque (N m) and nut factor (arrays, broadcast)."""
        if self.k_nominal is None:
            p = self.law.clamp_parameters(torque)
        else:
            p = self.law.clamp_parameters(torque, nut_factor=nut)
        m = np.asarray(p.m, dtype=float)
        vals = [np.asarray(p.k) / m, np.asarray(p.c) / m, -np.asarray(p.b) / m, np.asarray(p.F_c) / m]
        for name, v in zip(OBSERVABLES, vals):
            if not np.all(v > 0):
                raise InvalidArgumentError(f"law {getattr(self.law, '__name__', self.law)!r}: {name} gives non-positive "
                                 f"per-unit-mass values (b must be < 0, k, c, F_c > 0) on the torque grid")
        return np.log(np.stack(np.broadcast_arrays(*vals), axis=-1))

    # ---------------------------------------------------------------------------------------- grid
    def _build_grid(self):
        lo, hi = self.torque_range
        u_lo, u_hi = math.log(lo), math.log(hi)
        L = u_hi - u_lo
        probe = np.exp(np.linspace(u_lo, u_hi, 161))
        s_k = self.sigma("nut_factor", probe)
        sk_max, sk_min = float(np.max(s_k)), float(np.min(s_k))
        # resolution: the smallest sd of a component against the law's largest slope in log tau_eff
        wide = np.exp(np.linspace(u_lo - self.z_max * sk_max - 0.1, u_hi + self.z_max * sk_max + 0.1, 801))
        k0 = self.k_nominal
        mu = self._law_mean(wide, k0)
        slope = np.max(np.abs(np.gradient(mu, np.log(wide), axis=0)), axis=0)
        sm = self.sigma("m", probe) ** 2
        sd_min = np.array([np.sqrt(np.min(self.sigma(n, probe) ** 2 + sm + _VAR_FLOOR + self.law_discrepancy[i] ** 2))
                           for i, n in enumerate(OBSERVABLES)])
        h_p = float(np.clip(np.min(sd_min / np.maximum(slope, 1e-12)) / 3.0, _H_MIN, _H_MAX))
        h_t_target = min(_H_MAX, sk_min / 3.0) if sk_min > 0 else h_p
        mult = max(1, int(round(h_t_target / h_p)))
        n_t = max(8, int(math.ceil(L / (mult * h_p))))
        h_t = L / n_t
        h_p = h_t / mult
        J = int(math.ceil(self.z_max * sk_max / h_p)) if sk_max > 0 else 0
        u_t = u_lo + (np.arange(n_t) + 0.5) * h_t
        v = u_lo + 0.5 * h_t + (np.arange((n_t - 1) * mult + 2 * J + 1) - J) * h_p
        off = (np.arange(2 * J + 1) - J) * h_p              # v - u within a window
        self._u_t, self._v, self._off, self._mult, self._J = u_t, v, off, mult, J
        self.h_t, self.h_p = h_t, h_p
        tau = np.exp(u_t)
        # nut-factor kernel: K = K0 exp(u - v), z = (u - v) / sigma_K
        sig_k = self.sigma("nut_factor", tau)[:, None]
        if J == 0:
            logw = np.zeros((n_t, 1))
            z = np.zeros((n_t, 1))
        else:
            z = -off[None, :] / np.where(sig_k > 0, sig_k, np.inf)
            logw = -0.5 * z * z
            logw -= logsumexp(logw, axis=1, keepdims=True)
        edges_t = np.exp(u_lo + np.arange(n_t + 1) * h_t)
        if self.prior == "log-uniform":
            logp = np.full(n_t, -math.log(n_t))
        else:
            width = np.diff(edges_t)
            logp = np.log(width / width.sum())
        self._logprior_w = logp[:, None] + logw             # (n_t, W) joint prior weight of (tau, K) cells
        self._z2 = z * z
        nut = (k0 * np.exp(-off))[None, :] * np.ones((n_t, 1)) if k0 is not None else None
        # K = K0 tau / tau_eff = K0 exp(u - v) = K0 exp(-off)
        self._mu = self._law_mean(tau[:, None] * np.ones((1, 2 * J + 1)), nut if nut is not None else None)
        self._sd = {n: self.sigma(n, tau) for n in SCATTERED}
        self._edges_t = edges_t
        self._edges_v = np.exp(np.concatenate([v - 0.5 * h_p, v[-1:] + 0.5 * h_p]))
        # prior over the label grid
        self._prior_label = self._to_label(np.exp(self._logprior_w)[None])[0]

    @property
    def edges_nm(self) -> np.ndarray:
        """Cell edges (N m) of the label quantity's grid."""
        return self._edges_t if self.label == "torque" else self._edges_v

    def _to_label(self, joint: np.ndarray) -> np.ndarray:
        """(n, n_t, W) joint cell probabilities -> (n, cells of the label grid)."""
        if self.label == "torque":
            return joint.sum(axis=2)
        n, n_t, W = joint.shape
        out = np.zeros((n, self._v.size))
        for i in range(n_t):
            out[:, i * self._mult: i * self._mult + W] += joint[:, i, :]
        return out

    def prior_cdf(self, torque) -> float:
        """Prior P(label quantity < torque), torque in N m."""
        c = np.concatenate([[0.0], np.cumsum(self._prior_label)])
        return float(np.interp(math.log(float(torque)), np.log(self.edges_nm), c / c[-1]))

    def prior_class_probabilities(self) -> np.ndarray:
        """(3,) prior probabilities of severe, loose, tight."""
        a, b = self.prior_cdf(self.thresholds[0]), self.prior_cdf(self.thresholds[1])
        return np.array([a, b - a, 1.0 - b])

    # ---------------------------------------------------------------------------------------- posterior
    def _precisions(self, cov, mask):
        """Per tau cell: inverse covariance (n_t, d, d) and log det (n_t,) of the observed components."""
        idx = np.flatnonzero(mask)
        sd2 = np.stack([self._sd[n] ** 2 for n in OBSERVABLES], axis=1)[:, idx]       # (n_t, d)
        sd2 = sd2 + self.law_discrepancy[idx][None] ** 2
        S = np.einsum("ti,ij->tij", sd2 + _VAR_FLOOR, np.eye(idx.size)) + self._sd["m"][:, None, None] ** 2
        if cov is not None:
            S = S + np.asarray(cov, dtype=float)[np.ix_(idx, idx)][None]
        A = np.linalg.inv(S)
        logdet = np.linalg.slogdet(S)[1]
        return A, logdet, idx

    def _evaluate(self, y, cov, mask, misfit: bool = True, chunk_elems: int = 4_000_000):
        """Label-grid probabilities (n, cells) and misfit statistics (n,) (NaN unless ``misfit``) for
        observations y (n, 4) sharing cov and mask.

        With a = y - ref and M = mu - ref (ref centres the numbers), the log joint of cell (t, w) is
        a^T A_t M_tw - a^T A_t a / 2 + [- M^T A_t M / 2 - log det / 2 + log prior weight]: one matrix
        product, then exp; q = (a - M)^T A_t (a - M) for the misfit statistic."""
        A, logdet, idx = self._precisions(cov, mask)
        ref = self._mu[self._mu.shape[0] // 2, self._J, idx]
        mu = self._mu[:, :, idx] - ref                               # (n_t, W, d)
        B = np.einsum("tab,twb->twa", A, mu)                         # (n_t, W, d)
        c3 = np.einsum("twa,twa->tw", mu, B)
        n_t, W, d = mu.shape
        G = (self._logprior_w - 0.5 * c3 - 0.5 * logdet[:, None]).astype(np.float32)
        H = (-0.5 * (c3 + self._z2)).astype(np.float32)
        Bt = B.reshape(n_t * W, d).T.astype(np.float32)
        yo = y[:, idx] - ref
        step = max(1, chunk_elems // (n_t * W))
        probs, stats = [], []
        for s in range(0, yo.shape[0], step):
            yy = yo[s:s + step]
            half_c1 = (0.5 * np.einsum("oa,tab,ob->ot", yy, A, yy)).astype(np.float32)[:, :, None]
            M = (yy.astype(np.float32) @ Bt).reshape(-1, n_t, W)
            M -= half_c1
            if misfit:
                stats.append(-2.0 * np.max(M + H[None], axis=(1, 2)).astype(float))
            M += G[None]
            M -= M.max(axis=(1, 2), keepdims=True)
            np.exp(M, out=M)
            lab = self._to_label(M).astype(float)
            probs.append(lab / lab.sum(axis=1, keepdims=True))
        stat = np.concatenate(stats) if misfit else np.full(yo.shape[0], np.nan)
        return np.concatenate(probs), stat

    def posterior(self, y, cov=None, mask=None, misfit: bool = True) -> PosteriorResult:
        """Posterior of the label quantity for observations ``y`` ((4,) or (n, 4), log per unit mass, order
        :data:`OBSERVABLES`; NaN = not observed).

        cov : None, or a (4, 4) log-space measurement covariance shared by all rows, or (n, 4, 4) per row.
        mask : (4,) or (n, 4) bool of the observed components (default: the finite entries of y).
        misfit : also compute the law-misfit statistic (else NaN; a little faster).
        """
        y = np.atleast_2d(np.asarray(y, dtype=float))
        if y.shape[1] != 4:
            raise ValueError(f"y must have 4 columns {OBSERVABLES}, got shape {y.shape}")
        m = np.isfinite(y) if mask is None else np.broadcast_to(np.asarray(mask, bool), y.shape) & np.isfinite(y)
        if not m.any(axis=1).all():
            bad = int(np.flatnonzero(~m.any(axis=1))[0])
            raise UnusableDataError(f"observation {bad}: no finite component among {OBSERVABLES}")
        per_row = cov is not None and np.asarray(cov).ndim == 3
        prob = np.empty((y.shape[0], self.edges_nm.size - 1))
        stat = np.empty(y.shape[0])
        if per_row:
            covs = np.asarray(cov, dtype=float)
            for i in range(y.shape[0]):
                prob[i:i + 1], stat[i:i + 1] = self._evaluate(y[i:i + 1], covs[i], m[i], misfit)
        else:
            keys = {tuple(r) for r in m}
            for key in keys:
                rows = np.flatnonzero((m == np.array(key)).all(axis=1))
                prob[rows], stat[rows] = self._evaluate(y[rows], cov, np.array(key), misfit)
        return PosteriorResult(self.edges_nm, prob, stat, self.label, self.thresholds, LABELS[self.label])

    def from_parameters(self, m, k, c, b, F_c, cov=None, misfit: bool = True) -> PosteriorResult:
        """:meth:`posterior` of parameters in SI units (see :func:`observation`)."""
        return self.posterior(observation(m, k, c, b, F_c), cov=cov, misfit=misfit)

    # ---------------------------------------------------------------------------------------- simulation
    def draw(self, n: int, rng: np.random.Generator) -> dict:
        """n assemblies drawn from the model (the generator's draw, vectorised): dict of arrays torque (N m),
        nut_factor (-), preload (N), torque_eff (N m, the label of ``"preload"``), m, k, c, b, F_c (SI)."""
        lo, hi = self.torque_range
        u = rng.random(n)
        tau = np.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * u) if self.prior == "log-uniform" \
            else lo + (hi - lo) * u
        z = {name: rng.standard_normal(n) for name in SCATTERED}
        if self.k_nominal is not None:
            nut = self.k_nominal * np.exp(self.sigma("nut_factor", tau) * z["nut_factor"])
            p = self.law.clamp_parameters(tau, nut_factor=nut)
        else:
            nut = np.full(n, np.nan)
            p = self.law.clamp_parameters(tau)
        out = {"torque": tau, "nut_factor": nut, "preload": np.asarray(p.preload, dtype=float) * np.ones(n),
               "torque_eff": tau * (self.k_nominal / nut) if self.k_nominal is not None else tau}
        for name in ("m", "k", "c", "b", "F_c"):
            out[name] = np.asarray(getattr(p, name), dtype=float) * np.exp(self.sigma(name, tau) * z[name])
        return out

    def misfit_pvalue(self, stat, cov=None, mask=None, n_sim: int = 2000, seed: int = 0) -> np.ndarray:
        """P-value of law-misfit statistics ``stat`` (from :meth:`posterior`): the fraction of ``n_sim``
        observations simulated from this model (same observed subset, measurement noise of covariance
        ``cov``) whose statistic is at least as large; (1 + count) / (1 + n_sim)."""
        m = np.ones(4, bool) if mask is None else np.asarray(mask, bool)
        key = (m.tobytes(), None if cov is None else np.round(np.asarray(cov, float), 14).tobytes(), n_sim, seed)
        if key not in self._null:
            rng = np.random.default_rng(seed)
            d = self.draw(n_sim, rng)
            y = observation(d["m"], d["k"], d["c"], d["b"], d["F_c"])
            if cov is not None:
                C = np.asarray(cov, float)[np.ix_(m, m)]
                y[:, m] += rng.multivariate_normal(np.zeros(int(m.sum())), C, size=n_sim, method="eigh")
            if np.any(self.law_discrepancy[m] > 0):
                y[:, m] += rng.standard_normal((n_sim, int(m.sum()))) * self.law_discrepancy[m][None]
            y[:, ~m] = np.nan
            self._null[key] = np.sort(self._evaluate(y, cov, m)[1])
        null = self._null[key]
        s = np.atleast_1d(np.asarray(stat, dtype=float))
        count = null.size - np.searchsorted(null, s, side="left")
        return (1.0 + count) / (1.0 + null.size)

    @classmethod
    def from_spec(cls, spec, law=None, label: str = "torque", **kwargs) -> "TorquePosterior":
        """The model of a dataset spec (``classifier.generate.spec.Spec``, by torque): its prior, scatter
        and scale."""
        if spec.by != "torque" or spec.torque is None or spec.torque.distribution == "choice":
            raise InvalidArgumentError(f"{spec.path}: the torque posterior needs a spec drawn by torque from a uniform "
                             f"or log-uniform prior")
        sig = {n: float(v) for n, v in spec.scatter.items() if n in SCATTERED and v != "law"}
        return cls(law=law, torque_range=(spec.torque.low, spec.torque.high), prior=spec.torque.distribution,
                   scatter_scale=spec.scatter_scale, sigmas=sig, label=label, **kwargs)
