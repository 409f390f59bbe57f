"""Transmissibility of a clamp model along the data's own sweeps, simulated with the ClampPipe FMU.

Each data curve is re-run as the rig ran it (:func:`sweep_setup`, from ``curve.protocol``): same direction,
same band (the curve's frequency range, widened to its protocol's ``swept`` band: for a curve that
:func:`~classifier.identify.identification.check_curves` passed, its band before the settling cut), same rate (:func:`sweep_rate`: the curve's ``rate_hz_per_s``, else the default 1 Hz/s of the paper),
same g_n (else 9.80665 m/s^2); the FMU curve is interpolated (linearly, 0.02-0.05 Hz apart) at the data's
frequencies. This keeps the sweep-rate lag and the jumps that steady-state HB1 lacks.

Example
-------
>>> from classifier.physics.clamp import ClampParameters
>>> with FmuSweeper() as sim:                                           # doctest: +SKIP
...     T = sim.transmissibility(ClampParameters(0.162, 1.2e5, 5.0), curves)
"""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from typing import Sequence

import numpy as np

from ..curves import TransmissibilityCurve
from ..fmu import ClampPipe
from ..fmu.rig_protocol import run_sweep
from ..physics.clamp import ClampParameters
from ..protocol import RATE_ASSUMED, RATE_DEFAULT as RATE_PAPER, RATE_GIVEN, Protocol, protocol_of
from ..units import G_STANDARD as G_N

__all__ = ["FmuSweeper", "sweep_setup", "sweep_rate", "RATE_DEFAULT"]

#: Hz/s, sweep rate assumed when a curve does not record one (the paper's protocol).
RATE_DEFAULT = RATE_PAPER


def sweep_rate(curve: TransmissibilityCurve, default: float = RATE_DEFAULT) -> tuple[float, str]:
    """(rate in Hz/s, where it came from) of ``curve``: its protocol's ``rate_hz_per_s`` and ``rate_source``
    (given, measured by the rig reader, stated in a curve table), else ``default``, assumed.

    >>> from classifier.curves import TransmissibilityCurve
    >>> c = TransmissibilityCurve(np.array([1.0, 2.0]), np.ones(2), 1.0, "up", "x", {"sweep_rate_hz_s": -2.0})
    >>> sweep_rate(c)
    (2.0, 'measured by the rig reader')
    """
    p = protocol_of(curve)
    if p.rate_hz_per_s is None:
        return float(default), RATE_ASSUMED
    return float(p.rate_hz_per_s), p.rate_source or RATE_GIVEN


def sweep_setup(curve: TransmissibilityCurve) -> Protocol:
    """The FMU run that re-makes ``curve`` (one that :func:`classifier.identify.identification.check_curves`
    passed: its protocol complete): a sweep over its band and the drive's, in its direction, at its level,
    rate (else :data:`RATE_DEFAULT`) and g_n (else 9.80665 m/s^2), recording every 0.02-0.05 Hz."""
    p = curve.protocol
    f = curve.frequency
    lo, hi = float(np.min(f)), float(np.max(f))
    if p.swept is not None:
        lo, hi = min(lo, p.swept[0]), max(hi, p.swept[1])
    r = float(p.rate_hz_per_s) if p.rate_hz_per_s is not None else RATE_DEFAULT
    gn = float(p.g_n) if p.g_n is not None else G_N
    spacing = float(np.median(np.abs(np.diff(np.sort(f))))) if f.size > 1 else 0.05
    res = float(np.clip(spacing / 2.0, 0.02, 0.05))
    return Protocol("sweep", lo, hi, curve.direction, r, None, (float(curve.level_g),), gn, resolution=res)


class FmuSweeper:
    """ClampPipe FMU instances that re-run data sweeps for trial parameters.

    fmi_version : 2 or 3. tolerance : the FMU integrator's relative tolerance.
    workers : FMU instances run side by side, one curve each, in threads (the FMU's C code runs without
        Python's lock); default: 2 when the machine has 2 or more cores, else 1. The answers do not depend
        on it (each sweep starts from the instance's reset).
    ``n_runs`` counts the sweeps run (for reports); ``last_setups`` holds the runs of the last
    :meth:`transmissibility` (:func:`sweep_setup`'s protocols).
    """

    def __init__(self, fmi_version: int = 2, tolerance: float = 1e-7, path=None, workers: int | None = None):
        self._fmi_version, self._path = fmi_version, path
        self._fmus = [ClampPipe(fmi_version, path=path)]
        self.workers = max(1, int(workers if workers is not None else min(2, os.cpu_count() or 1)))
        self._pool = None
        self.tolerance = tolerance
        self.n_runs = 0
        self.last_status: list[tuple[str, str]] = []
        self.last_setups: list[Protocol] = []

    def close(self):
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        for fmu in self._fmus:
            fmu.close()
        self._fmus = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def run(self, model: ClampParameters, setup: Protocol, instance: int = 0
            ) -> tuple[TransmissibilityCurve | None, str, str]:
        """One FMU sweep (``setup``: :func:`sweep_setup`'s) on FMU instance ``instance`` (curve in visit order,
        status, message), at this sweeper's tolerance."""
        return run_sweep(self._fmus[instance], model.fmu_parameters(), setup.levels_g[0], setup.direction,
                         replace(setup, tolerance=self.tolerance))

    def _runs(self, model: ClampParameters, setups: Sequence[Protocol]) -> list:
        """The sweeps of ``setups`` in order, side by side on up to ``workers`` instances."""
        n = min(self.workers, len(setups))
        self.n_runs += len(setups)
        if n <= 1:
            return [self.run(model, s) for s in setups]
        while len(self._fmus) < n:
            self._fmus.append(ClampPipe(self._fmi_version, path=self._path))
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self.workers)
        jobs = [self._pool.submit(self._chain, model, setups[k::n], k) for k in range(n)]
        chains = [j.result() for j in jobs]
        return [chains[i % n][i // n] for i in range(len(setups))]

    def _chain(self, model, setups, instance: int) -> list:
        return [self.run(model, s, instance) for s in setups]

    def transmissibility(self, model: ClampParameters, curves: Sequence[TransmissibilityCurve],
                         setups: Sequence[Protocol] | None = None) -> list[np.ndarray]:
        """FMU transmissibility at each curve's frequencies (NaN for a curve whose run failed)."""
        setups = setups or [sweep_setup(c) for c in curves]
        out = []
        self.last_status, self.last_setups = [], list(setups)
        for c, (sim, status, message) in zip(curves, self._runs(model, setups)):
            self.last_status.append((status, message))
            if sim is None:
                out.append(np.full(c.frequency.shape, np.nan))
                continue
            order = np.argsort(sim.frequency)
            out.append(np.interp(c.frequency, sim.frequency[order], sim.transmissibility[order]))
        return out
