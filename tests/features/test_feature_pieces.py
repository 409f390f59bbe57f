"""Pieces of classifier.features that the curve tests pass through without pinning: repeated curves of one
level and direction averaged before anything is measured, curves with missing, repeated and unordered
points, and the damping ratio's range (NaN for T <= 1.05)."""
import math

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.features import FEATURE_NAMES, compute_features, zeta_from_peak

F = np.linspace(110.0, 150.0, 801)


def sdof(zeta, f_n=135.0, f=F):
    """Base-excitation transmissibility of a linear SDOF (closed form)."""
    r = f / f_n
    return np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)


def same(a: dict, b: dict):
    for k in FEATURE_NAMES:
        assert (math.isnan(a[k]) and math.isnan(b[k])) or a[k] == pytest.approx(b[k], rel=1e-9, abs=1e-12), k


def test_repeated_curves_are_averaged_on_the_first_grid():
    """Two up-sweeps at 1 g (the second on a coarser grid) and one at 2 g: the 1 g features are those of
    the mean of the two curves on the first one's grid, the 2 g ones untouched."""
    coarse = np.linspace(110.0, 150.0, 401)
    a = TransmissibilityCurve(F, sdof(0.02), 1.0, "up", "a.csv")
    b = TransmissibilityCurve(coarse, sdof(0.03, 136.0, coarse), 1.0004, "up", "b.csv")
    hi = TransmissibilityCurve(F, sdof(0.025, 134.0), 2.0, "up", "c.csv")
    mean = TransmissibilityCurve(F, 0.5 * (sdof(0.02) + np.interp(F, coarse, sdof(0.03, 136.0, coarse))), 1.0002,
                                 "up", "m.csv")
    got = compute_features([a, b, hi])
    same(got, compute_features([mean, hi]))
    assert got["level_lo_g"] == pytest.approx(1.0002) and got["level_hi_g"] == 2.0
    # the average lies between the two: its resonance between 135 and 136 Hz (a 1 g-only reading would be 135)
    assert 135.05 < got["f_res_lo_hz"] < 135.95


def test_one_curve_per_level_is_not_resampled():
    a = TransmissibilityCurve(F, sdof(0.02), 1.0, "up")
    same(compute_features([a, a]), compute_features([a]))


def test_missing_repeated_and_unordered_points():
    """NaN points dropped, a repeated frequency kept once, the order of the points irrelevant."""
    t = sdof(0.02)
    rng = np.random.default_rng(4)
    order = rng.permutation(F.size)
    f_messy, t_messy = F[order].copy(), t[order].copy()
    bad = rng.choice(F.size, 20, replace=False)
    t_messy[bad] = np.nan
    keep = np.isfinite(t_messy)
    clean = TransmissibilityCurve(f_messy[keep], t_messy[keep], 1.0, "up")
    messy = TransmissibilityCurve(np.r_[f_messy, f_messy[keep][:5]], np.r_[t_messy, t_messy[keep][:5]], 1.0, "up")
    ref = compute_features([TransmissibilityCurve(np.sort(f_messy[keep]), t_messy[keep][np.argsort(f_messy[keep])],
                                                  1.0, "up")])
    same(compute_features([clean]), ref)
    same(compute_features([messy]), ref)
    nan_f = TransmissibilityCurve(np.r_[F, np.nan], np.r_[t, 50.0], 1.0, "up")   # a point without frequency
    same(compute_features([nan_f]), compute_features([TransmissibilityCurve(F, t, 1.0, "up")]))


def _peak(zeta):
    """Peak transmissibility of the closed form, by a fine search over r (not the module's formula)."""
    r = np.linspace(0.01, 3.0, 300001)
    return float(np.max(np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)))


@pytest.mark.parametrize("zeta", [0.005, 0.02, 0.3, 1.0, 1.9])
def test_damping_recovered_up_to_two(zeta):
    assert zeta_from_peak(_peak(zeta)) == pytest.approx(zeta, rel=1e-5)


@pytest.mark.parametrize("t", [1.05, 1.0, 0.5, float("inf"), float("nan"), _peak(2.0) - 1e-9, _peak(2.5)])
def test_no_damping_ratio_without_a_resonance(t):
    """T <= 1.05 or non-finite: NaN. (Damping 2 peaks at 1.047, so every damping above about 1.95 is in it.)"""
    assert math.isnan(zeta_from_peak(t))


def test_damping_ratio_of_a_text_value():
    assert zeta_from_peak(str(_peak(0.02))) == pytest.approx(0.02, rel=1e-5)


def test_no_complete_feature_set_is_a_clear_error():
    """A feature dict lacking features (here all but one) refuses every set, with the one message."""
    from classifier.features import feature_set

    msg = "^no feature set is complete: the curves give no resonance and peak at any level$"
    with pytest.raises(ValueError, match=msg):
        feature_set({"f_res_lo_hz": 135.0})
    with pytest.raises(ValueError, match=msg):
        feature_set({})
