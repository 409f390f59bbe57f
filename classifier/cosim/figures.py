"""Pictures of the co-simulation studies (matplotlib, files only, no window).

run_up_response           the clamp's absolute acceleration along the run-up, one panel per torque
run_up_transmissibility   order-tracked transmissibility of the 1x and 2x orders against their frequency
convergence               error against communication step, with the observed orders
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _pyplot():
    # matplotlib (slow to import, and its backend chosen here) only when a figure is drawn
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    _pyplot().close(fig)
    return path


def run_up_response(study: dict, path) -> Path:
    """a_abs of the clamp and a_casing against shaft frequency, one panel per torque."""
    plt = _pyplot()
    torques = sorted(study, reverse=True)
    fig, axes = plt.subplots(len(torques), 1, figsize=(9, 2.4 * len(torques)), sharex=True, sharey=True)
    axes = np.atleast_1d(axes)
    for ax, tq in zip(axes, torques):
        r = study[tq]["cosim"]
        ax.plot(r.f_shaft, r.values["a_abs"], color="C0", lw=0.3, label="pipe a_abs")
        ax.plot(r.f_shaft, r.a_base, color="C1", lw=0.3, alpha=0.8, label="casing a_casing (input)")
        ax.set_ylabel("acceleration (m/s$^2$)")
        ax.set_title(f"{tq:g} N m", loc="left", fontsize=10)
        for f_cross, label in ((135.0 / 2, "2x at 135 Hz"), (135.0, "1x at 135 Hz")):
            ax.axvline(f_cross, color="k", lw=0.6, ls=":")
            ax.text(f_cross, 0.92, label, transform=ax.get_xaxis_transform(), fontsize=8, ha="center")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[-1].set_xlabel("shaft frequency (Hz)")
    return _save(fig, path)


def run_up_transmissibility(study: dict, path) -> Path:
    """|a_abs| / |a_casing| of orders 1 and 2 against the order's frequency, all torques."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    for tq in sorted(study, reverse=True):
        for ax, k in zip(axes, (1, 2)):
            f, T, _ = study[tq]["orders"][k]
            ax.plot(f, T, lw=1.2, label=f"{tq:g} N m (peak {T.max():.2f} at {f[np.argmax(T)]:.1f} Hz)")
    for ax, k in zip(axes, (1, 2)):
        ax.set_xlim(115, 150)
        ax.set_xlabel(f"{k}x order frequency (Hz)")
        ax.set_title(f"order {k}: transmissibility a_abs / a_casing", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("transmissibility (-)")
    return _save(fig, path)


def convergence(study: dict, path) -> Path:
    """Relative max error against the communication step on log axes."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    h = np.asarray(study["steps"])
    for hold, errs in study["errors"].items():
        ax.loglog(h, errs, "o-", label=f"fmpy master, {hold} hold (order {study['order'][hold]:.2f})")
    if "container" in study:
        c = study["container"]
        label = "container FMU" + (f" (order {c['order']:.2f})" if c.get("order") is not None else "")
        ax.loglog(c["steps"], c["errors"], "s--", label=label)
    ax.axhline(0.01, color="k", lw=0.6, ls=":")
    ax.text(h.min(), 0.0105, "1 %", fontsize=8)
    ax.set_xlabel("communication step (s)")
    ax.set_ylabel(f"max |{study['output']} - reference| / max |reference|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return _save(fig, path)
