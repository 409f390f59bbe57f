"""Calibration of the default clamp law (classifier/physics/clamp_law.py) against the paper's Tables 3-5.

Run ``python -m classifier.calibration.default_law`` to print, for the stored law, the six rig rows: target,
steady-state (HB1 up-sweep branch) and time-domain (the rig protocol) resonance frequency and peak
transmissibility, the errors and the constants. ``--fit`` re-runs the calibration from scratch (HB1 least
squares, then two rounds of correcting the targets by the time-domain sweep lag), ~1-2 min.

The rows are those of :mod:`.rig_rows`, the optimiser that of :mod:`.least_squares`; this module holds the
law with trial constants, its fit vector, its physics priors and the command line.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..physics import clamp_law as law
from .least_squares import calibrate
from .rig_rows import TARGETS, steady_state_peak, time_domain_peak

__all__ = ["FIT_NAMES", "B_RATIO_PRIOR", "P_SEAT_MAX_KN", "stored_constants", "law_with", "steady_state_rows",
           "time_domain_rows", "fit", "main"]

# ------------------------------------------------------------------------------------------------
# The law with trial constants (same formulas as clamp_law.clamp_parameters; tests check equality)
# ------------------------------------------------------------------------------------------------
FIT_NAMES = ("P_SEAT", "K_TIGHT", "K_LOOSE_DROP", "C_TIGHT", "C_LOOSE_DROP", "B_TIGHT", "B_LOOSE", "N_LOOSE")


def stored_constants() -> dict:
    """The stored law's constants (the fitted ones and those it keeps fixed), by name."""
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


#: Physics prior: |b(1 N m)| / |b(10 N m)| >= 2.9 / 2.1 (the paper's 1 g -> 2 g shifts at 1 and 10 N m, at
#: nearly equal amplitudes). Without it the least squares drives the loose part of b to ~0 because the
#: 10 N m shift (2.1 Hz) exceeds the 5 N m one (1.6 Hz), which a monotone law cannot follow.
B_RATIO_PRIOR = 2.9 / 2.1
#: Physics prior: the liner is at least half seated at the paper's nominal 10 N m (P_SEAT <= 10 kN), so the
#: friction and the loose part of the softening fade over the calibrated range (the paper: "the system under
#: this torque can be regarded as a linear system"). Unconstrained, the fit puts P_SEAT ~ 12.7 kN for a
#: 0.1 Hz better worst row.
P_SEAT_MAX_KN = 10.0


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
