"""Start-up and end-to-end times of the command line (issue 16). Run: ``python benchmarks/bench_startup.py``.

Every timing is the median of ``--repeat`` fresh processes and is printed with its ratio to the baseline
measured in the same run: a Python that does nothing (``python -c pass``). Measured:

- ``clamp --help`` (the parser only: every command module imports its heavy modules inside its command);
- ``clamp predict`` on the two protocol recordings of ``datasets/rig_samples`` (1 g and 2 g TDMS) with the
  default model, end to end, with ``--no-physics`` and (``--physics``) with the clamp law's FMU fit;
- the default model file's load (``load_model``) in a fresh process, and where it goes: importing skops
  (which imports all of scikit-learn to list its trusted estimators), the one-pass audited load, and the
  former two-pass check (``get_untrusted_types`` then ``loads``) measured in the same process for the ratio.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = ROOT / "datasets" / "rig_samples"
PY = sys.executable


def wall(argv, repeat: int, env=None) -> float:
    """Median wall time (s) of ``repeat`` runs of ``argv`` in fresh processes (output discarded)."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        proc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=ROOT)
        times.append(time.perf_counter() - t)
        if proc.returncode != 0:
            raise SystemExit(f"{' '.join(map(str, argv))} failed: {proc.stderr.decode()[-500:]}")
    return statistics.median(times)


LOAD_BREAKDOWN = r"""
import time, json
t0 = time.perf_counter()
import skops.io as sio
t1 = time.perf_counter()
from classifier.default_model import SHIPPED
from classifier.model.persistence import TRUSTED_TYPES, _open, load_model
t2 = time.perf_counter()
load_model(SHIPPED)
t3 = time.perf_counter()
_, blob = _open(SHIPPED)
t4 = time.perf_counter()
untrusted = sio.get_untrusted_types(data=blob)                 # the former check: a first walk of the tree
assert not set(untrusted) - set(TRUSTED_TYPES)
sio.loads(blob, trusted=sorted(untrusted))                      # ... and a second one to load
t5 = time.perf_counter()
sio.loads(blob, trusted=list(TRUSTED_TYPES))                    # now: one audited walk
t6 = time.perf_counter()
print(json.dumps({"import_skops": t1 - t0, "import_package": t2 - t1, "first_load": t3 - t2,
                  "two_pass": t5 - t4, "one_pass": t6 - t5, "payload_mb": len(blob) / 1e6}))
"""


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=5, help="fresh processes per timing (median; default 5)")
    p.add_argument("--physics", action="store_true", help="also time clamp predict with the physics torque fit")
    a = p.parse_args(argv)
    env = dict(os.environ)
    files = [str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")]  # the model's own protocol
    clamp = [PY, "-m", "classifier.cli"]
    wall(clamp + ["predict", *files, "--no-physics"], 1, env)          # warm the disk cache, build the FMU

    base = wall([PY, "-c", "pass"], a.repeat, env)
    rows = [("python -c pass (baseline)", base)]
    rows.append(("clamp --help", wall(clamp + ["--help"], a.repeat, env)))
    rows.append(("clamp simulate --help", wall(clamp + ["simulate", "--help"], a.repeat, env)))
    rows.append(("clamp predict (2 files, --no-physics)", wall(clamp + ["predict", *files, "--no-physics"], a.repeat, env)))
    if a.physics:
        rows.append(("clamp predict (2 files, physics fit)", wall(clamp + ["predict", *files], max(1, a.repeat // 2), env)))
    rows.append(("python -c 'load_model(default)'",
                 wall([PY, "-c", "from classifier.default_model import SHIPPED; "
                       "from classifier.model.persistence import load_model; load_model(SHIPPED)"], a.repeat, env)))
    print(f"{'what':44s} {'median s':>9s} {'x baseline':>11s}")
    for name, t in rows:
        print(f"{name:44s} {t:9.3f} {t / base:11.1f}")

    import json

    out = subprocess.run([PY, "-c", LOAD_BREAKDOWN], capture_output=True, text=True, cwd=ROOT, env=env, check=True)
    b = json.loads(out.stdout)
    print(f"\nmodel load, one fresh process ({b['payload_mb']:.1f} MB payload):")
    print(f"  import skops.io (imports all of scikit-learn)  {b['import_skops']:.3f} s")
    print(f"  import the package's model modules             {b['import_package']:.3f} s")
    print(f"  load_model (checks + one audited load)         {b['first_load']:.3f} s")
    print(f"  payload: former two passes {b['two_pass']:.3f} s, one pass {b['one_pass']:.3f} s "
          f"({b['two_pass'] / b['one_pass']:.2f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
