"""Calibration of the clamp law (classifier/physics/clamp_law.py) against the paper's Tables 3-5.

Run ``python -m classifier.physics.clamp_law_fit`` to print, for the stored law, the six rig rows: target,
steady-state (HB1 up-sweep branch) and time-domain (the rig protocol) resonance frequency and peak
transmissibility, the errors and the constants. ``--fit`` re-runs the calibration from scratch (HB1 least
squares, then two rounds of correcting the targets by the time-domain sweep lag), ~1-2 min.

Contents
--------
- ``friction_df``: first-harmonic describing function of tanh friction, by Gauss-Legendre quadrature.
- ``steady_state_sweep`` / ``steady_state_rows``: single-harmonic balance of
  m x'' + c v + k x + b x^3 + F_c tanh(v/v_eps) = -m A sin(w t), followed along the up-sweep branch.
- ``sweep_time_domain`` / ``time_domain_rows``: fixed-step RK4 of the rig protocol (110 -> 150 Hz at 1 Hz/s,
  from rest), fundamental of a_abs fitted per drive period (least squares with harmonics 0-3), peak located by
  a parabola through the periods around the maximum. ``sweep_time_domain_ivp`` is the solve_ivp
  (DOP853, rtol 1e-8) cross-check.
- ``calibrate``: the least-squares calibration shared by the default and the alternative law
  (classifier/physics/clamp_law_alt_fit.py); ``fit``: the default law's calibration.

Only numpy/scipy and classifier.physics.clamp_law are used.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from classifier.physics import clamp_law as law

from ..units import G_PAPER  # noqa: E402 (m/s^2)
F_START, F_STOP, SWEEP_RATE = 110.0, 150.0, 1.0  # Hz, Hz, Hz/s (paper, Sec. III)

# Tables 3-5: (torque N m, level g, resonance Hz, transmissibility)
TARGETS = (
    (1.0, 1.0, 135.7, 25.70),
    (1.0, 2.0, 132.8, 26.87),
    (5.0, 1.0, 134.4, 26.24),
    (5.0, 2.0, 132.8, 27.28),
    (10.0, 1.0, 136.5, 25.62),
    (10.0, 2.0, 134.4, 25.88),
)
TOL_F, TOL_T = 1.0, 1.0  # Hz, - (brief, section 2)

# ------------------------------------------------------------------------------------------------
# Describing function of tanh friction:  F_c tanh(V sin psi / v_eps) ~ F_c G(V / v_eps) sin psi,
# G(r) = (4/pi) int_0^{pi/2} tanh(r sin psi) sin psi dpsi;  G ~ r (r << 1), G -> 4/pi (r >> 1).
# ------------------------------------------------------------------------------------------------
_GX, _GW = np.polynomial.legendre.leggauss(400)
_PSI = (_GX + 1.0) * np.pi / 4.0
_WQ = _GW * np.pi / 4.0


def friction_df_quadrature(r):
    """G(r) by 400-point Gauss-Legendre quadrature (r = velocity amplitude / v_eps)."""
    r = np.asarray(r, dtype=float)
    return (4.0 / np.pi) * np.sum(np.tanh(r[..., None] * np.sin(_PSI)) * np.sin(_PSI) * _WQ, axis=-1)


_LR = np.linspace(np.log(1e-4), np.log(1e5), 6001)
_GT = friction_df_quadrature(np.exp(_LR))


def friction_df(r):
    """G(r), tabulated from the quadrature (log-spaced, linear interpolation; |error| < 1e-6)."""
    r = np.asarray(r, dtype=float)
    out = np.interp(np.log(np.clip(r, 1e-4, 1e5)), _LR, _GT)
    return np.where(r < 1e-4, r, out)


# ------------------------------------------------------------------------------------------------
# Steady state: HB1
# ------------------------------------------------------------------------------------------------
_AGRID = np.geomspace(1e-6, 5e-3, 300)  # m, relative-displacement amplitudes scanned for roots
F_GRID = np.arange(122.0, 148.0 + 1e-9, 0.05)  # Hz


def _hb_residual(a, w, m, k, c, b, fc, veps, acc):
    keq = k + 0.75 * b * a * a
    return (keq - m * w * w) ** 2 * a * a + (c * w * a + fc * friction_df(a * w / veps)) ** 2 - (m * acc) ** 2


def steady_state_sweep(m, k, c, b, fc, veps, acc, f=F_GRID):
    """HB1 frequency response along an up-sweep.

    All roots a(w) of [(k + 3/4 b a^2 - m w^2)^2 a^2 + (c w a + F_c G(a w / v_eps))^2] = (m acc)^2 are found
    on a log grid (bisection); the branch is followed upward in frequency (nearest root; where a branch ends,
    the sweep jumps to the remaining one). Returns dict f (Hz), a (m), T (fundamental |a_abs| / acc),
    multi (max number of coexisting solutions; > 1 means a bistable band), escaped (True where no bounded
    solution exists: the softening well is exceeded).
    """
    f = np.asarray(f, dtype=float)
    w = 2.0 * np.pi * f
    R = _hb_residual(_AGRID[None, :], w[:, None], m, k, c, b, fc, veps, acc)
    if b < 0:  # beyond the top of the softening well the cubic model is meaningless: cut the scan there
        a_top = math.sqrt(k / (-3.0 * b))
        R = np.where(_AGRID[None, :] < a_top, R, np.nan)
    sg = np.sign(R)
    ii, jj = np.nonzero(sg[:, :-1] * sg[:, 1:] < 0)
    lo, hi = np.log(_AGRID[jj]), np.log(_AGRID[jj + 1])
    wl, rlo = w[ii], R[ii, jj]
    for _ in range(36):
        mid = 0.5 * (lo + hi)
        rm = _hb_residual(np.exp(mid), wl, m, k, c, b, fc, veps, acc)
        same = np.sign(rm) == np.sign(rlo)
        lo = np.where(same, mid, lo)
        rlo = np.where(same, rm, rlo)
        hi = np.where(same, hi, mid)
    roots = np.exp(0.5 * (lo + hi))
    bounds = np.searchsorted(ii, np.arange(len(f) + 1))
    amps = np.full(len(f), np.nan)
    prev = None
    for i in range(len(f)):
        rr = roots[bounds[i]:bounds[i + 1]]
        if len(rr) == 0:
            prev = None
            continue
        a = rr.min() if prev is None else rr[np.argmin(np.abs(np.log(rr / prev)))]
        amps[i] = a
        prev = a
    keq = k + 0.75 * b * amps ** 2
    fr = fc * friction_df(amps * w / veps)
    T = np.sqrt((keq * amps) ** 2 + (c * w * amps + fr) ** 2) / m / acc
    return {"f": f, "a": amps, "T": T, "multi": int(np.diff(bounds).max()), "escaped": bool(np.isnan(amps).any())}


def _parabolic_peak(f, y):
    i = int(np.nanargmax(y))
    i = min(max(i, 1), len(f) - 2)
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2.0 * y1 + y2
    d = float(np.clip(0.5 * (y0 - y2) / den, -1.0, 1.0)) if den < 0 else 0.0
    return float(f[i] + d * (f[1] - f[0])), float(y1 - 0.25 * (y0 - y2) * d)


def steady_state_peak(params, amp_g, g=G_PAPER):
    """(resonance Hz, peak transmissibility, info) of the HB1 up-sweep for a ClampParameters-like object."""
    r = steady_state_sweep(float(params["m"]), float(params["k"]), float(params["c"]), float(params["b"]),
                           float(params["F_c"]), float(params["v_eps"]), amp_g * g)
    fpk, tpk = _parabolic_peak(r["f"], r["T"])
    return fpk, tpk, r


# ------------------------------------------------------------------------------------------------
# Time domain: the rig protocol
# ------------------------------------------------------------------------------------------------
def sweep_time_domain(m, k, c, b, fc, veps, acc, f0=F_START, f1=F_STOP, rate=SWEEP_RATE, dt=1e-4):
    """Classical RK4, fixed step dt, of the base-excited model under a_b = acc sin(2 pi (f0 t + rate t^2/2)),
    from rest. Returns t, x, v arrays (every step). dt = 1e-4 s agrees with solve_ivp(DOP853, rtol=1e-8)
    to < 1e-3 Hz and < 1e-3 in transmissibility."""
    n = int(round((f1 - f0) / rate / dt))
    xs = np.empty(n + 1)
    vs = np.empty(n + 1)
    x = v = 0.0
    xs[0] = vs[0] = 0.0
    tw, tanh, sin = 2.0 * math.pi, math.tanh, math.sin
    im, h, h2 = 1.0 / m, dt, 0.5 * dt
    for i in range(n):
        t = i * h
        tm, t1 = t + h2, t + h
        s0 = acc * sin(tw * (f0 * t + 0.5 * rate * t * t))
        sm = acc * sin(tw * (f0 * tm + 0.5 * rate * tm * tm))
        s1 = acc * sin(tw * (f0 * t1 + 0.5 * rate * t1 * t1))
        a1 = -(c * v + k * x + b * x * x * x + fc * tanh(v / veps)) * im - s0
        x2 = x + h2 * v
        v2 = v + h2 * a1
        a2 = -(c * v2 + k * x2 + b * x2 * x2 * x2 + fc * tanh(v2 / veps)) * im - sm
        x3 = x + h2 * v2
        v3 = v + h2 * a2
        a3 = -(c * v3 + k * x3 + b * x3 * x3 * x3 + fc * tanh(v3 / veps)) * im - sm
        x4 = x + h * v3
        v4 = v + h * a3
        a4 = -(c * v4 + k * x4 + b * x4 * x4 * x4 + fc * tanh(v4 / veps)) * im - s1
        x += h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
        v += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        if not (abs(x) < 1.0):  # escape from the softening well: stop, report
            xs[i + 1:] = np.nan
            vs[i + 1:] = np.nan
            break
        xs[i + 1] = x
        vs[i + 1] = v
    return np.arange(n + 1) * dt, xs, vs


def sweep_time_domain_ivp(m, k, c, b, fc, veps, acc, f0=F_START, f1=F_STOP, rate=SWEEP_RATE,
                          rtol=1e-8, dt_out=1e-4):
    """Same sweep with scipy solve_ivp (DOP853, rtol, atol 1e-12); slow (~20 s per sweep)."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        x, v = y
        th = 2.0 * math.pi * (f0 * t + 0.5 * rate * t * t)
        return [v, -(c * v + k * x + b * x ** 3 + fc * math.tanh(v / veps)) / m - acc * math.sin(th)]

    T = (f1 - f0) / rate
    te = np.arange(0.0, T + 0.5 * dt_out, dt_out)
    s = solve_ivp(rhs, (0.0, T), [0.0, 0.0], method="DOP853", rtol=rtol, atol=1e-12, t_eval=te)
    return s.t, s.y[0], s.y[1]


def fundamental_per_period(t, x, v, m, k, c, b, fc, veps, f0=F_START, rate=SWEEP_RATE):
    """Amplitude of the fundamental of a_abs per drive period: least squares of a_abs on
    [1, sin n theta, cos n theta], n = 1..3, over each period of the drive phase theta. Returns (f_mid, amp)."""
    ok = np.isfinite(x)
    t, x, v = t[ok], x[ok], v[ok]
    aabs = -(c * v + k * x + b * x ** 3 + fc * np.tanh(v / veps)) / m
    th = 2.0 * np.pi * (f0 * t + 0.5 * rate * t * t)
    j = np.floor(th / (2.0 * np.pi)).astype(np.int64)
    starts = np.concatenate([[0], np.nonzero(np.diff(j))[0] + 1])
    cols = [np.ones_like(th)]
    for n in (1, 2, 3):
        cols += [np.sin(n * th), np.cos(n * th)]
    X = np.stack(cols, axis=1)
    XtX = np.add.reduceat(X[:, :, None] * X[:, None, :], starts, axis=0)
    Xty = np.add.reduceat(X * aabs[:, None], starts, axis=0)
    cnt = np.diff(np.concatenate([starts, [len(t)]]))
    good = cnt >= 20
    coef = np.linalg.solve(XtX[good], Xty[good][..., None])[..., 0]
    tmid = np.add.reduceat(t, starts)[good] / cnt[good]
    return f0 + rate * tmid, np.hypot(coef[:, 1], coef[:, 2])


def _sweep_peak(f, amp, half=6):
    i = int(np.argmax(amp))
    sl = slice(max(i - half, 0), min(i + half + 1, len(f)))
    p = np.polyfit(f[sl] - f[i], amp[sl], 2)
    d = -p[1] / (2.0 * p[0]) if p[0] < 0 else 0.0
    d = float(np.clip(d, f[sl][0] - f[i], f[sl][-1] - f[i]))
    return float(f[i] + d), float(np.polyval(p, d))


def time_domain_peak(params, amp_g, g=G_PAPER, dt=1e-4, f0=F_START, f1=F_STOP, integrator="rk4"):
    """(resonance Hz, peak transmissibility) of the simulated rig sweep for a ClampParameters-like object."""
    args = [float(params[n]) for n in ("m", "k", "c", "b", "F_c", "v_eps")]
    acc = amp_g * g
    if integrator == "rk4":
        t, x, v = sweep_time_domain(*args, acc, f0=f0, f1=f1, dt=dt)
    else:
        t, x, v = sweep_time_domain_ivp(*args, acc, f0=f0, f1=f1)
    fm, amp = fundamental_per_period(t, x, v, *args, f0=f0)
    return _sweep_peak(fm, amp / acc)


# ------------------------------------------------------------------------------------------------
# The law with trial constants (same formulas as clamp_law.clamp_parameters; tests check equality)
# ------------------------------------------------------------------------------------------------
FIT_NAMES = ("P_SEAT", "K_TIGHT", "K_LOOSE_DROP", "C_TIGHT", "C_LOOSE_DROP", "B_TIGHT", "B_LOOSE", "N_LOOSE")


def stored_constants() -> dict:
    return {n: getattr(law, n) for n in FIT_NAMES + ("N_SEAT", "K_NUT", "D_BOLT", "M_PIPE", "MU_LINER", "V_EPS")}


def law_with(torque, C: dict) -> dict:
    """clamp_parameters with constants from C (dict of the names in clamp_law)."""
    P = torque / (C["K_NUT"] * C["D_BOLT"])
    lam = 1.0 / (1.0 + (P / C["P_SEAT"]) ** C["N_SEAT"])
    return {
        "m": C["M_PIPE"], "k": C["K_TIGHT"] * (1.0 - C["K_LOOSE_DROP"] * lam),
        "c": C["C_TIGHT"] * (1.0 - C["C_LOOSE_DROP"] * lam), "b": C["B_TIGHT"] + C["B_LOOSE"] * lam,
        "F_c": C["MU_LINER"] * C["N_LOOSE"] * lam, "v_eps": C["V_EPS"], "unseated": lam,
    }


def steady_state_rows(C=None):
    """Six rows (f_res, T) from HB1 for constants C (default: the stored law)."""
    if C is None:
        out = []
        for tq, ag, _, _ in TARGETS:
            p = law.clamp_parameters(tq)
            out.append(steady_state_peak(p, ag)[:2])
        return np.array(out)
    return np.array([steady_state_peak(law_with(tq, C), ag)[:2] for tq, ag, _, _ in TARGETS])


def time_domain_rows(C=None, dt=1e-4):
    """Six rows (f_res, T) from the time-domain rig sweep for constants C (default: the stored law)."""
    out = []
    for tq, ag, _, _ in TARGETS:
        p = law.clamp_parameters(tq) if C is None else law_with(tq, C)
        out.append(time_domain_peak(p, ag, dt=dt))
    return np.array(out)


# ------------------------------------------------------------------------------------------------
# Fit
# ------------------------------------------------------------------------------------------------
def _unpack(q, base):
    """Fit vector (scaled) -> constants. q = [P_seat kN, f_tight Hz, dk %, zeta_t %, dc %, alpha_t 1e10,
    alpha_l 1e10, F_l N]; alpha = -b/m in m^-2 s^-2."""
    C = dict(base)
    m = C["M_PIPE"]
    wt = 2.0 * math.pi * q[1]
    C.update(P_SEAT=q[0] * 1e3, K_TIGHT=m * wt * wt, K_LOOSE_DROP=q[2] * 1e-2, C_TIGHT=2.0 * m * wt * q[3] * 1e-2,
             C_LOOSE_DROP=q[4] * 1e-2, B_TIGHT=-m * q[5] * 1e10, B_LOOSE=-m * q[6] * 1e10,
             N_LOOSE=q[7] / C["MU_LINER"])
    return C


def _pack(C):
    m = C["M_PIPE"]
    wt = math.sqrt(C["K_TIGHT"] / m)
    return np.array([C["P_SEAT"] * 1e-3, wt / (2 * math.pi), C["K_LOOSE_DROP"] * 1e2,
                     C["C_TIGHT"] / (2 * m * wt) * 1e2, C["C_LOOSE_DROP"] * 1e2, -C["B_TIGHT"] / m * 1e-10,
                     -C["B_LOOSE"] / m * 1e-10, C["MU_LINER"] * C["N_LOOSE"]])


def _errors(rows, offset):
    tgt = np.array([[r[2], r[3]] for r in TARGETS])
    return rows + offset - tgt


#: Physics prior: |b(1 N m)| / |b(10 N m)| >= 2.9 / 2.1 (the paper's 1 g -> 2 g shifts at 1 and 10 N m, at
#: nearly equal amplitudes). Without it the least squares drives the loose part of b to ~0 because the
#: 10 N m shift (2.1 Hz) exceeds the 5 N m one (1.6 Hz), which a monotone law cannot follow.
B_RATIO_PRIOR = 2.9 / 2.1
#: Physics prior: the liner is at least half seated at the paper's nominal 10 N m (P_SEAT <= 10 kN), so the
#: friction and the loose part of the softening fade over the calibrated range (the paper: "the system under
#: this torque can be regarded as a linear system"). Unconstrained, the fit puts P_SEAT ~ 12.7 kN for a
#: 0.1 Hz better worst row.
P_SEAT_MAX_KN = 10.0


def ordering_penalties(rows):
    """Penalties (>= 0, 0 when satisfied) for the measured orderings of six rows (f, T) in TARGETS order:
    transmissibility rise at 10 N m >= 0.05, rise(1) >= rise(5), rise(5) >= rise(10) + 0.05, and every
    1 g -> 2 g resonance shift <= -0.3 Hz."""
    rise = rows[1::2, 1] - rows[::2, 1]
    shift = rows[1::2, 0] - rows[::2, 0]
    return [max(0.0, 0.05 - rise[2]), max(0.0, rise[1] - rise[0]), max(0.0, 0.05 + rise[2] - rise[1]),
            *np.maximum(0.0, shift + 0.3)]


def calibrate(unpack, hb1_rows, sweep_rows, starts, lb, ub, x_scale, priors=lambda C: [], rounds=2,
              verbose=True):
    """Least-squares calibration of a clamp law against Tables 3-5 (shared by every law's fit).

    unpack : fit vector q -> constants dict C.
    hb1_rows : C -> (6, 2) array of steady-state (HB1) rows (resonance Hz, peak transmissibility).
    sweep_rows : C -> (6, 2) rows of the rig protocol (time-domain sweep); used only for the lag correction.
    starts, lb, ub, x_scale : multi-start points, bounds and scales of q.
    priors : C -> list of penalties (>= 0) for physics priors, put before the ordering penalties.

    Objective: the 12 errors (6 rows x frequency, transmissibility), each divided by its tolerance, raised to
    a signed square (least squares on e|e| = minimising sum e^4, a smooth proxy of the worst row), plus
    10 x the penalties (priors, then ``ordering_penalties``). The steady-state HB1 rows are used inside the
    optimiser; the sweep lag (swept - HB1, per row) is then added as an offset and the fit repeated
    (``rounds`` times). Returns (q, constants dict, offset array (6, 2)).
    """
    from scipy.optimize import least_squares

    offset = np.zeros((6, 2))

    def resid(q):
        C = unpack(q)
        rows = hb1_rows(C)
        e = _errors(rows, offset) / np.array([TOL_F, TOL_T])
        rows = rows + offset
        pen = [*priors(C), *ordering_penalties(rows)]
        e = e.ravel()
        return np.concatenate([np.sign(e) * e * e, 10.0 * np.array(pen)])

    t0 = time.time()
    sols = [least_squares(resid, q, bounds=(lb, ub), x_scale=x_scale) for q in starts]  # multi-start
    q0 = min(sols, key=lambda r: r.cost).x
    if verbose:
        print("multi-start costs:", [round(float(r.cost), 5) for r in sols], f"{time.time() - t0:.1f} s")
    C = None
    for rnd in range(rounds + 1):
        t0 = time.time()
        s = least_squares(resid, q0, bounds=(lb, ub), x_scale=x_scale)
        q0 = s.x
        C = unpack(s.x)
        if verbose:
            print(f"round {rnd}: cost {s.cost:.4g}, {time.time() - t0:.1f} s, q = {np.round(s.x, 5)}")
        if rnd < rounds:
            offset = sweep_rows(C) - hb1_rows(C)
            if verbose:
                print("  sweep - HB1 offsets (Hz, T):", np.round(offset, 4).tolist())
    return q0, C, offset


def fit(n_seat=law.N_SEAT, rounds=2, verbose=True, p_seat_max_kn=None):
    """Calibrate the default law's constants (see ``calibrate``; sweep lag from the RK4 rig sweep).

    p_seat_max_kn : upper bound of P_SEAT in kN (default P_SEAT_MAX_KN, the prior; pass e.g. 100 to free it).
    Returns (constants dict, offset array (6, 2)).
    """
    base = stored_constants()
    base["N_SEAT"] = n_seat
    starts = [np.array([9.6, 137.2, 2.2, 1.94, 12.0, 3.3, 4.3, 0.13]),
              np.array([9.0, 137.0, 2.0, 1.9, 10.0, 4.0, 4.0, 0.13]),
              np.array([7.0, 137.0, 2.0, 1.9, 10.0, 2.0, 6.0, 0.15])]
    lb = [1.0, 120.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0]
    ub = [P_SEAT_MAX_KN if p_seat_max_kn is None else p_seat_max_kn, 150.0, 20.0, 5.0, 50.0, 50.0, 50.0, 2.0]

    def b_ratio(C):
        b1, b10 = law_with(1.0, C)["b"], law_with(10.0, C)["b"]
        return [max(0.0, B_RATIO_PRIOR - b1 / b10)]

    xs = [1, 1, 1, 0.1, 1, 1, 1, 0.05]
    _, C, offset = calibrate(lambda q: _unpack(q, base), steady_state_rows, time_domain_rows, starts, lb, ub,
                             xs, priors=b_ratio, rounds=rounds, verbose=verbose)
    return C, offset


# ------------------------------------------------------------------------------------------------
def _table(ss, td):
    lines = [
        "torque level | target f   T     | time-domain f   T      (err f, T)    | steady-state f  T      (err f, T)",
        "-" * 112,
    ]
    for (tq, ag, ft, tt), (fs, ts), (fd, tdv) in zip(TARGETS, ss, td):
        lines.append(
            f"{tq:5.0f} N m {ag:3.0f} g | {ft:6.1f} {tt:6.2f} | {fd:8.2f} {tdv:7.2f} ({fd - ft:+5.2f}, {tdv - tt:+5.2f}) |"
            f" {fs:8.2f} {ts:7.2f} ({fs - ft:+5.2f}, {ts - tt:+5.2f})"
        )
    for name, r in (("time-domain", td), ("steady-state", ss)):
        rise = r[1::2, 1] - r[::2, 1]
        shift = r[1::2, 0] - r[::2, 0]
        lines.append(f"{name:12s}: 1g->2g shift (Hz) 1/5/10 N m = {np.round(shift, 2).tolist()},"
                     f" T rise = {np.round(rise, 2).tolist()}   (paper: [-2.9, -1.6, -2.1], [1.17, 1.04, 0.26])")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fit", action="store_true", help="re-run the calibration (1-2 min) and print constants")
    ap.add_argument("--ivp", action="store_true", help="also cross-check one row with solve_ivp (~20 s)")
    ap.add_argument("--p-seat-max", type=float, default=None, metavar="KN",
                    help=f"with --fit: upper bound of P_SEAT in kN (default: the prior, {P_SEAT_MAX_KN:g})")
    a = ap.parse_args(argv)
    if a.fit:
        C, off = fit(p_seat_max_kn=a.p_seat_max)
        print("\nfitted constants (paste into clamp_law.py):")
        for n in FIT_NAMES:
            print(f"  {n} = {C[n]:.5g}")
        ss, td = steady_state_rows(C), time_domain_rows(C)
    else:
        C = stored_constants()
        t0 = time.time()
        ss = steady_state_rows()
        t1 = time.time()
        td = time_domain_rows()
        t2 = time.time()
        print(f"steady-state rows: {t1 - t0:.2f} s; time-domain rows (6 sweeps RK4 dt=1e-4 s): {t2 - t1:.1f} s")
    print(_table(ss, td))
    print("\nconstants:")
    for n, v in C.items():
        print(f"  {n:14s} = {v:.6g}")
    print(f"  {'S_LOOSE':14s} = {law.S_LOOSE:.6g}  (derived: s(5) - s(10) = 7.6e-5 m)")
    tq = np.array([0.5, 1.0, 5.0, 10.0, 12.0])
    p = law_with(tq, C)
    p["clearance"] = law.S_LOOSE * p["unseated"]
    print("\nlaw at 0.5/1/5/10/12 N m:")
    for n in ("unseated", "k", "c", "b", "F_c", "clearance"):
        print(f"  {n:10s} " + " ".join(f"{x:11.5g}" for x in p[n] * np.ones_like(tq)))
    if a.ivp:
        t0 = time.time()
        pr = law.clamp_parameters(1.0)
        r_ivp = time_domain_peak(pr, 2.0, integrator="ivp")
        r_rk = time_domain_peak(pr, 2.0)
        print(f"\n1 N m 2 g: solve_ivp {r_ivp}, RK4 {r_rk} ({time.time() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
