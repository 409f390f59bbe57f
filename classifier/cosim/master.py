"""A co-simulation master on fmpy (through :class:`classifier.fmu.FmuSession`): the EngineCasing FMU
drives the ClampPipe FMU.

The coupling is one-way: the casing's ``a_casing`` output is the clamp's ``a_base_in`` input.
At each communication step from t_i to t_{i+1} the casing is stepped first (it does not
depend on the clamp), then the clamp, with its input held constant over the step at

* ``hold="zoh"``:     a(t_i), the value at the start of the step (what a plain master
  that steps every FMU in parallel does). Global error O(h).
* ``hold="average"``: (a(t_i) + a(t_{i+1})) / 2, the trapezoidal mean over the step,
  available because the casing has already reached t_{i+1}. Global error O(h^2).

Three ways to choose the communication points: :meth:`CoSimMaster.run_fixed` (a fixed
step), :meth:`CoSimMaster.run_points` (any increasing points: variable steps) and
:meth:`CoSimMaster.run_adaptive` (step-size control by step doubling, which rolls both
FMUs back with get/set FMU state when a step is rejected).

Example
-------
>>> from classifier.fmu import fmu_path, casing_fmu_path
>>> master = CoSimMaster(fmu_path(2), casing_fmu_path(3), torque=5.0)      # doctest: +SKIP
>>> r = master.run_fixed(t_end=1.0, step=1e-4)                              # doctest: +SKIP
>>> r.values["x"].shape                                                      # doctest: +SKIP
(10001,)
"""
from __future__ import annotations

import os
import time as _time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..errors import ClampError
from ..fmu_enums import Excitation, Spring
from ..fmu.session import DISCARD, FmuCallError, FmuSession
from ..errors import InvalidArgumentError

#: ClampPipe outputs recorded by default.
CLAMP_OUTPUTS = ("x", "v", "a_abs", "F_support")
#: ClampPipe start values for a casing-driven clamp: calibrated law, base-acceleration input.
CLAMP_COUPLED = {"spring": Spring.CLAMP_LAW, "excitation": Excitation.BASE_INPUT}
HOLDS = ("zoh", "average")


@dataclass
class CoSimResult:
    """What a co-simulation run returns.

    time : communication points reached (s).
    values : ClampPipe output name -> array over ``time`` (x m, v m/s, a_abs m/s^2, F_support N).
    a_base : the casing acceleration at ``time`` (m/s^2).
    theta_shaft, f_shaft : the casing's shaft angle (rad) and frequency (Hz) at ``time``.
    steps : accepted communication steps; rejected : steps rolled back (adaptive master),
    rejected_at : the times (s) from which each rolled-back step had started.
    forced : steps the adaptive master accepted at h_min although their error exceeded rtol.
    wall_time : seconds spent in the stepping loop.
    status : "ok", or "error" with the FMU's ``message``.
    """

    time: np.ndarray
    values: dict[str, np.ndarray]
    a_base: np.ndarray
    theta_shaft: np.ndarray
    f_shaft: np.ndarray
    steps: int
    rejected: int = 0
    rejected_at: list = field(default_factory=list)
    forced: int = 0
    wall_time: float = 0.0
    status: str = "ok"
    message: str = ""
    settings: dict = field(default_factory=dict)


class CoSimMaster:
    """Couples an EngineCasing FMU to a ClampPipe FMU (either FMI version, Co-Simulation).

    Parameters
    ----------
    clamp_fmu, casing_fmu : paths of the two FMUs (FMI 2.0 or 3.0, mixed as you like).
    torque : clamp tightening torque (N m) for the calibrated clamp law (``spring = 3``).
    clamp_start : further ClampPipe start values (override ``spring``, ``excitation``, ...).
    casing_start : EngineCasing start values (run-up range and rate, order amplitudes, noise).
    outputs : ClampPipe outputs to record.
    tolerance : relative tolerance of the clamp FMU's internal integrator (None: its default).
    """

    def __init__(self, clamp_fmu: str | os.PathLike, casing_fmu: str | os.PathLike, torque: float = 5.0,
                 clamp_start: Mapping[str, float] | None = None,
                 casing_start: Mapping[str, float] | None = None,
                 outputs: Sequence[str] = CLAMP_OUTPUTS, tolerance: float | None = None):
        self.clamp_fmu, self.casing_fmu = str(clamp_fmu), str(casing_fmu)
        self.clamp_start = {**CLAMP_COUPLED, "torque": float(torque), **dict(clamp_start or {})}
        self.casing_start = dict(casing_start or {})
        self.outputs = tuple(outputs)
        self.tolerance = tolerance

    # -- set-up --------------------------------------------------------------------------------
    def _open(self, t0: float, hold: str) -> "_Pair":
        """Load and initialize both FMUs; on failure close them and raise CoSimSetupError."""
        opened: list[FmuSession] = []
        try:
            casing = FmuSession(self.casing_fmu, "casing")
            opened.append(casing)
            clamp = FmuSession(self.clamp_fmu, "clamp")
            opened.append(clamp)
            for slave, start, tol in ((casing, self.casing_start, None), (clamp, self.clamp_start, self.tolerance)):
                unknown = [name for name in start if name not in slave.variables]
                if unknown:
                    raise CoSimSetupError(f"{slave.name} ({os.path.basename(slave.path)}): no variable named "
                                          f"{', '.join(map(repr, unknown))}")
                try:
                    slave.initialize(start, start_time=t0, tolerance=tol)
                except FmuCallError as exc:
                    raise CoSimSetupError(f"{slave.name}: {slave.failure(exc)}") from None
            return _Pair(casing, clamp, self.outputs, hold)
        except BaseException:
            for slave in reversed(opened):
                slave.close()
            raise

    # -- fixed and variable steps -------------------------------------------------------------
    def run_fixed(self, t_end: float, step: float, hold: str = "average", t0: float = 0.0) -> CoSimResult:
        """Fixed communication step ``step`` (s) from ``t0`` to ``t_end`` (s)."""
        if not (step > 0 and t_end > t0):
            raise InvalidArgumentError(f"need step > 0 and t_end > t0, got step={step}, t0={t0}, t_end={t_end}")
        n = int(round((t_end - t0) / step))
        if abs(n * step - (t_end - t0)) > 1e-9 * max(1.0, t_end):
            raise InvalidArgumentError(f"t_end - t0 = {t_end - t0} s is not a whole number of steps of {step} s")
        return self.run_points(np.linspace(t0, t_end, n + 1), hold)

    def run_points(self, points: Sequence[float], hold: str = "average") -> CoSimResult:
        """Communication steps between the given increasing points (s): variable steps."""
        if hold not in HOLDS:
            raise InvalidArgumentError(f"hold must be one of {HOLDS}, not {hold!r}")
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 1 or pts.size < 2 or not np.all(np.diff(pts) > 0):
            raise InvalidArgumentError("points must be at least two strictly increasing times")
        pair = self._open(pts[0], hold)
        try:
            out = np.full((pts.size, len(self.outputs)), np.nan)
            cas = np.full((pts.size, 3), np.nan)
            cas[0] = pair.start()
            out[0] = pair.outputs()
            status, message, done = "ok", "", 0
            t_start = _time.perf_counter()
            try:
                for i in range(pts.size - 1):
                    cas[i + 1] = pair.step(pts[i], pts[i + 1] - pts[i], cas[i, 0])
                    out[i + 1] = pair.outputs()
                    done = i + 1
            except FmuCallError as exc:
                status, message = "error", pair.failure(exc)
            wall = _time.perf_counter() - t_start
        finally:
            pair.close()
        keep = done + 1
        return CoSimResult(pts[:keep], {n: out[:keep, j] for j, n in enumerate(self.outputs)},
                           cas[:keep, 0], cas[:keep, 1], cas[:keep, 2], steps=done, wall_time=wall,
                           status=status, message=message,
                           settings={"hold": hold, "kind": "points", **self._settings()})

    # -- step-size control with rollback -------------------------------------------------------
    def run_adaptive(self, t_end: float, rtol: float = 1e-3, h_init: float = 1e-4, h_min: float = 1e-6,
                     h_max: float = 1e-3, hold: str = "average", t0: float = 0.0,
                     max_steps: int = 1_000_000) -> CoSimResult:
        """Step-size control by step doubling; a rejected step is undone with set FMU state.

        Each trial from t takes one step of h and, after restoring both FMUs, two steps of h/2;
        the difference of the clamp's x and v estimates the local error (scaled by ``rtol``
        times the largest |x| and |v| seen so far). An accepted trial keeps the two half steps;
        a rejected one restores the state saved at t and retries with a smaller h. A trial that
        an FMU discards (ClampPipe's escape check) is rejected the same way. The next h follows
        the usual controller for a method of order 2 (average hold) or 1 (zoh). At ``h_min`` a
        trial is accepted whatever its error; such steps are counted in ``result.forced``.

        Parameters
        ----------
        t_end : end time (s).   rtol : relative error per step (-).
        h_init, h_min, h_max : first, smallest and largest communication step (s).
        max_steps : trials (accepted + rejected) after which the run stops with status "error".
        """
        if hold not in HOLDS:
            raise InvalidArgumentError(f"hold must be one of {HOLDS}, not {hold!r}")
        if not (0 < h_min <= h_init <= h_max) or not (t_end > t0) or not (rtol > 0):
            raise InvalidArgumentError("need 0 < h_min <= h_init <= h_max, t_end > t0 and rtol > 0")
        pair = self._open(t0, hold)
        try:
            run = _Adaptive(t0, h_init, h_min, h_max, rtol, 2 if hold == "average" else 1)
            cas0 = list(pair.start())                  # sets the clamp's input: read its outputs after
            run.accepted(t0, pair.outputs(), cas0)
            status, message = "ok", ""
            t_start = _time.perf_counter()
            try:
                while run.t < t_end - 1e-12 * max(1.0, t_end):
                    if run.trials >= max_steps:
                        raise _Stop(f"more than max_steps = {max_steps} trials before t_end; "
                                    f"stopped at t = {run.t:.9g} s with h = {run.h:.3g} s")
                    run.h = min(run.h, t_end - run.t)
                    _adaptive_trial(pair, run)
            except FmuCallError as exc:
                status, message = "error", pair.failure(exc)
            except _Stop as exc:
                status, message = "error", str(exc)
            wall = _time.perf_counter() - t_start
        finally:
            pair.close()
        out = np.array(run.outs)
        cas_arr = np.array(run.cass)
        return CoSimResult(np.array(run.times), {n: out[:, j] for j, n in enumerate(self.outputs)},
                           cas_arr[:, 0], cas_arr[:, 1], cas_arr[:, 2], steps=len(run.times) - 1,
                           rejected=run.rejected, rejected_at=run.rejected_at, forced=run.forced, wall_time=wall,
                           status=status, message=message,
                           settings={"hold": hold, "kind": "adaptive", "rtol": rtol, "h_min": h_min,
                                     "h_max": h_max, **self._settings()})

    def _settings(self) -> dict:
        return {"clamp_fmu": os.path.basename(self.clamp_fmu), "casing_fmu": os.path.basename(self.casing_fmu),
                "clamp_start": dict(self.clamp_start), "casing_start": dict(self.casing_start),
                "tolerance": self.tolerance, "outputs": list(self.outputs)}


class _Pair:
    """The two initialized FMUs of a run, coupled casing -> clamp with the input ``hold``."""

    CASING = ("a_casing", "theta_shaft", "f_shaft")

    def __init__(self, casing: FmuSession, clamp: FmuSession, outputs: Sequence[str], hold: str):
        self.casing, self.clamp, self.average = casing, clamp, hold == "average"
        self.vr_out = [clamp.vr(n) for n in outputs]
        self.vr_xv = [clamp.vr("x"), clamp.vr("v")]
        self.vr_cas = [casing.vr(n) for n in self.CASING]
        self.vr_in = [clamp.vr("a_base_in")]
        self.who = casing                       # the FMU of the call under way

    def start(self) -> list[float]:
        """The casing's outputs at the start; the clamp's input set from them."""
        cas = self.casing.get_vr(self.vr_cas)
        self.clamp.set_vr(self.vr_in, [cas[0]])
        return cas

    def step(self, t: float, h: float, a_start: float, may_roll_back: bool = False) -> list[float]:
        """Casing, then clamp, from ``t`` over ``h`` (s), the casing's acceleration at t being ``a_start``
        (m/s^2); returns the casing's outputs at t + h."""
        self.who = self.casing
        self.casing.do_step(t, h, may_roll_back=may_roll_back)
        c_new = self.casing.get_vr(self.vr_cas)
        u = 0.5 * (a_start + c_new[0]) if self.average else a_start
        self.who = self.clamp
        self.clamp.set_vr(self.vr_in, [u])
        self.clamp.do_step(t, h, may_roll_back=may_roll_back)
        return c_new

    def outputs(self) -> list[float]:
        return list(self.clamp.get_vr(self.vr_out))

    def xv(self) -> np.ndarray:
        return np.array(self.clamp.get_vr(self.vr_xv))

    def save(self):
        return self.clamp.get_state(), self.casing.get_state()

    def restore(self, states, t: float) -> None:
        self.clamp.set_state(states[0], t)
        self.casing.set_state(states[1], t)

    def free(self, states) -> None:
        self.clamp.free_state(states[0])
        self.casing.free_state(states[1])

    def failure(self, exc: FmuCallError) -> str:
        return f"{self.who.name}: {self.who.failure(exc)}"

    def close(self) -> None:
        self.clamp.close()
        self.casing.close()


@dataclass
class _Adaptive:
    """Where an error-controlled run stands: the accepted points and the step to try next."""

    t: float
    h: float
    h_min: float
    h_max: float
    rtol: float
    order: int
    times: list = field(default_factory=list)
    outs: list = field(default_factory=list)
    cass: list = field(default_factory=list)
    scale: np.ndarray = field(default_factory=lambda: np.array([1e-12, 1e-9]))   # m, m/s: floors of the error scale
    rejected: int = 0
    rejected_at: list = field(default_factory=list)
    forced: int = 0
    just_rejected: bool = False                 # no growth in the step after a rejection

    @property
    def trials(self) -> int:
        return len(self.times) - 1 + self.rejected

    def at_min(self) -> bool:
        return self.h <= self.h_min * (1 + 1e-9)

    def accepted(self, t: float, outs: list, cas: list) -> None:
        self.times.append(t)
        self.outs.append(outs)
        self.cass.append(cas)

    def accept(self, err: float, y_half: np.ndarray, outs: list, cas: list) -> None:
        """Keep the trial's two half steps; the next step from the controller."""
        self.forced += err > 1.0
        self.scale = np.maximum(self.scale, np.abs(y_half))
        self.t += self.h
        self.accepted(self.t, outs, cas)
        grow = 1.5 if err == 0 else min(1.5, 0.8 * err ** (-1.0 / (self.order + 1)))
        self.h = min(self.h_max, self.h * (min(1.0, grow) if self.just_rejected else grow))
        self.just_rejected = False

    def reject(self, err: float) -> None:
        """Count the rejection; a smaller step from the controller (a fifth for a discarded trial)."""
        self.rejected += 1
        self.rejected_at.append(self.t)
        shrink = 0.8 * err ** (-1.0 / (self.order + 1)) if np.isfinite(err) else 0.2
        self.h = max(self.h_min, self.h * max(0.2, shrink))
        self.just_rejected = True


def _adaptive_trial(pair: _Pair, run: _Adaptive) -> None:
    """One trial of step doubling from ``run.t`` over ``run.h``: accepted or rolled back."""
    states = pair.save()
    try:
        err, y_half, c_end = _step_doubling(pair, run, states)
        if err <= 1.0 or run.at_min():
            run.accept(err, y_half, pair.outputs(), c_end)
        else:
            pair.restore(states, run.t)
            run.reject(err)
    finally:
        pair.free(states)


def _step_doubling(pair: _Pair, run: _Adaptive, states):
    """(error, the half steps' x and v, the casing's outputs at the end) of one step of h against two of
    h/2 from the saved ``states``; error inf for a trial an FMU discards while h is above h_min."""
    t, h, a0 = run.t, run.h, run.cass[-1][0]
    try:
        pair.step(t, h, a0, may_roll_back=True)
        y_full = pair.xv()
        pair.restore(states, t)
        c_mid = pair.step(t, 0.5 * h, a0, may_roll_back=True)
        c_end = pair.step(t + 0.5 * h, 0.5 * h, c_mid[0], may_roll_back=True)
        y_half = pair.xv()
    except FmuCallError as exc:
        if exc.status != DISCARD or run.at_min():      # not a Discard, or no room left
            raise
        return np.inf, None, None                      # a discarded trial: reject it
    err = float(np.max(np.abs(y_half - y_full) / (run.rtol * np.maximum(run.scale, np.abs(y_half)))))
    return err, y_half, list(c_end)


class _Stop(Exception):
    """The adaptive master gives up (too many trials)."""


class CoSimSetupError(ClampError, ValueError):
    """An FMU could not be loaded or initialized with the given start values (the FMU's reason included): a
    user's input (a start value, a variable name, an FMU file), so the command line answers it with status 2."""


def relative_error(result_values: np.ndarray, reference_values: np.ndarray) -> float:
    """max |a - b| / max |b| over the samples: the agreement measure used throughout (-)."""
    ref = np.asarray(reference_values, dtype=float)
    scale = np.max(np.abs(ref))
    if not scale > 0:
        raise InvalidArgumentError("the reference is zero everywhere: a relative error is undefined")
    return float(np.max(np.abs(np.asarray(result_values, dtype=float) - ref)) / scale)


def convergence_order(steps: Sequence[float], errors: Sequence[float]) -> float:
    """Slope of log(error) against log(step) by least squares: the observed order."""
    slope, _ = np.polyfit(np.log(np.asarray(steps, float)), np.log(np.asarray(errors, float)), 1)
    return float(slope)


__all__ = ["CoSimMaster", "CoSimResult", "CoSimSetupError", "relative_error", "convergence_order", "CLAMP_OUTPUTS", "HOLDS"]
