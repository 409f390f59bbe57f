"""A longer fuzzing run of the rig readers and the model and baseline loaders (issue 26).

    python benchmarks/fuzz_long.py --minutes 10 [--seed 1] [--save]

Random cases of :mod:`tests.hostile.fuzzing` (mutations of the files in ``datasets/rig_samples/`` and the
shipped model and baseline) until the time is up, run by a worker process so that a case that kills its
process (a segmentation fault in a reader's C code) is counted as a crash, not the end of the run: the worker
is restarted with the next seed. Prints the cases run, the outcomes per seed file (ok = a correct answer,
refused = one ClampError line, crash = anything else, fatal = the process died), the worker's peak resident
memory and the slowest case; with ``--save`` each new crash is kept in ``tests/hostile/corpus/`` for the
regression test. Exit status 1 when a crash was found.
"""
from __future__ import annotations

import argparse
import collections
import json
import random
import resource
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.hostile import fuzzing as fz  # noqa: E402


def worker(seed: int, workdir: Path) -> None:
    """Run cases forever; before each, its bytes go to ``workdir/current`` (what a fatal crash leaves)."""
    warnings.simplefilter("ignore")
    import logging
    logging.disable(logging.CRITICAL)
    rng = random.Random(seed)
    while True:
        source = rng.choice(fz.seeds())
        blob, what = fz.make_case(rng, source)
        (workdir / "current").write_bytes(blob)
        (workdir / "current.json").write_text(json.dumps({"seed": source.name, "what": what}))
        t = time.perf_counter()
        outcome, detail = fz.run_bytes(blob, "case" + source.suffix, fz.kind_of(source), workdir)
        took = time.perf_counter() - t
        key = detail.strip().splitlines()[-1][:160] if outcome == "crash" else ""
        if outcome == "crash":
            (workdir / "crash").write_bytes(blob)
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(json.dumps({"seed": source.name, "outcome": outcome, "what": what, "key": key, "s": took,
                          "rss": rss}), flush=True)


def _record(line: dict, workdir: Path, state: dict, save: bool) -> None:
    state["counts"][line["seed"]][line["outcome"]] += 1
    state["n"] += 1
    state["slowest"] = max(state["slowest"], (line["s"], line["what"]))
    state["rss"] = max(state["rss"], line["rss"])
    if line["outcome"] == "crash" and line["key"] not in state["crashes"]:
        state["crashes"][line["key"]] = line["what"]
        if save:
            source = next(p for p in fz.seeds() if p.name == line["seed"])
            fz.save_crash((workdir / "crash").read_bytes(), source, line["key"])


def _fatal(workdir: Path, state: dict, save: bool, status: int) -> None:
    case = json.loads((workdir / "current.json").read_text())
    key = f"the worker died (status {status})"
    state["counts"][case["seed"]]["fatal"] += 1
    state["n"] += 1
    state["crashes"].setdefault(f"{key}: {case['what']}", case["what"])
    if save:
        source = next(p for p in fz.seeds() if p.name == case["seed"])
        fz.save_crash((workdir / "current").read_bytes(), source, key)


def run(minutes: float, seed: int, save: bool) -> dict:
    workdir = Path(tempfile.mkdtemp(prefix="clamp-fuzz-"))
    state = {"counts": collections.defaultdict(collections.Counter), "crashes": {}, "n": 0,
             "slowest": (0.0, ""), "rss": 0.0, "restarts": 0}
    end = time.monotonic() + 60 * minutes
    while time.monotonic() < end:
        proc = subprocess.Popen([sys.executable, __file__, "--worker", "--seed", str(seed + 1000 * state["restarts"]),
                                 "--workdir", str(workdir)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                text=True, cwd=ROOT)
        try:
            for text in proc.stdout:
                _record(json.loads(text), workdir, state, save)
                if time.monotonic() >= end:
                    break
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            elif time.monotonic() < end:
                _fatal(workdir, state, save, proc.returncode)
                state["restarts"] += 1
    return state


def report(state: dict, seconds: float, seed: int) -> None:
    n = state["n"]
    print(f"fuzz_long: {n} cases in {seconds:.0f} s (seed {seed}), {n / seconds:.1f} cases/s, "
          f"{state['restarts']} worker restart(s)")
    for name in sorted(state["counts"]):
        c = state["counts"][name]
        print(f"  {name:28s} {sum(c.values()):6d} cases: ok {c['ok']:5d}  refused {c['refused']:5d}  "
              f"crash {c['crash']:3d}  fatal {c['fatal']:3d}")
    print(f"  worker peak RSS {state['rss']:.0f} MiB; slowest case {state['slowest'][0]:.2f} s "
          f"({state['slowest'][1]})")
    print(f"  distinct crashes: {len(state['crashes'])}")
    for key, what in state["crashes"].items():
        print(f"    {what}: {key}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--save", action="store_true", help="keep new crashes in tests/hostile/corpus/")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--workdir", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        worker(args.seed, args.workdir)
        return 0
    start = time.monotonic()
    state = run(args.minutes, args.seed, args.save)
    report(state, time.monotonic() - start, args.seed)
    return 1 if state["crashes"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
