"""The Co-Simulation integrator's step-size control against Hairer's, as scipy implements it.

The FMU's DOP853 (fmu_src/ClampPipe/integrator.c) controls the error as Hairer's dop853 does (the 5th-
and 3rd-order estimates, err = |h| err5 / sqrt((err5 + 0.01 err3) n), h_new = h clip(0.9 err^(-1/8),
0.2, 10)), on the scale tol * max(largest |x| so far, |x|) for x and tol * max(that times the natural
angular frequency, |v|) for v. scipy's DOP853 has the same estimator and controller; given that scale
as its absolute tolerance (rtol at its floor), it must take as many steps, plus at most one for each
drive-period boundary, where the FMU ends a step. Too few steps means the error is underestimated (an
answer less accurate than asked for); more, or rejected steps, mean the error scale is wrong (time
spent for nothing). The FMU's doStep reports its counts under logCalls.

The case: the linear oscillator under the paper's harmonic force (136 Hz), started on its steady
state (closed form), so that the largest |x| so far is the amplitude from the first period on; one
doStep of 0.3 s (41 drive periods). And the same with a communication point 1 ns after every period
boundary: each such point costs one short step more, not a climb back from the short step to the
step size the error allows (a factor of at most 10 a step).
"""
import re

import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.integrate import DOP853

from classifier.fmu.session import FmuSession

M, K, C, F0, F_EXC, T_END = 0.162, 1.129e5, 9.996, 6.378, 136.0, 0.3
W = 2 * np.pi * F_EXC
_DET = (K - M * W ** 2) ** 2 + (C * W) ** 2
A_COS, B_SIN = F0 * (K - M * W ** 2) / _DET, F0 * C * W / _DET   # x = A cos(wt) + B sin(wt)
AMPLITUDE, W_N = np.hypot(A_COS, B_SIN), np.sqrt(K / M)
BOUNDARIES = int(T_END * F_EXC)    # drive-period boundaries inside the run


def scipy_counts(tol):
    """Accepted and rejected steps of scipy's DOP853 on (x, v, cos, sin) with the FMU's error scale."""
    def rhs(t, y):
        return np.array([y[1], (F0 * y[2] - C * y[1] - K * y[0]) / M, -W * y[3], W * y[2]])
    solver = DOP853(rhs, 0.0, np.array([A_COS, W * B_SIN, 1.0, 0.0]), T_END, rtol=1e-13,
                    atol=np.array([tol * AMPLITUDE, tol * AMPLITUDE * W_N, tol, tol]))
    steps = 0
    while solver.status == "running":
        solver.step()
        steps += 1
    trials = (solver.nfev - 2) // 12      # 12 evaluations a trial step; 2 for the start and first step size
    return steps, trials - steps


START = dict(spring=1, k=K, b=0.0, excitation=3, F0=F0, f_exc=F_EXC, m=M, c=C, x=A_COS, v=W * B_SIN)
COUNTS = re.compile(r"doStep: .*: (\d+) steps, (\d+) rejected, (\d+) kinks")


def fmu_counts(path, tol):
    """Steps, rejected steps and kinks of one doStep over the whole run (the FMU's logCalls message)."""
    counts = np.zeros(3, int)

    def logger(*args):
        found = COUNTS.search(args[-1].decode())
        if found:
            counts[:] += [int(g) for g in found.groups()]

    simulate_fmu(path, fmi_type="CoSimulation", start_values=START, stop_time=T_END, output_interval=T_END,
                 output=["x"], relative_tolerance=tol, debug_logging=True, logger=logger)
    return counts


def fmu_counts_past_boundaries(path, tol, lag=1e-9):
    """The same, with a communication point lag (s) after every drive-period boundary."""
    times = np.concatenate([[0.0], np.arange(1, BOUNDARIES + 1) / F_EXC + lag, [T_END]])
    with FmuSession(path, "steps", logging=True) as fmu:
        fmu.initialize(START, tolerance=tol)
        for t0, t1 in zip(times[:-1], times[1:]):
            fmu.do_step(t0, t1 - t0)
        found = [COUNTS.search(text) for _, _, text in fmu.messages]
    return np.sum([[int(g) for g in f.groups()] for f in found if f], axis=0)


@pytest.mark.parametrize("tol", [1e-6, 1e-9])
def test_steps_are_hairers_plus_the_period_boundaries(any_fmu, tol):
    _, path = any_fmu
    steps, rejected, kinks = fmu_counts(path, tol)
    ref_steps, ref_rejected = scipy_counts(tol)
    assert kinks == 0
    assert ref_steps <= steps <= ref_steps + BOUNDARIES + 0.02 * ref_steps, \
        f"tol {tol:g}: {steps} steps, scipy's DOP853 {ref_steps} (+ at most {BOUNDARIES} period ends)"
    assert rejected <= ref_rejected + 2, f"tol {tol:g}: {rejected} steps rejected, scipy's DOP853 {ref_rejected}"


def test_the_start_is_the_steady_state():
    """The closed form used as the start: x = A cos(wt) + B sin(wt) solves m x'' + c x' + k x = F0 cos(wt)."""
    t = np.linspace(0.0, 0.01, 7)
    x = A_COS * np.cos(W * t) + B_SIN * np.sin(W * t)
    v = W * (-A_COS * np.sin(W * t) + B_SIN * np.cos(W * t))
    a = -W ** 2 * x
    np.testing.assert_allclose(M * a + C * v + K * x, F0 * np.cos(W * t), atol=1e-12 * F0)


@pytest.mark.parametrize("tol", [1e-6, 1e-9])
def test_a_communication_point_just_past_a_boundary_costs_one_short_step(any_fmu, tol):
    _, path = any_fmu
    steps, rejected, _ = fmu_counts_past_boundaries(path, tol)
    ref_steps, ref_rejected = scipy_counts(tol)
    assert ref_steps <= steps <= ref_steps + 2 * BOUNDARIES + 0.02 * ref_steps, \
        f"tol {tol:g}: {steps} steps, scipy's DOP853 {ref_steps} (+ at most {2 * BOUNDARIES} period ends and points)"
    assert rejected <= ref_rejected + 2
