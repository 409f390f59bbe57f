"""The demo's rig-protocol stage: the paper's sweeps through the FMU with the calibrated clamp law, beside
Tables 3-5, and their figure (``transmissibility_per_torque.png``)."""
from __future__ import annotations

from pathlib import Path

from ..fmu_enums import Spring
from ..units import G_PAPER
from .settings import TORQUES
from .stages import Stages


def rig_protocol_rows(fmu) -> tuple[list[dict], dict]:
    """Each row of Tables 3-5 run through ``fmu`` (base up-sweep, tolerance 1e-7): the rows (FMU peak
    frequency, Hz, and transmissibility beside the paper's, or the run's status and message) and the curves
    by (torque N m, level g)."""
    from ..fmu.rig_protocol import run_sweep
    from ..protocol import Protocol
    from ..paper_data import rig_tables

    table = rig_tables()
    rows, curves = [], {}
    for _, row in table.iterrows():
        torque, level = float(row.torque_nm), float(row.level_g)
        curve, status, message = run_sweep(fmu, {"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                           Protocol.sweep(tolerance=1e-7))
        if curve is None:
            rows.append(dict(torque_nm=torque, level_g=level, status=status, message=message))
            continue
        f, T = curve.peak()
        curves[(torque, level)] = curve
        rows.append(dict(torque_nm=torque, level_g=level, status=status, frequency_hz=round(f, 2),
                         paper_frequency_hz=float(row.frequency_hz), transmissibility=round(T, 2),
                         paper_transmissibility=float(row.transmissibility)))
    return rows, curves


def plot_rig_protocol(curves: dict, path: Path, plt) -> None:
    """One panel per torque: the FMU's curves at 1 g and 2 g and the paper's peaks (Tables 3-5)."""
    from ..paper_data import rig_tables

    table = rig_tables()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.6), sharey=True)
    for ax, torque in zip(axes, TORQUES):
        paper = table[table.torque_nm == torque]
        for level, color, style, marker in ((1.0, "C0", "-", "o"), (2.0, "C3", "--", "s")):
            c = curves.get((torque, level))
            if c is not None:
                ax.plot(c.frequency, c.transmissibility, style, color=color, label=f"FMU, base {level:g} g")
            pts = paper[paper.level_g == level]
            ax.plot(pts.frequency_hz, pts.transmissibility, marker, color=color, ms=8,
                    mfc=color if level == 1.0 else "white", mew=1.5, ls="none",
                    label=f"paper peak, base {level:g} g (Tables 3-5)")
        ax.set_title(f"clamp tightened to {torque:g} N m")
        ax.set_xlabel("base frequency (Hz)")
        ax.set_xlim(110, 150)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_ylabel("transmissibility (-)")
    fig.suptitle("Rig protocol through the FMU, calibrated clamp law: 110-150 Hz up-sweep at 1 Hz/s, "
                 f"base 1 g and 2 g (g = {G_PAPER:g} m/s^2)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def rig_protocol_stage(fmu, out: Path, stages: Stages, plt) -> list[dict]:
    """The stage: the rows of :func:`rig_protocol_rows`, the figure in ``out``."""
    stages.start("rig protocol at 1, 5, 10 N m, 1 g and 2 g (Tables 3-5)")
    rows, curves = rig_protocol_rows(fmu)
    plot_rig_protocol(curves, out / "transmissibility_per_torque.png", plt)
    stages.done()
    return rows
