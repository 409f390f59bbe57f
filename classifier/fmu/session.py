"""One FMU instance (FMI 2.0 or 3.0, Co-Simulation or Model Exchange) behind one interface.

:class:`FmuSession` is the one place that tells FMI 2 from FMI 3: it reads the version and the
interface once, when it instantiates, and binds the matching fmpy calls. Everything else in the
package (:class:`classifier.fmu.ClampPipe`, the rig protocol, the co-simulation master, the
container runs) goes through it: variables set and read by name (the type from the model
description), :meth:`FmuSession.initialize` (FMI 2: setupExperiment, start values,
enter/exit initialization; FMI 3: start values, enter/exit initialization), ``do_step(t, h)``,
FMU state get/set/free/serialize, ``reset`` and ``terminate``. The FMU's log messages are
collected in :attr:`FmuSession.messages`; whether a response escaped is the FMU's Boolean output
``escaped`` (:meth:`FmuSession.escaped`).

Example
-------
>>> from classifier.fmu import fmu_path
>>> with FmuSession(fmu_path(3), "clamp") as clamp:                # doctest: +SKIP
...     clamp.initialize({"excitation": 2, "spring": 3, "torque": 5.0})
...     clamp.set({"a_base_in": 9.80665})
...     clamp.do_step(0.0, 1e-4)
...     clamp.get(["x", "a_abs"])
"""
from __future__ import annotations

import itertools
import os
import shutil
import threading
from ctypes import byref
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.logging import addLoggerProxy

from ..errors import ClampError, InvalidArgumentError

#: An FMI call that returned Error or Discard (raised by the session's methods).
FmuCallError = FMICallException


class FmuFileError(ClampError, ValueError):
    """An FMU file this package cannot use as asked: without the interface asked for, of an FMI version other
    than 2 and 3, or without the variables or records asked for. The message names the file."""


#: The status code of an FMI Discard (the FMU refused a step: e.g. a response escaping its well).
DISCARD = 2

INTERFACES = ("CoSimulation", "ModelExchange")
_FLOAT_TYPES = ("Real", "Float64")
_INT_TYPES = ("Integer", "Enumeration", "Int64", "Int32")    # set with setInteger / setInt64 / setInt32

_FMI2_SINKS: dict = {}               # FMI 2 instance name -> its message recorder
_FMI2_COUNTER = itertools.count(1)
_FMI2_LOGGER = []                    # the one FMI 2 logger callback, created on first use, never freed


def _fmi2_logger():
    if not _FMI2_LOGGER:
        def route(env, instance, status, category, message):
            sink = _FMI2_SINKS.get((instance or b"").decode(errors="replace"))
            if sink is not None:
                sink(status, category, message)

        _FMI2_LOGGER.append(fmi2CallbackLoggerTYPE(route))
    return _FMI2_LOGGER[0]


#: fmpy's FMU constructors chdir into the binary's folder to load it and back to the folder they found: two
#: threads loading at once can leave the process in the other's unzip folder, which is later deleted (every
#: later os.getcwd() then fails). One constructor at a time, and the folder restored whatever happens.
_LOAD_LOCK = threading.Lock()


def _load(cls, **kwargs):
    """``cls(**kwargs)`` (an fmpy FMU class: it loads the shared library) with the working folder kept."""
    with _LOAD_LOCK:
        cwd = os.getcwd()
        try:
            return cls(**kwargs)
        finally:
            os.chdir(cwd)


def _instantiate2(md, kind, unzipdir: str, name: str, record, cs: bool, logging: bool):
    # fmpy's native proxy (it formats the variadic FMI 2 message) keeps ONE logger for the whole
    # process: the last one registered. So every FMI 2 instance registers the same logger, which
    # hands each message to the list of the instance that sent it.
    unique = f"{name}#{next(_FMI2_COUNTER)}"
    _FMI2_SINKS[unique] = record
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _fmi2_logger()
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    fmu = _load(FMU2Slave if cs else FMU2Model, guid=md.guid, unzipDirectory=unzipdir,
                modelIdentifier=kind.modelIdentifier, instanceName=unique)
    try:
        fmu.instantiate(callbacks=callbacks, loggingOn=logging)
    except BaseException:
        _FMI2_SINKS.pop(unique, None)
        raise
    fmu._log_callbacks = callbacks          # the ctypes structure must outlive the instance
    return fmu


def _instantiate3(md, kind, unzipdir: str, name: str, record, cs: bool, logging: bool):
    fmu = _load(FMU3Slave if cs else FMU3Model, guid=md.guid, unzipDirectory=unzipdir,
                modelIdentifier=kind.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=logging, logMessage=lambda env, status, cat, msg: record(status, cat, msg))
    return fmu


class _Fmi2:
    """The FMI 2 spelling of each call the session makes."""

    def __init__(self, fmu):
        self.get_real, self.set_real, self.set_int32 = fmu.getReal, fmu.setReal, fmu.setInteger
        self.set_int64 = fmu.setInteger
        self.get_state, self.set_state, self.free_state = fmu.getFMUstate, fmu.setFMUstate, fmu.freeFMUstate
        self.serialize, self.deserialize = fmu.serializeFMUstate, fmu.deSerializeFMUstate
        self.fmu = fmu

    def start(self, session, start_values, start_time, tolerance):
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time)
        session.set(start_values)
        self.fmu.enterInitializationMode()

    def do_step(self, session, t, h, may_roll_back):    # FMI 2 has no rollback flag
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def settle_events(self):
        while self.fmu.newDiscreteStates()[0]:
            pass


class _Fmi3:
    """The FMI 3 spelling of each call the session makes."""

    def __init__(self, fmu):
        self.get_real, self.set_real, self.set_int32 = fmu.getFloat64, fmu.setFloat64, fmu.setInt32
        self.set_int64 = fmu.setInt64
        self.get_state, self.set_state, self.free_state = fmu.getFMUState, fmu.setFMUState, fmu.freeFMUState
        self.serialize, self.deserialize = fmu.serializeFMUState, fmu.deserializeFMUState
        self.fmu = fmu

    def start(self, session, start_values, start_time, tolerance):
        session.set(start_values)
        self.fmu.enterInitializationMode(tolerance=tolerance, startTime=start_time)

    def do_step(self, session, t, h, may_roll_back):
        _, terminate, early, last = self.fmu.doStep(t, h, noSetFMUStatePriorToCurrentPoint=not may_roll_back)
        if terminate or early:
            session.messages.append((DISCARD, "logStatusDiscard", f"doStep from {t:.12g} s over {h:.3g} s ended at "
                                     f"{last:.12g} s ({'terminateSimulation' if terminate else 'earlyReturn'})"))
            raise FMICallException("fmi3DoStep", DISCARD)

    def settle_events(self):
        while self.fmu.updateDiscreteStates()[0]:
            pass


class FmuSession:
    """One instance of an FMU.

    Parameters
    ----------
    path : the .fmu file (FMI 2.0 or 3.0).
    name : instance name (appears in the FMU's log messages).
    interface : ``"CoSimulation"`` or ``"ModelExchange"``.
    logging : pass the FMU's messages of every category (else only warnings and errors).
    unzipdir : an already extracted copy of the FMU to use (it is then not removed on close).
    model_description : fmpy's model description, if already read (else read from ``path``).
    messages : the list to collect the log messages in (default: a new one).

    Attributes
    ----------
    fmi_version : 2 or 3.
    variables : name -> fmpy ScalarVariable.
    messages : (status, category, message) of each log message, in order.
    fmu : the fmpy object (FMU2Slave, FMU3Slave, FMU2Model or FMU3Model), for calls the session
        does not wrap.
    time : s, the time the instance has reached (after initialize, do_step, set_state).

    Raises ValueError naming the file for an FMI version other than 2 or 3 or a missing interface,
    and FmuCallError (an fmpy exception naming ``instantiate``) when the FMU refuses to instantiate.
    """

    def __init__(self, path: str | os.PathLike, name: str = "instance", *, interface: str = "CoSimulation",
                 logging: bool = False, unzipdir: str | os.PathLike | None = None, model_description=None,
                 messages: list | None = None):
        self.path, self.name, self.interface = str(path), name, interface
        md = self.model_description = model_description or read_model_description(self.path)
        if interface not in INTERFACES:
            raise InvalidArgumentError(f"interface must be one of {INTERFACES}, not {interface!r}")
        kind = md.coSimulation if interface == "CoSimulation" else md.modelExchange
        if kind is None:
            raise FmuFileError(f"{self.path}: the FMU has no {interface} interface")
        self.fmi_version = int(md.fmiVersion.split(".")[0])
        if self.fmi_version not in (2, 3):
            raise FmuFileError(f"{self.path}: FMI version {md.fmiVersion} is not supported (2.0 or 3.0)")
        self.variables = {v.name: v for v in md.modelVariables}
        self.messages: list[tuple[int, str, str]] = messages if messages is not None else []
        self._own_dir = unzipdir is None
        self._unzipdir = str(unzipdir) if unzipdir else extract(self.path)
        make = _instantiate2 if self.fmi_version == 2 else _instantiate3
        try:
            self.fmu = make(md, kind, self._unzipdir, name, self._record, interface == "CoSimulation", logging)
        except BaseException:
            if self._own_dir:
                shutil.rmtree(self._unzipdir, ignore_errors=True)
            raise
        self._calls = (_Fmi2 if self.fmi_version == 2 else _Fmi3)(self.fmu)
        self.time = 0.0
        self._freed = False

    def _record(self, status, category, message):
        self.messages.append((status, (category or b"").decode(errors="replace"),
                              (message or b"").decode(errors="replace")))

    # -- variables --------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        """Value reference of a variable; KeyError naming the FMU if there is none."""
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"{os.path.basename(self.path)} has no variable {name!r}") from None

    def set(self, values: Mapping[str, float] | None) -> None:
        """Set variables by name; reals as float, integers and enumerations as int, Booleans as bool."""
        c = self._calls
        for name, value in (values or {}).items():
            vr = [self.vr(name)]
            kind = self.variables[name].type
            if kind in _FLOAT_TYPES:
                c.set_real(vr, [float(value)])
            elif kind in _INT_TYPES:
                (c.set_int32 if kind == "Int32" else c.set_int64)(vr, [int(value)])
            elif kind == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                raise TypeError(f"{name}: variables of type {kind} cannot be set here")

    def get(self, names: Iterable[str]) -> list[float]:
        """Read real (Float64) variables by name."""
        return list(self._calls.get_real([self.vr(n) for n in names]))

    def get_vr(self, vrs: list[int]) -> list[float]:
        """Read real variables by value reference (the fast path inside a stepping loop)."""
        return self._calls.get_real(vrs)

    def set_vr(self, vrs: list[int], values: list[float]) -> None:
        """Set real variables by value reference."""
        self._calls.set_real(vrs, values)

    def escaped(self) -> bool:
        """Whether the response has left the softening well: the FMU's Boolean output ``escaped``
        (readable after the step it discarded; False for an FMU without it or one that cannot answer)."""
        if "escaped" not in self.variables:
            return False
        try:
            return bool(self.fmu.getBoolean([self.vr("escaped")])[0])
        except FMICallException:
            return False

    # -- life cycle ---------------------------------------------------------------------------
    def initialize(self, start_values: Mapping[str, float] | None = None, start_time: float = 0.0,
                   tolerance: float | None = None) -> None:
        """Set start values and go through initialization at ``start_time`` (s): into step mode
        (Co-Simulation) or, after the event iteration, continuous-time mode (Model Exchange).
        ``tolerance``: relative tolerance of the FMU's integrator (None: the FMU's default)."""
        self._calls.start(self, start_values, start_time, tolerance)
        self.fmu.exitInitializationMode()
        if self.interface == "ModelExchange":
            self._calls.settle_events()
            self.fmu.enterContinuousTimeMode()
        self.time = start_time

    def do_step(self, t: float, h: float, may_roll_back: bool = False) -> None:
        """One communication step from ``t`` over ``h`` (s). Raises FmuCallError on Error/Discard.

        ``may_roll_back`` tells an FMI 3 FMU that the master may restore an earlier state
        (``noSetFMUStatePriorToCurrentPoint = false``); FMI 2 has no such flag. An FMI 3 step
        that asks to terminate or returns early raises FmuCallError with status Discard.
        """
        self._calls.do_step(self, t, h, may_roll_back)
        self.time = t + h

    def get_state(self):
        """A copy of the FMU's state (free it with :meth:`free_state`)."""
        return self._calls.get_state()

    def set_state(self, state, time: float) -> None:
        """Restore a state saved at ``time`` (s)."""
        self._calls.set_state(state)
        self.time = time

    def free_state(self, state) -> None:
        self._calls.free_state(state)

    def serialize_state(self, state) -> bytes:
        """A saved state as bytes (to restore in another process with :meth:`deserialize_state`)."""
        return bytes(self._calls.serialize(state))

    def deserialize_state(self, blob: bytes):
        """A state from :meth:`serialize_state`'s bytes (restore it with :meth:`set_state`)."""
        return self._calls.deserialize(blob)

    def reset(self) -> None:
        """Back to the instantiated state, the parameters at their defaults."""
        self.fmu.reset()
        self.time = 0.0

    def terminate(self) -> None:
        """Terminate the simulation; a refusal (an instance already terminated or in error) is ignored."""
        try:
            self.fmu.terminate()
        except FMICallException:
            pass

    def close(self) -> None:
        """Terminate and free the instance; remove the extracted copy if this object made it."""
        if not self._freed:
            self._freed = True
            self.terminate()
            try:
                self.fmu.freeInstance()
            finally:
                _FMI2_SINKS.pop(getattr(self.fmu, "instanceName", None), None)
                if self._own_dir:
                    shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- messages -----------------------------------------------------------------------------
    def last_message(self) -> str:
        """The FMU's last log message ('' if none)."""
        return self.messages[-1][2] if self.messages else ""

    def failure(self, exc: FMICallException) -> str:
        """The FMU's own Error/Discard message for a failed call, else the call that failed."""
        bad = [m for status, _, m in self.messages if status >= 2]
        return bad[-1] if bad else str(exc)


def record_run(session: FmuSession, start_values: Mapping[str, float] | None, times: Sequence[float],
               outputs: Sequence[str], *, tolerance: float | None = None,
               inputs: Callable[[float], Mapping[str, float]] | None = None, start_time: float | None = None):
    """Initialize ``session`` at ``start_time`` (s; default ``times[0]``) with ``start_values``, step it
    through ``times`` and read the real ``outputs`` after initialization and after every step.

    inputs : optional function t -> {input name: value}, set before the step from t (held over it).

    Returns ``(times reached, data, error)``: data has one row per time reached and one column per output;
    error is the FmuCallError that stopped the run (then the rows stop at the last point reached; a run
    whose initialization fails keeps its start time with NaN outputs), or None.
    """
    times = np.asarray(times, dtype=float)
    vrs = [session.vr(name) for name in outputs]
    data = np.full((len(times), len(vrs)), np.nan)
    done = 0
    try:
        session.initialize(start_values, start_time=times[0] if start_time is None else start_time,
                           tolerance=tolerance)
        get, step = session.get_vr, session.do_step          # bound once: the loop runs per sample
        data[0] = get(vrs)
        for i in range(len(times) - 1):
            if inputs is not None:
                session.set(inputs(times[i]))
            step(times[i], times[i + 1] - times[i])
            data[i + 1] = get(vrs)
            done = i + 1
    except FMICallException as exc:
        return times[:done + 1], data[:done + 1], exc
    return times, data, None


def simulate(path: str | os.PathLike, stop_time: float, output_interval: float, outputs: Sequence[str],
             start_values: Mapping[str, float] | None = None, messages: list | None = None,
             name: str = "instance") -> dict[str, np.ndarray]:
    """Run a Co-Simulation FMU from 0 s to ``stop_time`` (s) at a fixed communication step
    ``output_interval`` (s); returns ``time`` and each output (real) over it.

    messages : if a list, receives the FMU's log messages (status, category, message).
    Raises FmuCallError when the FMU stops the run (its messages are in ``messages``).
    """
    with FmuSession(path, name, messages=messages) as session:
        n = int(round(stop_time / output_interval))
        times = output_interval * np.arange(n + 1)
        times[-1] = stop_time
        times, data, error = record_run(session, start_values, times, outputs)
        if error is not None:
            raise error
    return {"time": times, **{out: data[:, j] for j, out in enumerate(outputs)}}
