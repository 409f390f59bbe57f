"""One sample: draw the assembly, run every level and direction of the spec through the FMU, and
return its row (labels, parameters, curves on the spec's grid, peaks, features, status).

A sample never raises: an escape from the potential well gives status ``escape``, any other
failure ``failed``, with the reason in ``message``; the curves that did run are kept.

Example
-------
>>> from classifier.fmu import ClampPipe
>>> from classifier.generate.spec import load_spec
>>> with ClampPipe() as fmu:                                                   # doctest: +SKIP
...     row = simulate_sample(load_spec("datasets/specs/small.toml"), 0, fmu)
>>> row["status"], len(row["T_up_1g"])                                           # doctest: +SKIP
('ok', 91)
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..severity import severity_index
from ..curves import TransmissibilityCurve
from ..features import compute_features
from ..fmu.rig_protocol import run_stepped, run_sweep
from .sampling import draw_assembly
from .spec import SESSION_SIGMAS, Spec, curve_key

ASSEMBLY_COLUMNS = ("torque", "severity", "severity_rank", "clearance", "nut_factor", "preload", "unseated",
                    "m", "k", "c", "b", "F_c", "v_eps")


def measure_session(spec: Spec, assembly, rng: np.random.Generator, fmu, *, gain: float = 1.0,
                    prefix: str = "") -> tuple[dict, list, list, list]:
    """Run every level and direction of ``spec`` on ``assembly``: one measurement session.

    Per curve, in ``spec.curve_keys()`` order, one standard normal per grid point is drawn from ``rng``
    (whatever happens, so streams stay aligned) for the sensor noise. The stored curve is
    ``T_fmu * gain * (1 + noise_rel * noise)`` (``gain``: the session's sensor gain, -); the clean curve is
    ``T_fmu`` (no gain, no noise).

    Returns ``(row fields with `prefix`, stored curves, clean curves, problems)``; problems is a list of
    ``(status, message)``.
    """
    row: dict = {}
    protocol = spec.protocol
    run = run_sweep if protocol.kind == "sweep" else run_stepped
    curves, clean, problems = [], [], []
    for level in spec.excitation.levels_g:
        for direction in protocol.directions:
            key = curve_key(direction, level)
            noise = rng.standard_normal(len(spec.grid))  # drawn whatever happens: streams stay aligned
            try:
                curve, status, message = run(fmu, assembly.fmu_parameters(), level, direction, protocol)
            except Exception as exc:  # noqa: BLE001
                curve, status, message = None, "failed", f"{type(exc).__name__}: {exc}"
            if curve is None:
                row[f"{prefix}status_{key}"] = "escape" if status == "escape" else "failed"
                problems.append((row[f"{prefix}status_{key}"], f"{prefix}{key}: {message}"))
                continue
            T_clean = curve.on_grid(spec.grid)
            T = T_clean * gain * (1.0 + spec.noise_rel * noise)
            order = slice(None) if direction == "up" else slice(None, None, -1)
            on_grid = replace(curve.protocol, f_low=float(spec.grid[0]), f_high=float(spec.grid[-1]))
            stored = TransmissibilityCurve(spec.grid[order], T[order], level, direction, source="fmu",
                                           protocol=on_grid)
            curves.append(stored)
            clean.append(TransmissibilityCurve(spec.grid[order], T_clean[order], level, direction, source="fmu",
                                               protocol=on_grid))
            row[f"{prefix}T_{key}"] = T.tolist()
            row[f"{prefix}status_{key}"] = "ok"
            try:
                row[f"{prefix}f_res_{key}"], row[f"{prefix}T_peak_{key}"] = stored.peak()
            except ValueError as exc:
                row[f"{prefix}status_{key}"] = "failed"
                problems.append(("failed", f"{prefix}{key}: {exc}"))
    return row, curves, clean, problems


def drift_session(assembly, sigmas: dict, z: dict):
    """One session of ``assembly``: its k, c, b and F_c multiplied by ``exp(sigma z)`` for the
    ``stiffness_sigma``, ``damping_sigma``, ``cubic_sigma`` and ``friction_sigma`` of ``sigmas`` (missing: 0) and
    the standard normals ``z`` under the same names, and the session's sensor gain from ``gain_sigma``.
    Returns ``(assembly, gain)``."""
    f = {k: math.exp(float(sigmas.get(k, 0.0)) * float(z[k])) for k in SESSION_SIGMAS}
    return replace(assembly, k=assembly.k * f["stiffness_sigma"], c=assembly.c * f["damping_sigma"],
                   b=assembly.b * f["cubic_sigma"], F_c=assembly.F_c * f["friction_sigma"]), f["gain_sigma"]


def session_of(spec: Spec, index: int, assembly):
    """The one session sample ``index`` is: with a ``[session]`` table, ``assembly`` moved by its sigmas
    (:func:`drift_session`), the normals (``SESSION_SIGMAS`` order) drawn from the sample's own session stream
    ``default_rng([seed, index, 3])`` (so a spec without the table makes the same samples as before); without it the
    assembly and gain 1. Returns ``(assembly, gain)``; the row's k, c, b, F_c are then the session's."""
    if not spec.session:
        return assembly, 1.0
    z = np.random.default_rng([int(spec.seed), int(index), 3]).standard_normal(len(SESSION_SIGMAS))
    return drift_session(assembly, spec.session, dict(zip(SESSION_SIGMAS, z)))


def simulate_sample(spec: Spec, index: int, fmu) -> dict:
    """The row of sample ``index`` (see ``datasets/specs/README.md`` for the columns)."""
    row: dict = {"sample": index, "status": "ok", "message": ""}
    nan_grid = [math.nan] * len(spec.grid)
    for key in spec.curve_keys():
        row.update({f"T_{key}": nan_grid, f"f_res_{key}": math.nan, f"T_peak_{key}": math.nan,
                    f"status_{key}": "not run"})
    try:
        assembly, rng = draw_assembly(spec, index)
    except Exception as exc:  # noqa: BLE001 - recorded, never crashes the run
        row.update(status="failed", message=f"drawing the assembly: {type(exc).__name__}: {exc}")
        return row
    assembly, gain = session_of(spec, index, assembly)
    d = assembly.as_dict()
    row.update({name: d[name] for name in ASSEMBLY_COLUMNS if name in d})
    row["severity_rank"] = int(severity_index(assembly.torque))
    part, curves, clean, problems = measure_session(spec, assembly, rng, fmu, gain=gain)
    row.update(part)
    if problems:
        row["status"] = "escape" if any(s == "escape" for s, _ in problems) else "failed"
        row["message"] = "; ".join(m for _, m in problems)
        return row
    try:
        row.update({f"feat_{k}": float(v) for k, v in compute_features(curves).items()})
        # the same features without sensor noise: the report's "noise-free curves" ceiling
        row.update({f"clean_feat_{k}": float(v) for k, v in compute_features(clean).items()})
    except Exception as exc:  # noqa: BLE001
        row.update(status="failed", message=f"features: {type(exc).__name__}: {exc}")
    return row
