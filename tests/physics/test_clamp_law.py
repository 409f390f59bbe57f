"""Tests of the calibrated clamp law (classifier/physics/clamp_law.py) and its calibration."""

import math

import numpy as np
import pytest

from classifier.physics import clamp_law as L
from classifier.physics import clamp_law_fit as F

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


def test_fit_module_law_matches_stored_law():
    C = F.stored_constants()
    for tq in (0.5, 1.0, 5.0, 10.0, 12.0):
        a, b = F.law_with(tq, C), L.clamp_parameters(tq)
        for name in ("m", "k", "c", "b", "F_c", "v_eps"):
            assert float(a[name]) == pytest.approx(float(b[name]), rel=1e-12)


def test_scatter_wider_when_loose():
    s = L.scatter_parameters(TAU)
    for name in ("k", "c", "b", "clearance", "F_c"):
        assert np.all(s[name] > 0)
        assert np.all(np.diff(s[name]) <= 0), name
        assert s[name][0] > s[name][-1], name
    assert np.allclose(s.m, s.m[0]) and 0.0 < s.m[0] < 0.05
    assert np.all(s.nut_factor == L.SIGMA_NUT_FACTOR)


def test_friction_describing_function_limits():
    assert F.friction_df(1e-3) == pytest.approx(1e-3, rel=1e-3)
    assert F.friction_df(1e4) == pytest.approx(4 / math.pi, rel=1e-3)
    r = np.geomspace(1e-3, 1e4, 50)
    assert np.allclose(F.friction_df(r), F.friction_df_quadrature(r), atol=1e-5)


def test_hb_linear_matches_closed_form():
    m, zeta, fn = 0.162, 0.02, 136.0
    wn = 2 * math.pi * fn
    k, c = m * wn * wn, 2 * m * wn * zeta
    r = F.steady_state_sweep(m, k, c, 0.0, 0.0, 0.01, 9.8, f=np.arange(130, 142, 0.01))
    fr = r["f"] / fn
    T = np.sqrt(1 + (2 * zeta * fr) ** 2) / np.sqrt((1 - fr ** 2) ** 2 + (2 * zeta * fr) ** 2)
    assert np.allclose(r["T"], T, rtol=1e-6)


def _check_rows(rows):
    tgt = np.array([[t[2], t[3]] for t in F.TARGETS])
    err = rows - tgt
    assert np.all(np.abs(err[:, 0]) <= F.TOL_F), err
    assert np.all(np.abs(err[:, 1]) <= F.TOL_T), err
    shift = rows[1::2, 0] - rows[::2, 0]
    rise = rows[1::2, 1] - rows[::2, 1]
    assert np.all(shift < 0), shift           # resonance falls 1 g -> 2 g
    assert np.all(rise > 0), rise             # transmissibility rises 1 g -> 2 g
    assert rise[0] >= rise[1] > rise[2], rise  # ordered 1 N m >= 5 N m > 10 N m


def test_six_rows_steady_state():
    _check_rows(F.steady_state_rows())


def test_steady_state_single_valued_and_bounded():
    for tq, ag, _, _ in F.TARGETS:
        _, _, r = F.steady_state_peak(L.clamp_parameters(tq), ag)
        assert r["multi"] == 1 and not r["escaped"]


def test_six_rows_time_domain_sweep():
    """The rig protocol (110 -> 150 Hz at 1 Hz/s from rest, RK4 dt = 1e-4 s): ~7-10 s for the six sweeps."""
    td = F.time_domain_rows()
    _check_rows(td)
    ss = F.steady_state_rows()
    lag = td[:, 0] - ss[:, 0]
    assert np.all((lag > 0.0) & (lag < 0.5)), lag  # an up-sweep lags the steady-state peak slightly
