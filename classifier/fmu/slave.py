"""Any Co-Simulation FMU (FMI 2 or 3) behind one small interface, for co-simulation masters.

:class:`Slave` hides the differences between fmpy's ``FMU2Slave`` and ``FMU3Slave``: variables
are set and read by name (the type comes from the model description), a step is
``do_step(t, h)`` for both versions, and the FMU state is saved and restored with
``get_state`` / ``set_state`` (the calls a rolling-back master needs). The FMU's log
messages are collected in :attr:`Slave.messages`.

Example
-------
>>> from classifier.fmu import fmu_path
>>> with Slave(fmu_path(3), "clamp") as clamp:                     # doctest: +SKIP
...     clamp.initialize({"excitation": 2, "spring": 3, "torque": 5.0})
...     clamp.set({"a_base_in": 9.80665})
...     clamp.do_step(0.0, 1e-4)
...     clamp.get(["x", "a_abs"])
"""
from __future__ import annotations

import itertools
import os
import shutil
from ctypes import byref
from typing import Iterable, Mapping

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

_FLOAT_TYPES = ("Real", "Float64")
_INT_TYPES = ("Integer", "Enumeration", "Int64", "Int32")    # set with setInteger / setInt64 / setInt32


_FMI2_SINKS: dict = {}               # FMI 2 instance name -> its message recorder
_FMI2_COUNTER = itertools.count(1)
_FMI2_LOGGER = []                    # the one FMI 2 logger callback, created on first use, never freed


def _fmi2_logger():
    if not _FMI2_LOGGER:
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        def route(env, instance, status, category, message):
            sink = _FMI2_SINKS.get((instance or b"").decode(errors="replace"))
            if sink is not None:
                sink(status, category, message)

        _FMI2_LOGGER.append(fmi2CallbackLoggerTYPE(route))
    return _FMI2_LOGGER[0]


def instantiate(model_description, unzipdir: str, instance_name: str, messages: list, logging: bool = False,
                interface: str = "CoSimulation"):
    """Instantiate an extracted FMU with fmpy, its log messages appended to ``messages``.

    Parameters
    ----------
    model_description : fmpy's ModelDescription of the FMU (FMI 2.0 or 3.0).
    unzipdir : the folder the FMU was extracted to.
    instance_name : the instance's name in the FMU's messages.
    messages : receives (status, category, message) for each log message.
    logging : pass the FMU's messages of every category (else only warnings and errors).
    interface : "CoSimulation" (an FMU2Slave / FMU3Slave) or "ModelExchange" (FMU2Model / FMU3Model).

    Returns the instantiated fmpy object (it keeps the logger callbacks alive).
    """
    md = model_description
    version = int(md.fmiVersion.split(".")[0])
    cs = interface == "CoSimulation"
    kind = md.coSimulation if cs else md.modelExchange
    if kind is None:
        raise ValueError(f"{md.modelName}: the FMU has no {interface} interface")
    common = dict(guid=md.guid, unzipDirectory=str(unzipdir), modelIdentifier=kind.modelIdentifier,
                  instanceName=instance_name)

    def record(status, category, message):
        messages.append((status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace")))

    if version == 2:
        from fmpy.fmi1 import calloc, free
        from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions)
        from fmpy.logging import addLoggerProxy

        # fmpy's native proxy (it formats the variadic FMI 2 message) keeps ONE logger for the
        # whole process: the last one registered. So every FMI 2 instance registers the same
        # logger, which hands each message to the list of the instance that sent it.
        common["instanceName"] = unique = f"{instance_name}#{next(_FMI2_COUNTER)}"
        _FMI2_SINKS[unique] = record
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = _fmi2_logger()
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))
        fmu = (FMU2Slave if cs else FMU2Model)(**common)
        fmu.instantiate(callbacks=callbacks, loggingOn=logging)
        fmu._log_callbacks = callbacks          # the ctypes structure must outlive the instance
    else:
        from fmpy.fmi3 import FMU3Model, FMU3Slave

        fmu = (FMU3Slave if cs else FMU3Model)(**common)
        fmu.instantiate(loggingOn=logging, logMessage=lambda env, status, cat, msg: record(status, cat, msg))
    return fmu


def forget(fmu) -> None:
    """Drop a freed instance's FMI 2 message route (see :func:`instantiate`)."""
    _FMI2_SINKS.pop(getattr(fmu, "instanceName", None), None)


class Slave:
    """One instance of a Co-Simulation FMU.

    Parameters
    ----------
    path : the .fmu file (FMI 2.0 or 3.0, with Co-Simulation).
    name : instance name (appears in the FMU's log messages).
    logging : pass the FMU's messages of every category (else only warnings and errors).
    unzipdir : an already extracted copy of the FMU to use (it is then not removed on close).

    Attributes
    ----------
    fmi_version : 2 or 3.
    variables : name -> fmpy ScalarVariable.
    messages : (status, category, message) of each log message, in order.
    """

    def __init__(self, path: str | os.PathLike, name: str, logging: bool = False,
                 unzipdir: str | os.PathLike | None = None):
        self.path = str(path)
        self.name = name
        self.model_description = read_model_description(self.path)
        md = self.model_description
        if md.coSimulation is None:
            raise ValueError(f"{self.path}: the FMU has no Co-Simulation interface")
        self.fmi_version = int(md.fmiVersion.split(".")[0])
        self.variables = {v.name: v for v in md.modelVariables}
        self.messages: list[tuple[int, str, str]] = []
        if self.fmi_version not in (2, 3):
            raise ValueError(f"{self.path}: FMI version {md.fmiVersion} is not supported (2.0 or 3.0)")
        self._own_dir = unzipdir is None
        self._unzipdir = str(unzipdir) if unzipdir else extract(self.path)
        try:
            self.fmu = instantiate(md, self._unzipdir, name, self.messages, logging=logging)
        except BaseException:
            if self._own_dir:
                shutil.rmtree(self._unzipdir, ignore_errors=True)
            raise
        self.time = 0.0
        self._freed = False

    # -- variables --------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        """Value reference of a variable; KeyError naming the FMU if there is none."""
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"{os.path.basename(self.path)} has no variable {name!r}") from None

    def set(self, values: Mapping[str, float]) -> None:
        """Set variables by name; reals as float, integers and enumerations as int."""
        f = self.fmu
        for name, value in values.items():
            kind = self.variables[name].type if name in self.variables else None
            vr = [self.vr(name)]
            if kind in _FLOAT_TYPES:
                (f.setReal if self.fmi_version == 2 else f.setFloat64)(vr, [float(value)])
            elif kind in _INT_TYPES:
                if self.fmi_version == 2:
                    f.setInteger(vr, [int(value)])
                elif kind == "Int32":
                    f.setInt32(vr, [int(value)])
                else:
                    f.setInt64(vr, [int(value)])
            elif kind == "Boolean":
                f.setBoolean(vr, [bool(value)])
            else:
                raise TypeError(f"{name}: variables of type {kind} cannot be set here")

    def get(self, names: Iterable[str]) -> list[float]:
        """Read real (Float64) variables by name."""
        f = self.fmu
        return list((f.getReal if self.fmi_version == 2 else f.getFloat64)([self.vr(n) for n in names]))

    def get_vr(self, vrs: list[int]) -> list[float]:
        """Read real variables by value reference (the fast path inside a master's loop)."""
        return (self.fmu.getReal if self.fmi_version == 2 else self.fmu.getFloat64)(vrs)

    def set_vr(self, vrs: list[int], values: list[float]) -> None:
        """Set real variables by value reference."""
        (self.fmu.setReal if self.fmi_version == 2 else self.fmu.setFloat64)(vrs, values)

    # -- life cycle ---------------------------------------------------------------------------
    def initialize(self, start_values: Mapping[str, float] | None = None, start_time: float = 0.0,
                   tolerance: float | None = None) -> None:
        """Set start values and go through initialization into step mode at ``start_time`` (s)."""
        f = self.fmu
        if self.fmi_version == 2:
            f.setupExperiment(tolerance=tolerance, startTime=start_time)
            self.set(start_values or {})
            f.enterInitializationMode()
        else:
            self.set(start_values or {})
            f.enterInitializationMode(tolerance=tolerance, startTime=start_time)
        f.exitInitializationMode()
        self.time = start_time

    def do_step(self, t: float, h: float, may_roll_back: bool = False) -> None:
        """One communication step from ``t`` over ``h`` (s). Raises FMICallException on Error/Discard.

        ``may_roll_back`` tells an FMI 3 FMU that the master may restore an earlier state
        (``noSetFMUStatePriorToCurrentPoint = false``); FMI 2 has no such flag. An FMI 3 step
        that asks to terminate or returns early raises FMICallException with status Discard.
        """
        if self.fmi_version == 2:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        else:
            _, terminate, early, last = self.fmu.doStep(t, h, noSetFMUStatePriorToCurrentPoint=not may_roll_back)
            if terminate or early:
                self.messages.append((2, "logStatusDiscard", f"doStep from {t:.12g} s over {h:.3g} s ended at "
                                      f"{last:.12g} s ({'terminateSimulation' if terminate else 'earlyReturn'})"))
                raise FMICallException("fmi3DoStep", 2)
        self.time = t + h

    def get_state(self):
        """A copy of the FMU's state (free it with :meth:`free_state`)."""
        return self.fmu.getFMUstate() if self.fmi_version == 2 else self.fmu.getFMUState()

    def set_state(self, state, time: float) -> None:
        """Restore a state saved at ``time`` (s)."""
        (self.fmu.setFMUstate if self.fmi_version == 2 else self.fmu.setFMUState)(state)
        self.time = time

    def free_state(self, state) -> None:
        (self.fmu.freeFMUstate if self.fmi_version == 2 else self.fmu.freeFMUState)(state)

    def close(self) -> None:
        """Terminate and free the instance; remove the extracted copy if this object made it."""
        if not self._freed:
            self._freed = True
            try:
                self.fmu.terminate()
            except FMICallException:
                pass
            try:
                self.fmu.freeInstance()
                forget(self.fmu)
            finally:
                if self._own_dir:
                    shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def last_message(self) -> str:
        return self.messages[-1][2] if self.messages else ""
