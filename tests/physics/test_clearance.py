import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from classifier.physics.clearance import (
    EQ31_GAP, EQ31_K, clearance_force, cubic_fit, describing_stiffness, fit_range_for)

D = EQ31_GAP / 2


def eq31_as_printed(x):
    """Eq. 31 literally, with the printed offset 4.29 N."""
    return np.where(x > 3.8e-5, 1.129e5 * x - 4.29, np.where(x < -3.8e-5, 1.129e5 * x + 4.29, 0.0))


def test_eq31_matches_the_paper():
    x = np.linspace(-8e-4, 8e-4, 2001)
    np.testing.assert_allclose(clearance_force(x, EQ31_K, EQ31_GAP), eq31_as_printed(x), atol=1e-3)


def test_no_gap_is_linear():
    x = np.linspace(-1e-3, 1e-3, 11)
    np.testing.assert_allclose(clearance_force(x, 2e5, 0.0), 2e5 * x)
    fit = cubic_fit(2e5, 0.0, 1e-3)
    assert fit.k1 == pytest.approx(2e5, rel=1e-12) and abs(fit.b) < 1e-3 * 2e5 / 1e-6


def sampled_fit(k, gap, X, n=200001):
    x = np.linspace(-X, X, n)
    A = np.column_stack([x, x**3])
    coef, *_ = np.linalg.lstsq(A, clearance_force(x, k, gap), rcond=None)
    return coef


@settings(max_examples=30, deadline=None)
@given(st.floats(1.05, 60.0))
def test_closed_form_fit_equals_dense_least_squares_and_b_positive(ratio):
    X = ratio * D
    fit = cubic_fit(EQ31_K, EQ31_GAP, X)
    k1, b = sampled_fit(EQ31_K, EQ31_GAP, X)
    assert fit.k1 == pytest.approx(k1, rel=1e-3)
    assert fit.b == pytest.approx(b, rel=1e-3)
    assert fit.b > 0  # a clearance spring fitted by a cubic is always hardening
    assert fit.x_range == (-X, X)


def test_rms_error_against_quadrature():
    X = 3.8e-4
    fit = cubic_fit(EQ31_K, EQ31_GAP, X)
    r2 = quad(lambda x: (clearance_force(x, EQ31_K, EQ31_GAP) - fit.k1 * x - fit.b * x**3) ** 2,
              0, X, points=[D], limit=200)[0]
    assert fit.rms_error == pytest.approx(np.sqrt(r2 / X), rel=1e-4)


def test_eq32_k1_reproduced_at_brief_range():
    # BRIEF: k1 = 7.947e4 N/m at X ~ 3.56e-4 m (then b ~ 2.03e11)
    X = fit_range_for(EQ31_K, EQ31_GAP, k1=7.947e4)
    assert X == pytest.approx(3.56e-4, rel=3e-3)
    assert cubic_fit(EQ31_K, EQ31_GAP, X).b == pytest.approx(2.03e11, rel=5e-3)


def test_eq32_b_reproduced_at_brief_range():
    # BRIEF: b = 1.736e11 N/m^3 at X ~ 3.76e-4 m (then k1 ~ 8.11e4)
    X = fit_range_for(EQ31_K, EQ31_GAP, b=1.736e11)
    assert X == pytest.approx(3.76e-4, rel=3e-3)
    assert cubic_fit(EQ31_K, EQ31_GAP, X).k1 == pytest.approx(8.11e4, rel=3e-3)


def test_eq32_at_ten_half_gaps_within_four_percent():
    fit = cubic_fit(EQ31_K, EQ31_GAP, 10 * D)
    assert fit.k1 == pytest.approx(7.947e4, rel=0.03)
    assert fit.b == pytest.approx(1.736e11, rel=0.04)
    # no single range gives both of the paper's numbers
    assert abs(fit_range_for(EQ31_K, EQ31_GAP, k1=7.947e4) - fit_range_for(EQ31_K, EQ31_GAP, b=1.736e11)) > 1e-5


def test_paper_stiffness_drop_29_61_percent():
    assert (1 - 7.947e4 / 1.129e5) * 100 == pytest.approx(29.61, abs=0.01)


def fourier_keq(a, k, d):
    """First Fourier coefficient of the dead-zone force for x = a cos(theta), over a; the integral is split at
    the contact kinks |x| = d so that quad's accuracy does not depend on where they fall."""
    g = lambda th: clearance_force(a * np.cos(th), k, 2 * d) * np.cos(th)
    kink = np.arccos(min(d / a, 1.0))
    return quad(g, 0, np.pi, points=[kink, np.pi - kink], limit=200, epsabs=0, epsrel=1e-12)[0] * 2 / (np.pi * a)


@settings(max_examples=25, deadline=None)
@given(st.floats(1.001, 100.0))
def test_describing_function_against_fourier_integral(ratio):
    a = ratio * D
    assert describing_stiffness(a, EQ31_K, D) == pytest.approx(fourier_keq(a, EQ31_K, D), rel=1e-6, abs=1e-6)


def test_describing_function_limits():
    a = np.array([0.0, 0.5 * D, D, 1e3 * D])
    keq = describing_stiffness(a, EQ31_K, D)
    assert keq[0] == 0 and keq[1] == 0 and keq[2] == 0
    assert keq[3] == pytest.approx(EQ31_K * (1 - 4 / (np.pi * 1e3)), rel=1e-6)  # k(1 - 4d/(pi a))
    aa = np.linspace(1.01 * D, 50 * D, 200)
    assert np.all(np.diff(describing_stiffness(aa, EQ31_K, D)) > 0)  # frequency rises with level
