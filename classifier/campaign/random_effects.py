"""One random-effects estimator for the campaign's three questions: how far a rig's clamps scatter at a fixed
torque, how far a clamp moves between sessions, and (with a prior) how its law departs from the shipped one.

Model, for n observations y (one per clamp session, in the parameter's own scale)::

    y = X beta + u + e,   u_i ~ N(0, s2 * v_i),   e_i ~ N(0, se_i^2)   (independent)

X holds the fixed effects (a mean per torque group, a mean per clamp, or the law's basis), v_i the shape of the
random variance (1, or the shipped world's scatter at that torque, so that s2 is a scale factor), se_i the
identification's standard error (known). s2 is estimated by restricted maximum likelihood (REML, which does not
lose the degrees of freedom the fixed effects take), its interval by the profile of the restricted likelihood
(likelihood-ratio, chi-square with one degree of freedom), beta by generalised least squares at the estimate.
A Gaussian prior on beta (``prior_sd``) shrinks it toward zero where the data are thin.

With se = 0 (and no prior) the weighted residual sum of squares Q is s2 times a chi-square with n - rank(X)
degrees of freedom: then s2 = Q / df (the REML estimate; with v = 1 and one mean per group, the pooled
within-group variance) and its interval is the exact chi-square interval (``tests/campaign``).

Example
-------
>>> import numpy as np
>>> y = np.array([1.0, 1.2, 0.9, 2.0, 2.3, 2.1])
>>> X = np.repeat(np.eye(2), 3, axis=0)
>>> fit = fit_random_effects(y, X, se=np.zeros(6), v=np.ones(6))
>>> round(fit.s2, 4), fit.df
(0.0233, 4)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

__all__ = ["RandomEffectsFit", "fit_random_effects", "gls"]


@dataclass(frozen=True)
class RandomEffectsFit:
    """Result of :func:`fit_random_effects`.

    s2 : the random variance scale (REML); s2_interval : its profile-likelihood interval at ``level``;
    beta, beta_cov : fixed effects and their covariance at s2; df : n - rank(X), the observations left for s2
    (0: s2 cannot be estimated, then s2 is None and beta uses s2 = ``s2_fallback``).
    """

    s2: float | None
    s2_interval: tuple[float, float] | None
    level: float
    beta: np.ndarray
    beta_cov: np.ndarray
    df: int
    n: int

    @property
    def s(self) -> float | None:
        return None if self.s2 is None else float(np.sqrt(self.s2))

    @property
    def s_interval(self) -> tuple[float, float] | None:
        return None if self.s2_interval is None else tuple(float(np.sqrt(x)) for x in self.s2_interval)


def _gls(y, X, var, prior_prec):
    w = 1.0 / var
    A = X.T @ (X * w[:, None]) + prior_prec
    cov = np.linalg.inv(A)
    beta = cov @ (X.T @ (w * y))
    return beta, cov, A


def gls(y, X, var, prior_sd=None, prior_cov=None) -> tuple[np.ndarray, np.ndarray]:
    """Generalised least squares with known variances ``var`` and an optional Gaussian prior about 0 on the
    coefficients (independent, ``prior_sd``, or correlated, ``prior_cov``): the posterior mean and covariance."""
    X = np.asarray(X, float).reshape(len(y), -1)
    prec = np.zeros((X.shape[1],) * 2)
    if prior_cov is not None:
        prec = np.linalg.inv(np.asarray(prior_cov, float))
    elif prior_sd is not None:
        prec = np.diag(1.0 / np.broadcast_to(np.asarray(prior_sd, float), (X.shape[1],)) ** 2)
    beta, cov, _ = _gls(np.asarray(y, float), X, np.asarray(var, float), prec)
    return beta, cov


def _restricted_loglik(s2, y, X, se2, v, prior_prec):
    var = se2 + s2 * v
    beta, _, A = _gls(y, X, var, prior_prec)
    r = y - X @ beta
    sign, logdet_a = np.linalg.slogdet(A)
    quad = np.sum(r * r / var) + beta @ prior_prec @ beta
    return -0.5 * (np.sum(np.log(var)) + logdet_a + quad)


def fit_random_effects(y, X, se, v, *, prior_sd=None, level: float = 0.9, s2_fallback: float = 1.0,
                       s2_max: float | None = None) -> RandomEffectsFit:
    """Estimate the random variance scale s2 and the fixed effects beta (module docstring).

    Parameters
    ----------
    y : (n,) observations. X : (n, p) fixed-effect design. se : (n,) known standard errors (>= 0).
    v : (n,) shape of the random variance (> 0). prior_sd : (p,) prior standard deviation of each beta about 0
        (None or inf: no prior). level : coverage of the s2 interval. s2_fallback : s2 used for beta when the
        data leave no degree of freedom for it. s2_max : upper search bound (default: 100 x the raw variance).

    Returns
    -------
    RandomEffectsFit
    """
    y = np.asarray(y, float)
    X = np.asarray(X, float).reshape(len(y), -1)
    se2 = np.asarray(se, float) ** 2
    v = np.asarray(v, float)
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(se2)) and np.all(v > 0)):
        raise ValueError("fit_random_effects: y and se must be finite and v > 0")
    p = X.shape[1]
    prior_prec = np.zeros((p, p))
    if prior_sd is not None:
        sd = np.broadcast_to(np.asarray(prior_sd, float), (p,))
        prior_prec = np.diag(np.where(np.isfinite(sd), 1.0 / np.maximum(sd, 1e-300) ** 2, 0.0))
    keep = np.any(X != 0, axis=0) | (np.diag(prior_prec) > 0)          # unused columns would be singular
    X, prior_prec = X[:, keep], prior_prec[np.ix_(keep, keep)]
    df = len(y) - int(np.linalg.matrix_rank(X))
    if df <= 0:
        beta, cov, _ = _gls(y, X, se2 + s2_fallback * v, prior_prec)
        return RandomEffectsFit(None, None, level, _expand(beta, keep), _expand_cov(cov, keep), 0, len(y))
    if np.all(se2 == 0) and not np.any(prior_prec):   # exact: the weighted residual SS is s2 chi2(df)
        beta, cov, _ = _gls(y, X, v, prior_prec)
        q = float(np.sum((y - X @ beta) ** 2 / v))
        s2_hat = q / df
        interval = (q / stats.chi2.ppf(0.5 + level / 2, df), q / stats.chi2.ppf(0.5 - level / 2, df))
        return RandomEffectsFit(s2_hat, interval, level, _expand(beta, keep), _expand_cov(cov * s2_hat, keep),
                                df, len(y))
    scale = float(np.var(y - X @ np.linalg.lstsq(X, y, rcond=None)[0]) / np.mean(v)) + 1e-300
    hi = s2_max if s2_max is not None else 100.0 * scale + 10.0 * float(np.max(se2 / v, initial=0.0))

    def nll(t):  # in log s2 for the search; s2 = 0 checked apart
        return -_restricted_loglik(np.exp(t), y, X, se2, v, prior_prec)

    lo_t, hi_t = np.log(max(hi, 1e-300) * 1e-10), np.log(max(hi, 1e-300))
    grid = np.linspace(lo_t, hi_t, 41)
    vals = np.array([nll(t) for t in grid])
    i = int(np.argmin(vals))
    res = optimize.minimize_scalar(nll, bounds=(grid[max(i - 1, 0)], grid[min(i + 1, 40)]), method="bounded",
                                   options={"xatol": 1e-6})
    s2_hat, best = float(np.exp(res.x)), float(res.fun)
    at_zero = -_restricted_loglik(0.0, y, X, se2, v, prior_prec) if np.all(se2 > 0) else np.inf
    if at_zero <= best:
        s2_hat, best = 0.0, at_zero
    crit = 0.5 * stats.chi2.ppf(level, 1)

    def excess(t):
        return nll(t) - best - crit

    def bound(lo, hi_):
        return float(np.exp(optimize.brentq(excess, lo, hi_, xtol=1e-8)))

    t_hat = np.log(s2_hat) if s2_hat > 0 else lo_t
    lower = 0.0 if (s2_hat == 0.0 or excess(lo_t) < 0) else bound(lo_t, t_hat)
    t_up = t_hat
    while excess(t_up + 1.0) < 0 and t_up < hi_t + 30:
        t_up += 1.0
    upper = bound(t_up, t_up + 1.0)
    beta, cov, _ = _gls(y, X, se2 + s2_hat * v, prior_prec)
    return RandomEffectsFit(s2_hat, (lower, upper), level, _expand(beta, keep), _expand_cov(cov, keep), df, len(y))


def _expand(beta, keep):
    out = np.full(keep.shape, np.nan)
    out[keep] = beta
    return out


def _expand_cov(cov, keep):
    out = np.full((keep.size, keep.size), np.nan)
    out[np.ix_(keep, keep)] = cov
    return out
