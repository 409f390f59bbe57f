"""The demo's backbone stage: resonance frequency against the displacement amplitude at resonance, from FMU
sweeps at several base levels, beside the harmonic-balance (HB1) backbone of the calibrated clamp law
(``backbone.png``)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fmu_enums import Spring
from ..units import G_PAPER
from .settings import BACKBONE_LEVELS_G, TORQUES
from .stages import Stages


def resonance_amplitude_m(transmissibility: float, level_g: float, frequency_hz: float) -> float:
    """Relative displacement amplitude at resonance (m) from the peak transmissibility (-), the base level (g,
    g = :data:`~classifier.units.G_PAPER`) and the peak frequency (Hz): ``|x| ~ T A / w^2``."""
    w = 2 * np.pi * frequency_hz
    return transmissibility * level_g * G_PAPER / w ** 2


def backbone_points(fmu, torque: float) -> tuple[list[dict], list[float]]:
    """The peak of an up-sweep 120-145 Hz (tolerance 1e-6) at each of :data:`~.settings.BACKBONE_LEVELS_G`
    for a clamp at ``torque`` N m (runs that stop early are left out): one row per level (resonance_hz
    rounded to 1 mHz, amplitude_m) and the peak frequencies unrounded (Hz)."""
    from ..fmu.rig_protocol import run_sweep
    from ..protocol import Protocol

    points, frequencies = [], []
    for level in BACKBONE_LEVELS_G:
        curve, status, _ = run_sweep(fmu, {"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                     Protocol.sweep(f_low=120.0, f_high=145.0, tolerance=1e-6))
        if curve is None:
            continue
        f, T = curve.peak()
        frequencies.append(f)
        points.append(dict(torque_nm=torque, level_g=level, resonance_hz=round(f, 3),
                           amplitude_m=resonance_amplitude_m(T, level, f)))
    return points, frequencies


def hb1_line(torque: float, amplitude_max_m: float, n: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """HB1's backbone of the calibrated law at ``torque`` N m: amplitudes 0 .. ``amplitude_max_m`` (m) and the
    resonance frequency at each (Hz)."""
    from ..physics.clamp_law import clamp_parameters
    from ..physics.harmonic_balance import hb1_backbone

    law = clamp_parameters(torque)
    m, k, b = float(law.m), float(law.k), float(law.b)
    a_line = np.linspace(0.0, amplitude_max_m, n)
    return a_line, hb1_backbone(a_line, np.sqrt(k / m), b / m) / (2 * np.pi)


def backbone_stage(fmu, out: Path, stages: Stages, plt) -> list[dict]:
    """The stage: the sweeps' points for each of :data:`~.settings.TORQUES` and the figure in ``out``."""
    stages.start("backbone: sweeps at 0.5-2.5 g")
    points = []
    fig, ax = plt.subplots(figsize=(7, 5))
    for torque, color in zip(TORQUES, ("C3", "C1", "C0")):
        found, frequencies = backbone_points(fmu, torque)
        amp = np.array([p["amplitude_m"] for p in found])
        ax.plot(amp * 1e3, frequencies, "o", color=color,
                label=f"{torque:g} N m, FMU sweeps")
        a_line, f_line = hb1_line(torque, max(amp) * 1.1)
        ax.plot(a_line * 1e3, f_line, "-", color=color, lw=1, label=f"{torque:g} N m, harmonic-balance backbone")
        points += found
    ax.set_xlabel("displacement amplitude at resonance (mm)")
    ax.set_ylabel("resonance frequency (Hz)")
    ax.set_title("Softening backbone of the calibrated clamp law: sweeps at base 0.5-2.5 g")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "backbone.png", dpi=120)
    plt.close(fig)
    stages.done()
    return points

