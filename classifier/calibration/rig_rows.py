"""The six rig rows of a clamp (paper, Tables 3-5): resonance frequency (Hz) and peak transmissibility (-)
at 1, 5, 10 N m and 1, 2 g, computed two ways for the law calibration.

- steady state: the HB1 up-sweep branch of the clamp (:func:`classifier.physics.hb1_friction`) on a 0.05 Hz
  grid, peak by a parabola through the three highest points (:func:`classifier.curves.peak_of`);
- time domain: the rig protocol (110 -> 150 Hz at 1 Hz/s, from rest) by fixed-step RK4 of
  m x'' + c v + k x + b x^3 + F_c tanh(v/v_eps) = -m A sin(w t), the fundamental of a_abs fitted per drive
  period (least squares with harmonics 0-3), peak by a least-squares parabola through the 13 periods around
  the maximum (the per-period amplitudes are noisy at the 1e-4 level, which a 3-point parabola would follow).
  ``sweep_time_domain_ivp`` is the solve_ivp (DOP853, rtol 1e-8) cross-check.

A clamp is any object with ``p["m"]``, ``p["k"]``, ... (a :class:`classifier.physics.clamp.ClampParameters`
or the dict of a law with trial constants).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..curves import peak_of
from ..paper_data import rig_tables
from ..physics.clamp import ClampParameters
from ..physics.hb1_friction import amplitude_roots, follow_branch, hb1_transmissibility
from ..units import G_PAPER

__all__ = ["TARGETS", "TOL_F", "TOL_T", "F_START", "F_STOP", "SWEEP_RATE", "F_GRID", "steady_state_sweep",
           "steady_state_peak", "sweep_time_domain", "sweep_time_domain_ivp", "fundamental_per_period",
           "time_domain_peak"]

F_START, F_STOP, SWEEP_RATE = 110.0, 150.0, 1.0  # Hz, Hz, Hz/s (paper, Sec. III)
#: Tables 3-5 (classifier.paper_data): (torque N m, level g, resonance Hz, transmissibility) per row.
TARGETS = tuple((float(r.torque_nm), float(r.level_g), float(r.frequency_hz), float(r.transmissibility))
                for r in rig_tables().itertuples())
TOL_F, TOL_T = 1.0, 1.0  # Hz, - (brief, section 2)
F_GRID = np.arange(122.0, 148.0 + 1e-9, 0.05)  # Hz, the steady-state frequency grid

_KEYS = ("m", "k", "c", "b", "F_c", "v_eps")


def steady_state_sweep(m, k, c, b, fc, veps, acc, f=F_GRID):
    """HB1 frequency response along an up-sweep of the clamp (m kg, k N/m, c N s/m, b N/m^3, F_c N,
    v_eps m/s) under base acceleration amplitude ``acc`` (m/s^2), at frequencies ``f`` (Hz, increasing).

    The roots and the branch are those of :mod:`classifier.physics.hb1_friction`. Returns dict f (Hz), a (m),
    T (fundamental |a_abs| / acc), multi (max number of coexisting solutions inside the softening well; > 1
    means a bistable band), escaped (True where the followed state lies beyond the top of the softening well
    a = sqrt(k / (-3 b)), where the cubic model is meaningless).
    """
    f = np.asarray(f, dtype=float)
    w = 2.0 * np.pi * f
    p = ClampParameters(m, k, c, b, fc, veps)
    roots = amplitude_roots(w, acc, p)
    a_top = math.sqrt(k / (-3.0 * b)) if b < 0 else math.inf
    amps = follow_branch(roots)
    inside = np.where(np.isfinite(roots), roots < a_top, False)
    T = hb1_transmissibility(amps, w, p, acc)
    escaped = bool(np.any(~np.isfinite(amps) | (amps >= a_top)))
    return {"f": f, "a": amps, "T": T, "multi": int(inside.sum(axis=1).max()), "escaped": escaped}


def steady_state_peak(params, amp_g, g=G_PAPER):
    """(resonance Hz, peak transmissibility, info) of the HB1 up-sweep of a clamp at ``amp_g`` (g of
    ``g`` m/s^2); info is the dict of :func:`steady_state_sweep`."""
    r = steady_state_sweep(*(float(params[n]) for n in _KEYS), amp_g * g)
    fpk, tpk = peak_of(r["f"], r["T"])
    return fpk, tpk, r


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
    """(f, amp) at the vertex of the least-squares parabola through the 2 half + 1 points around the maximum."""
    i = int(np.argmax(amp))
    sl = slice(max(i - half, 0), min(i + half + 1, len(f)))
    p = np.polyfit(f[sl] - f[i], amp[sl], 2)
    d = -p[1] / (2.0 * p[0]) if p[0] < 0 else 0.0
    d = float(np.clip(d, f[sl][0] - f[i], f[sl][-1] - f[i]))
    return float(f[i] + d), float(np.polyval(p, d))


def time_domain_peak(params, amp_g, g=G_PAPER, dt=1e-4, f0=F_START, f1=F_STOP, integrator="rk4"):
    """(resonance Hz, peak transmissibility) of the simulated rig sweep of a clamp at ``amp_g`` (g of ``g``
    m/s^2); ``integrator`` "rk4" (fixed step ``dt`` s) or "ivp" (solve_ivp)."""
    args = [float(params[n]) for n in _KEYS]
    acc = amp_g * g
    if integrator == "rk4":
        t, x, v = sweep_time_domain(*args, acc, f0=f0, f1=f1, dt=dt)
    else:
        t, x, v = sweep_time_domain_ivp(*args, acc, f0=f0, f1=f1)
    fm, amp = fundamental_per_period(t, x, v, *args, f0=f0)
    return _sweep_peak(fm, amp / acc)
