"""The rig protocol run through the ClampPipe FMU (paper, Sec. III).

A base sine sweep, linear in frequency (110-150 Hz at 1 Hz/s in the paper), at a base
acceleration amplitude given in g; the FMU latches the fundamental of the pipe's absolute
acceleration over every drive period, so the transmissibility curve is read directly off
its ``transmissibility`` output.

A stepped sine (:func:`run_stepped`) holds the base sine at each frequency for a dwell of whole
drive periods and reads the FMU's ``transmissibility`` (the fundamental over the last complete
period) at its end; one FMU run for the whole staircase: the drive frequency is a tunable
parameter, so setting it between steps carries the motion and the drive's phase over.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..curves import TransmissibilityCurve
from ..fmu_enums import Excitation
from ..units import G_PAPER  # m/s^2
from .runner import ClampPipe
from .session import FmuCallError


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

    clamp : FMU parameters that define the clamp, e.g. ``{"spring": Spring.CLAMP_LAW, "torque": 5.0}`` or
        ``{"spring": Spring.CUBIC, "k": ..., "c": ..., "b": ..., "F_c": ...}`` (:mod:`classifier.fmu_enums`).
    level_g : base acceleration amplitude (g).
    direction : ``"up"`` (f_low -> f_high) or ``"down"``.
    """
    if direction not in ("up", "down"):
        raise ValueError(f"direction must be 'up' or 'down', not {direction!r}")
    f0, f1 = (protocol.f_low, protocol.f_high) if direction == "up" else (protocol.f_high, protocol.f_low)
    duration = abs(f1 - f0) / protocol.rate
    params = dict(clamp)
    params.update(excitation=Excitation.BASE_SWEEP, amp_g=level_g, f_start=f0, f_stop=f1, sweep_rate=protocol.rate, g_n=protocol.g_n)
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


@dataclass(frozen=True)
class SteppedSineProtocol:
    """A stepped sine of the base.

    f_low, f_high : Hz, the band; points every ``step`` Hz from the start end (the far end included).
    step : Hz between points.
    dwell : s at each point, rounded up to a whole number of drive periods (so the base
        acceleration, A sin(2 pi f (t - t_k)), is continuous, zero, at every change of frequency).
    g_n : m/s^2, the value of one g. tolerance : the FMU integrator's relative tolerance.
    """

    f_low: float = 110.0
    f_high: float = 150.0
    step: float = 0.1
    dwell: float = 0.5
    g_n: float = G_PAPER
    tolerance: float = 3e-6

    def frequencies(self, direction: str = "up") -> np.ndarray:
        """The points in the order visited (Hz)."""
        n = int(np.floor((self.f_high - self.f_low) / self.step + 1e-9))
        f = self.f_low + self.step * np.arange(n + 1)
        if f[-1] < self.f_high - 1e-9:
            f = np.append(f, self.f_high)
        return f if direction == "up" else f[::-1]


def run_stepped(fmu: ClampPipe, clamp: Mapping[str, float], level_g: float, direction: str = "up",
                protocol: SteppedSineProtocol = SteppedSineProtocol()
                ) -> tuple[TransmissibilityCurve | None, str, str]:
    """Run one stepped sine; return (curve or None, status, message), like :func:`run_sweep`.

    Example
    -------
    >>> with ClampPipe() as fmu:                                                   # doctest: +SKIP
    ...     curve, status, _ = run_stepped(fmu, {"spring": 1}, 1.0, "up",
    ...                                    SteppedSineProtocol(125, 145, step=0.5, dwell=0.3))
    """
    if direction not in ("up", "down"):
        raise ValueError(f"direction must be 'up' or 'down', not {direction!r}")
    freqs = protocol.frequencies(direction)
    params = dict(clamp)
    params.update(excitation=Excitation.BASE_SWEEP, amp_g=level_g, f_start=float(freqs[0]), f_stop=float(freqs[0]),
                  sweep_rate=1.0, g_n=protocol.g_n)
    T = np.full(len(freqs), np.nan)
    s = fmu.session
    s.messages.clear()
    try:
        s.reset()  # from whatever state a previous run left
        s.initialize(params, start_time=0.0, tolerance=protocol.tolerance)
        t = 0.0
        for i, f in enumerate(freqs):
            if i:
                s.set({"f_start": float(f), "f_stop": float(f)})
            periods = max(2, int(np.ceil(protocol.dwell * f - 1e-9)))
            s.do_step(t, periods / f)
            t += periods / f
            T[i] = s.get(("transmissibility",))[0]
    except FmuCallError as exc:
        status = "escape" if s.escaped() else "error"
        return None, status, s.last_message() or str(exc)
    finally:
        s.terminate()  # leave the instance as ClampPipe.run expects to find it: instantiated
        s.reset()
    curve = TransmissibilityCurve(freqs, T, level_g, direction, source="fmu",
                                  meta={"dwell_s": protocol.dwell, "step_hz": protocol.step, "g_n": protocol.g_n})
    return curve, "ok", ""
