"""The co-simulation studies: convergence to the monolithic reference, and the run-up scenario.

:func:`convergence_study` runs the coupled system with the fmpy master (both holds) and,
optionally, as a container FMU, at a ladder of communication steps, and measures each run
against :func:`~classifier.cosim.reference.solve_reference` at the points all runs share.

:func:`run_up_study` runs the engine run-up in which the 1x order crosses the clamp resonance
(and the 2x order crosses it earlier), at several torques, with the reference beside each
co-simulation for agreement and wall time, and tracks the orders of the response.

Example
-------
>>> from classifier.fmu import fmu_path, casing_fmu_path
>>> s = convergence_study(fmu_path(2), casing_fmu_path(2), steps=[4e-4, 2e-4, 1e-4])   # doctest: +SKIP
>>> s["order"]["average"]                                                               # doctest: +SKIP
2.0...
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .container import build_container, simulate_container
from .master import CoSimMaster, convergence_order, relative_error
from .orders import order_transmissibility
from .reference import ReferenceSolution, clamp_coefficients, solve_reference
from ..errors import InvalidArgumentError

#: A short run-up through the resonance, for convergence: 1x from 125 to 145 Hz in 1 s.
CONVERGENCE_CASING = {"f_shaft_start": 125.0, "f_shaft_stop": 145.0, "run_up_rate": 20.0, "run_up_start": 0.0}
#: The scenario: 1x from 50 to 150 Hz at 10 Hz/s (the 2x crosses 135 Hz at 67.5 Hz shaft speed).
RUN_UP_CASING = {"f_shaft_start": 50.0, "f_shaft_stop": 150.0, "run_up_rate": 10.0, "run_up_start": 0.2}
RUN_UP_END = 10.4           # s
DEFAULT_STEP = 1e-4         # s, the fmpy master's documented default (average hold)
CONTAINER_STEP = 1e-5       # s, the container's documented default (its links hold the last value)
TORQUES = (10.0, 5.0, 1.0)  # N m


def convergence_study(clamp_fmu, casing_fmu, torque: float = 5.0, t_end: float = 1.0,
                      steps: Sequence[float] = (8e-4, 4e-4, 2e-4, 1e-4, 5e-5),
                      holds: Sequence[str] = ("zoh", "average"),
                      casing: Mapping[str, float] = CONVERGENCE_CASING, container_dir: str | None = None,
                      container_steps: Sequence[float] = (), output: str = "x") -> dict:
    """Error of each co-simulation against the monolithic reference, per communication step.

    Parameters
    ----------
    clamp_fmu, casing_fmu : the FMUs (either FMI version).
    torque : clamp torque (N m).    t_end : length of the run (s).
    steps : communication steps (s) for the fmpy master; each must divide the coarsest.
    holds : input holds of the fmpy master (see :mod:`classifier.cosim.master`).
    casing : EngineCasing parameters (default: 1x sweeping 125 -> 145 Hz in 1 s).
    container_dir, container_steps : if given, also build and run container FMUs there.
    output : the ClampPipe output compared (x, v, a_abs or F_support).

    Returns
    -------
    dict with ``steps``, ``errors`` {hold: [relative max error per step]}, ``order`` {hold: slope},
    and, with containers, the same under the key ``"container"``.
    """
    coarse = max(list(steps) + list(container_steps))
    n = int(round(t_end / coarse))
    if abs(n * coarse - t_end) > 1e-9 * t_end:
        raise InvalidArgumentError(f"t_end = {t_end} s is not a whole number of the coarsest step {coarse} s")
    for h in list(steps) + list(container_steps):
        if abs(coarse / h - round(coarse / h)) > 1e-9:
            raise InvalidArgumentError(f"step {h} s does not divide the coarsest step {coarse} s")
    t_common = coarse * np.arange(n + 1)
    ref = solve_reference(clamp_coefficients(torque), casing, t_common)
    master = CoSimMaster(clamp_fmu, casing_fmu, torque=torque, casing_start=casing)
    errors = {hold: [] for hold in holds}
    wall = {hold: [] for hold in holds}
    for hold in holds:
        for h in steps:
            r = master.run_fixed(t_end, h, hold=hold)
            if r.status != "ok":
                raise RuntimeError(f"co-simulation at step {h} s failed: {r.message}")
            stride = int(round(coarse / h))
            errors[hold].append(relative_error(r.values[output][::stride], ref[output]))
            wall[hold].append(r.wall_time)
    study = {"steps": list(steps), "errors": errors, "wall_time": wall, "torque": torque, "output": output,
             "order": {hold: convergence_order(steps, e) for hold, e in errors.items()}}
    if container_dir and container_steps:
        errs = []
        for h in container_steps:
            fmu = build_container(Path(container_dir) / f"step_{h:g}", clamp_fmu, casing_fmu, torque=torque,
                                  step=h, casing_start=casing)
            res = simulate_container(fmu, t_end, output_interval=coarse)
            errs.append(relative_error(np.interp(t_common, res["time"], res[output]), ref[output]))
        study["container"] = {"steps": list(container_steps), "errors": errs,
                              "order": convergence_order(container_steps, errs) if len(errs) > 1 else None}
    return study


def run_up_study(clamp_fmu, casing_fmu, torques: Sequence[float] = TORQUES, step: float = DEFAULT_STEP,
                 t_end: float = RUN_UP_END, casing: Mapping[str, float] = RUN_UP_CASING,
                 reference: bool = True, window: float = 0.1) -> dict:
    """The run-up scenario at each torque: co-simulation, reference, order tracking, timings.

    Returns a dict keyed by torque (N m), each with the co-simulation result ``cosim``, the
    ``reference`` outputs (if asked), their relative error on x and a_abs, the wall times (s),
    and the order-tracked transmissibility of a_abs over a_casing for orders 1 and 2
    (``orders[k] = (f_order Hz, T, phase lag rad)``).
    """
    master_settings = dict(casing_start=casing)
    out = {}
    for torque in torques:
        t0 = time.perf_counter()   # the whole run: loading, instantiation and stepping
        r = CoSimMaster(clamp_fmu, casing_fmu, torque=torque, **master_settings).run_fixed(t_end, step)
        wall = time.perf_counter() - t0
        if r.status != "ok":
            raise RuntimeError(f"run-up at {torque} N m stopped: {r.message}")
        entry = {"cosim": r, "wall_cosim": wall, "orders": {}}
        for k in (1, 2):
            tc, T, lag = order_transmissibility(r.time, r.values["a_abs"], r.a_base, r.theta_shaft, k, window)
            entry["orders"][k] = (k * np.interp(tc, r.time, r.f_shaft), T, lag)
        if reference:
            t0 = time.perf_counter()
            ref = solve_reference(clamp_coefficients(torque), casing, r.time)
            entry["wall_reference"] = time.perf_counter() - t0
            entry["reference"] = ref
            entry["error"] = {name: relative_error(r.values[name], ref[name]) for name in ("x", "a_abs")}
            entry["equal_accuracy"] = equal_accuracy_reference(torque, casing, r.time, ref["x"], entry["error"]["x"])
        out[float(torque)] = entry
    return out


def equal_accuracy_reference(torque: float, casing: Mapping[str, float], t_eval: np.ndarray, x_tight: np.ndarray,
                             target: float, rtols: Sequence[float] = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)) -> dict:
    """The scipy reference at the loosest rtol whose error (against ``x_tight``) is at most ``target``.

    That is the fair baseline for a speed comparison: scipy asked for the accuracy the
    co-simulation has, not for ten digits. Returns ``rtol``, ``error`` and ``wall`` (s).
    """
    for rtol in rtols:
        t0 = time.perf_counter()
        x = solve_reference(clamp_coefficients(torque), casing, t_eval, rtol=rtol, atol=rtol * 1e-5)["x"]
        wall = time.perf_counter() - t0
        err = relative_error(x, x_tight)
        if err <= target:
            return {"rtol": rtol, "error": err, "wall": wall}
    return {"rtol": rtols[-1], "error": err, "wall": wall}


def rollback_study(clamp_fmu, casing_fmu, torque: float = 5.0, t_end: float = 1.0,
                   rtols: Sequence[float] = (1e-2, 1e-3, 1e-4), casing: Mapping[str, float] = CONVERGENCE_CASING,
                   h_max: float = 1e-3) -> list[dict]:
    """The step-doubling master at each rtol against the reference, beside the fixed default step.

    Returns one row per run: ``rtol`` (None for the fixed step), accepted ``steps``, ``rejected``,
    ``forced``, smallest and largest step (s), relative error on x and wall time (s).
    """
    master = CoSimMaster(clamp_fmu, casing_fmu, torque=torque, casing_start=casing)
    ref = ReferenceSolution(clamp_coefficients(torque), casing, 0.0, t_end)
    rows = []
    for rtol in list(rtols) + [None]:
        t0 = time.perf_counter()
        if rtol is None:
            r = master.run_fixed(t_end, DEFAULT_STEP)
        else:
            r = master.run_adaptive(t_end, rtol=rtol, h_init=1e-4, h_min=1e-6, h_max=h_max)
        wall = time.perf_counter() - t0
        if r.status != "ok":
            raise RuntimeError(f"rollback study at rtol {rtol}: {r.message}")
        h = np.diff(r.time)
        rows.append({"rtol": rtol, "steps": r.steps, "rejected": r.rejected, "forced": r.forced,
                     "h_min": float(h.min()), "h_max": float(h.max()),
                     "error_x": relative_error(r.values["x"], ref(r.time)["x"]), "wall": wall})
    return rows
