"""Run the ClampPipe FMU through fmpy: one instance, many experiments.

:class:`ClampPipe` loads an FMU once (Co-Simulation, FMI 2 or 3), and :meth:`ClampPipe.run`
sets parameters, steps the FMU at a fixed communication interval and returns the outputs.
A run that the FMU stops (a softening response escaping its potential well, a bad value)
comes back with ``status`` set and the FMU's own message, not as an exception.
"""
from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from .build import fmu_path
from .slave import forget, instantiate

#: An FMI call that returned Error or Discard (raised by the slave's methods, caught by ClampPipe.run).
FmuCallError = FMICallException

DEFAULT_OUTPUTS = ("x", "v", "a_abs", "F_support", "f_drive")
ENUMERATIONS = ("spring", "excitation")


@dataclass
class RunResult:
    """Outputs of one run.

    time : communication points (s), starting at the start time.
    values : output name -> array over ``time``.
    status : ``"ok"``, ``"escape"`` (the FMU discarded a step: the response left the
        potential well) or ``"error"``.
    message : the FMU's last log message when status is not ok.
    last_time : last time the FMU reached (s).
    """

    time: np.ndarray
    values: dict[str, np.ndarray]
    status: str = "ok"
    message: str = ""
    last_time: float = 0.0
    parameters: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class ClampPipe:
    """The ClampPipe FMU, loaded once for many runs.

    Parameters
    ----------
    fmi_version : 2 or 3.
    path : an FMU file; default: the package's own, built on first use.
    logging : pass FMU messages of every category (else errors, discards and warnings only).

    Example
    -------
    >>> with ClampPipe() as fmu:                                        # doctest: +SKIP
    ...     r = fmu.run({"excitation": 4, "amp_g": 1.0, "spring": 3, "torque": 5.0},
    ...                 stop_time=40.0, output_interval=0.05, outputs=["f_drive", "transmissibility"])
    """

    def __init__(self, fmi_version: int = 2, path: str | os.PathLike | None = None, logging: bool = False):
        self.fmi_version = fmi_version
        self.path = str(path) if path else str(fmu_path(fmi_version))
        self.model_description = read_model_description(self.path)
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.messages: list[tuple[int, str, str]] = []
        self._logging = logging
        self._unzipdir = extract(self.path)
        self._slave = None
        self._fresh = True

    # -- life cycle -------------------------------------------------------------------
    def _instantiate(self):
        self._slave = instantiate(self.model_description, self._unzipdir, "clamp", self.messages,
                                  logging=self._logging)

    @property
    def slave(self):
        """The fmpy slave object (FMU2Slave or FMU3Slave), instantiated on first use."""
        if self._slave is None:
            self._instantiate()
        return self._slave

    def close(self):
        """Free the instance and remove the extracted FMU."""
        if self._slave is not None:
            try:
                self._slave.freeInstance()
                forget(self._slave)
            finally:
                self._slave = None
        shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- variables --------------------------------------------------------------------
    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"the ClampPipe FMU has no variable {name!r}") from None

    def set(self, values: Mapping[str, float]):
        """Set parameters or inputs by name (enumerations as integers)."""
        s = self._slave
        for name, value in values.items():
            vr = [self.vr(name)]
            if name in ENUMERATIONS:
                (s.setInteger if self.fmi_version == 2 else s.setInt64)(vr, [int(value)])
            else:
                (s.setReal if self.fmi_version == 2 else s.setFloat64)(vr, [float(value)])

    def escaped(self) -> bool:
        """Whether the response has left the softening well: the FMU's Boolean output ``escaped`` (readable
        after the step it discarded; False if the instance cannot answer)."""
        s = self.slave
        try:
            value = s.getBoolean([self.vr("escaped")])[0]
        except (FMICallException, KeyError):
            return False
        return bool(value)

    def get(self, names: Iterable[str]) -> list[float]:
        s = self._slave
        getter = s.getReal if self.fmi_version == 2 else s.getFloat64
        return list(getter([self.vr(n) for n in names]))

    # -- a run ------------------------------------------------------------------------
    def run(self, parameters: Mapping[str, float] | None = None, *, stop_time: float,
            output_interval: float, outputs: Iterable[str] = DEFAULT_OUTPUTS, start_time: float = 0.0,
            tolerance: float | None = None,
            inputs: Callable[[float], Mapping[str, float]] | None = None) -> RunResult:
        """Run one experiment from rest.

        Parameters
        ----------
        parameters : parameter name -> value (SI; ``amp_g`` in g; enumerations as int).
        stop_time : end time (s).
        output_interval : communication step (s); the outputs are read after every step.
        outputs : names of the variables to record.
        tolerance : relative tolerance of the FMU's integrator (default: the FMU's, 1e-9).
        inputs : optional function t -> {input name: value}, applied before each step
            (held over the step).

        Returns
        -------
        RunResult
        """
        if not (stop_time > start_time) or not (output_interval > 0):
            raise ValueError("need stop_time > start_time and output_interval > 0")
        if self._slave is None:
            self._instantiate()
        elif not self._fresh:
            self._slave.reset()
        self._fresh = False
        self.messages.clear()
        s = self._slave
        outputs = list(outputs)
        n = int(round((stop_time - start_time) / output_interval))
        times = start_time + output_interval * np.arange(n + 1)
        times[-1] = stop_time
        data = np.full((n + 1, len(outputs)), np.nan)
        vrs = [self.vr(name) for name in outputs]
        getter = s.getReal if self.fmi_version == 2 else s.getFloat64
        status, message, last = "ok", "", start_time
        try:
            if self.fmi_version == 2:
                s.setupExperiment(tolerance=tolerance, startTime=start_time)
                self.set(parameters or {})
                s.enterInitializationMode()
                s.exitInitializationMode()
            else:
                self.set(parameters or {})
                s.enterInitializationMode(tolerance=tolerance, startTime=start_time)
                s.exitInitializationMode()
            data[0] = getter(vrs)
            for i in range(n):
                if inputs is not None:
                    self.set(inputs(times[i]))
                s.doStep(currentCommunicationPoint=times[i], communicationStepSize=times[i + 1] - times[i])
                data[i + 1] = getter(vrs)
                last = times[i + 1]
        except FMICallException as exc:
            status = "escape" if self.escaped() else "error"
            message = self.messages[-1][2] if self.messages else str(exc)
            keep = int(np.searchsorted(times, last, side="right"))
            times, data = times[:keep], data[:keep]
        try:
            s.terminate()
        except FMICallException:
            pass
        values = {name: data[:, j] for j, name in enumerate(outputs)}
        return RunResult(times, values, status, message, float(last), dict(parameters or {}))
