"""Mutation testing of one Python module: mutmut (operators, numbers, strings, arguments inside functions)
and a pass of our own over the module-level numeric constants (thresholds, tolerances), which mutmut does
not mutate: each constant doubled and halved, the module's tests run against each.

Everything runs in a scratch copy of the checkout; the checkout is not touched.
"""
from __future__ import annotations

import ast
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

PYTHON = sys.executable
MUTMUT = str(Path(sys.executable).with_name("mutmut"))
#: pytest options of every run: no cache, no gremlins plugin, doctests only where a module is named
PYTEST_ARGS = ["-p", "no:cacheprovider", "-p", "no:gremlins", "-p", "benchmarks.mutation.fast_first", "-o", "addopts=",
               "--doctest-modules", "-x", "-q"]
#: one thread for OpenMP and BLAS: mutmut forks a process that has run scikit-learn's gradient boosting, and
#: OpenMP's thread pool does not survive a fork (the child waits for threads it does not have: a hang that
#: mutmut, whose limit is CPU time, never ends, or a spin that it ends as a "timeout" counted as killed)
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
COPY = ["classifier", "tests", "datasets", "fmu_src", "pyproject.toml", "setup.py", "benchmarks/mutation/fast_first.py"]


def scratch_copy(root: Path, dest: Path) -> Path:
    """A copy of the checkout's sources (no build/, no caches) in ``dest``."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "mutants", ".pytest_cache")
    for name in COPY:
        src = root / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.exists():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)
    return dest


def _mutmut_config(module: str, tests: list[str]) -> str:
    """The [tool.mutmut] table of one module's run (appended to the scratch copy's pyproject.toml)."""
    q = lambda xs: "[" + ", ".join(json.dumps(x) for x in xs) + "]"       # noqa: E731
    return (f"\n[tool.mutmut]\nsource_paths = [\"classifier\"]\nonly_mutate = {q([module])}\n"
            f"pytest_add_cli_args_test_selection = {q(tests)}\n"
            f"pytest_add_cli_args = {q(PYTEST_ARGS)}\nalso_copy = [\"datasets\", \"fmu_src\", \"benchmarks\"]\n")


def run_mutmut(work: Path, module: str, tests: list[str], env: dict, max_children: int) -> dict:
    """mutmut on ``module`` in the scratch copy ``work``: {mutant name: status}, and the diffs of survivors."""
    from mutmut.stats import status_by_exit_code

    pyproject = work / "pyproject.toml"
    text = re.sub(r"\n\[tool\.mutmut\]\n(?:(?!\[).*(?:\n|$))*", "\n", pyproject.read_text())
    pyproject.write_text(text + _mutmut_config(module, tests))
    shutil.rmtree(work / "mutants", ignore_errors=True)
    proc = subprocess.run(["nice", "-n", "15", MUTMUT, "run", "--max-children", str(max_children)], cwd=work,
                          env=env, capture_output=True, text=True)
    meta = work / "mutants" / (module + ".meta")
    if not meta.is_file():
        raise RuntimeError(f"mutmut produced no results for {module}:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    codes = json.loads(meta.read_text())["exit_code_by_key"]
    status = {k: status_by_exit_code[v] for k, v in codes.items()}
    names = [n for n, st in status.items() if st not in ("killed", "caught by type check", "timeout")]
    return {"status": status, "diffs": _diffs(work, module, names, env)}


def partial_mutmut(work: Path, module: str) -> dict:
    """The mutmut results so far of a run still going (or stopped) in the scratch copy ``work``: the mutants
    tested, their diffs; ``not_run`` counts the others (left out of the score)."""
    from mutmut.stats import status_by_exit_code

    codes = json.loads((work / "mutants" / (module + ".meta")).read_text())["exit_code_by_key"]
    status = {k: status_by_exit_code[v] for k, v in codes.items() if v is not None}
    names = [n for n, st in status.items() if st not in ("killed", "caught by type check", "timeout")]
    env = {**os.environ, "PYTHONPATH": "."}
    return {"status": status, "diffs": _diffs(work, module, names, env),
            "not_run": sum(v is None for v in codes.values())}


def recheck(root: Path, work: Path, module: str, tests: list[str], names: list[str], max_children: int = 2
            ) -> dict[str, str]:
    """Named mutants run again against the checkout's current tests: mutmut in a fresh scratch copy ``work``
    (it makes every mutant and its stats run, then tests only these). {name: status}."""
    from mutmut.stats import status_by_exit_code

    scratch_copy(root, work)
    pyproject = work / "pyproject.toml"
    text = re.sub(r"\n\[tool\.mutmut\]\n(?:(?!\[).*(?:\n|$))*", "\n", pyproject.read_text())
    pyproject.write_text(text + _mutmut_config(module, tests))
    env = {**os.environ, "PYTHONPATH": ".", "MPLBACKEND": "Agg", "CLAMP_FMU_DIR": str(root / "build" / "fmus"),
           **ONE_THREAD}
    subprocess.run(["nice", "-n", "15", MUTMUT, "run", "--max-children", str(max_children), *names], cwd=work,
                   env=env, capture_output=True, text=True)
    codes = json.loads((work / "mutants" / (module + ".meta")).read_text())["exit_code_by_key"]
    return {n: status_by_exit_code[codes[n]] for n in names if codes.get(n) is not None}


_DIFFS = """import json, sys
from mutmut.mutation.diff_apply import get_diff_for_mutant
out = {}
for n in json.loads(sys.argv[2]):
    d = get_diff_for_mutant(n, path=sys.argv[1])
    out[n] = "\\n".join(l for l in d.splitlines() if l[:1] in "+-" and l[:3] not in ("+++", "---"))
print(json.dumps(out))
"""


def _diffs(work: Path, module: str, names: list[str], env: dict) -> dict:
    """The diff of each named mutant (mutmut's own, in one process)."""
    if not names:
        return {}
    r = subprocess.run([PYTHON, "-c", _DIFFS, module, json.dumps(names)], cwd=work, env=env, capture_output=True,
                       text=True)
    return json.loads(r.stdout) if r.returncode == 0 else {n: f"(no diff: {r.stderr[-200:]})" for n in names}


def module_constants(path: Path) -> list[tuple]:
    """(line, first column, end column, name, value) of each number assigned at module level, alone or in a
    tuple of numbers (``RATE_TOL = 0.10``, ``SEVERITY_THRESHOLDS_NM = (3.0, 7.5)``)."""
    tree = ast.parse(path.read_text())
    out = []
    for node in tree.body:
        target, value = None, None
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            target, value = node.targets[0].id, node.value
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None:
            target, value = node.target.id, node.value
        if target is None:
            continue
        items = value.elts if isinstance(value, ast.Tuple) else [value]
        nums = [e for e in items if isinstance(e, ast.Constant) and type(e.value) in (int, float)]
        if nums and len(nums) == len(items):
            for e in nums:
                out.append((e.lineno, e.col_offset, e.end_col_offset, target, e.value))
    return out


def _scaled(v):
    if isinstance(v, int):
        return [v + 1, v - 1] if v not in (0, 1) else [v + 1]
    return [v * 2.0, v * 0.5] if v != 0 else [1.0]


def run_constants(work: Path, module: str, tests: list[str], env: dict) -> dict:
    """Each module-level numeric constant doubled and halved (integers: +-1), the module's tests run once each."""
    path = work / module
    original = path.read_text()
    lines = original.splitlines(keepends=True)
    status, diffs = {}, {}
    for line, c0, c1, name, value in module_constants(path):
        for new in _scaled(value):
            mutated = list(lines)
            src = lines[line - 1]
            mutated[line - 1] = src[:c0] + repr(new) + src[c1:]
            path.write_text("".join(mutated))
            try:
                r = subprocess.run(["nice", "-n", "15", PYTHON, "-m", "pytest", *PYTEST_ARGS, *tests], cwd=work,
                                   env=env, capture_output=True, text=True, timeout=900)
                st = "survived" if r.returncode == 0 else "killed" if r.returncode == 1 else f"exit {r.returncode}"
            except subprocess.TimeoutExpired:
                st = "timeout"
            finally:
                path.write_text(original)
            key = f"{module}:{line}:{name}={new!r}"
            status[key] = st
            if st != "killed":
                diffs[key] = f"-{src.rstrip()}\n+{mutated[line - 1].rstrip()}"
    return {"status": status, "diffs": diffs}


def run_module(root: Path, work: Path, module: str, tests: list[str], max_children: int = 2) -> dict:
    """Both passes on one module; seconds of each."""
    env = {**os.environ, "PYTHONPATH": str(work), "CLAMP_FMU_DIR": str(root / "build" / "fmus"),
           "MPLBACKEND": "Agg", **ONE_THREAD}
    t0, c0 = time.perf_counter(), children_cpu()
    mm = run_mutmut(work, module, tests, {**env, "PYTHONPATH": "."}, max_children)   # mutmut runs in mutants/
    t1, c1 = time.perf_counter(), children_cpu()
    const = run_constants(work, module, tests, env)
    t2, c2 = time.perf_counter(), children_cpu()
    return {"module": module, "tests": tests, "mutmut": mm, "constants": const,
            "seconds": {"mutmut": round(t1 - t0, 1), "constants": round(t2 - t1, 1)},
            "cpu_seconds": {"mutmut": round(c1 - c0, 1), "constants": round(c2 - c1, 1)},
            "load_average": round(os.getloadavg()[0], 1)}


def children_cpu() -> float:
    """CPU seconds (user + system) of every finished child process and its descendants so far: unlike wall
    time, it hardly depends on how many other jobs share the machine."""
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime
