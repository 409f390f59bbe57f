"""The numbers of the paper reproduction (classifier/paper/report.py), computed from classifier.physics.

Each function evaluates one part of the paper (Table 2, Eq. 32, the softening escape of Eq. 33, the rig
Tables 3-5, a softening sweep, backbones, the analytic solutions at the paper's drive); SI units, g = 9.8.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq, minimize_scalar

from ..paper_data import rig_tables
from ..physics.clearance import EQ31_GAP, EQ31_K, clearance_force, cubic_fit, fit_range_for
from ..physics.harmonic_balance import hb1_amplitude, hb1_base_response, linear_transmissibility
from ..physics.multiple_scales import ms_amplitude
from ..physics.table2 import G_PAPER, PAPER_EQ32, PAPER_EQ34, PAPER_TABLE2, identify_linear, mass_implied_by_table2
from ..physics.validity import nonlinearity_eps, simulate_until_escape, softening_well

__all__ = ["rig_table_rows", "table2_reproduced", "eq32_fits", "escape_scan", "rig_implied", "softening_sweep",
           "exact_backbone_ratio", "validity_checks"]


def rig_table_rows() -> dict:
    """Tables 3-5 (classifier.paper_data): torque (N m) -> [(level g, first natural frequency Hz,
    transmissibility)], levels ascending."""
    out: dict = {}
    for r in rig_tables().itertuples():
        out.setdefault(int(r.torque_nm), []).append((int(r.level_g), float(r.frequency_hz), float(r.transmissibility)))
    return {k: sorted(v) for k, v in out.items()}


def table2_reproduced():
    """Table 2 identified with the printed mass and with the mass its k, c, F0 imply: (printed, implied, m kg)."""
    t = PAPER_TABLE2
    # c and F0 are printed to 4 digits and pin m to +-1e-5 kg; k (1.129e5) only to +-7e-5 kg
    m_star = round(mass_implied_by_table2()["from_c"], 5)
    printed = identify_linear(t["w_n"], t["W"], t["a"], t["m"], t["alpha"], t["beta"])
    implied = identify_linear(t["w_n"], t["W"], t["a"], m_star, t["alpha"], t["beta"])
    return printed, implied, m_star


def eq32_fits():
    """Eq. 32's cubic fits of Eq. 31 on the ranges that match k1, b and 10 d, and a one-sided polynomial variant."""
    X_k1 = fit_range_for(EQ31_K, EQ31_GAP, k1=PAPER_EQ32["k1"])
    X_b = fit_range_for(EQ31_K, EQ31_GAP, b=PAPER_EQ32["b"])
    X_10 = 10 * EQ31_GAP / 2
    fits = {name: cubic_fit(EQ31_K, EQ31_GAP, X) for name, X in
            (("X_k1", X_k1), ("X_b", X_b), ("X_10d", X_10))}
    # a variant the paper may have used: full cubic polynomial on the one-sided range [0, X]
    def one_sided(X):
        x = np.linspace(0.0, X, 4001)
        return np.polyfit(x, clearance_force(x, EQ31_K, EQ31_GAP), 3)
    X_os = brentq(lambda X: one_sided(X)[2] - PAPER_EQ32["k1"], 3e-4, 8e-4)
    p_os = one_sided(X_os)
    return fits, {"X": X_os, "k1": p_os[2], "b": p_os[0], "p2": p_os[1], "p0": p_os[3]}


def escape_scan():
    """Eq. 33 with the minus sign: the softening well, and time integrations from rest over W (rad/s)."""
    k, b, m, c, F0 = PAPER_EQ32["k1"], PAPER_EQ32["b"], PAPER_TABLE2["m"], PAPER_TABLE2["c"], PAPER_TABLE2["F0"]
    well = softening_well(k, b)
    w_lin = np.sqrt(k / m)
    scan = []
    for W in np.arange(450.0, 901.0, 25.0):
        r = simulate_until_escape(m, c, k, -b, F0, float(W), 0.3)
        scan.append((float(W), r))
    W_paper = PAPER_TABLE2["W"]
    r_paper = simulate_until_escape(m, c, k, -b, F0, W_paper, 0.3)
    return {
        "well": well,
        "w_lin": w_lin,
        "a_res": F0 / (c * w_lin),
        "a_res_W": F0 / (c * W_paper),
        "scan": scan,
        "paper_W": r_paper,
        "a_lin_paper_W": F0 / abs(k - m * W_paper**2 + 1j * c * W_paper),
    }


def rig_implied():
    """Damping ratio from peak transmissibility; b/m from the resonance shifts (HB1 backbone)."""
    def zeta_for(T):
        def peak(z):
            return -minimize_scalar(lambda r: -linear_transmissibility(r, z), bounds=(0.8, 1.1),
                                    method="bounded", options={"xatol": 1e-10}).fun
        return brentq(lambda z: peak(z) - T, 1e-3, 0.2, xtol=1e-12)

    rows = []
    for torque, ((g1, f1, T1), (g2, f2, T2)) in rig_table_rows().items():
        w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
        z1 = T1 * g1 * G_PAPER / w1**2  # relative displacement at resonance ~ T A_b / w^2
        z2 = T2 * g2 * G_PAPER / w2**2
        alpha = 4.0 / 3.0 * (w2**2 - w1**2) / (z2**2 - z1**2)
        rows.append({"torque": torque, "f1": f1, "f2": f2, "T1": T1, "T2": T2,
                     "zeta1": zeta_for(T1), "zeta2": zeta_for(T2), "z1": z1, "z2": z2,
                     "alpha": alpha, "eps2": nonlinearity_eps(z2, w2, alpha)})
    return rows


def softening_sweep(alpha=-8e10, zeta=0.019, f_n=136.4, m=0.162):
    """Peak of HB1 transmissibility for a softening cubic at constant base acceleration."""
    wn = 2 * np.pi * f_n
    W = 2 * np.pi * np.linspace(125.0, 145.0, 8001)
    out = []
    for level in (1e-3, 1.0, 2.0):
        Ab = level * G_PAPER
        r = hb1_base_response(W, m, 2 * m * zeta * wn, m * wn**2, m * alpha, Ab)
        T = np.nanmax(np.where(r.stable, r.T, np.nan), axis=1)
        i = int(np.nanargmax(T))
        out.append({"level": level, "f_peak": W[i] / (2 * np.pi), "T_peak": T[i],
                    "a_peak": float(np.nanmax(np.where(r.stable[i], r.a[i], np.nan))),
                    "W": W, "T": T})
    return {"alpha": alpha, "zeta": zeta, "f_n": f_n, "levels": out}


def exact_backbone_ratio(eps, sign):
    """Exact w/w_n of the undamped Duffing oscillator at amplitude 1, alpha = sign * eps."""
    al = sign * eps

    def V(x):
        return 0.5 * x**2 + 0.25 * al * x**4

    g = lambda th: np.cos(th) / np.sqrt(2 * (V(1.0) - V(np.sin(th))))
    return 2 * np.pi / (4 * quad(g, 0, np.pi / 2, limit=200)[0])


def validity_checks():
    """Evaluate the analytic solutions where the paper did, so that their warnings are recorded."""
    wn = np.sqrt(PAPER_EQ34["k_m"])
    mu = PAPER_EQ34["c_m"] / 2
    out = []
    for sgn in (+1, -1):
        al = sgn * PAPER_EQ34["b_m"]
        ms = ms_amplitude([PAPER_EQ34["W"]], wn, mu, al, PAPER_EQ34["f"])
        hb = hb1_amplitude([PAPER_EQ34["W"]], wn, mu, al, PAPER_EQ34["f"])
        out.append({"sign": sgn, "ms_a": ms.a[0], "ms_eps": ms.eps[0], "hb_a": hb.a[0], "hb_eps": hb.eps[0],
                    "hb_stable": hb.stable[0]})
    return out
