"""The analytic frequency responses against the FMU's time-domain steady states.

Where the nonlinearity is weak (eps = |b/m| a^2 / w_n^2 <= 0.05) and away from folds (one
branch only), HB1 is within 1 % of the FMU's fixed-frequency amplitude and multiple
scales within 2 % near resonance.
"""
import numpy as np
import pytest

from classifier.fmu import ClampPipe
from classifier.physics.harmonic_balance import hb1_force_response
from classifier.physics.multiple_scales import ms_amplitude

M, K, C, F0 = 0.162, 1.129e5, 9.996, 2.0
WN = np.sqrt(K / M)


@pytest.fixture(scope="module")
def fmu():
    with ClampPipe(2) as f:
        yield f


def fmu_amplitude(fmu, b, W, c=C, F=F0):
    f_hz = W / (2 * np.pi)
    settle = 30 * 2 * M / c          # 30 time constants 1/(zeta w_n)
    t_end = np.ceil(settle * f_hz) / f_hz
    r = fmu.run(dict(spring=1, m=M, k=K, c=c, b=b, excitation=3, F0=F, f_exc=f_hz), stop_time=t_end,
                output_interval=t_end / 2, outputs=["x_amp"])
    assert r.ok, r.message
    return r.values["x_amp"][-1]


@pytest.mark.parametrize("b", [1.0e11, -1.0e11], ids=["hardening", "softening"])
def test_hb1_within_one_percent(fmu, b):
    W = WN * np.array([0.85, 0.93, 0.97, 1.0, 1.03, 1.08, 1.15])
    hb = hb1_force_response(W, M, C, K, b, F0)
    checked = 0
    for i, w in enumerate(W):
        if hb.n_branches[i] != 1:
            continue                                 # near a fold: not compared
        a_hb = float(np.nanmax(hb.a[i]))
        assert hb.eps[i][np.isfinite(hb.eps[i])].max() <= 0.05
        assert fmu_amplitude(fmu, b, w) == pytest.approx(a_hb, rel=0.01)
        checked += 1
    assert checked >= 5


@pytest.mark.parametrize("b", [5.0e10, -5.0e10], ids=["hardening", "softening"])
def test_multiple_scales_within_two_percent_near_resonance(fmu, b):
    """Multiple scales is first order in damping and detuning: compared at the rig's damping
    ratio (0.019, Tables 3-5) within 1 % of resonance, where its own linear error is small."""
    c, f0 = 0.019 * 2 * np.sqrt(K * M), 1.0
    W = WN * np.array([0.99, 0.995, 1.0, 1.005, 1.01])
    ms = ms_amplitude(W, WN, c / (2 * M), b / M, f0 / M)
    for i, w in enumerate(W):
        assert ms.n_branches[i] == 1
        assert np.nanmax(ms.eps[i]) <= 0.05
        assert fmu_amplitude(fmu, b, w, c=c, F=f0) == pytest.approx(float(np.nanmax(ms.a[i])), rel=0.02)


def test_the_comparison_is_nonlinear(fmu):
    """At these levels the cubic moves the response measurably: the linear answer is off by > 2 %."""
    w = WN * 1.03
    linear = fmu_amplitude(fmu, 0.0, w)
    assert abs(fmu_amplitude(fmu, 1.0e11, w) / linear - 1) > 0.02
