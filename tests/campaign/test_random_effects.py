"""The campaign's one random-effects estimator against closed forms and by simulation."""
import numpy as np
from scipy import stats

from classifier.campaign.random_effects import fit_random_effects, gls


def _groups(n_groups, per, rng, mu_sd=1.0):
    X = np.repeat(np.eye(n_groups), per, axis=0)
    return X, X @ rng.normal(0, mu_sd, n_groups)


def test_no_measurement_error_gives_the_pooled_variance_and_the_exact_chi2_interval():
    rng = np.random.default_rng(1)
    X, mu = _groups(4, 5, rng)
    y = mu + rng.normal(0, 0.3, len(mu))
    fit = fit_random_effects(y, X, np.zeros(len(y)), np.ones(len(y)))
    ss = sum(np.sum((y[X[:, g] == 1] - y[X[:, g] == 1].mean()) ** 2) for g in range(4))
    assert fit.df == 16 and np.isclose(fit.s2, ss / 16)
    assert np.allclose(fit.s2_interval, (ss / stats.chi2.ppf(0.95, 16), ss / stats.chi2.ppf(0.05, 16)))


def test_known_equal_errors_are_subtracted_in_a_balanced_design():
    """Balanced groups, equal se: the REML total variance is the pooled variance, so s2 = S^2 - se^2."""
    rng = np.random.default_rng(2)
    X, mu = _groups(5, 4, rng)
    y = mu + rng.normal(0, 0.5, len(mu))
    se = np.full(len(y), 0.2)
    fit = fit_random_effects(y, X, se, np.ones(len(y)))
    pooled = sum(np.sum((y[X[:, g] == 1] - y[X[:, g] == 1].mean()) ** 2) for g in range(5)) / 15
    assert np.isclose(fit.s2, pooled - 0.04, rtol=1e-4)


def test_variance_shape_scales_the_estimate():
    """v_i = 4 everywhere: s2 is a quarter of the variance."""
    rng = np.random.default_rng(3)
    X, mu = _groups(3, 6, rng)
    y = mu + rng.normal(0, 1.0, len(mu))
    a = fit_random_effects(y, X, np.zeros(len(y)), np.ones(len(y)))
    b = fit_random_effects(y, X, np.zeros(len(y)), np.full(len(y), 4.0))
    assert np.isclose(b.s2, a.s2 / 4)


def test_profile_interval_covers_at_about_its_level():
    rng = np.random.default_rng(4)
    hits, n = 0, 300
    for _ in range(n):
        X, mu = _groups(6, 3, rng)
        se = rng.uniform(0.05, 0.3, len(mu))
        y = mu + rng.normal(0, 0.4, len(mu)) + rng.normal(0, se)
        lo, hi = fit_random_effects(y, X, se, np.ones(len(y))).s2_interval
        hits += lo <= 0.16 <= hi
    assert 0.84 <= hits / n <= 0.96, hits / n


def test_no_degree_of_freedom_says_so():
    X = np.eye(3)
    fit = fit_random_effects(np.array([1.0, 2.0, 3.0]), X, np.full(3, 0.1), np.ones(3))
    assert fit.s2 is None and fit.df == 0 and fit.s_interval is None


def test_gls_with_a_prior_is_the_augmented_least_squares_solution():
    """Independent reference: the prior as extra rows of a weighted least-squares problem."""
    rng = np.random.default_rng(5)
    X = np.column_stack([np.ones(7), rng.uniform(0, 1, 7), rng.uniform(0, 1, 7)])
    var = rng.uniform(0.1, 0.5, 7)
    y = X @ np.array([0.3, -0.2, 0.1]) + rng.normal(0, np.sqrt(var))
    prior = np.array([0.5, 1.0, 2.0])
    beta, cov = gls(y, X, var, prior)
    A = np.vstack([X / np.sqrt(var)[:, None], np.diag(1 / prior)])
    b = np.concatenate([y / np.sqrt(var), np.zeros(3)])
    ref, *_ = np.linalg.lstsq(A, b, rcond=None)
    assert np.allclose(beta, ref) and np.allclose(cov, np.linalg.inv(A.T @ A))
