"""Describing function of the tanh friction against an independent quadrature and its limits."""
import numpy as np
import pytest

from classifier.physics.describing import cubic_stiffness_gain, friction_gain


def _fourier_reference(r, n=200001):
    """First sine Fourier coefficient of tanh(r sin(phi)) over a full period (trapezoid, periodic = spectral)."""
    phi = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return 2.0 * np.mean(np.tanh(r * np.sin(phi)) * np.sin(phi))


@pytest.mark.parametrize("r", [1e-4, 3e-3, 0.05, 0.7, 1.0, 2.5, 6.0, 40.0, 800.0, 5e3])
def test_gain_equals_fundamental_of_tanh(r):
    assert friction_gain(r) == pytest.approx(_fourier_reference(r), rel=2e-6, abs=1e-12)


def test_limits_viscous_and_coulomb():
    assert friction_gain(1e-6) == pytest.approx(1e-6, rel=1e-9)   # F_c tanh(v/v_eps) ~ (F_c/v_eps) v
    assert friction_gain(1e7) == pytest.approx(4 / np.pi, rel=1e-12)  # Coulomb: 4 F_c / pi
    r = np.geomspace(1e-4, 1e4, 400)
    g = friction_gain(r)
    assert np.all(np.diff(g) > 0) and np.all(g < 4 / np.pi) and np.all(g <= r)
    assert np.allclose(friction_gain(-r), -g)


def test_cubic_gain_is_three_quarters():
    a = 2e-4
    theta = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    fundamental = 2 * np.mean(-1.2e10 * (a * np.cos(theta)) ** 3 * np.cos(theta)) / a
    assert cubic_stiffness_gain(-1.2e10, a) == pytest.approx(fundamental, rel=1e-12)
