"""Generate ``docs/paper-reproduction.md`` and its figures from the physics modules.

Usage::

    python -m classifier.physics.paper_report --out docs

Every number in the document is computed here, at generation time, from
:mod:`classifier.physics`; nothing is typed in except the paper's printed values
(quoted as "paper") and the measured Tables 3-5.
"""
from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq, minimize_scalar

from .clearance import EQ31_GAP, EQ31_K, clearance_force, cubic_fit, describing_stiffness, fit_range_for
from .harmonic_balance import (
    hb1_amplitude,
    hb1_base_response,
    hb1_frequencies_of_amplitude,
    hb1_is_stable,
    linear_transmissibility,
)
from .table2 import (
    G_PAPER,
    PAPER_EQ32,
    PAPER_EQ34,
    PAPER_RESPONSE_G,
    PAPER_TABLE2,
    equation_coefficients,
    identify_linear,
    mass_implied_by_table2,
)
from .multiple_scales import ms_amplitude, ms_detuning, ms_hysteresis_onset, ms_is_stable, ms_kappa
from .rayleigh import rayleigh_damping_ratio
from .validity import (
    HB1_EPS_MAX_SOFTENING,
    MS_EPS_MAX,
    WeakNonlinearityWarning,
    nonlinearity_eps,
    simulate_until_escape,
    softening_well,
)

__all__ = ["write_report", "main", "RIG_TABLES"]

#: Tables 3-5: torque (N m) -> [(level g, first natural frequency Hz, transmissibility)].
RIG_TABLES = {
    1: [(1, 135.7, 25.70), (2, 132.8, 26.87)],
    5: [(1, 134.4, 26.24), (2, 132.8, 27.28)],
    10: [(1, 136.5, 25.62), (2, 134.4, 25.88)],
}


def _pct(ours, paper):
    return 100.0 * (ours / paper - 1.0)


def _fmt(v, sig=4):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return f"{v:.{sig}g}"


# ----------------------------------------------------------------------------- computations
def _table2():
    t = PAPER_TABLE2
    # c and F0 are printed to 4 digits and pin m to +-1e-5 kg; k (1.129e5) only to +-7e-5 kg
    m_star = round(mass_implied_by_table2()["from_c"], 5)
    printed = identify_linear(t["w_n"], t["W"], t["a"], t["m"], t["alpha"], t["beta"])
    implied = identify_linear(t["w_n"], t["W"], t["a"], m_star, t["alpha"], t["beta"])
    return printed, implied, m_star


def _eq32():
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


def _escape():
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


def _rig():
    """Damping ratio from peak transmissibility; b/m from the resonance shifts (HB1 backbone)."""
    def zeta_for(T):
        def peak(z):
            return -minimize_scalar(lambda r: -linear_transmissibility(r, z), bounds=(0.8, 1.1),
                                    method="bounded", options={"xatol": 1e-10}).fun
        return brentq(lambda z: peak(z) - T, 1e-3, 0.2, xtol=1e-12)

    rows = []
    for torque, ((g1, f1, T1), (g2, f2, T2)) in RIG_TABLES.items():
        w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
        z1 = T1 * g1 * G_PAPER / w1**2  # relative displacement at resonance ~ T A_b / w^2
        z2 = T2 * g2 * G_PAPER / w2**2
        alpha = 4.0 / 3.0 * (w2**2 - w1**2) / (z2**2 - z1**2)
        rows.append({"torque": torque, "f1": f1, "f2": f2, "T1": T1, "T2": T2,
                     "zeta1": zeta_for(T1), "zeta2": zeta_for(T2), "z1": z1, "z2": z2,
                     "alpha": alpha, "eps2": nonlinearity_eps(z2, w2, alpha)})
    return rows


def _softening_sweep(alpha=-8e10, zeta=0.019, f_n=136.4, m=0.162):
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


def _exact_backbone_ratio(eps, sign):
    """Exact w/w_n of the undamped Duffing oscillator at amplitude 1, alpha = sign * eps."""
    al = sign * eps

    def V(x):
        return 0.5 * x**2 + 0.25 * al * x**4

    g = lambda th: np.cos(th) / np.sqrt(2 * (V(1.0) - V(np.sin(th))))
    return 2 * np.pi / (4 * quad(g, 0, np.pi / 2, limit=200)[0])


def _validity_checks():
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


# ----------------------------------------------------------------------------- figures

def _save(fig, fig_dir: Path, names: list, name: str) -> None:
    """Lay out, write ``fig_dir/name`` (PNG, 120 dpi), record the name and close the figure."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(fig_dir / name, dpi=120)
    names.append(name)
    plt.close(fig)

def _figures(fig_dir: Path, eq32_fits, soft):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig_dir.mkdir(parents=True, exist_ok=True)
    names = []

    # Fig. 9-10: Eq. 31 and its cubic fits
    x = np.linspace(-5e-4, 5e-4, 1001)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(x * 1e3, clearance_force(x, EQ31_K, EQ31_GAP), "k", lw=2, label="Eq. 31 (clearance)")
    ax[0].plot(x * 1e3, EQ31_K * x, "k:", label="k x (tight)")
    for key, style in (("X_k1", "C0--"), ("X_b", "C1-.")):
        f = eq32_fits[key]
        ax[0].plot(x * 1e3, f.k1 * x + f.b * x**3, style,
                   label=f"fit on +-{f.x_range[1]*1e3:.3f} mm: k1={f.k1:.4g}, b={f.b:.4g}")
    ax[0].plot(x * 1e3, PAPER_EQ32["k1"] * x + PAPER_EQ32["b"] * x**3, "C2", lw=1, label="Eq. 32 (+b, paper)")
    ax[0].set(xlabel="displacement x (mm)", ylabel="support force F (N)",
              title="Eq. 31 and cubic fits, x within +-0.5 mm (paper Fig. 9)")
    ax[0].legend(fontsize=7)
    ax[0].grid(alpha=0.3)
    xx = np.linspace(-8e-4, 8e-4, 1001)
    ax[1].plot(xx * 1e3, PAPER_EQ32["k1"] * xx + PAPER_EQ32["b"] * xx**3, "C3", label="k1 x + b x^3")
    ax[1].plot(xx * 1e3, PAPER_EQ32["k1"] * xx - PAPER_EQ32["b"] * xx**3, "C0", label="k1 x - b x^3")
    well = softening_well(PAPER_EQ32["k1"], PAPER_EQ32["b"])
    for xv in (well.x_star, well.x_barrier):
        ax[1].axvline(xv * 1e3, color="gray", ls=":")
    ax[1].set(xlabel="displacement x (mm)", ylabel="support force F (N)",
              title="Eq. 32 with both signs, x within +-0.8 mm (paper Fig. 10)")
    ax[1].text(well.x_star * 1e3, 0, " x*", fontsize=8)
    ax[1].text(well.x_barrier * 1e3, 0, " barrier", fontsize=8)
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    _save(fig, fig_dir, names, "eq31_cubic_fit.png")

    # Fig. 11: frequency response with Eq. 34's coefficients, MS (Eq. 35) and HB1
    wn = np.sqrt(PAPER_EQ34["k_m"])
    mu = PAPER_EQ34["c_m"] / 2
    f = PAPER_EQ34["f"]
    a = np.linspace(1e-6, f / (2 * mu * wn) * 0.99999, 4000)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WeakNonlinearityWarning)
        for j, sgn in enumerate((+1, -1)):
            al = sgn * PAPER_EQ34["b_m"]
            lo, hi = ms_detuning(a, wn, mu, al, f, warn=False)
            for s_ in (lo, hi):
                W = wn + s_
                st = ms_is_stable(a, W, wn, mu, al)
                ax[j].plot(np.where(st, W, np.nan), a * 1e3, "C0", lw=1.5)
                ax[j].plot(np.where(~st, W, np.nan), a * 1e3, "C0--", lw=1)
            aa = np.linspace(1e-6, 1.2e-3, 4000)
            for W in hb1_frequencies_of_amplitude(aa, wn, mu, al, f):
                st = hb1_is_stable(aa, W, wn, mu, al)
                ax[j].plot(np.where(st, W, np.nan), aa * 1e3, "C3", lw=1.5)
                ax[j].plot(np.where(~st, W, np.nan), aa * 1e3, "C3--", lw=1)
            ax[j].axvline(PAPER_EQ34["W"], color="gray", ls=":", lw=1)
            ax[j].set(xlabel="drive frequency W (rad/s)",
                      title=f"Eq. 34, {'hardening' if sgn > 0 else 'softening'}: b/m = "
                            f"{sgn * PAPER_EQ34['b_m']:+.4g} 1/(m^2 s^2)")
            ax[j].grid(alpha=0.3)
            ax[j].set_xlim(0, 1600)
    ax[1].axhline(well.x_barrier * 1e3, color="k", ls=":", lw=1)
    ax[1].text(20, well.x_barrier * 1e3, "softening barrier sqrt(k/b)", fontsize=8, va="bottom")
    ax[0].set_ylabel("amplitude a (mm)")
    for a_ in ax:          # the same legend on both panels
        a_.plot([], [], "C0", label="multiple scales, Eq. 35 (stable)")
        a_.plot([], [], "C0--", label="multiple scales (unstable)")
        a_.plot([], [], "C3", label="harmonic balance, 1 term (stable)")
        a_.plot([], [], "C3--", label="harmonic balance (unstable)")
        a_.plot([], [], color="gray", ls=":", lw=1, label=f"paper's drive, W = {PAPER_EQ34['W']:g} rad/s")
        a_.legend(fontsize=7, loc="upper left" if a_ is ax[0] else "upper right")
    eps_pk = float(nonlinearity_eps(f / (2 * mu * wn), wn, PAPER_EQ34["b_m"]))
    fig.suptitle(f"Paper Fig. 11 recomputed, W from 0 to 1600 rad/s (nonlinearity eps = |b/m| a^2 / w_n^2 "
                 f"reaches {eps_pk:.2f}: both methods outside their range)", fontsize=9)
    _save(fig, fig_dir, names, "frequency_response_eq34.png")

    # weak softening, base excitation: transmissibility at 1 g and 2 g
    fig, ax = plt.subplots(figsize=(6.5, 4))
    styles = {0: ("C7", ":", None), 1: ("C0", "-", "o"), 2: ("C3", "--", "s")}
    for lv in soft["levels"]:
        key = 0 if lv["level"] < 0.01 else int(round(lv["level"]))
        color, ls, marker = styles.get(key, ("C2", "-.", "^"))
        lab = "linear (0 g)" if key == 0 else f"base {lv['level']:.0f} g"
        ax.plot(lv["W"] / (2 * np.pi), lv["T"], color=color, ls=ls,
                label=f"{lab}: peak {lv['T_peak']:.2f} at {lv['f_peak']:.2f} Hz")
        if marker:
            ax.plot(lv["f_peak"], lv["T_peak"], marker, color=color, mfc="white" if key == 2 else color, ms=7)
    ax.set(xlabel="frequency f (Hz)", ylabel="transmissibility (largest stable branch)",
           title=f"Softening cubic b/m = {soft['alpha']:.0e} 1/(m^2 s^2), damping ratio {soft['zeta']}:\n"
                 f"the peak falls as the level rises (1-term harmonic balance, 128-140 Hz)")
    ax.title.set_fontsize(10)
    ax.set_xlim(128, 140)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, fig_dir, names, "transmissibility_softening.png")

    # backbones
    eps = np.linspace(0.0, 2.0, 201)
    fig, ax = plt.subplots(figsize=(9.5, 4))
    for sgn, col in ((1, "C3"), (-1, "C0")):
        e = eps if sgn > 0 else eps[eps < 0.98]
        ex = [_exact_backbone_ratio(v, sgn) if v > 0 else 1.0 for v in e]
        ax.plot(e, ex, col, lw=2, label=f"exact ({'hardening' if sgn > 0 else 'softening'})")
        hb = np.sqrt(np.clip(1 + 0.75 * sgn * e, 0, None))
        ax.plot(e, hb, col + "--", label=f"harmonic balance sqrt(1 {'+' if sgn > 0 else '-'} 3/4 eps)")
        ax.plot(e, 1 + 3 / 8 * sgn * e, col + ":", label=f"multiple scales 1 {'+' if sgn > 0 else '-'} 3/8 eps")
    ax.axvline(MS_EPS_MAX, color="gray", ls=":", label=f"multiple scales valid up to eps = {MS_EPS_MAX:g}")
    ax.axvline(HB1_EPS_MAX_SOFTENING, color="gray", ls="-.",
               label=f"harmonic balance (softening) valid up to eps = {HB1_EPS_MAX_SOFTENING:g}")
    ax.set(xlabel="nonlinearity eps = |b/m| a^2 / w_n^2", ylabel="backbone frequency / natural frequency",
           title="Backbone curves, eps from 0 to 2")
    ax.set_xlim(0, 2)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.grid(alpha=0.3)
    _save(fig, fig_dir, names, "backbone.png")
    return names


# ----------------------------------------------------------------------------- document
def write_report(out_dir) -> Path:
    """Compute everything, write ``out_dir/paper-reproduction.md`` and ``out_dir/figures/*.png``.

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created if needed).

    Returns
    -------
    Path
        The markdown file written.

    Examples
    --------
    >>> write_report("docs")            # doctest: +SKIP
    PosixPath('docs/paper-reproduction.md')
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    caught = []
    with warnings.catch_warnings(record=True) as wlist:
        warnings.simplefilter("always", WeakNonlinearityWarning)
        printed, implied, m_star = _table2()
        masses = mass_implied_by_table2()
        eq32_fits, one_sided = _eq32()
        esc = _escape()
        rig = _rig()
        soft = _softening_sweep()
        figs = _figures(out_dir / "figures", eq32_fits, soft)
        checks = _validity_checks()
        caught = [str(w.message) for w in wlist if issubclass(w.category, WeakNonlinearityWarning)]

    t = PAPER_TABLE2
    L = []
    add = L.append
    add("# Reproduction of Lin et al. (IEEE Access 9, 2021), Table 2 and Eq. 30-35\n")
    add("*Generated by `python -m classifier.physics.paper_report --out docs`; do not edit by hand.* "
        "All numbers below are computed by `classifier.physics` at generation time. "
        f"g = {G_PAPER} m/s^2 as in the paper.\n")

    # ---- Table 2
    add("## 1. Table 2 (linear identification at 5 N m)\n")
    add("Procedure reconstructed: k = m w_n^2; c = alpha m + beta k (Eq. 1); A = a / W^2; "
        "F0 = A |k - m W^2 + i c W| (linear receptance); zeta = c / (2 m w_n); r = W / w_n; "
        "phase = atan(2 zeta r / (1 - r^2)).\n")
    add(f"The printed k, c and F0 follow from the other entries only with m = {m_star:.5f} kg, not the "
        f"printed 0.162 kg: m = k / w_n^2 = {masses['from_k']:.5f}, m = c / (alpha + beta w_n^2) = "
        f"{masses['from_c']:.5f}, m from F0 = {masses['from_F0']:.5f} kg (three independent routes agree to "
        f"{1e5 * np.ptp(list(masses.values())):.1f}e-5 kg; the rounding of the printed k = 1.129e5 alone allows "
        f"m = {1.1285e5 / t['w_n']**2:.5f}-{1.1295e5 / t['w_n']**2:.5f}, that of c = 9.996 allows "
        f"{9.9955 / (t['alpha'] + t['beta'] * t['w_n']**2):.5f}-{9.9965 / (t['alpha'] + t['beta'] * t['w_n']**2):.5f}). "
        f"The paper computed with m = {m_star} kg and printed it rounded to 0.162; with that mass every entry "
        "of Table 2 is reproduced to its printed digits.\n")
    add("| quantity | paper | ours, m = 0.162 | diff | ours, m = %.5f | diff | explanation |" % m_star)
    add("|---|---|---|---|---|---|---|")
    rows = [
        ("w_n (rad/s)", t["w_n"], t["w_n"], t["w_n"], "input (measured 133.0 Hz)"),
        ("W (rad/s)", t["W"], t["W"], t["W"], "input (136.0 Hz)"),
        ("a (m/s^2)", t["a"], PAPER_RESPONSE_G * G_PAPER, PAPER_RESPONSE_G * G_PAPER, "47.64 g x 9.8"),
        ("m (kg)", t["m"], 0.162, m_star, "printed value is rounded"),
        ("alpha (1/s)", t["alpha"], t["alpha"], t["alpha"], "input (f1, f2, zeta1, zeta2 of Eq. 2 not given)"),
        ("beta (s)", t["beta"], t["beta"], t["beta"], "input"),
        ("k (N/m)", t["k"], printed.k, implied.k, "k = m w_n^2; differs only through m"),
        ("c (N s/m)", t["c"], printed.c, implied.c, "c = alpha m + beta k; differs only through m"),
        ("A (m)", t["A"], printed.A, implied.A, "A = a / W^2"),
        ("F0 (N)", t["F0"], printed.F0, implied.F0, "linear receptance; differs only through m"),
        ("phase (rad)", t["phase"], printed.phase_paper, implied.phase_paper,
         f"principal-value arctan; the physical lag of x behind F is {printed.phase_lag:.4f} rad "
         f"(= pi + {printed.phase_paper:.4f}), since r > 1"),
        ("r", t["r"], printed.r, implied.r, "W / w_n"),
        ("zeta", t["zeta"], printed.zeta, implied.zeta,
         f"c / (2 m w_n); Rayleigh zeta(133 Hz) = {float(rayleigh_damping_ratio(t['w_n'] / (2 * np.pi), t['alpha'], t['beta'])):.5f}"),
    ]
    for name, pv, o1, o2, why in rows:
        add(f"| {name} | {pv:.6g} | {_fmt(o1, 5)} | {_pct(o1, pv):+.3f} % | {_fmt(o2, 5)} | "
            f"{_pct(o2, pv):+.3f} % | {why} |")
    add("")

    # ---- Eq. 30-34
    eq30 = equation_coefficients(t["m"], t["c"], t["k"], t["F0"], t["W"])
    eq33 = equation_coefficients(t["m"], t["c"], PAPER_EQ32["k1"], t["F0"], t["W"], b=PAPER_EQ32["b"])
    pum = eq33.per_unit_mass
    add("## 2. Eq. 30-34\n")
    add(f"Eq. 30 is Table 2 written out: {eq30.m} x'' + {eq30.c} x' + {eq30.k:.4g} x = {eq30.F0} cos({eq30.W} t) "
        f"(w_n = sqrt(k/m) = {eq30.w_n:.3f} rad/s with the printed m, vs 835.664 printed).\n")
    add(f"Eq. 31: the offset k d = 1.129e5 x 3.8e-5 = {EQ31_K * EQ31_GAP / 2:.4f} N (paper 4.29).\n")
    add("**Eq. 32** (continuous uniform least squares of k1 x + b x^3 on [-X, X], closed form):\n")
    add("| range X (m) | k1 (N/m) | diff vs 7.947e4 | b (N/m^3) | diff vs 1.736e11 | rms error (N) |")
    add("|---|---|---|---|---|---|")
    for key, label in (("X_k1", "k1 matched"), ("X_b", "b matched"), ("X_10d", "10 d")):
        fit = eq32_fits[key]
        add(f"| {fit.x_range[1]:.4e} ({label}) | {fit.k1:.5g} | {_pct(fit.k1, PAPER_EQ32['k1']):+.2f} % | "
            f"{fit.b:.5g} | {_pct(fit.b, PAPER_EQ32['b']):+.2f} % | {fit.rms_error:.3f} |")
    add("")
    add(f"No single range gives both printed coefficients; X = 10 d = 3.8e-4 m is within "
        f"{abs(_pct(eq32_fits['X_10d'].k1, PAPER_EQ32['k1'])):.1f} % (k1) and "
        f"{abs(_pct(eq32_fits['X_10d'].b, PAPER_EQ32['b'])):.1f} % (b). The paper does not state its range. "
        f"(A full cubic polynomial fitted on the one-sided range [0, {one_sided['X']:.3e}] reproduces k1 but gives "
        f"b = {one_sided['b']:.4g} with spurious x^2 = {one_sided['p2']:.3g} and constant {one_sided['p0']:.3g} terms, so "
        "that is not it either, although its b < 0 could be the origin of the paper's +-.) "
        f"The drop 1 - 7.947e4 / 1.129e5 = {100 * (1 - PAPER_EQ32['k1'] / EQ31_K):.2f} % matches the paper's 29.61 %.\n")
    add("| Eq. 34 coefficient | paper | ours = Eq. 33 / 0.162 | diff | / m = %.5f |" % m_star)
    add("|---|---|---|---|---|")
    for key, label in (("c_m", "c/m (1/s)"), ("k_m", "k1/m (1/s^2)"), ("b_m", "b/m (1/(m^2 s^2))"), ("f", "F0/m (m/s^2)")):
        alt = {"c_m": implied.c, "k_m": PAPER_EQ32["k1"], "b_m": PAPER_EQ32["b"], "f": implied.F0}[key] / m_star
        add(f"| {label} | {_fmt(PAPER_EQ34[key], 5)} | {_fmt(pum[key], 5)} | {_pct(pum[key], PAPER_EQ34[key]):+.3f} % | {_fmt(alt, 5)} |")
    add("")
    add("Eq. 34 is Eq. 33 divided by the printed m = 0.162 kg (all four to the printed digits).\n")

    # ---- inconsistencies
    well = esc["well"]
    wl = esc["w_lin"]
    add("## 3. Where the paper's model contradicts its own numbers\n")
    add("### 3.1 Eq. 33/34 with the minus sign escapes\n")
    add(f"For F = k1 x - b x^3 (k1 = 7.947e4, b = 1.736e11) the stiffness vanishes at x* = sqrt(k1/3b) = "
        f"{well.x_star:.3e} m (largest restoring force {well.force_max:.2f} N) and the potential barrier is at "
        f"sqrt(k1/b) = {well.x_barrier:.3e} m. The linear resonance of Eq. 33 is sqrt(k1/m) = {wl:.1f} rad/s "
        f"({wl / 2 / np.pi:.1f} Hz, not the measured 133 Hz); the forced response there is ~ F0/(c w) = "
        f"{esc['a_res']:.2e} m, beyond the barrier (at W = 854.5 rad/s, F0/(c W) = {esc['a_res_W']:.2e} m). "
        "So no bounded resonant response exists.\n")
    add("Time integration of Eq. 33 with -b from rest (0.3 s, escape = |x| > 3 x barrier):\n")
    add("| W (rad/s) | outcome |")
    add("|---|---|")
    for W, r in esc["scan"]:
        add(f"| {W:.0f} | " + (f"escapes at t = {r['t_escape'] * 1e3:.1f} ms" if r["escaped"]
                                 else f"bounded, max |x| = {r['x_max_late']:.2e} m") + " |")
    rp = esc["paper_W"]
    hb_soft = float(np.nanmax([c_ for c_ in checks if c_["sign"] < 0][0]["hb_a"]))
    add(f"\nAt the paper's own test frequency 854.513 rad/s the softening system stays in the well "
        f"(max |x| = {rp['x_max_late']:.2e} m vs linear {esc['a_lin_paper_W']:.2e} m) because that frequency is far "
        f"above Eq. 33's linear resonance (HB1 there: {hb_soft:.3e} m, single stable branch). Started from rest, the motion escapes in the band where the softened "
        "resonance lies (table above). "
        "`validity.simulate_until_escape` detects this and always terminates.\n")

    add("### 3.2 Multiple scales is used far outside its range\n")
    eps_A = nonlinearity_eps(t["A"], wl, PAPER_EQ34["b_m"])
    eps_A_t2 = nonlinearity_eps(t["A"], t["w_n"], PAPER_EQ34["b_m"])
    mu34 = PAPER_EQ34["c_m"] / 2
    a_pk = PAPER_EQ34["f"] / (2 * mu34 * wl)
    add(f"With Eq. 34, eps = |b/m| a^2 / w_n^2 at the identified amplitude A = 6.394e-4 m is {eps_A:.3f} "
        f"(w_n = {wl:.1f} rad/s of Eq. 34; {eps_A_t2:.3f} with Table 2's w_n); at the linear peak "
        f"f/(2 mu w_n) = {a_pk:.2e} m it is {nonlinearity_eps(a_pk, wl, PAPER_EQ34['b_m']):.2f}. The backbone shift "
        f"kappa a^2 at A is {ms_kappa(wl, PAPER_EQ34['b_m']) * t['A']**2:.0f} rad/s. Multiple scales is stated "
        f"valid here for eps <= {MS_EPS_MAX} and HB1 for eps <= 10 (hardening) / {HB1_EPS_MAX_SOFTENING} (softening). "
        f"Critical forcing for hysteresis f_c = {ms_hysteresis_onset(wl, mu34, PAPER_EQ34['b_m'])[1]:.3g} m/s^2 vs "
        f"f = {PAPER_EQ34['f']} m/s^2: Fig. 11 is deep in the bistable regime, see figure 2.\n")

    add("### 3.3 Tables 3-5 imply other parameters than Table 2\n")
    add("Damping ratio from the peak transmissibility (exact maximum of the linear base transmissibility); "
        "b/m from the resonance shift between 1 g and 2 g via the HB1 backbone "
        "W2^2 - W1^2 = 3/4 (b/m)(z2^2 - z1^2), relative displacement at resonance z ~ T A_b / W^2:\n")
    add("| torque (N m) | f 1 g -> 2 g (Hz) | T 1 g -> 2 g | zeta 1 g | zeta 2 g | z 1 g (m) | z 2 g (m) | b/m (1/(m^2 s^2)) | Eq. 34 / this | eps at 2 g |")
    add("|---|---|---|---|---|---|---|---|---|---|")
    for r in rig:
        add(f"| {r['torque']} | {r['f1']} -> {r['f2']} ({r['f2'] - r['f1']:+.1f}) | {r['T1']} -> {r['T2']} "
            f"({r['T2'] - r['T1']:+.2f}) | {r['zeta1']:.4f} | {r['zeta2']:.4f} | {r['z1']:.2e} | {r['z2']:.2e} | "
            f"{r['alpha']:.3g} | {PAPER_EQ34['b_m'] / abs(r['alpha']):.1f} | {r['eps2']:.3f} |")
    add(f"\nThe measured peaks need zeta ~ {np.mean([r['zeta1'] for r in rig] + [r['zeta2'] for r in rig]):.4f}, half "
        f"Table 2's 0.037; the shifts need |b/m| ~ 1e11, about 10-20 x below Eq. 34's 1.07e12, and with the "
        "opposite sign to a clearance fit. The rig's nonlinearity is weak (eps < 0.1), so multiple scales and HB1 "
        "are both adequate for it - with these parameters, not the paper's.\n")

    add("### 3.4 A softening cubic alone lowers the peak transmissibility\n")
    lv = soft["levels"]
    add(f"HB1 under constant base acceleration, b/m = {soft['alpha']:.1e}, zeta = {soft['zeta']}, "
        f"f_n = {soft['f_n']} Hz:\n")
    add("| level | peak f (Hz) | peak T | relative amplitude (m) |")
    add("|---|---|---|---|")
    for v in lv:
        add(f"| {'~0 g (linear)' if v['level'] < 0.01 else '%.0f g' % v['level']} | {v['f_peak']:.2f} | "
            f"{v['T_peak']:.2f} | {v['a_peak']:.2e} |")
    add("\nOn the backbone the damping force balances the excitation, a ~ A_b / (2 mu W), and the absolute "
        "acceleration is a W sqrt(W^2 + 4 mu^2), so T_peak ~ sqrt(W^2 + 4 mu^2) / (2 mu): it falls in proportion to "
        "the peak frequency. The measured rise of T with level (+1.17, +1.04, +0.26) needs damping whose share falls "
        "with amplitude (e.g. dry friction in a loose liner), not a cubic spring.\n")

    add("### 3.5 A clearance spring is hardening\n")
    add("The cubic fit of the dead-zone force of Eq. 31 has b > 0 for every range:\n")
    add("| X / d | k1 (N/m) | b (N/m^3) |")
    add("|---|---|---|")
    d = EQ31_GAP / 2
    for ratio in (1.5, 2, 5, 10, 20, 50):
        fit = cubic_fit(EQ31_K, EQ31_GAP, ratio * d)
        add(f"| {ratio} | {fit.k1:.4g} | {fit.b:.4g} |")
    keq = describing_stiffness(np.array([3.5e-4, 7e-4]), EQ31_K, d)
    fq = np.sqrt(keq / t["m"]) / (2 * np.pi)
    add(f"\nIts describing function k_eq(a) rises with amplitude: at the rig's 1 g and 2 g amplitudes "
        f"(3.5e-4, 7e-4 m) k_eq = {keq[0]:.4g}, {keq[1]:.4g} N/m, i.e. f = {fq[0]:.1f} -> {fq[1]:.1f} Hz with m = 0.162 kg: "
        "the resonance would rise with level, whereas Tables 3-5 show it falling. The paper's '-' sign in Eq. 32-34 "
        "is not a result of the fit; the softening must come from the loosening law.\n")

    add("## 4. Figures\n")
    caps = {
        "eq31_cubic_fit.png": "Eq. 31 with cubic fits at the two ranges (paper Fig. 9-10); right: Eq. 32 with both signs, "
                              "x* and barrier of the softening well.",
        "frequency_response_eq34.png": "Paper Fig. 11 recomputed with Eq. 34: multiple scales (Eq. 35) and HB1, "
                                       "stable solid, unstable dashed. The softening HB1 branch runs into the barrier.",
        "transmissibility_softening.png": "Weak softening cubic at 1 g and 2 g base acceleration: peak transmissibility "
                                          "falls as the level rises.",
        "backbone.png": "Backbones: exact (period integral), HB1 and multiple scales versus eps.",
    }
    for n in figs:
        add(f"![{n}](figures/{n})\n\n*{caps[n]}*\n")

    add("## 5. Validity warnings raised while generating this report\n")
    add("Steady states at the paper's W = 854.513 rad/s with Eq. 34 (all branches, amplitudes in m):\n")
    add("| sign of b | multiple scales a | eps | HB1 a | eps | HB1 stable |")
    add("|---|---|---|---|---|---|")
    for c_ in checks:
        fl = lambda v, fmt: ", ".join(fmt % x for x in v if np.isfinite(x))
        add(f"| {c_['sign']:+d} | {fl(c_['ms_a'], '%.3e')} | {fl(c_['ms_eps'], '%.3f')} | "
            f"{fl(c_['hb_a'], '%.3e')} | {fl(c_['hb_eps'], '%.3f')} | "
            f"{', '.join(str(bool(b)) for b, x in zip(c_['hb_stable'], c_['hb_a']) if np.isfinite(x))} |")
    add("")
    uniq = sorted(set(caught))
    add(f"{len(caught)} `WeakNonlinearityWarning`s ({len(uniq)} distinct):\n")
    for msg in uniq[:12]:
        add(f"- {msg}")
    add("")
    path = out_dir / "paper-reproduction.md"
    path.write_text("\n".join(L) + "\n", encoding="utf-8")
    return path


def main(argv=None) -> int:
    """Command line: ``python -m classifier.physics.paper_report --out docs``."""
    p = argparse.ArgumentParser(description="Generate the paper-reproduction document and figures.")
    p.add_argument("--out", default="docs", help="output directory (default: docs)")
    args = p.parse_args(argv)
    path = write_report(args.out)
    print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
