"""classifier.model.predictive at exact values: the bin edges (the law's range and the severity thresholds
as edges, geometric steps), the bin of a torque at and beside every boundary, the ranked probability
score of one-bin distributions in closed form, and the small pieces (levels read back, set names)."""
import numpy as np
import pytest

from classifier.model.predictive import (TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution, conformal_level,
                                         set_names, torque_bin)

N_BINS = 14


def test_edges_as_stated():
    """15 edges: 0.5 N m, 8 geometric steps to 3, 4 to 7.5, 2 to 12 (8 severe, 4 loose, 2 tight bins)."""
    e = np.asarray(TORQUE_EDGES_NM)
    assert e.shape == (15,)
    assert e[[0, 8, 12, 14]] == pytest.approx([0.5, 3.0, 7.5, 12.0], rel=1e-12)
    assert e[1:9] / e[0:8] == pytest.approx(np.full(8, 6.0 ** (1 / 8)), rel=1e-12)
    assert e[9:13] / e[8:12] == pytest.approx(np.full(4, 2.5 ** (1 / 4)), rel=1e-12)
    assert e[13:15] / e[12:14] == pytest.approx(np.full(2, 1.6 ** (1 / 2)), rel=1e-12)


@pytest.mark.parametrize("torque, b", [(0.1, 0), (0.5, 0), (0.51, 0), (2.99, 7), (3.0, 8), (3.01, 8), (7.49, 11),
                                        (7.5, 12), (11.99, 13), (12.0, 13), (20.0, 13)])
def test_bin_of_a_torque(torque, b):
    assert torque_bin([torque]).tolist() == [b]


def test_bin_of_torques_given_as_text():
    assert torque_bin(["3.0", "7.49"]).tolist() == [8, 11]


def _one_bin(j, n=1):
    p = np.zeros((n, N_BINS))
    p[:, j] = 1.0
    return TorqueDistribution(p)


def test_ranked_probability_score_in_closed_form():
    """A distribution sure of bin j, the truth in bin m >= j: the CDFs differ by 1 at the interior edges
    j+1..m, each weighed by half the ln-width of its two bins: (ln e_{m+1} + ln e_m - ln e_{j+1} - ln e_j) / 2."""
    L = np.log(np.asarray(TORQUE_EDGES_NM))
    mid = lambda k: np.sqrt(TORQUE_EDGES_NM[k] * TORQUE_EDGES_NM[k + 1])     # noqa: E731  the bin's log-centre
    for j, m in [(0, 0), (0, 1), (2, 9), (5, 13), (12, 13)]:
        want = (L[m + 1] + L[m] - L[j + 1] - L[j]) / 2 if m > j else 0.0
        assert _one_bin(j).crps_log([mid(m)])[0] == pytest.approx(want, abs=1e-12)
    # and the truth below: symmetric
    assert _one_bin(9).crps_log([mid(2)])[0] == pytest.approx((L[10] + L[9] - L[3] - L[2]) / 2, abs=1e-12)


def test_ranked_probability_score_per_row_and_at_an_edge():
    """One score per row; a truth exactly on edge e_m counts as at or below e_m (P(T <= e_m) = 1)."""
    L = np.log(np.asarray(TORQUE_EDGES_NM))
    d = _one_bin(8, n=3)
    got = d.crps_log([TORQUE_EDGES_NM[8], TORQUE_EDGES_NM[9], "3.5"])
    assert got.shape == (3,)
    assert got[0] == pytest.approx((L[9] - L[7]) / 2, abs=1e-12)   # truth on edge 8 (3 N m): the CDFs differ there only
    assert got[1] == pytest.approx(0.0, abs=1e-12)                 # edge 9: the CDFs agree from edge 9 on
    assert got[2] == pytest.approx(0.0, abs=1e-12)                 # 3.5 N m lies in bin 8 (3-3.77 N m)


def test_levels_read_back():
    cal = PredictiveCalibration.from_levels("0.8", "0.85", ["0.5", 0.6, np.float32(0.7)])
    assert cal.coverage == 0.8 and cal.interval_level_ == 0.85 and cal.set_levels_ == pytest.approx([0.5, 0.6, 0.7])
    assert all(type(v) is float for v in [cal.coverage, cal.interval_level_, *cal.set_levels_])
    assert cal.set_level_ == pytest.approx(0.7)
    assert cal.sets(_one_bin(9)).tolist() == [[False, True, False]]
    assert PredictiveCalibration().coverage == 0.9


def test_set_names():
    assert set_names([True, False, True]) == ("severe", "tight")
    assert set_names(np.array([False, True, False])) == ("loose",)
    assert set_names([False, False, False]) == ()


def test_conformal_level_of_scores_as_text():
    assert conformal_level(["0.5", "0.25", "0.75"], 0.5) == 0.5      # ceil(4 x 0.5) = 2nd smallest


def test_calibration_class_of_a_torque_on_a_threshold():
    """Torques of exactly 3 N m are loose (3 <= loose): ten such rows calibrate the loose level alone."""
    s = np.arange(1, 11) / 11
    p = np.zeros((10, N_BINS))
    p[:, 0], p[:, -1] = (1 + s) / 2, (1 - s) / 2          # loose-class score |2 w - 1| = s
    cal = PredictiveCalibration(0.9).fit(TorqueDistribution(p), ["3.0"] * 10)
    assert cal.set_levels_[1] == pytest.approx(10 / 11, abs=1e-12)
    assert cal.set_levels_[0] == cal.set_levels_[2] == cal.interval_level_


def test_wrong_number_of_bins_is_named():
    with pytest.raises(ValueError, match=r"^bin_proba needs 14 columns, got 13$"):
        TorqueDistribution(np.ones((2, 13)))


def test_negative_probabilities_are_clipped_then_normalised():
    p = np.zeros(N_BINS)
    p[:3] = [-0.5, 1.0, 3.0]
    d = TorqueDistribution(p)
    assert d.p[0].tolist() == pytest.approx([0.0, 0.25, 0.75] + [0.0] * 11)


def test_cdf_outside_the_law_range():
    d = TorqueDistribution(np.full((1, N_BINS), 1 / N_BINS))
    assert d.cdf(0.3)[0] == 0.0 and d.cdf(0.5)[0] == 0.0
    assert d.cdf(12.0)[0] == pytest.approx(1.0) and d.cdf(30.0)[0] == pytest.approx(1.0)


def test_quantile_clipped_to_probabilities_and_at_the_ends():
    """u outside [0, 1] is clipped; u = 0 is the lower edge of the first bin holding mass, also when the
    last bin holds mass too; a median that falls in a gap between two bins is its lower end."""
    e = np.asarray(TORQUE_EDGES_NM)
    p = np.zeros((1, N_BINS))
    p[0, 0], p[0, 13] = 0.5, 0.5
    d = TorqueDistribution(p)
    assert d.quantile(0.0)[0] == pytest.approx(0.5) and d.quantile(-0.2)[0] == pytest.approx(0.5)
    assert d.quantile(1.0)[0] == pytest.approx(12.0) and d.quantile(1.7)[0] == pytest.approx(12.0)
    assert d.median()[0] == pytest.approx(e[1])
    last = _one_bin(13)
    assert last.quantile(0.0)[0] == pytest.approx(e[13]) and last.median()[0] == pytest.approx(np.sqrt(e[13] * 12.0))
    mid = _one_bin(5)
    assert mid.quantile(0.0)[0] == pytest.approx(e[5]) and mid.quantile(1.0)[0] == pytest.approx(e[6])


def test_interval_level_clipped():
    d = _one_bin(5)
    lo, hi = d.interval(-0.5)
    assert lo[0] == pytest.approx(d.median()[0]) and hi[0] == pytest.approx(d.median()[0])
    lo, hi = d.interval(1.5)
    assert (lo[0], hi[0]) == pytest.approx((TORQUE_EDGES_NM[5], TORQUE_EDGES_NM[6]))
