import numpy as np
import pytest

from classifier.physics.harmonic_balance import linear_receptance
from classifier.physics.table2 import (
    G_PAPER, PAPER_TABLE2 as T2, equation_coefficients, identify_linear, mass_implied_by_table2)

M_PAPER = 0.16173  # the mass the paper must have computed with (see mass_implied test)


def half_unit(value, digits):
    """Half a unit in the last printed digit for a value printed with ``digits`` significant digits."""
    return 0.5 * 10 ** (np.floor(np.log10(abs(value))) - digits + 1)


def test_response_amplitude_is_47_64_g():
    assert 47.64 * G_PAPER == pytest.approx(T2["a"], abs=1e-9)


@pytest.fixture
def ident():
    return identify_linear(T2["w_n"], T2["W"], T2["a"], M_PAPER, T2["alpha"], T2["beta"])


@pytest.mark.parametrize("key,attr,digits", [
    ("k", "k", 4), ("c", "c", 4), ("A", "A", 4), ("F0", "F0", 4), ("phase", "phase_paper", 4),
    ("r", "r", 4), ("zeta", "zeta", 2)])
def test_table2_reproduced_to_printed_digits(ident, key, attr, digits):
    assert getattr(ident, attr) == pytest.approx(T2[key], abs=half_unit(T2[key], digits) * 1.2)


def test_printed_mass_does_not_reproduce_k_c_F0():
    r = identify_linear(T2["w_n"], T2["W"], T2["a"], T2["m"], T2["alpha"], T2["beta"])
    for key in ("k", "c", "F0"):
        assert abs(getattr(r, key) / T2[key] - 1) > 1e-3  # 0.15-0.2 % off


def test_three_independent_routes_give_the_same_mass():
    ms = mass_implied_by_table2()
    vals = np.array(list(ms.values()))
    # k / w_n^2 by hand: 1.129e5 / 835.664^2 = 0.161670
    assert ms["from_k"] == pytest.approx(1.129e5 / 835.664**2, rel=1e-12)
    assert np.ptp(vals) < 2e-4 and np.all(np.abs(vals - 0.1617) < 1e-4)


def test_physical_phase_is_pi_plus_printed(ident):
    # above resonance (r > 1) the lag is obtuse; the paper printed the principal arctan
    assert ident.phase_lag == pytest.approx(np.pi + T2["phase"], abs=1e-3)


def test_F0_and_A_consistent_with_receptance(ident):
    H = linear_receptance(T2["W"], M_PAPER, ident.c, ident.k)
    assert abs(H) * T2["F0"] == pytest.approx(T2["A"], rel=1e-3)
    assert T2["a"] / T2["W"] ** 2 == pytest.approx(T2["A"], rel=1e-3)


def test_eq34_is_eq33_divided_by_printed_mass():
    # Eq. 33: 0.162 x'' + 9.996 x' + 7.947e4 x +- 1.736e11 x^3 = 6.378 cos(854.513 t)
    e = equation_coefficients(0.162, 9.996, 7.947e4, 6.378, 854.513, b=1.736e11).per_unit_mass
    # Eq. 34 printed: 61.7, 4.906e5, 10.716e11, 39.37
    assert e["c_m"] == pytest.approx(61.7, abs=0.05)
    assert e["k_m"] == pytest.approx(4.906e5, abs=50)
    assert e["b_m"] == pytest.approx(10.716e11, abs=5e7)
    assert e["f"] == pytest.approx(39.37, abs=0.005)


def test_eq30_coefficients_from_table2():
    e = equation_coefficients(T2["m"], T2["c"], T2["k"], T2["F0"], T2["W"])
    assert e.b == 0 and e.w_n == pytest.approx(np.sqrt(1.129e5 / 0.162))
    assert e.mu == pytest.approx(9.996 / 0.324)
