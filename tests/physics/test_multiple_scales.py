import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from classifier.physics.harmonic_balance import hb1_amplitude
from classifier.physics.multiple_scales import (
    ms_amplitude, ms_backbone, ms_detuning, ms_fold_frequencies, ms_hysteresis_onset, ms_is_stable,
    ms_kappa, ms_phase)
from classifier.physics.validity import WeakNonlinearityWarning

WN, MU, AL, F = 1.0, 0.01, 0.05, 0.01  # peak a = 0.5, eps = 0.0125


def test_linear_limit_closed_form():
    W = np.linspace(0.95, 1.05, 101)
    r = ms_amplitude(W, WN, MU, 0.0, F)
    np.testing.assert_allclose(r.a[:, 0], F / (2 * WN * np.sqrt(MU**2 + (W - WN) ** 2)), rtol=1e-10)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.97, 1.03), st.floats(-0.05, 0.05))
def test_roots_satisfy_eq28(W, al):
    r = ms_amplitude([W], WN, MU, al, F, warn=False)
    a = r.a[0][np.isfinite(r.a[0])]
    assert a.size >= 1
    k = 3 * al / (8 * WN)  # kappa written out
    lhs = 4 * WN**2 * (MU**2 + (W - WN - k * a**2) ** 2) * a**2
    np.testing.assert_allclose(lhs, F**2, rtol=1e-7)


def test_ms_agrees_with_hb1_and_time_integration(steady_state):
    W = np.array([0.995, 1.0, 1.005])  # within half a bandwidth; MS has O(sigma/w_n) error
    ms = ms_amplitude(W, WN, MU, AL, F).a
    hb = hb1_amplitude(W, WN, MU, AL, F).a
    np.testing.assert_allclose(np.nanmax(ms, axis=1), np.nanmax(hb, axis=1), rtol=0.01)
    ss = steady_state(WN, MU, AL, F, 1.0)
    assert np.nanmax(ms[1]) == pytest.approx(ss["a"], rel=0.01)


def test_eq35_inverts_eq28():
    a = np.linspace(0.05, 0.49, 30)
    lo, hi = ms_detuning(a, WN, MU, AL, F)
    for s in (lo, hi):
        r = ms_amplitude(WN + s, WN, MU, AL, F)
        assert np.all(np.nanmin(np.abs(r.a - a[:, None]), axis=1) < 1e-8)
    lo, hi = ms_detuning(0.6, WN, MU, AL, F)  # above f/(2 w_n mu) = 0.5: no steady state
    assert np.isnan(lo) and np.isnan(hi)


def test_stability_is_sign_of_derivative_of_eq28():
    # independent: unstable exactly where d(F^2)/d(a^2) < 0 at fixed W (numerical derivative)
    W = np.linspace(1.0, 1.06, 25)
    r = ms_amplitude(W, WN, MU, 0.2, 0.02, warn=False)
    k = 3 * 0.2 / 8
    for i, Wi in enumerate(W):
        for a in r.a[i][np.isfinite(r.a[i])]:
            u = a * a
            g = lambda uu: (MU**2 + (Wi - WN - k * uu) ** 2) * uu
            d = (g(u * (1 + 1e-6)) - g(u * (1 - 1e-6))) / (2e-6 * u)
            assert ms_is_stable(a, Wi, WN, MU, 0.2) == (d > 0)


def test_phase_eq29_and_linear_limit():
    a, W = 0.3, 1.004
    g = ms_phase(a, W, WN, MU, AL)
    assert np.tan(g) == pytest.approx(-MU / (W - WN - ms_kappa(WN, AL) * a**2), rel=1e-10)
    assert 0 < g < np.pi
    # linear limit: lag of the receptance near resonance, atan2(2 mu W, w_n^2 - W^2)
    assert ms_phase(a, W, WN, MU, 0.0) == pytest.approx(np.arctan2(2 * MU * W, WN**2 - W**2), abs=0.01)


@pytest.mark.parametrize("alpha", [0.05, -0.05])
def test_hysteresis_onset_by_scanning(alpha):
    sc, fc = ms_hysteresis_onset(WN, MU, alpha)
    assert fc**2 == pytest.approx(256 * WN**3 * MU**3 / (9 * np.sqrt(3) * abs(alpha)))
    W = np.linspace(0.9, 1.1, 40001)
    below = ms_amplitude(W, WN, MU, alpha, 0.98 * fc, warn=False).n_branches
    above = ms_amplitude(W, WN, MU, alpha, 1.02 * fc, warn=False).n_branches
    assert below.max() == 1 and above.max() == 3
    Wf, _ = ms_fold_frequencies(WN, MU, alpha, 1.0001 * fc)
    assert Wf.size == 2
    np.testing.assert_allclose(Wf - WN, sc, atol=0.03 * MU)  # folds merge at sigma_c
    assert np.sign(sc) == np.sign(alpha) and abs(sc) == pytest.approx(np.sqrt(3) * MU)


def test_fold_frequencies_bound_three_branch_band():
    Wf, af = ms_fold_frequencies(WN, MU, 0.2, 0.02, warn=False)
    n = lambda W: ms_amplitude([W], WN, MU, 0.2, 0.02, warn=False).n_branches[0]
    assert n(Wf[0] - 1e-4) == 1 and n(Wf[0] + 1e-4) == 3 and n(Wf[1] - 1e-4) == 3 and n(Wf[1] + 1e-4) == 1


def test_backbone_and_warning_with_paper_eq34():
    # Eq. 34: w_n^2 = 4.906e5, b/m = 10.716e11; at Table 2's A = 6.394e-4 m eps ~ 0.89
    wn = np.sqrt(4.906e5)
    with pytest.warns(WeakNonlinearityWarning):
        W = ms_backbone(6.394e-4, wn, 10.716e11)
    assert W - wn == pytest.approx(3 * 10.716e11 * 6.394e-4**2 / (8 * wn), rel=1e-12)
    assert W - wn > 200  # hundreds of rad/s: outside any weak-nonlinearity assumption
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ms_amplitude(np.linspace(0.9, 1.1, 11), WN, MU, AL, F)
