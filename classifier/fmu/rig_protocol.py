"""The rig protocol run through the ClampPipe FMU (paper, Sec. III).

A base sine sweep, linear in frequency (110-150 Hz at 1 Hz/s in the paper), at a base
acceleration amplitude given in g; the FMU latches the fundamental of the pipe's absolute
acceleration over every drive period, so the transmissibility curve is read directly off
its ``transmissibility`` output.

A stepped sine (:func:`run_stepped`) holds the base sine at each frequency for a dwell of whole
drive periods and reads the FMU's ``transmissibility`` (the fundamental over the last complete
period) at its end; one FMU run for the whole staircase: the drive frequency is a tunable
parameter, so setting it between steps carries the motion and the drive's phase over.

Both take the protocol as :class:`classifier.protocol.Protocol` (the drive's band, rate or step and dwell,
g_n, and the run's ``resolution`` and ``tolerance``: :meth:`Protocol.sweep`, :meth:`Protocol.stepped`, or a
spec's ``spec.protocol``); each curve comes back with the protocol it was run with (its level and direction,
the band it covers) in ``curve.protocol``.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Mapping

import numpy as np

from ..curves import TransmissibilityCurve
from ..fmu_enums import Excitation
from ..protocol import Protocol
from .runner import ClampPipe
from .session import FmuCallError
from ..errors import InvalidArgumentError


def run_sweep(fmu: ClampPipe, clamp: Mapping[str, float], level_g: float, direction: str = "up",
              protocol: Protocol = Protocol.sweep()) -> tuple[TransmissibilityCurve | None, str, str]:
    """Run one sweep; return (curve or None, status, message).

    clamp : FMU parameters that define the clamp, e.g. ``{"spring": Spring.CLAMP_LAW, "torque": 5.0}`` or
        ``{"spring": Spring.CUBIC, "k": ..., "c": ..., "b": ..., "F_c": ...}`` (:mod:`classifier.fmu_enums`).
    level_g : base acceleration amplitude (g).
    direction : ``"up"`` (low -> high end of ``protocol.drive_band``) or ``"down"``.
    protocol : a sweep: the drive's band, ``rate_hz_per_s``, ``g_n``, ``resolution`` (Hz between recorded
        points) and ``tolerance`` (the FMU integrator's relative tolerance).
    """
    if direction not in ("up", "down"):
        raise InvalidArgumentError(f"direction must be 'up' or 'down', not {direction!r}")
    f0, f1 = protocol.start_stop(direction)
    rate = protocol.rate_hz_per_s
    duration = abs(f1 - f0) / rate
    params = dict(clamp)
    params.update(excitation=Excitation.BASE_SWEEP, amp_g=level_g, f_start=f0, f_stop=f1, sweep_rate=rate, g_n=protocol.g_n)
    dt = protocol.resolution / rate
    result = fmu.run(params, stop_time=duration, output_interval=dt, outputs=("f_drive", "transmissibility"),
                     tolerance=protocol.tolerance)
    if not result.ok:
        return None, result.status, result.message
    f = result.values["f_drive"]
    T = result.values["transmissibility"]
    # the first drive periods have no latched value yet
    keep = np.arange(len(f)) * dt > 3.0 / min(f0, f1)
    curve = TransmissibilityCurve(f[keep], T[keep], level_g, direction, source="fmu",
                                  protocol=_as_run(protocol, f[keep], direction, level_g))
    return curve, "ok", ""


def run_stepped(fmu: ClampPipe, clamp: Mapping[str, float], level_g: float, direction: str = "up",
                protocol: Protocol = Protocol.stepped()) -> tuple[TransmissibilityCurve | None, str, str]:
    """Run one stepped sine; return (curve or None, status, message), like :func:`run_sweep`.

    Example
    -------
    >>> with ClampPipe() as fmu:                                                   # doctest: +SKIP
    ...     curve, status, _ = run_stepped(fmu, {"spring": 1}, 1.0, "up",
    ...                                    Protocol.stepped(125, 145, step=0.5, dwell=0.3))

    protocol : a stepped sine: the drive's band, ``step`` (Hz between points, from the band's low end, the
        high end included), ``dwell`` (s at each point, rounded up to a whole number of drive periods, so the
        base acceleration is continuous, zero, at every change of frequency), ``g_n``, ``tolerance``.
    """
    if direction not in ("up", "down"):
        raise InvalidArgumentError(f"direction must be 'up' or 'down', not {direction!r}")
    freqs = protocol.stepped_frequencies(direction)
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
                                  protocol=_as_run(protocol, freqs, direction, level_g))
    return curve, "ok", ""


def _as_run(protocol: Protocol, frequency: np.ndarray, direction: str, level_g: float) -> Protocol:
    """The protocol of one curve run with ``protocol``: its direction and level, the band it covers, the
    drive's band swept."""
    lo, hi = protocol.drive_band
    if np.size(frequency) >= 2 and np.max(frequency) > np.min(frequency):
        lo, hi = float(np.min(frequency)), float(np.max(frequency))
    return replace(protocol, f_low=lo, f_high=hi, direction=direction, levels_g=(float(level_g),),
                   swept=protocol.drive_band)
