"""Calibration of the alternative clamp law (classifier/physics/clamp_law_alt.py) against Tables 3-5.

Run ``python -m classifier.calibration.alt_law`` to print the six rig rows of the stored law through
the ClampPipe FMU (spring 1 with the law's explicit m, k, c, b, F_c, v_eps: how the generator runs every
assembly), beside HB1 and the default law, plus the parameter table of both laws. ``--fit`` recalibrates
(HB1 least squares, then two rounds of correcting the targets by the FMU sweep's lag; ~1 min) and prints the
constants to paste into clamp_law_alt.py. ``--profile`` refits over a range of the chosen contact scale
P_CONTACT and prints the worst row of each: what the data say about it.

The optimiser and the objective are those of :mod:`.least_squares`, the HB1 steady state that of
:mod:`.rig_rows`; only the law, its fit vector and the sweep (the FMU instead of the RK4 mirror) differ.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..fmu import ClampPipe
from ..fmu.rig_protocol import run_sweep
from ..physics import clamp_law as default_law
from ..physics import clamp_law_alt as alt
from ..protocol import Protocol
from ..units import G_PAPER
from .least_squares import calibrate
from .rig_rows import TARGETS, steady_state_peak
#: relative tolerance of the FMU integrator for the calibration sweeps (as tests/fmu/test_clamp_law_fmu.py)
FMU_TOLERANCE = 1e-8
#: the fitted constants, in the order of the fit vector
FIT_NAMES = ("K_LOOSE", "K_RISE", "C_TIGHT", "C_DROP", "B_TIGHT", "B_LOOSE")
#: torques (N m) of the comparison table (docs/clamp-law.md)
TABLE_TORQUES = (0.5, 1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 12.0)

def fmu_rows(law_at, tolerance=FMU_TOLERANCE) -> np.ndarray:
    """Six rows (resonance Hz, peak transmissibility) of the rig protocol run through the FMU (FMI 2):
    110 -> 150 Hz up-sweep at 1 Hz/s, 1 g and 2 g with g = 9.8 m/s^2. ``law_at(torque)`` returns the clamp
    (a :class:`~classifier.physics.clamp.ClampParameters`, scalar torque). Raises RuntimeError if a sweep fails
    (e.g. escape from the well)."""
    out = []
    with ClampPipe(2) as fmu:
        for tq, ag, _, _ in TARGETS:
            curve, status, message = run_sweep(fmu, law_at(tq).fmu_parameters(), ag, "up",
                                               Protocol.sweep(tolerance=tolerance, g_n=G_PAPER))
            if status != "ok":
                raise RuntimeError(f"FMU sweep at {tq} N m, {ag} g: {status}: {message}")
            out.append(curve.peak())
    return np.array(out)


def hb1_rows(C) -> np.ndarray:
    """Six rows from the HB1 up-sweep branch for alternative-law constants C."""
    return np.array([steady_state_peak(alt.evaluate(tq, C), ag)[:2] for tq, ag, _, _ in TARGETS])


def _unpack(q, base) -> dict:
    """Fit vector q = [f_loose Hz, k_rise %, zeta_tight %, c_drop %, alpha_tight 1e10, alpha_loose 1e10]
    (alpha = -b/m, m^-2 s^-2) -> constants."""
    C = dict(base)
    m = C["M_PIPE"]
    wl = 2.0 * math.pi * q[0]
    C.update(K_LOOSE=m * wl * wl, K_RISE=q[1] * 1e-2, C_TIGHT=2.0 * m * wl * q[2] * 1e-2, C_DROP=q[3] * 1e-2,
             B_TIGHT=-m * q[4] * 1e10, B_LOOSE=-m * q[5] * 1e10)
    return C


def fit(p_contact=None, rounds=2, verbose=True):
    """Calibrate the six fitted constants of the alternative law (the chosen ones from clamp_law_alt, or
    P_CONTACT = ``p_contact`` N). Returns (constants dict, offset (6, 2) = FMU sweep - HB1)."""
    base = alt.constants()
    if p_contact is not None:
        base["P_CONTACT"] = float(p_contact)
    starts = [np.array([135.8, 2.0, 1.9, 20.0, 5.0, 1.0]), np.array([135.5, 5.0, 1.9, 15.0, 7.0, 0.5])]
    lb = [120.0, 0.0, 0.5, 0.0, 0.0, 0.0]
    ub = [150.0, 20.0, 5.0, 90.0, 50.0, 50.0]
    xs = [1.0, 1.0, 0.1, 1.0, 1.0, 1.0]

    def sweep(C):
        return fmu_rows(lambda tq: alt.evaluate(tq, C))

    _, C, offset = calibrate(lambda q: _unpack(q, base), hb1_rows, sweep, starts, lb, ub, xs,
                                      rounds=rounds, verbose=verbose)
    return C, offset


# ------------------------------------------------------------------------------------------------
def summary(law_module, torques=TABLE_TORQUES) -> dict:
    """f_n (Hz), zeta (viscous, -), b/m (m^-2 s^-2), F_c/m (m/s^2) and the open/unseated fraction of a law
    module at ``torques``."""
    p = law_module.clamp_parameters(np.asarray(torques, dtype=float))
    return {"f_n": p.f_n, "zeta": p.zeta, "b/m": p.alpha, "F_c/m": p.F_c / p.m,
            "unseated": p.unseated, "clearance": p.clearance}


def parameter_table(torques=TABLE_TORQUES) -> str:
    """Markdown table of both laws' parameters at ``torques``."""
    d, a = summary(default_law, torques), summary(alt, torques)
    fmt = {"f_n": "{:.2f}", "zeta": "{:.5f}", "b/m": "{:.3e}", "F_c/m": "{:.4f}", "unseated": "{:.3f}",
           "clearance": "{:.3e}"}
    unit = {"f_n": "Hz", "zeta": "-", "b/m": "m^-2 s^-2", "F_c/m": "m/s^2", "unseated": "-", "clearance": "m"}
    lines = ["| quantity | law | " + " | ".join(f"{t:g} N m" for t in torques) + " |",
             "|---|---|" + "---|" * len(torques)]
    for name in fmt:
        for label, s in (("default", d), ("alternative", a)):
            lines.append(f"| {name} ({unit[name]}) | {label} | " + " | ".join(fmt[name].format(v) for v in s[name])
                         + " |")
    return "\n".join(lines)


def rows_table(alt_fmu, alt_hb1, default_fmu) -> str:
    """Markdown table of the six rows: paper, alternative (FMU, HB1), default (FMU)."""
    lines = ["| torque | level | paper f (Hz) | paper T | alt. FMU f | T | error f, T | alt. HB1 f | T |"
             " default FMU f | T | error f, T |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for (tq, ag, ft, tt), (fa, ta), (fh, th), (fd, td) in zip(TARGETS, alt_fmu, alt_hb1, default_fmu):
        lines.append(f"| {tq:g} N m | {ag:g} g | {ft:.1f} | {tt:.2f} | {fa:.2f} | {ta:.2f} | {fa - ft:+.2f}, "
                     f"{ta - tt:+.2f} | {fh:.2f} | {th:.2f} | {fd:.2f} | {td:.2f} | {fd - ft:+.2f}, {td - tt:+.2f} |")
    tgt = np.array([[r[2], r[3]] for r in TARGETS])
    for name, r in (("paper", tgt), ("alternative (FMU)", alt_fmu), ("default (FMU)", default_fmu)):
        shift = r[1::2, 0] - r[::2, 0]
        rise = r[1::2, 1] - r[::2, 1]
        lines.append(f"\n{name}: 1 g -> 2 g shift at 1 / 5 / 10 N m = "
                     + " / ".join(f"{x:+.2f}" for x in shift) + " Hz, transmissibility rise = "
                     + " / ".join(f"{x:+.2f}" for x in rise))
    return "\n".join(lines)


def profile(values_kn=(2.0, 3.0, 4.0, 6.0, 9.0, 13.0, 20.0)) -> str:
    """Refit (HB1 only, no sweep correction) for each P_CONTACT (kN); worst |error| in f and T, shifts."""
    lines = ["| P_CONTACT (kN) | u(1) | u(5) | u(10) | worst f err (Hz) | worst T err | shifts 1/5/10 (Hz) |"
             " rises 1/5/10 |", "|---|---|---|---|---|---|---|---|"]
    tgt = np.array([[r[2], r[3]] for r in TARGETS])
    for v in values_kn:
        C, _ = fit(p_contact=v * 1e3, rounds=0, verbose=False)
        r = hb1_rows(C)
        e = np.abs(r - tgt).max(axis=0)
        u = alt.evaluate(np.array([1.0, 5.0, 10.0]), C).unseated
        shift, rise = r[1::2, 0] - r[::2, 0], r[1::2, 1] - r[::2, 1]
        lines.append(f"| {v:g} | {u[0]:.3f} | {u[1]:.3f} | {u[2]:.3f} | {e[0]:.2f} | {e[1]:.2f} | "
                     + " / ".join(f"{x:+.2f}" for x in shift) + " | " + " / ".join(f"{x:+.2f}" for x in rise) + " |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fit", action="store_true", help="recalibrate (~1 min) and print the constants")
    ap.add_argument("--profile", action="store_true", help="refit over P_CONTACT = 2-20 kN (~2 min)")
    a = ap.parse_args(argv)
    if a.profile:
        print(profile())
        return 0
    if a.fit:
        C, off = fit()
        print("\nfitted constants (paste into clamp_law_alt.py):")
        for n in FIT_NAMES:
            print(f"{n} = {C[n]:.6g}")
        law_at = lambda tq: alt.evaluate(tq, C)  # noqa: E731
    else:
        C = alt.constants()
        law_at = alt.clamp_parameters
    t0 = time.time()
    fa = fmu_rows(law_at)
    fd = fmu_rows(default_law.clamp_parameters)
    print(f"12 FMU sweeps: {time.time() - t0:.1f} s\n")
    print(rows_table(fa, hb1_rows(C), fd))
    print("\n" + parameter_table())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
