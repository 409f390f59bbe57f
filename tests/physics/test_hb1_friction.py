"""HB1 with friction against the package's friction-free HB1, the linear closed form, and the FMU."""
import numpy as np

from classifier.physics.hb1_friction import amplitude_roots, follow_branch, hb1_sweep
from classifier.physics.clamp import ClampParameters
from classifier.physics.harmonic_balance import hb1_base_response, linear_transmissibility

G = 9.80665


def test_linear_matches_closed_form():
    p = ClampParameters(0.162, 1.2e5, 5.0)
    f = np.linspace(100, 170, 301)
    T, _ = hb1_sweep(f, 1.0, "up", p, G)
    assert np.allclose(T, linear_transmissibility(2 * np.pi * f / p.w_n, p.zeta), rtol=1e-10)


def test_cubic_without_friction_matches_existing_hb1_all_branches():
    p = ClampParameters(0.162, 1.2e5, 3.0, b=-3e10)
    W = 2 * np.pi * np.linspace(120, 150, 301)
    ours = amplitude_roots(W, 2 * G, p)
    ref = hb1_base_response(W, p.m, p.c, p.k, p.b, 2 * G, warn=False).a
    assert np.isfinite(ref).sum() > W.size  # the test covers a bistable band
    assert ours.shape[1] == 3
    assert np.allclose(np.sort(ours, axis=1), ref, rtol=1e-9, equal_nan=True)


def test_up_and_down_sweeps_take_different_branches_in_the_bistable_band():
    p = ClampParameters(0.162, 1.2e5, 3.0, b=-3e10)
    f = np.linspace(120, 150, 601)
    up, _ = hb1_sweep(f, 2.0, "up", p, G)
    down, _ = hb1_sweep(f, 2.0, "down", p, G)
    W = 2 * np.pi * f
    r = hb1_base_response(W, p.m, p.c, p.k, p.b, 2 * G, warn=False)
    bistable = np.isfinite(r.T).sum(axis=1) == 3
    # softening: the down-sweep stays on the resonant (upper) branch, the up-sweep on the lower one
    assert np.allclose(down[bistable], np.nanmax(r.T, axis=1)[bistable], rtol=1e-8)
    assert np.allclose(up[bistable], np.nanmin(r.T, axis=1)[bistable], rtol=1e-8)


def test_small_velocity_friction_is_viscous():
    """v << v_eps: F_c tanh(v/v_eps) ~ (F_c / v_eps) v, i.e. extra damping c' = F_c / v_eps."""
    p = ClampParameters(0.162, 1.2e5, 4.0, F_c=0.05, v_eps=50.0)
    q = ClampParameters(0.162, 1.2e5, 4.0 + 0.05 / 50.0)
    f = np.linspace(120, 150, 121)
    assert np.allclose(hb1_sweep(f, 1.0, "up", p, G)[0], hb1_sweep(f, 1.0, "up", q, G)[0], rtol=1e-6)


def test_follow_branch_stays_then_jumps():
    roots = np.array([[1.0, np.nan, np.nan], [1.2, 3.0, 5.0], [1.4, 2.0, 6.0], [7.0, np.nan, np.nan]])
    assert follow_branch(roots).tolist() == [1.0, 1.2, 1.4, 7.0]
