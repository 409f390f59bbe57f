"""Tests of the alternative clamp law (classifier/physics/clamp_law_alt.py): interface, physics shape,
bad input, the differences from the default law it documents, its steady-state rows against the paper,
(its calibration: tests/calibration/)."""

import math

import numpy as np
import pytest

from classifier.physics import clamp_law as D
from classifier.physics import clamp_law_alt as A

TAU = np.linspace(A.TORQUE_MIN, A.TORQUE_MAX, 2001)
WIDE = np.geomspace(1e-3, 1e3, 4001)   # far beyond the claimed range, both ways


def _summary(law, tau):
    p = law.clamp_parameters(np.asarray(tau, dtype=float))
    wn = np.sqrt(p.k / p.m)
    return {"f_n": wn / (2 * math.pi), "zeta": p.c / (2 * p.m * wn), "b/m": p.b / p.m, "F_c/m": p.F_c / p.m,
            "unseated": p.unseated}


# ---------------------------------------------------------------------------------------------- interface
def test_interface_like_the_default_law():
    assert (A.K_NUT, A.D_BOLT) == (D.K_NUT, D.D_BOLT)
    assert (A.TORQUE_MIN, A.TORQUE_MAX) == (0.5, 12.0)
    p = A.clamp_parameters(5.0)
    assert isinstance(p, D.ClampParameters) and np.ndim(p.k) == 0
    q = A.clamp_parameters([1.0, 5.0, 10.0])
    for name in ("k", "c", "b", "F_c", "v_eps", "clearance", "preload", "m", "unseated"):
        assert q[name].shape == (3,) and np.all(np.isfinite(q[name])), name
    assert float(q.preload[2]) == pytest.approx(10.0 / (0.2 * 5e-3))
    assert isinstance(A.scatter_parameters(5.0), D.ScatterParameters)
    # a lower nut factor gives a higher preload, i.e. a tighter clamp
    lo, hi = A.clamp_parameters(5.0, nut_factor=0.15), A.clamp_parameters(5.0, nut_factor=0.25)
    assert float(lo.preload) > float(hi.preload) and float(lo.F_c) < float(hi.F_c)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), [1.0, -2.0], [5.0, float("nan")]])
def test_bad_torque_raises(bad):
    for fn in (A.clamp_parameters, A.scatter_parameters, A.unseated_fraction):
        with pytest.raises(ValueError, match="torque"):
            fn(bad)


def test_evaluate_with_stored_constants_is_the_law():
    a, b = A.evaluate(TAU, A.constants()), A.clamp_parameters(TAU)
    for name in a.as_dict():
        assert np.array_equal(a[name], b[name]), name


# ------------------------------------------------------------------------------------------------ physics
def test_formulas_against_an_independent_evaluation():
    tau = np.array([0.5, 2.0, 7.5, 12.0])
    P = tau / (0.2 * 5e-3)
    u = np.exp(-P / A.P_CONTACT)
    w = np.exp(-((P / A.P_LOCK) ** 4))
    p = A.clamp_parameters(tau)
    assert np.allclose(p.unseated, u, rtol=1e-13)
    assert np.allclose(p.k, A.K_LOOSE * (1 + A.K_RISE * (1 - w)), rtol=1e-13)
    assert np.allclose(p.F_c, 0.2 * 0.162 * 9.80665 * u, rtol=1e-13)   # mu x the pipe's weight when open


def test_paper_clearance_difference():
    s = A.clamp_parameters([5.0, 10.0]).clearance
    assert s[0] - s[1] == pytest.approx(7.6e-5, rel=1e-9)


@pytest.mark.parametrize("tau", [TAU, WIDE], ids=["0.5-12 N m", "1e-3-1e3 N m"])
def test_monotone_and_finite(tau):
    p = A.clamp_parameters(tau)
    for name in ("k", "c", "b", "F_c", "clearance", "unseated"):
        assert np.all(np.isfinite(p[name])), name
    assert np.all(np.diff(p.k) >= 0) and p.k[-1] > p.k[0]       # the band stiffens as it locks
    assert np.all(np.diff(p.c) >= 0) and p.c[-1] > p.c[0]       # the liner's material damping as it seats
    assert np.all(p.b < 0) and np.all(np.diff(np.abs(p.b)) <= 0)  # softening, largest when loose
    assert np.all(np.diff(p.F_c) <= 0) and np.all(p.F_c >= 0)   # friction only while the contact is open
    assert np.all(np.diff(p.clearance) <= 0) and np.all(p.clearance >= 0)
    assert np.all(np.diff(p.F_c / p.c) <= 0)                    # friction's share falls as it tightens


def test_strictly_monotone_in_the_valid_range():
    p = A.clamp_parameters(TAU)
    for name, sign in (("k", 1), ("c", 1), ("b", 1), ("F_c", -1), ("clearance", -1)):
        assert np.all(sign * np.diff(p[name]) > 0), name


def test_smooth_no_kinks():
    p = A.clamp_parameters(TAU)
    for name in ("k", "c", "b", "F_c", "clearance"):
        d1 = np.diff(p[name])
        d2 = np.diff(d1)
        assert np.max(np.abs(d2)) < 1e-2 * np.max(np.abs(d1)), name


def test_limits_beyond_the_range():
    assert float(A.clamp_parameters(1e-9).F_c) == pytest.approx(0.2 * 0.162 * 9.80665, rel=1e-9)
    p = A.clamp_parameters([1e-9, 1e9])
    assert p.F_c[1] == 0.0 and p.clearance[1] == 0.0
    assert p.k[1] == pytest.approx(A.K_LOOSE * (1 + A.K_RISE), rel=1e-12)
    assert p.k[0] == pytest.approx(A.K_LOOSE, rel=1e-12)
    assert p.c[1] == pytest.approx(A.C_TIGHT, rel=1e-12) and p.b[1] == pytest.approx(A.B_TIGHT, rel=1e-12)


def test_softening_well_far_above_the_rig_amplitudes():
    # x* = sqrt(k / 3|b|) must exceed the 2 g resonance amplitude (~0.7 mm) by a wide margin everywhere
    p = A.clamp_parameters(WIDE)
    assert np.all(np.sqrt(p.k / (3 * np.abs(p.b))) > 1.5e-3)


def test_scatter_follows_this_laws_seating():
    s = A.scatter_parameters(TAU)
    u = A.unseated_fraction(TAU)
    for name, pair in (("k", D.SIGMA_K), ("c", D.SIGMA_C), ("b", D.SIGMA_B), ("F_c", D.SIGMA_FRICTION),
                       ("clearance", D.SIGMA_CLEARANCE)):
        assert np.allclose(s[name], pair[0] + (pair[1] - pair[0]) * u), name
        assert np.all(np.diff(s[name]) < 0), name              # wider when loose
    assert np.all(s.nut_factor == D.SIGMA_NUT_FACTOR)
    # the seating differs: at 10 N m this law's scatter is much closer to the tight values than the default's
    assert float(A.scatter_parameters(10.0).F_c) < float(D.scatter_parameters(10.0).F_c) - 0.02


# ------------------------------------------------------------------- documented differences (docs/clamp-law.md)
def test_changes_between_1_and_5_nm_where_the_default_is_flat():
    a, d = _summary(A, [1.0, 3.0, 5.0]), _summary(D, [1.0, 3.0, 5.0])
    assert a["F_c/m"][2] / a["F_c/m"][0] < 0.55 and d["F_c/m"][2] / d["F_c/m"][0] > 0.9
    assert a["unseated"][1] < 0.65 and d["unseated"][1] > 0.99
    assert (a["zeta"][2] - a["zeta"][0]) > 5 * (d["zeta"][2] - d["zeta"][0])


def test_differences_at_3_nm():
    a, d = _summary(A, 3.0), _summary(D, 3.0)
    assert a["F_c/m"] > 1.25 * d["F_c/m"]          # more friction
    assert a["zeta"] < d["zeta"]                   # less viscous damping
    assert abs(a["f_n"] - d["f_n"]) < 0.2          # the same stiffness (the 1 and 5 N m rows pin it)


def test_differences_at_7_5_nm():
    a, d = _summary(A, 7.5), _summary(D, 7.5)
    assert a["unseated"] < 0.3 < 0.75 < d["unseated"]
    assert a["F_c/m"] < 0.85 * d["F_c/m"]          # the contact has mostly closed
    assert abs(a["b/m"]) > 1.1 * abs(d["b/m"])     # the softening has not faded


def test_dissipation_split_when_loose_and_shape_beyond_10_nm():
    a, d = _summary(A, [1.0, 10.0, 12.0]), _summary(D, [1.0, 10.0, 12.0])
    assert a["F_c/m"][0] > 1.7 * d["F_c/m"][0]     # friction-dominated loose clamp
    assert a["zeta"][0] < 0.95 * d["zeta"][0]
    assert abs(a["b/m"][1] / a["b/m"][0]) > 0.9 > 0.75 > abs(d["b/m"][1] / d["b/m"][0])  # softening split
    assert a["f_n"][2] - d["f_n"][2] > 0.5         # still stiffening beyond 10 N m
    assert abs(a["b/m"][2]) > 1.4 * abs(d["b/m"][2])
    assert a["F_c/m"][2] / a["F_c/m"][0] < 0.2 < 0.3 < d["F_c/m"][2] / d["F_c/m"][0]


# ------------------------------------------------------------------------- steady-state rows vs the paper


# ------------------------------------------------------------------------------ shared calibration code


