import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

from classifier.physics.harmonic_balance import (
    hb1_amplitude, hb1_backbone, hb1_base_response, hb1_fold_frequencies, hb1_force_response,
    hb1_is_stable, hb1_phase, linear_transmissibility,
    positive_real_roots)
from classifier.physics.validity import WeakNonlinearityWarning

# weakly nonlinear hardening case (dimensionless, w_n = 1): peak eps ~ 0.15
WN, MU, AL, F = 1.0, 0.02, 0.5, 0.04


def test_linear_limit_equals_receptance():
    W = np.linspace(0.1, 3.0, 301)
    r = hb1_force_response(W, 2.0, 0.3, 50.0, 0.0, 4.0)
    ref = 4.0 * np.abs(1.0 / (50.0 - 2.0 * W**2 + 0.3j * W))
    np.testing.assert_allclose(r.a[:, 0], ref, rtol=1e-10)
    assert np.all(r.n_branches == 1) and np.all(r.stable[:, 0])
    np.testing.assert_allclose(hb1_phase(r.a[:, 0], W, 5.0, 0.075, 0.0),
                               -np.angle(1.0 / (50.0 - 2.0 * W**2 + 0.3j * W)), atol=1e-12)


def test_b_to_zero_converges_to_linear():
    W = np.array([0.9, 1.0, 1.1])
    lin = hb1_amplitude(W, WN, MU, 0.0, F).a[:, 0]
    for al in (1e-3, 1e-5, 1e-7):
        a = hb1_amplitude(W, WN, MU, al, F).a
        np.testing.assert_allclose(np.nanmax(a, axis=1), lin, rtol=30 * al)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.3, 2.0), st.floats(-0.3, 2.0), st.floats(0.005, 0.05))
def test_roots_satisfy_the_hb1_equation(W, al, f):
    # for 0 < |alpha| < 1e-12 the large-amplitude branches sit at a^2 ~ 1 / alpha (e.g. 1e154 for
    # alpha = 3e-156): real roots, but the check below overflows double precision there
    assume(al == 0 or abs(al) > 1e-12)
    r = hb1_amplitude([W], WN, MU, al, f, warn=False)
    a = r.a[0][np.isfinite(r.a[0])]
    assert a.size in (1, 2, 3) or al < 0
    lhs = ((WN**2 - W**2 + 0.75 * al * a**2) ** 2 + (2 * MU * W) ** 2) * a**2
    np.testing.assert_allclose(lhs, f**2, rtol=1e-7)


def test_positive_real_roots_against_numpy_roots():
    rng = np.random.default_rng(1)
    c = rng.normal(size=(200, 4))
    got = positive_real_roots(*c.T)
    for row, g in zip(c, got):
        rr = np.roots(row)
        ref = np.sort(rr[(np.abs(rr.imag) < 1e-7) & (rr.real > 0)].real)
        np.testing.assert_allclose(g[np.isfinite(g)], ref, rtol=1e-6, atol=1e-9)


def test_linear_transmissibility_closed_form():
    r = np.linspace(0, 3, 61)
    z = 0.05
    ref = np.abs((1 + 2j * z * r) / (1 - r**2 + 2j * z * r))
    np.testing.assert_allclose(linear_transmissibility(r, z), ref, rtol=1e-12)
    wn, m = 800.0, 0.2
    W = r * wn
    res = hb1_base_response(W, m, 2 * m * z * wn, m * wn**2, 0.0, 9.80665)
    np.testing.assert_allclose(res.T[:, 0], ref, rtol=1e-10)


@pytest.mark.parametrize("W", [0.9, 1.0, 1.2])
def test_hb1_against_time_integration_single_branch(steady_state, W):
    r = hb1_amplitude([W], WN, MU, AL, F)
    assert r.n_branches[0] == 1
    ss = steady_state(WN, MU, AL, F, W)
    assert r.a[0, 0] == pytest.approx(ss["a"], rel=0.01)


def test_hb1_three_branches_stability_against_time_integration(steady_state):
    W = 1.11
    r = hb1_amplitude([W], WN, MU, AL, F)
    assert r.n_branches[0] == 3
    assert list(r.stable[0]) == [True, False, True]
    for j in (0, 1, 2):
        a = r.a[0, j]
        g = hb1_phase(a, W, WN, MU, AL)
        x0, v0 = a * np.cos(-g), -a * W * np.sin(-g)
        ss = steady_state(WN, MU, AL, F, W, x0=x0, v0=v0, settle_tau=6)
        if j == 1:  # unstable: leaves towards one of the stable branches
            nearest = np.argmin(np.abs(r.a[0, [0, 2]] - ss["a"]))
            assert abs(ss["a"] - a) > 0.1 * a
            assert ss["a"] == pytest.approx(r.a[0, [0, 2]][nearest], rel=0.01)
        else:
            assert ss["a"] == pytest.approx(a, rel=0.01)


def test_base_excitation_transmissibility_against_time_integration(steady_state):
    # physical units: w_n = 2 pi 135 Hz, zeta = 0.02, softening alpha = -8e10, 2 g base
    wn, zeta, al, Ab = 2 * np.pi * 135, 0.02, -8e10, 2 * 9.80665
    m = 0.162
    for W in (wn * 0.97, wn * 1.0):
        res = hb1_base_response([W], m, 2 * m * zeta * wn, m * wn**2, m * al, Ab)
        j = int(np.nanargmax(np.where(res.stable[0], res.a[0], np.nan)))
        ss = steady_state(wn, zeta * wn, al, Ab, W, base=True, settle_tau=10)
        assert res.a[0, j] == pytest.approx(ss["a"], rel=0.01)
        assert res.T[0, j] == pytest.approx(ss["acc"] / Ab, rel=0.01)


def test_fold_frequencies_bound_the_three_branch_band():
    Wf, af = hb1_fold_frequencies(WN, MU, AL, F)
    assert Wf.size == 2
    count = lambda W: hb1_amplitude([W], WN, MU, AL, F).n_branches[0]
    assert count(Wf[0] * 0.999) == 1 and count(Wf[0] * 1.001) == 3
    assert count(Wf[1] * 0.999) == 3 and count(Wf[1] * 1.001) == 1
    # independent: the cubic's discriminant vanishes at the folds
    def disc(W):
        D, g = WN**2 - W**2, 0.75 * AL
        a3, a2, a1, a0 = g * g, 2 * D * g, D * D + (2 * MU * W) ** 2, -F**2
        return 18*a3*a2*a1*a0 - 4*a2**3*a0 + a2**2*a1**2 - 4*a3*a1**3 - 27*a3**2*a0**2
    for Wk in Wf:
        assert brentq(disc, Wk * 0.99, Wk * 1.01) == pytest.approx(Wk, rel=1e-8)


def exact_backbone(alpha, a, w_n=1.0):
    V = lambda x: 0.5 * w_n**2 * x**2 + 0.25 * alpha * x**4
    g = lambda th: a * np.cos(th) / np.sqrt(2 * (V(a) - V(a * np.sin(th))))
    return 2 * np.pi / (4 * quad(g, 0, np.pi / 2, limit=200)[0])


@pytest.mark.parametrize("alpha,tol", [(0.1, 2e-4), (1.0, 0.005), (10.0, 0.02), (-0.1, 2e-4), (-0.5, 0.01)])
def test_backbone_against_exact_period(alpha, tol):
    assert hb1_backbone(1.0, 1.0, alpha) == pytest.approx(exact_backbone(alpha, 1.0), rel=tol)


def test_transmissibility_at_backbone_peak():
    # near the backbone a ~ f/(2 mu W) and T ~ sqrt(W^2 + 4 mu^2)/(2 mu): T falls with W
    wn, mu, al, Ab = 850.0, 16.0, -8e10, 9.8
    W = np.linspace(0.95 * wn, 1.02 * wn, 20001)
    res = hb1_base_response(W, 1.0, 2 * mu, wn**2, al, Ab)
    a = np.nanmax(np.where(res.stable, res.a, np.nan), axis=1)
    i = np.nanargmax(a)
    j = np.nanargmax(np.where(res.stable[i], res.a[i], np.nan))
    # at the amplitude peak d(f^2)/dW = 0 gives G_r = 2 mu^2, so a = f / (2 mu sqrt(W^2 + mu^2))
    assert a[i] == pytest.approx(Ab / (2 * mu * np.sqrt(W[i] ** 2 + mu**2)), rel=1e-5)
    T_pk = a[i] * np.sqrt((W[i] ** 2 + 2 * mu**2) ** 2 + 4 * mu**2 * W[i] ** 2) / Ab
    assert res.T[i, j] == pytest.approx(T_pk, rel=1e-5)
    T = np.nanmax(np.where(res.stable, res.T, np.nan), axis=1)
    i = np.nanargmax(T)
    assert W[i] < wn  # softening: peak moves down, and T falls with it
    assert T[i] < linear_transmissibility(1.0, mu / wn) * 0.999


def test_warns_outside_range():
    with pytest.warns(WeakNonlinearityWarning):
        hb1_amplitude([0.5], 1.0, 0.02, -1.0, 0.03)  # softening, eps large
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hb1_amplitude([1.0], WN, MU, AL, F)


def test_stability_damping_condition():
    # negative effective stiffness beyond the softening barrier fails the trace condition
    assert not hb1_is_stable(2.0, 0.1, 1.0, 0.02, -1.0)
    assert hb1_is_stable(0.1, 0.1, 1.0, 0.02, -1.0)


@pytest.mark.parametrize("alpha", [0.5, -0.1])
def test_frequencies_of_amplitude_invert_the_cubic(alpha):
    from classifier.physics.harmonic_balance import hb1_frequencies_of_amplitude
    a = np.linspace(0.05, 0.9, 40)
    lo, hi = hb1_frequencies_of_amplitude(a, WN, MU, alpha, F)
    for W in (lo, hi):
        ok = np.isfinite(W)
        assert ok.sum() > 5
        lhs = ((WN**2 - W[ok] ** 2 + 0.75 * alpha * a[ok] ** 2) ** 2 + (2 * MU * W[ok]) ** 2) * a[ok] ** 2
        np.testing.assert_allclose(lhs, F**2, rtol=1e-9)
