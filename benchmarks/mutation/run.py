"""Mutation testing of the critical modules (not CI: it takes tens of minutes).

    nice -n 15 python -m benchmarks.mutation.run                     # every module, then the C model
    nice -n 15 python -m benchmarks.mutation.run --module classifier/severity.py
    nice -n 15 python -m benchmarks.mutation.run --c-only

Python modules: mutmut (configured per module: only that module mutated, only its tests run; see
:mod:`benchmarks.mutation.modules`) plus module-level constants doubled and halved. The C model: the
mutants of :mod:`benchmarks.mutation.c_mutants`, each rebuilt and run against the FMU tests. Results are
kept per module in ``build/mutation/results.json`` (a later run of some modules updates theirs) and the
report is written to ``docs/mutation.md``.
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from .c_mutants import run_c
from .modules import C_TESTS, EQUIVALENT, IMPORT_TIME, MODULES
from .python_mutants import partial_mutmut, recheck, run_module, scratch_copy
from .report import KILLED, markdown, score

ROOT = Path(__file__).resolve().parents[2]
C_KEY = "fmu_src/ClampPipe (model.c, integrator.c)"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--module", action="append", help="only these modules (repeatable; default: all)")
    ap.add_argument("--c-only", action="store_true", help="only the C model")
    ap.add_argument("--no-c", action="store_true", help="skip the C model")
    ap.add_argument("--c-mutant", type=int, action="append", help="only these C mutants (numbers, repeatable); "
                    "their results replace the earlier ones")
    ap.add_argument("--max-children", type=int, default=2, help="mutmut's parallel workers (2 cores: 2)")
    ap.add_argument("--results", type=Path, default=ROOT / "build" / "mutation" / "results.json")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "mutation.md")
    ap.add_argument("--merge", type=Path, action="append", default=[],
                    help="results of another run to fold in (runs in parallel keep separate result files)")
    ap.add_argument("--report-only", action="store_true", help="write the report from the results, run nothing")
    ap.add_argument("--partial", nargs=2, metavar=("SCRATCH", "MODULE"), help="fold in the mutmut results so far "
                    "of a run of MODULE still going (or stopped) in the scratch copy SCRATCH (no constants pass)")
    ap.add_argument("--recheck", nargs="+", metavar="MODULE [PART]", help="run the survivors of MODULE's results "
                    "(those whose name holds a PART, if given) again against the checkout's current tests")
    a = ap.parse_args(argv)
    results = json.loads(a.results.read_text()) if a.results.is_file() else {}
    for other in a.merge:
        results.update(json.loads(other.read_text()))
    if a.recheck:
        m = a.recheck[0]
        mm = results[m]["mutmut"]
        parts = a.recheck[1:]
        names = [k for k, v in mm["status"].items() if v not in KILLED and k not in EQUIVALENT
                 and (not parts or any(p in k for p in parts))]
        with tempfile.TemporaryDirectory(prefix="clamp-mutation-") as tmp:
            again = recheck(ROOT, Path(tmp), m, MODULES[m], names, a.max_children)
        mm["status"].update(again)
        mm["rechecked"] = {**mm.get("rechecked", {}), **again}
        _save(a, results)
        return 0
    if a.partial:
        work, m = Path(a.partial[0]), a.partial[1]
        results[m] = {"module": m, "tests": MODULES[m], "mutmut": partial_mutmut(work, m),
                      "constants": {"status": {}, "diffs": {}}, "seconds": {}, "partial": True}
        _save(a, results)
        return 0
    if a.report_only:
        _save(a, results)
        return 0
    modules = [] if a.c_only else (a.module or list(MODULES))
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="clamp-mutation-") as tmp:
        work = scratch_copy(ROOT, Path(tmp))
        for m in modules:
            t0 = time.perf_counter()
            res = run_module(ROOT, work, m, MODULES[m], a.max_children)
            results[m] = res
            s = score({**res["mutmut"]["status"], **res["constants"]["status"]}, EQUIVALENT, IMPORT_TIME)
            print(f"{m}: {s['killed']}/{s['total'] - s['equivalent']} killed ({100 * s['score']:.0f} %), "
                  f"{len(s['survived'])} survived, {time.perf_counter() - t0:.0f} s", flush=True)
            _save(a, results)
        if not a.no_c and (a.c_only or not a.module):
            t0 = time.perf_counter()
            res = run_c(ROOT, work, C_TESTS, only=set(a.c_mutant or []))
            if a.c_mutant and C_KEY in results:
                rerun = set(res["status"])
                for part in ("status", "diffs", "seconds"):
                    kept = {k: v for k, v in results[C_KEY][part].items() if k not in rerun}
                    res[part] = {**kept, **res[part]}
                res["diffs"] = {k: v for k, v in res["diffs"].items() if res["status"][k] != "killed"}
            results[C_KEY] = res
            s = score(res["status"], EQUIVALENT)
            print(f"C model: {s['killed']}/{s['total'] - s['equivalent']} killed, {time.perf_counter() - t0:.0f} s")
            _save(a, results)
    print(f"total {time.perf_counter() - t_all:.0f} s; report in {a.out}")
    return 0


def _save(a, results: dict) -> None:
    a.results.parent.mkdir(parents=True, exist_ok=True)
    a.results.write_text(json.dumps(results, indent=1))
    header = ["# Mutation testing of the critical parts", "",
              "Written by `benchmarks/mutation/run.py` (see its docstring); do not edit "
              "the scores by hand. Score = killed / (mutants - equivalent); a timeout counts as killed."]
    notes = ROOT / "benchmarks" / "mutation" / "NOTES.md"
    if notes.is_file():
        header += ["", notes.read_text().strip()]
    a.out.write_text(markdown(results, EQUIVALENT, header, IMPORT_TIME))


if __name__ == "__main__":
    raise SystemExit(main())
