"""Mutation testing of the C model: hand-written mutants of ``fmu_src/ClampPipe/model.c`` and
``integrator.c`` (sign, factor, off-by-one, comparison, wrong variable), each applied to a scratch copy
of the sources, the FMUs rebuilt into a scratch folder (``CLAMP_FMU_DIR``), and the FMU tests run
against that build. A mutant is killed when a test fails (or the build does)."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from .python_mutants import PYTEST_ARGS

PYTHON = sys.executable

#: (file under fmu_src/ClampPipe, exact text, replacement, kind, what it breaks); each text occurs once
MUTANTS: list[tuple[str, str, str, str, str]] = [
    ("model.c", "M->sweep_cycles + M->f_stop * (tau", "M->sweep_cycles + M->f_start * (tau", "variable",
     "the phase held after the sweep advances at f_start"),
    ("model.c", "(c - M->sweep_cycles) / M->f_stop;", "(c - M->sweep_cycles) / M->f_start;", "variable",
     "the periods after the sweep are f_start's"),
    ("model.c", "M->f_start * tau + 0.5 * M->sweep_rate_signed * tau * tau", "M->f_start * tau - 0.5 * "
     "M->sweep_rate_signed * tau * tau", "sign", "the sweep's phase bends the wrong way"),
    ("model.c", "M->f_stop >= M->f_start ? M->sweep_rate", "M->f_stop < M->f_start ? M->sweep_rate", "comparison",
     "the sweep's direction inverted"),
    ("model.c", "M->f_start * M->sweep_duration + 0.5 * M->sweep_rate_signed", "M->f_start * M->sweep_duration + "
     "1.0 * M->sweep_rate_signed", "factor", "the cycles of the whole sweep"),
    ("model.c", "M->two_over_v_eps = 2.0 * (1.0 / C->v_eps);", "M->two_over_v_eps = 1.0 * (1.0 / C->v_eps);",
     "factor", "the friction's regularisation twice as soft"),
    ("model.c", "M->amp_x = hypot(s[S_QXC], s[S_QXS]) / PI;", "M->amp_x = hypot(s[S_QXC], s[S_QXS]) / TWO_PI;",
     "factor", "x_amp halved"),
    ("model.c", "drive_phase = -0.5 * PI;", "drive_phase = 0.5 * PI;", "sign", "the base drive's phase off by pi"),
    ("model.c", "    M->period += 1;", "    M->period += 2;", "off-by-one", "every other period skipped"),
    ("model.c", "C->x_escape = (C->b < 0.0 && C->k > 0.0)", "C->x_escape = (C->b > 0.0 && C->k > 0.0)",
     "comparison", "the escape amplitude of a softening spring"),
    ("model.c", "out = v != 0.0 ? v : rest_acceleration(M, x);", "out = v;", "variable",
     "a clearance kink at rest decided by the velocity alone (always the gap's piece)"),
    ("integrator.c", "return (a > b || b != b) ? a : b;", "return (a < b || b != b) ? a : b;", "comparison",
     "the error scale's max is a min"),
    ("integrator.c", "k[Y_C] = -w * z[Y_S];", "k[Y_C] = w * z[Y_S];", "sign", "the drive pair's rotation"),
    ("integrator.c", "den = err5 + 0.01 * err3;", "den = err5 + 1.0 * err3;", "factor",
     "the error estimate's 3rd-order share"),
    ("integrator.c", "(s3 - s2) * h * f1;", "(s3 - s2) * h * f0;", "variable",
     "the Hermite interpolant's end slope (event location at the kinks)"),
    ("integrator.c", "if (M->spring != SPRING_CLEARANCE || d <= 0.0) return -1;",
     "if (M->spring != SPRING_CLEARANCE || d < 0.0) return -1;", "comparison", "a zero gap's kinks"),
    ("model.c", "return out < 0.0 ? -1 : 0;", "return out > 0.0 ? -1 : 0;", "comparison",
     "the piece entered from the lower kink inverted"),
    ("integrator.c", "if (!clipped) *h_prop = h * step_factor(err);", "*h_prop = h * step_factor(err);", "variable",
     "the step after a period boundary sized from the clipped step"),
]


def _apply(src_dir: Path, file: str, old: str, new: str) -> None:
    path = src_dir / "ClampPipe" / file
    text = path.read_text()
    if text.count(old) != 1:
        raise ValueError(f"C mutant text occurs {text.count(old)} times in {file}: {old!r}")
    path.write_text(text.replace(old, new))


def run_c(root: Path, work: Path, tests: list[str], log=print, only: set[int] | None = None) -> dict:
    """Every mutant of :data:`MUTANTS` (or those numbered in ``only``, 1-based) against ``tests`` in the
    scratch copy ``work``: status per mutant."""
    src = work / "fmu_src"
    pristine = {f: (src / "ClampPipe" / f).read_text() for f in ("model.c", "integrator.c")}
    build = work / "build" / "fmus-mutants"
    env = {**os.environ, "PYTHONPATH": str(work), "CLAMP_FMU_DIR": str(build), "MPLBACKEND": "Agg"}
    status, diffs, seconds = {}, {}, {}
    clean = subprocess.run(["nice", "-n", "15", PYTHON, "-m", "pytest", *PYTEST_ARGS, *tests], cwd=work, env=env,
                           capture_output=True, text=True)
    if clean.returncode != 0:
        raise RuntimeError(f"the FMU tests fail without a mutant:\n{clean.stdout[-3000:]}")
    for i, (file, old, new, kind, what) in enumerate(MUTANTS, 1):
        if only and i not in only:
            continue
        key = f"C{i:02d} {file} ({kind}): {what}"
        t0 = time.perf_counter()
        try:
            _apply(src, file, old, new)
            r = subprocess.run(["nice", "-n", "15", PYTHON, "-m", "pytest", *PYTEST_ARGS, *tests], cwd=work,
                               env=env, capture_output=True, text=True, timeout=900)
            st = "survived" if r.returncode == 0 else "killed" if r.returncode in (1, 3) else f"exit {r.returncode}"
        except subprocess.TimeoutExpired:
            st = "timeout"
        finally:
            for f, text in pristine.items():
                (src / "ClampPipe" / f).write_text(text)
        status[key] = st
        seconds[key] = round(time.perf_counter() - t0, 1)
        if st != "killed":
            diffs[key] = f"-{old}\n+{new}"
        log(f"  {key}: {st} ({seconds[key]} s)")
    return {"status": status, "diffs": diffs, "seconds": seconds}
