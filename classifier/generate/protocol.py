"""The rig protocol run through the ClampPipe FMU (paper, Sec. III).

A base sine sweep, linear in frequency (110-150 Hz at 1 Hz/s in the paper), at a base
acceleration amplitude given in g; the FMU latches the fundamental of the pipe's absolute
acceleration over every drive period, so the transmissibility curve is read directly off
its ``transmissibility`` output.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..curves import TransmissibilityCurve
from ..fmu import ClampPipe

G_PAPER = 9.8  # m/s^2, the paper's g (Sec. III: "1g = 1 x 9.8 m/s^2")


@dataclass(frozen=True)
class SweepProtocol:
    """A sine sweep of the base.

    f_low, f_high : Hz, the band swept.
    rate : Hz/s, sweep rate (linear in frequency).
    resolution : Hz between recorded points of the curve.
    g_n : m/s^2, the value of one g (the paper's 9.8 by default, to reproduce its tables).
    tolerance : relative tolerance of the FMU's integrator.
    """

    f_low: float = 110.0
    f_high: float = 150.0
    rate: float = 1.0
    resolution: float = 0.05
    g_n: float = G_PAPER
    tolerance: float = 1e-7


def run_sweep(fmu: ClampPipe, clamp: Mapping[str, float], level_g: float, direction: str = "up",
              protocol: SweepProtocol = SweepProtocol()) -> tuple[TransmissibilityCurve | None, str, str]:
    """Run one sweep; return (curve or None, status, message).

    clamp : FMU parameters that define the clamp, e.g. ``{"spring": 3, "torque": 5.0}`` or
        ``{"spring": 1, "k": ..., "c": ..., "b": ..., "F_c": ...}``.
    level_g : base acceleration amplitude (g).
    direction : ``"up"`` (f_low -> f_high) or ``"down"``.
    """
    if direction not in ("up", "down"):
        raise ValueError(f"direction must be 'up' or 'down', not {direction!r}")
    f0, f1 = (protocol.f_low, protocol.f_high) if direction == "up" else (protocol.f_high, protocol.f_low)
    duration = abs(f1 - f0) / protocol.rate
    params = dict(clamp)
    params.update(excitation=4, amp_g=level_g, f_start=f0, f_stop=f1, sweep_rate=protocol.rate, g_n=protocol.g_n)
    dt = protocol.resolution / protocol.rate
    result = fmu.run(params, stop_time=duration, output_interval=dt, outputs=("f_drive", "transmissibility"),
                     tolerance=protocol.tolerance)
    if not result.ok:
        return None, result.status, result.message
    f = result.values["f_drive"]
    T = result.values["transmissibility"]
    # the first drive periods have no latched value yet
    keep = np.arange(len(f)) * dt > 3.0 / min(f0, f1)
    curve = TransmissibilityCurve(f[keep], T[keep], level_g, direction, source="fmu",
                                  meta={"rate_hz_per_s": protocol.rate, "g_n": protocol.g_n})
    return curve, "ok", ""
