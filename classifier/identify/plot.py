"""Figure of an identification: data and fitted curves per level, residuals below.

Example
-------
>>> plot_identification(curves, ident, "fit.png")                        # doctest: +SKIP
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after choosing the file backend)
import numpy as np  # noqa: E402

from ..curves import TransmissibilityCurve  # noqa: E402
from ..physics.hb1_friction import hb1_sweep  # noqa: E402
from ..units import G_STANDARD as G_N  # noqa: E402
from .identification import Identification, check_curves  # noqa: E402

__all__ = ["plot_identification"]


def plot_identification(curves: Sequence[TransmissibilityCurve], ident: Identification, path,
                        fmu_curves: Sequence[np.ndarray] | None = None) -> Path:
    """Write a PNG: transmissibility (data dots, HB1 line, FMU dashed if given) and relative residuals.

    fmu_curves : FMU transmissibility at each (trimmed) curve's frequencies, e.g. from
        :meth:`classifier.identify.fmu_sweep.FmuSweeper.transmissibility`.
    """
    curves = check_curves(curves)
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    for i, c in enumerate(curves):
        color = f"C{i}"
        order = np.argsort(c.frequency)
        f = c.frequency[order]
        label = f"{c.level_g:g} g {c.direction}"
        ax.plot(f, c.transmissibility[order], ".", ms=2, color=color, label=f"data {label}")
        T_hb1, _ = hb1_sweep(f, c.level_g, c.direction, ident.model, float(c.g_n or G_N))
        ax.plot(f, T_hb1, "-", lw=1, color=color, label=f"HB1 {label}")
        ref = T_hb1
        if fmu_curves is not None:
            T_fmu = np.asarray(fmu_curves[i])[order]
            ax.plot(f, T_fmu, "--", lw=1, color=color, alpha=0.8, label=f"FMU {label}")
            ref = T_fmu
        axr.plot(f, (ref - c.transmissibility[order]) / c.transmissibility[order] * 100, ".", ms=2, color=color)
    e = ident.estimates
    ax.set_title(f"{ident.method}: f_n = {e['f_n'].value:.2f} Hz, zeta = {e['zeta'].value:.4f}, "
                 f"b = {e['b'].value:.3g} N/m^3, F_c = {e['F_c'].value:.3g} N", fontsize=9)
    ax.set_ylabel("transmissibility (-)")
    ax.legend(fontsize=7)
    axr.set_ylabel("residual (%)")
    axr.set_xlabel("frequency (Hz)")
    axr.axhline(0, color="k", lw=0.5)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
