"""The figures of the paper reproduction (PNG, 120 dpi), one function each; every one returns its file name."""
from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after choosing the file backend)
import numpy as np  # noqa: E402

from ..physics.clearance import EQ31_GAP, EQ31_K, clearance_force  # noqa: E402
from ..physics.harmonic_balance import hb1_frequencies_of_amplitude, hb1_is_stable  # noqa: E402
from ..physics.multiple_scales import ms_detuning, ms_is_stable  # noqa: E402
from ..physics.table2 import PAPER_EQ32, PAPER_EQ34  # noqa: E402
from ..physics.validity import (HB1_EPS_MAX_SOFTENING, MS_EPS_MAX, WeakNonlinearityWarning,  # noqa: E402
                                nonlinearity_eps, softening_well)
from .computations import exact_backbone_ratio  # noqa: E402

__all__ = ["write_figures", "eq31_figure", "eq34_figure", "softening_figure", "backbone_figure"]


def _save(fig, fig_dir: Path, name: str) -> str:
    """Lay out, write ``fig_dir/name`` (PNG, 120 dpi), close the figure; return ``name``."""
    fig.tight_layout()
    fig.savefig(fig_dir / name, dpi=120)
    plt.close(fig)
    return name


def write_figures(fig_dir: Path, eq32_fits, soft) -> list:
    """Write the four figures into ``fig_dir`` (created); return their file names in document order."""
    fig_dir.mkdir(parents=True, exist_ok=True)
    return [eq31_figure(fig_dir, eq32_fits), eq34_figure(fig_dir), softening_figure(fig_dir, soft),
            backbone_figure(fig_dir)]


def eq31_figure(fig_dir: Path, eq32_fits) -> str:
    """Paper Fig. 9-10: Eq. 31 with its cubic fits; Eq. 32 with both signs. Returns the file name."""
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
    return _save(fig, fig_dir, "eq31_cubic_fit.png")


def eq34_figure(fig_dir: Path) -> str:
    """Paper Fig. 11 recomputed with Eq. 34: multiple scales and HB1, both signs. Returns the file name."""
    # Fig. 11: frequency response with Eq. 34's coefficients, MS (Eq. 35) and HB1
    well = softening_well(PAPER_EQ32["k1"], PAPER_EQ32["b"])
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
    return _save(fig, fig_dir, "frequency_response_eq34.png")


def softening_figure(fig_dir: Path, soft) -> str:
    """Transmissibility of a weak softening cubic at 1 g and 2 g (``soft`` from computations.softening_sweep)."""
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
    return _save(fig, fig_dir, "transmissibility_softening.png")


def backbone_figure(fig_dir: Path) -> str:
    """Backbones: exact (period integral), HB1 and multiple scales versus eps. Returns the file name."""
    # backbones
    eps = np.linspace(0.0, 2.0, 201)
    fig, ax = plt.subplots(figsize=(9.5, 4))
    for sgn, col in ((1, "C3"), (-1, "C0")):
        e = eps if sgn > 0 else eps[eps < 0.98]
        ex = [exact_backbone_ratio(v, sgn) if v > 0 else 1.0 for v in e]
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
    return _save(fig, fig_dir, "backbone.png")
