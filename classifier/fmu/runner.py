"""Run the ClampPipe FMU: one instance, many experiments.

:class:`ClampPipe` loads an FMU once (Co-Simulation, FMI 2 or 3) through an
:class:`~classifier.fmu.session.FmuSession`, and :meth:`ClampPipe.run` sets parameters, steps the FMU
at a fixed communication interval and returns the outputs. A run that the FMU stops (a softening
response escaping its potential well, a bad value) comes back with ``status`` set and the FMU's own
message, not as an exception.
"""
from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

import numpy as np
from fmpy import extract, read_model_description

from .build import fmu_path
from .session import FmuCallError, FmuSession, record_run
from ..errors import InvalidArgumentError

__all__ = ["ClampPipe", "FmuCallError", "RunResult", "DEFAULT_OUTPUTS"]

DEFAULT_OUTPUTS = ("x", "v", "a_abs", "F_support", "f_drive")


@dataclass
class RunResult:
    """Outputs of one run.

    time : communication points (s), starting at the start time.
    values : output name -> array over ``time``.
    status : ``"ok"``, ``"escape"`` (the FMU discarded a step: the response left the
        potential well; the FMU's Boolean output ``escaped``) or ``"error"``.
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
        #: (status, category, message) of the FMU's log messages since the last run started.
        self.messages: list[tuple[int, str, str]] = []
        self._logging = logging
        self._unzipdir = extract(self.path)
        self._session: FmuSession | None = None
        self._fresh = True

    # -- life cycle -------------------------------------------------------------------
    @property
    def session(self) -> FmuSession:
        """The FMU instance (:class:`~classifier.fmu.session.FmuSession`), instantiated on first use."""
        if self._session is None:
            self._session = FmuSession(self.path, "clamp", logging=self._logging, unzipdir=self._unzipdir,
                                       model_description=self.model_description, messages=self.messages)
        return self._session

    @property
    def slave(self):
        """The fmpy object (FMU2Slave or FMU3Slave) of :attr:`session`, for direct FMI calls."""
        return self.session.fmu

    def close(self):
        """Free the instance and remove the extracted FMU."""
        if self._session is not None:
            try:
                self._session.close()
            finally:
                self._session = None
        shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def restart(self) -> FmuSession:
        """The session ready for a new experiment: instantiated on first use, else reset; its messages cleared."""
        s = self.session
        if not self._fresh:
            s.reset()
        self._fresh = False
        s.messages.clear()
        return s

    # -- variables --------------------------------------------------------------------
    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"the ClampPipe FMU has no variable {name!r}") from None

    def set(self, values: Mapping[str, float]):
        """Set parameters or inputs by name (enumerations as integers)."""
        self.session.set(values)

    def escaped(self) -> bool:
        """Whether the response has left the softening well: the FMU's Boolean output ``escaped``."""
        return self.session.escaped()

    def get(self, names: Iterable[str]) -> list[float]:
        return self.session.get(names)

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
            raise InvalidArgumentError("need stop_time > start_time and output_interval > 0")
        s = self.restart()
        outputs = list(outputs)
        n = int(round((stop_time - start_time) / output_interval))
        times = start_time + output_interval * np.arange(n + 1)
        times[-1] = stop_time
        times, data, error = record_run(s, parameters, times, outputs, tolerance=tolerance, inputs=inputs,
                                        start_time=start_time)
        status, message = "ok", ""
        if error is not None:
            status = "escape" if s.escaped() else "error"
            message = s.last_message() or str(error)
        s.terminate()
        last = float(times[-1]) if len(times) > 1 else start_time      # the last time a step reached
        values = {name: data[:, j] for j, name in enumerate(outputs)}
        return RunResult(times, values, status, message, last, dict(parameters or {}))
