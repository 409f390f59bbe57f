"""Every split-conformal quantile of the project at small n, where one rank shows: the level is the
ceil((n + 1) c)-th smallest score (Vovk et al. 2005; Angelopoulos & Bates 2021, Sec. 1), infinite (or 1, a
level's ceiling) when that rank exceeds n. Ranks below are worked out by hand for each (n, c)."""
import math

import numpy as np
import pytest

from classifier.model.baseline import conformal_quantile
from classifier.model.baseline_data import min_unchanged
from classifier.model.predictive import TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution, conformal_level

RNG = np.random.default_rng(7)


def shuffled(values):
    return RNG.permutation(np.asarray(values, dtype=float))


# (n, coverage, rank 1-based or None when beyond n)
RANKS = [(10, 0.9, 10), (10, 0.8, 9), (10, 0.5, 6), (9, 0.9, 9), (8, 0.9, None), (19, 0.95, 19),
         (18, 0.95, None), (20, 0.9, 19), (4, 0.5, 3), (1, 0.4, 1)]


@pytest.mark.parametrize("n, c, rank", RANKS)
def test_conformal_level_rank(n, c, rank):
    s = np.arange(1, n + 1) / (n + 1)                     # distinct levels in (0, 1): the k-th is k / (n + 1)
    got = conformal_level(shuffled(s), c)
    assert got == (1.0 if rank is None else pytest.approx(rank / (n + 1), abs=0))


@pytest.mark.parametrize("n, c, rank", RANKS)
def test_baseline_conformal_quantile_rank(n, c, rank):
    s = 10.0 * np.arange(1, n + 1)                       # the k-th smallest is 10 k
    got = conformal_quantile(shuffled(s), c)
    assert got == (math.inf if rank is None else 10.0 * rank)


def test_conformal_level_is_capped_at_one_and_empty_is_one():
    assert conformal_level([0.2, 1.5, 3.0], 0.5) == 1.0   # rank 2 of 3 is 1.5: a level is at most 1
    assert conformal_level([], 0.9) == 1.0


@pytest.mark.parametrize("false_alarm, n", [(0.05, 19), (0.02, 49), (0.1, 9), (0.2, 4), (0.01, 99)])
def test_fewest_unchanged_pairs(false_alarm, n):
    """n unchanged pairs give a finite 1 - false_alarm quantile, n - 1 do not: ceil(n (1 - a)) <= n - 1 < ..."""
    assert min_unchanged(false_alarm) == n
    assert conformal_quantile(np.arange(n, dtype=float), 1 - false_alarm) < math.inf
    assert conformal_quantile(np.arange(n - 1, dtype=float), 1 - false_alarm) == math.inf


def _log_uniform_prior(n):
    """n rows of the law's prior (log-uniform on 0.5-12 N m): F(t) = ln(t / 0.5) / ln 24 exactly."""
    return TorqueDistribution(np.tile(np.diff(np.log(TORQUE_EDGES_NM)), (n, 1)))


@pytest.mark.parametrize("n, c, rank", [(10, 0.9, 10), (10, 0.8, 9), (9, 0.9, 9), (20, 0.9, 19)])
def test_interval_level_rank(n, c, rank):
    """Torques placed so that their scores |2 F(t) - 1| are k / (n + 1), k = 1..n."""
    s = np.arange(1, n + 1) / (n + 1)
    t = 0.5 * 24.0 ** ((1 + shuffled(s)) / 2)
    cal = PredictiveCalibration(c).fit(_log_uniform_prior(n), t)
    assert cal.interval_level_ == pytest.approx(rank / (n + 1), abs=1e-12)
    assert cal.n_ == n


def _two_point_rows(w):
    """Rows with mass w in the lowest bin (severe) and 1 - w in the highest (tight)."""
    p = np.zeros((len(w), len(TORQUE_EDGES_NM) - 1))
    p[:, 0], p[:, -1] = w, 1 - np.asarray(w)
    return p


@pytest.mark.parametrize("c, rank", [(0.9, 10), (0.8, 9), (0.5, 6)])
def test_set_levels_rank_per_class(c, rank):
    """Ten rows of each class with known class scores k / 11 for their true class: severe rows (torque
    0.5 N m) score 1 - 2 w, tight rows (12 N m) 2 w - 1, loose rows (5 N m, no mass in the loose band)
    |1 - 2 w|. The severe and tight rows' interval scores are 1 (their torques sit at the law's ends), so
    the interval level is 1 and caps nothing; each class's level is its own rank-th smallest."""
    s = np.arange(1, 11) / 11
    shift = {"severe": 0.0, "loose": 0.01, "tight": 0.02}      # tell the classes' levels apart
    w_severe = (1 - (s + shift["severe"])) / 2
    w_loose = (1 + (s + shift["loose"])) / 2
    w_tight = (1 + (s + shift["tight"])) / 2
    w = np.concatenate([w_severe, w_loose, w_tight])
    t = np.repeat([0.5, 5.0, 12.0], 10)
    order = RNG.permutation(30)
    cal = PredictiveCalibration(c).fit(TorqueDistribution(_two_point_rows(w[order])), t[order])
    assert cal.interval_level_ == 1.0 and cal.set_capped_ == []
    expected = [rank / 11 + shift[k] for k in ("severe", "loose", "tight")]
    assert cal.set_levels_ == pytest.approx(expected, abs=1e-12)


def test_set_level_capped_at_the_interval_level():
    """Ten loose rows (5 N m, mass w low and 1 - w high: class and interval score both |2 w - 1| = k / 11) and
    twenty severe rows sure of their bin (torque at its log-midpoint: F = 1/2, both scores 0). The interval
    level over all 30 is the ceil(31 x 0.9) = 28th smallest: the 8th loose score, 8/11; the loose class's own
    level (its 10th, 10/11) is capped there; the tight class, without rows, gets the interval's level."""
    s = np.arange(1, 11) / 11
    loose = _two_point_rows((1 + s) / 2)
    sure = np.zeros((20, len(TORQUE_EDGES_NM) - 1))
    sure[:, 0] = 1.0
    t = np.concatenate([np.full(10, 5.0), np.full(20, np.sqrt(TORQUE_EDGES_NM[0] * TORQUE_EDGES_NM[1]))])
    order = RNG.permutation(30)
    cal = PredictiveCalibration(0.9).fit(TorqueDistribution(np.vstack([loose, sure])[order]), t[order])
    assert cal.interval_level_ == pytest.approx(8 / 11, abs=1e-12)
    assert cal.set_levels_ == pytest.approx([0.0, 8 / 11, 8 / 11], abs=1e-12)
    assert cal.set_capped_ == ["loose"]
