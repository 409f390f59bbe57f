import numpy as np
from hypothesis import given, settings, strategies as st

from classifier.physics.rayleigh import rayleigh_coefficients, rayleigh_damping, rayleigh_damping_ratio

freq = st.floats(10.0, 1000.0)
zeta = st.floats(1e-3, 0.2)


@settings(max_examples=50, deadline=None)
@given(freq, freq, zeta, zeta)
def test_eq2_solves_the_two_mode_conditions(f1, f2, z1, z2):
    """Independent reference: solve zeta_i = alpha/(2 w_i) + beta w_i / 2 as a 2x2 system."""
    if abs(f2 - f1) < 1.0:
        f2 = f1 + 5.0
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    ref = np.linalg.solve([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]], [z1, z2])
    alpha, beta = rayleigh_coefficients(f1, f2, z1, z2)
    np.testing.assert_allclose([alpha, beta], ref, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(rayleigh_damping_ratio([f1, f2], alpha, beta), [z1, z2], rtol=1e-8)


def test_table2_rayleigh_gives_paper_damping_ratio():
    # Table 2: alpha = 55.06, beta = 9.66e-6 at f_n = 835.664/(2 pi) -> zeta printed 0.037
    z = rayleigh_damping_ratio(835.664 / (2 * np.pi), 55.06, 9.66e-6)
    assert abs(z - 0.037) < 5e-4


def test_eq1_with_table2():
    # hand value: 55.06*0.162 + 9.66e-6*1.129e5 = 8.91972 + 1.090614 = 10.010334
    assert abs(rayleigh_damping(0.162, 1.129e5, 55.06, 9.66e-6) - 10.010334) < 1e-6
    # the paper prints c = 9.996: 0.14 % below what its own printed m, k, alpha, beta give
    assert abs(rayleigh_damping(0.162, 1.129e5, 55.06, 9.66e-6) / 9.996 - 1) > 1e-3


def test_equal_damping_ratio_is_not_mass_only():
    a, b = rayleigh_coefficients(100.0, 300.0, 0.02, 0.02)
    assert a > 0 and b > 0
