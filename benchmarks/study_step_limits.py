"""What sets the ClampPipe FMU's step count on the rig sweep, and what other methods would save.
Run: ``python benchmarks/study_step_limits.py`` (about a minute).

The FMU's Co-Simulation integrator is DOP853 (order 8). This study measures, on the 5 N m clamp
of the benchmark (1 g base sweep 110 -> 150 Hz at 1 Hz/s, resonance near 25.7 s):

1. solve_ivp DOP853's steps per drive period through the resonance for the clamp as it is, for the
   same clamp without its friction F_c tanh(v / v_eps), and for the linear clamp (b = F_c = 0):
   how much of the error at the clamp's step count is the friction's, and so what a method that
   integrates the linear oscillator exactly could save at best;
2. fixed steps per period N, 0.3 s at resonance, the error of DOP853 against that of Gauss-Legendre
   collocation with 6 and 8 stages (order 12 and 16, implicit; solved by simplified Newton with the
   Jacobian at each step's start): the steps a much higher-order method needs at equal error;
3. the same fixed-step DOP853 with the friction's tanh carried as a state, phi' = (1 - phi^2) v' / v_eps
   (no exp and no division in the stages, phi reset to tanh(v / v_eps) at each step's start): whether
   that cheaper right-hand side is usable;
4. adaptive steps: solve_ivp DOP853 against 8-stage Gauss collocation whose step size is controlled
   by an estimate of its local error of the right order, the integral of the collocation polynomial's
   defect u' - f(t, u) by an interpolatory rule on the nodes and s + 1 points between them (the
   defect vanishes at the nodes): trial steps, accepted steps and right-hand sides evaluated per
   period, at the error they reach.

Every comparison is with DOP853 in the same run. The error is max |x - x_ref| / max |x_ref| at the
step points, x_ref from solve_ivp DOP853 at rtol 1e-13.
"""
from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as dop

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from classifier.physics.clamp_law import clamp_parameters  # noqa: E402

P = clamp_parameters(5.0)
M, K, C, B, FC, VE = (float(P[n]) for n in ("m", "k", "c", "b", "F_c", "v_eps"))
A_BASE = 9.8                       # m/s^2, the 1 g of the benchmark
F0, RATE = 110.0, 1.0              # Hz, Hz/s
WINDOW = (25.5, 25.8)              # s, fixed-step comparison (the resonance)
STEPS_PER_PERIOD = (4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 40)
ERROR_LEVELS = (5e-5, 1.5e-6, 1.4e-8)   # the FMU's errors at tolerance 1e-6 / 1e-8 / 1e-10


def drive(t):
    return A_BASE * np.sin(2 * np.pi * (F0 * t + 0.5 * RATE * t * t))


def dv(t, x, v, b=B, fc=FC):
    """v' of the clamp (m/s^2), vectorised over stages."""
    return -(C * v + K * x + b * x ** 3 + fc * np.tanh(v / VE)) / M - drive(t)


def rhs(b=B, fc=FC):
    return lambda t, y: [y[1], dv(t, y[0], y[1], b, fc)]


def start_state(t0: float, b=B, fc=FC) -> np.ndarray:
    return solve_ivp(rhs(b, fc), (0.0, t0), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-18).y[:, -1]


def periods(t0: float, t1: float) -> float:
    return F0 * (t1 - t0) + 0.5 * RATE * (t1 * t1 - t0 * t0)


def part1() -> None:
    t0, t1 = 24.0, 28.0
    print(f"1. solve_ivp DOP853, steps per drive period over {t0:g}-{t1:g} s (through the resonance)")
    print(f"   {'rtol':>6s} {'clamp':>7s} {'no friction':>12s} {'linear':>7s} {'oscillator share':>17s}")
    cases = {"clamp": (B, FC), "no friction": (B, 0.0), "linear": (0.0, 0.0)}
    starts = {name: start_state(t0, *bf) for name, bf in cases.items()}
    for rtol in (1e-6, 1e-8, 1e-10):
        n = {name: len(solve_ivp(rhs(*bf), (t0, t1), starts[name], method="DOP853", rtol=rtol,
                                 atol=rtol * 1e-6).t) / periods(t0, t1) for name, bf in cases.items()}
        print(f"   {rtol:6.0e} {n['clamp']:7.1f} {n['no friction']:12.1f} {n['linear']:7.1f}"
              f" {(n['no friction'] / n['clamp']) ** 8:16.0%}")
    print("   oscillator share: (no friction / clamp)^8, the part of the clamp's error at its step count that is the"
          " friction-free clamp's (DOP853's error goes as h^8); the rest is the friction's, so a method exact for"
          " the linear oscillator would save about that share of the error and hardly a step")


def gauss_tableau(s: int):
    """Gauss-Legendre collocation: nodes c, matrix A and weights b of the s-stage method (order 2 s)."""
    x, _ = leggauss(s)
    c = 0.5 * (x + 1.0)
    vander = np.vander(c, s, increasing=True)
    a = np.empty((s, s))
    w = np.empty(s)
    for j in range(s):
        coef = np.linalg.solve(vander, np.eye(s)[j])        # Lagrange basis l_j as a power series
        integral = coef / np.arange(1, s + 1)                 # of int_0^sigma l_j
        a[:, j] = [np.sum(integral * ci ** np.arange(1, s + 1)) for ci in c]
        w[j] = integral.sum()
    return c, a, w


def stage_derivatives(t: float, c: np.ndarray, h: float, z: np.ndarray) -> np.ndarray:
    """(x', v') at the stage points t + c h, z = (x, v) per stage."""
    return np.column_stack([z[:, 1], dv(t + c * h, z[:, 0], z[:, 1])])


def collocation_solve(c, a, t: float, y: np.ndarray, h: float, z: np.ndarray, tol: np.ndarray):
    """The stages z (s, 2) of collocation (c, a) over [t, t + h] from y, by simplified Newton with
    the Jacobian at (t, y), from the guess z, until every |dz| <= tol (m, m/s); returns z and the
    number of sweeps (each s right-hand sides)."""
    s = len(c)
    x0, v0 = y
    jac = np.array([[0.0, 1.0], [-(K + 3 * B * x0 * x0) / M, -(C + FC / (VE * np.cosh(v0 / VE) ** 2)) / M]])
    newton = np.linalg.inv(np.eye(2 * s) - h * np.kron(a, jac))
    z = z.copy()
    for sweep in range(1, 51):
        dz = -(newton @ (z - y - h * a @ stage_derivatives(t, c, h, z)).reshape(-1)).reshape(s, 2)
        z += dz
        if np.all(np.abs(dz) <= tol):
            break
    return z, sweep


def gauss_run(s: int, n: int, y0: np.ndarray, tight: float):
    """Fixed step 1 / (n f_drive); returns the step times and x."""
    c, a, w = gauss_tableau(s)
    t, y = WINDOW[0], y0.copy()
    ts, xs = [t], [y[0]]
    f_prev = None
    while t < WINDOW[1] - 1e-12:
        h = min(1.0 / (F0 + RATE * t) / n, WINDOW[1] - t)    # the last step ends on the window
        guess = np.tile(y, (s, 1)) + (h * a @ f_prev if f_prev is not None else 0.0)
        z, _ = collocation_solve(c, a, t, y, h, guess, np.array([tight, np.inf]))
        f_prev = stage_derivatives(t, c, h, z)
        y = y + h * w @ f_prev
        t += h
        ts.append(t)
        xs.append(y[0])
    return np.array(ts), np.array(xs)


def dop853_run(n: int, y0: np.ndarray, tanh_state: bool = False):
    """Fixed-step DOP853; with ``tanh_state`` the friction's tanh is a third component phi."""
    a, w, c = dop.A[:12, :12], dop.B, dop.C[:12]
    t, y = WINDOW[0], np.array([y0[0], y0[1], np.tanh(y0[1] / VE)])
    ts, xs = [t], [y[0]]
    while t < WINDOW[1] - 1e-12:
        h = min(1.0 / (F0 + RATE * t) / n, WINDOW[1] - t)    # the last step ends on the window
        y[2] = np.tanh(y[1] / VE)
        k = np.zeros((12, 3))
        for i in range(12):
            z = y + h * a[i, :i] @ k[:i]
            ti = t + c[i] * h
            if tanh_state:
                acc = -(C * z[1] + K * z[0] + B * z[0] ** 3 + FC * z[2]) / M - drive(ti)
                k[i] = (z[1], acc, (1.0 - z[2] ** 2) * acc / VE)
            else:
                k[i] = (z[1], dv(ti, z[0], z[1]), 0.0)
        y = y + h * w @ k
        t += h
        ts.append(t)
        xs.append(y[0])
        if not np.all(np.isfinite(y)):
            break
    return np.array(ts), np.array(xs)


def steps_at(errors: dict[int, float], level: float) -> float:
    """Steps per period at error ``level``, log-log interpolated; nan outside the runs."""
    ns = sorted(errors)
    for n0, n1 in zip(ns, ns[1:]):
        e0, e1 = errors[n0], errors[n1]
        if e0 >= level >= e1 and e0 > e1:
            return float(np.exp(np.log(n0) + (np.log(level) - np.log(e0)) * np.log(n1 / n0) / np.log(e1 / e0)))
    return float("nan")


def part2_3() -> None:
    y0 = start_state(WINDOW[0])
    ref = solve_ivp(rhs(), WINDOW, y0, method="DOP853", rtol=1e-13, atol=1e-19, dense_output=True)
    scale = float(np.max(np.abs(ref.y[0])))

    def error(run) -> float:
        ts, xs = run
        if len(xs) < 2 or not np.all(np.isfinite(xs)) or ts[-1] < WINDOW[1] - 1e-9:
            return float("inf")
        return float(np.max(np.abs(xs - ref.sol(ts)[0])) / scale)

    methods = {"DOP853": lambda n: dop853_run(n, y0),
               "Gauss 6": lambda n: gauss_run(6, n, y0, 1e-15 * scale),
               "Gauss 8": lambda n: gauss_run(8, n, y0, 1e-15 * scale),
               "DOP853, tanh as state": lambda n: dop853_run(n, y0, tanh_state=True)}
    errors = {name: {} for name in methods}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)   # the tanh-as-state runs overflow
        for name, run in methods.items():
            for n in STEPS_PER_PERIOD:
                errors[name][n] = error(run(n))
    print(f"2./3. fixed steps per drive period N, {WINDOW[0]:g}-{WINDOW[1]:g} s: error of x")
    print("   " + f"{'N':>3s} " + " ".join(f"{name:>22s}" for name in methods))
    for n in STEPS_PER_PERIOD:
        print("   " + f"{n:3d} " + " ".join(f"{errors[name][n]:22.1e}" for name in methods))
    print("   steps per period at the FMU's three error levels, and against DOP853:")
    base = {level: steps_at(errors["DOP853"], level) for level in ERROR_LEVELS}
    for name in ("DOP853", "Gauss 6", "Gauss 8"):
        cells = []
        for level in ERROR_LEVELS:
            n = steps_at(errors[name], level)
            cells.append(f"{level:.1e}: {n:5.1f} ({n / base[level]:.2f}x)")
        print(f"   {name:>8s}  " + "   ".join(cells))
    print("   (a Gauss step is an implicit solve, each simplified-Newton sweep of it 6 or 8 right-hand sides, against"
          " DOP853's 12 explicit stages; inf: the run diverged)")


def gauss_adaptive(s: int, tol: float, y0: np.ndarray, scale: float):
    """Gauss collocation with step-size control on a defect-based estimate of the local error (see
    the module docstring, 4.); returns (step times, x, trial steps, right-hand sides evaluated)."""
    c, a, w = gauss_tableau(s)
    powers = np.arange(s)
    coef = np.linalg.solve(np.vander(c, s, increasing=True), np.eye(s))        # l_j = sum_p coef[p, j] sigma^p

    def basis(sigma):            # l_j(sigma) and int_0^sigma l_j, [point, j]
        return (sigma[:, None] ** powers) @ coef, (sigma[:, None] ** (powers + 1)) @ (coef / (powers + 1)[:, None])

    extra = np.concatenate([[0.0], 0.5 * (c[1:] + c[:-1]), [1.0]])            # s + 1 points off the nodes
    nodes = np.concatenate([c, extra])
    weights = np.linalg.solve(np.vander(nodes, len(nodes), increasing=True).T, 1.0 / np.arange(1, len(nodes) + 1))
    w_extra = weights[s:]                          # the defect vanishes at the nodes: their weights drop out
    ell_extra, int_extra = basis(extra)
    sc = np.array([scale, scale * np.sqrt(K / M)]) * tol
    t, y, h, prev, trials, evaluations = WINDOW[0], y0.copy(), 1.0 / (F0 + RATE * WINDOW[0]) / 8, None, 0, 0
    ts, xs = [t], [y[0]]
    while t < WINDOW[1] - 1e-12:
        h = min(h, WINDOW[1] - t)
        trials += 1
        if prev is None:
            guess = np.tile(y, (s, 1))
        else:                                      # the previous step's collocation polynomial, extrapolated
            y_prev, h_prev, f_prev = prev
            guess = y_prev + h_prev * basis(1.0 + c * h / h_prev)[1] @ f_prev
        z, sweeps = collocation_solve(c, a, t, y, h, guess, 0.01 * sc)
        evaluations += s * sweeps
        f = stage_derivatives(t, c, h, z)
        u, du = y + h * int_extra @ f, ell_extra @ f                 # the polynomial off the nodes
        defect = du - np.column_stack([u[:, 1], dv(t + extra * h, u[:, 0], u[:, 1])])
        evaluations += 2 * s + 1
        est = float(np.max(np.abs(h * w_extra @ defect) / sc))     # ~ the local error, O(h^(2s+1))
        factor = min(3.0, max(0.2, 0.9 * est ** (-1.0 / (2 * s + 1)))) if est > 0 else 3.0
        if est > 1.0:
            h *= factor
            continue
        prev = (y.copy(), h, f)
        y = y + h * w @ f
        t += h
        ts.append(t)
        xs.append(y[0])
        h *= factor
    return np.array(ts), np.array(xs), trials, evaluations


def part4() -> None:
    y0 = start_state(WINDOW[0])
    ref = solve_ivp(rhs(), WINDOW, y0, method="DOP853", rtol=1e-13, atol=1e-19, dense_output=True)
    scale = float(np.max(np.abs(ref.y[0])))
    n_periods = periods(*WINDOW)
    print(f"4. adaptive steps, {WINDOW[0]:g}-{WINDOW[1]:g} s, per drive period: trial steps (accepted) and"
          f" right-hand sides evaluated, at the error reached")
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        sol = solve_ivp(rhs(), WINDOW, y0, method="DOP853", rtol=rtol, atol=rtol * 1e-6)
        error = np.max(np.abs(sol.y[0] - ref.sol(sol.t)[0])) / scale
        print(f"   DOP853  rtol {rtol:6.0e}: error {error:7.1e}, {sol.nfev / 12 / n_periods:5.1f} trials"
              f" ({(len(sol.t) - 1) / n_periods:4.1f}), {sol.nfev / n_periods:6.0f} right-hand sides")
    for tol in (1e-5, 1e-6, 1e-8, 1e-10):
        ts, xs, trials, evaluations = gauss_adaptive(8, tol, y0, scale)
        error = np.max(np.abs(xs - ref.sol(ts)[0])) / scale
        print(f"   Gauss 8 tol  {tol:6.0e}: error {error:7.1e}, {trials / n_periods:5.1f} trials"
              f" ({(len(ts) - 1) / n_periods:4.1f}), {evaluations / n_periods:6.0f} right-hand sides")
    print("   the order-16 method accepts half DOP853's steps or fewer, but each is an implicit solve (about four"
          " simplified-Newton sweeps of 8 right-hand sides) whose solution and error estimate take 2 s + 1 more:"
          " it evaluates the right-hand side more often than DOP853 at equal error")


def main():
    part1()
    part2_3()
    part4()


if __name__ == "__main__":
    main()
