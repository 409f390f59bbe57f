"""The two numerical helpers of classifier.features that stand in for scipy (start-up cost), against scipy."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq
from scipy.signal import savgol_filter

from classifier.features import _bisect, _t_max, savgol, zeta_from_peak


@pytest.mark.parametrize("window,order", [(5, 3), (7, 3), (21, 3), (51, 3), (9, 2), (11, 4)])
def test_savgol_equals_scipy(window, order):
    rng = np.random.default_rng(window * 10 + order)
    x = np.cumsum(rng.standard_normal(300)) + 5 * np.sin(np.linspace(0, 9, 300))
    ref = savgol_filter(x, window, order)
    assert np.max(np.abs(savgol(x, window, order) - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_savgol_on_a_short_series_equals_scipy():
    x = np.array([1.0, 3.0, 2.0, 5.0, 4.0, 6.0, 7.0])
    assert np.allclose(savgol(x, 7, 3), savgol_filter(x, 7, 3), rtol=0, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.floats(1.06, 1000.0))
def test_zeta_from_peak_equals_brentq(t_peak):
    """Peaks up to 1000 (zeta down to 5e-4; the clamps' are 10-60). Far beyond, the closed form T_max(zeta)
    itself loses digits to cancellation and any root finder lands within that noise."""
    ref = brentq(lambda z: _t_max(z) - t_peak, 1e-5, 2.0, xtol=1e-12)
    assert zeta_from_peak(t_peak) == pytest.approx(ref, abs=2e-12)


def test_bisect_on_a_known_root():
    assert _bisect(lambda x: x * x - 2.0, 0.0, 2.0, 1e-13) == pytest.approx(np.sqrt(2.0), abs=1e-13)
