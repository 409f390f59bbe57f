"""The least-squares calibration of a clamp law against the paper's Tables 3-5, shared by every law's fit
(:mod:`.default_law`, :mod:`.alt_law`): the objective, the measured-ordering penalties and the
sweep-lag correction rounds."""
from __future__ import annotations

import time

import numpy as np
from scipy.optimize import least_squares

from .rig_rows import TARGETS, TOL_F, TOL_T

__all__ = ["calibrate", "ordering_penalties"]


def _errors(rows, offset):
    tgt = np.array([[r[2], r[3]] for r in TARGETS])
    return rows + offset - tgt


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
