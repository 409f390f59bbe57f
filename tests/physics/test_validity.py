import warnings

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from classifier.physics.validity import (
    WeakNonlinearityWarning, nonlinearity_eps, simulate_until_escape, softening_well,
    warn_if_hb1_invalid, warn_if_ms_invalid)


def test_eps_definition():
    assert nonlinearity_eps(2e-4, 800.0, -5e10) == pytest.approx(5e10 * 4e-8 / 6.4e5)


def test_thresholds():
    with pytest.warns(WeakNonlinearityWarning):
        warn_if_ms_invalid([0.05, 0.2])
    with pytest.warns(WeakNonlinearityWarning):
        warn_if_hb1_invalid([0.6], alpha=-1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_if_ms_invalid([0.05, np.nan])
        warn_if_hb1_invalid([0.6], alpha=1.0)


def test_softening_well_of_eq33():
    k, b = 7.947e4, 1.736e11
    w = softening_well(k, b)
    res = minimize_scalar(lambda x: -(k * x - b * x**3), bounds=(0, 1e-3), method="bounded",
                          options={"xatol": 1e-12})
    assert w.x_star == pytest.approx(res.x, rel=1e-5)
    assert w.x_star == pytest.approx(3.9e-4, rel=0.01)  # BRIEF: x* ~ 3.9e-4 m
    assert w.force_max == pytest.approx(-res.fun, rel=1e-8)
    assert k * w.x_barrier - b * w.x_barrier**3 == pytest.approx(0, abs=1e-9)
    # BRIEF: forced response near resonance ~ F0 / (c w) ~ 9e-4 m > barrier
    assert 6.378 / (9.996 * np.sqrt(4.906e5)) > w.x_barrier


def test_escape_detected_and_terminates():
    r = simulate_until_escape(0.162, 9.996, 7.947e4, -1.736e11, 6.378, 600.0, 0.3)
    assert r["escaped"] and 0 < r["t_escape"] < 0.3
    # at the paper's drive frequency 854.5 rad/s the response stays in the well, near linear
    r = simulate_until_escape(0.162, 9.996, 7.947e4, -1.736e11, 6.378, 854.513, 0.3)
    lin = 6.378 / abs(7.947e4 - 0.162 * 854.513**2 + 9.996j * 854.513)
    assert not r["escaped"] and r["x_max_late"] == pytest.approx(lin, rel=0.15)
