"""A longer fuzzing run of the rig readers and the model and baseline loaders (issue 26).

    python benchmarks/fuzz_long.py --minutes 10 [--seed 1] [--save]

Random cases of :mod:`tests.hostile.fuzzing` (mutations of the files in ``datasets/rig_samples/`` and the
shipped model and baseline) until the time is up; prints the cases run, the outcomes per seed file (ok =
a correct answer, refused = one ClampError line, crash = anything else), the peak resident memory and the
slowest case; with ``--save`` each new crash is kept in ``tests/hostile/corpus/`` for the regression test.
Exit status 1 when a crash was found.
"""
from __future__ import annotations

import argparse
import collections
import random
import resource
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.hostile import fuzzing as fz  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--save", action="store_true", help="keep new crashes in tests/hostile/corpus/")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    rng = random.Random(args.seed)
    workdir = Path(tempfile.mkdtemp(prefix="clamp-fuzz-"))
    counts = collections.defaultdict(collections.Counter)
    crashes: dict[str, str] = {}
    slowest = (0.0, "")
    start = time.perf_counter()
    end = start + 60 * args.minutes
    n = 0
    while time.perf_counter() < end:
        seed = rng.choice(fz.seeds())
        blob, what = fz.make_case(rng, seed)
        t = time.perf_counter()
        outcome, detail = fz.run_bytes(blob, "case" + seed.suffix, fz.kind_of(seed), workdir)
        took = time.perf_counter() - t
        slowest = max(slowest, (took, what))
        counts[seed.name][outcome] += 1
        n += 1
        if outcome == "crash":
            key = detail.strip().splitlines()[-1][:160]
            if key not in crashes:
                crashes[key] = what
                if args.save:
                    fz.save_crash(blob, seed, detail)
    elapsed = time.perf_counter() - start
    print(f"fuzz_long: {n} cases in {elapsed:.0f} s (seed {args.seed}), {n / elapsed:.1f} cases/s")
    for name in sorted(counts):
        c = counts[name]
        print(f"  {name:28s} {sum(c.values()):6d} cases: ok {c['ok']:5d}  refused {c['refused']:5d}  "
              f"crash {c['crash']:3d}")
    print(f"  peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB; slowest case "
          f"{slowest[0]:.2f} s ({slowest[1]})")
    print(f"  distinct crashes: {len(crashes)}")
    for key, what in crashes.items():
        print(f"    {what}: {key}")
    return 1 if crashes else 0


if __name__ == "__main__":
    raise SystemExit(main())
