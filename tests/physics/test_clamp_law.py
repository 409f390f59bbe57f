"""Tests of the calibrated clamp law (classifier/physics/clamp_law.py); its calibration: tests/calibration/."""

import numpy as np
import pytest

from classifier.physics import clamp_law as L

TAU = np.linspace(L.TORQUE_MIN, L.TORQUE_MAX, 2001)


@pytest.fixture(scope="module")
def law_grid():
    return L.clamp_parameters(TAU)


def test_vectorised_and_scalar():
    p = L.clamp_parameters(5.0)
    assert np.ndim(p.k) == 0 and float(p.m) == pytest.approx(0.162)
    q = L.clamp_parameters([1.0, 5.0, 10.0])
    for name in ("k", "c", "b", "F_c", "v_eps", "clearance", "preload", "m"):
        assert q[name].shape == (3,)
        assert np.all(np.isfinite(q[name]))
    assert float(q.preload[2]) == pytest.approx(10.0 / (0.2 * 5e-3))
    assert set(p.as_dict()) >= {"k", "c", "b", "F_c", "v_eps", "clearance", "preload", "m"}


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_torque_raises(bad):
    with pytest.raises(ValueError):
        L.clamp_parameters(bad)


def test_paper_clearance_difference():
    s = L.clamp_parameters([5.0, 10.0]).clearance
    assert s[0] - s[1] == pytest.approx(7.6e-5, rel=1e-9)


def test_monotone_over_valid_range(law_grid):
    p = law_grid
    assert np.all(np.diff(p.preload) > 0)
    assert np.all(np.diff(p.k) > 0)                # support stiffness rises with torque
    assert np.all(np.diff(p.clearance) < 0)        # clearance grows as torque falls
    assert np.all(p.b < 0)                         # softening
    assert np.all(np.diff(np.abs(p.b)) < 0)        # softening grows as the clamp loosens
    assert np.all(np.diff(p.F_c) < 0)              # friction grows as the clamp loosens
    assert np.all(np.diff(p.F_c / p.c) < 0)        # friction's share of the damping grows as it loosens
    assert np.all(p.F_c > 0) and np.all(p.clearance > 0)


def test_friction_vanishes_when_tight():
    f = L.clamp_parameters([1.0, 10.0, 30.0, 100.0]).F_c
    assert f[1] < 0.6 * f[0]
    assert f[2] < 0.05 * f[0] and f[3] < 1e-3 * f[0]


def test_smooth_no_kinks(law_grid):
    h = TAU[1] - TAU[0]
    for name in ("k", "c", "b", "F_c", "clearance"):
        y = law_grid[name]
        d1 = np.diff(y) / h
        d2 = np.diff(d1)
        # a kink would show as one second difference much larger than its neighbours
        assert np.max(np.abs(d2)) < 1e-2 * np.max(np.abs(d1)) + 1e-30, name


def test_extrapolation_finite():
    p = L.clamp_parameters([1e-3, 0.1, 50.0, 1e3])
    for name in ("k", "c", "b", "F_c", "clearance"):
        assert np.all(np.isfinite(p[name]))
    assert float(p.k[-1]) == pytest.approx(L.K_TIGHT, rel=1e-6)


def test_scatter_wider_when_loose():
    s = L.scatter_parameters(TAU)
    for name in ("k", "c", "b", "clearance", "F_c"):
        assert np.all(s[name] > 0)
        assert np.all(np.diff(s[name]) <= 0), name
        assert s[name][0] > s[name][-1], name
    assert np.allclose(s.m, s.m[0]) and 0.0 < s.m[0] < 0.05
    assert np.all(s.nut_factor == L.SIGMA_NUT_FACTOR)


