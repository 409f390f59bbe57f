"""Start-up and end-to-end times of the command line (issue 16). Run: ``python benchmarks/bench_startup.py``.

Every timing is the median of ``--repeat`` fresh processes and is printed with its ratio to the baseline
measured in the same run: a Python that does nothing (``python -c pass``); beside the wall time, the CPU time
of the process (user + system; it varies less than the wall time on a shared machine). Measured:

- ``clamp --help`` and ``clamp simulate --help`` (the parser only: every command module imports its heavy
  modules inside its command);
- ``clamp predict`` on the two protocol recordings of ``datasets/rig_samples`` (1 g and 2 g TDMS) with the
  shipped model, end to end, ``--no-physics``: through the model file's numpy part (the default), and
  through skops/scikit-learn (the same model file without its numpy part, as a format-2 file is read), in
  the same run for the ratio; with ``--physics`` also with the clamp law's FMU fit;
- the model's load alone in a fresh process: ``load_predictor`` (numpy part) against ``load_model`` (skops);
- the imports that remain on the prediction path, each alone in a fresh process (minus the baseline): what
  a lighter path would still have to shed;
- with ``--physics``, in this process: the identification behind the physics torque of the two protocol
  recordings (:func:`classifier.identify.identification.identify`) and the whole physics torque, each the
  median of ``--repeat`` runs, with their ratio to one FMU evaluation (both curves' sweeps once) measured
  here too: the identification's cost in FMU evaluations, which a loaded machine does not change.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = ROOT / "datasets" / "rig_samples"
SHIPPED = ROOT / "classifier" / "shipped" / "default.clamp-model"
PY = sys.executable
#: modules imported alone (fresh process each): the prediction path's remaining imports, and what it sheds.
IMPORTS = ("numpy", "scipy.fft", "scipy.ndimage", "scipy.optimize", "scipy.signal", "pandas",
           "classifier.features", "classifier.rig", "sklearn.linear_model", "skops.io")


def timed(argv, repeat: int, env=None) -> tuple[float, float]:
    """Median wall time and median CPU time (user + system), s, of ``repeat`` runs of ``argv`` in fresh
    processes (output discarded)."""
    walls, cpus = [], []
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        proc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=ROOT)
        walls.append(time.perf_counter() - t)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        if proc.returncode != 0:
            raise SystemExit(f"{' '.join(map(str, argv))} failed: {proc.stderr.decode()[-500:]}")
    return statistics.median(walls), statistics.median(cpus)


def without_numpy_part(src: Path, dst: Path) -> Path:
    """A copy of model file ``src`` without its numpy part (predicted through skops, as a format-2 file)."""
    with zipfile.ZipFile(src) as z:
        manifest = json.loads(z.read("manifest.json"))
        payload = z.read("payload.skops")
    manifest.pop("numpy_sha256", None)
    with zipfile.ZipFile(dst, "w") as z:
        z.writestr("manifest.json", json.dumps(manifest))
        z.writestr("payload.skops", payload)
    return dst


def load_cmd(fn: str, path: Path) -> list[str]:
    return [PY, "-c", f"from classifier.model.persistence import {fn}; {fn}({str(path)!r})"]


def timings(repeat: int, physics: bool, skops_model: Path, env) -> list[tuple[str, tuple[float, float]]]:
    files = [str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")]   # the model's protocol
    clamp = [PY, "-m", "classifier.cli"]
    predict = clamp + ["predict", *files, "--no-physics"]
    timed(predict, 1, env)                                              # warm the disk cache
    rows = [("python -c pass (baseline)", timed([PY, "-c", "pass"], repeat, env)),
            ("clamp --help", timed(clamp + ["--help"], repeat, env)),
            ("clamp simulate --help", timed(clamp + ["simulate", "--help"], repeat, env)),
            ("clamp predict, 2 files, --no-physics (numpy)", timed(predict, repeat, env)),
            ("  same through skops/scikit-learn", timed(predict + ["--model", str(skops_model)], repeat, env))]
    if physics:
        rows.append(("clamp predict, 2 files, physics fit (numpy)", timed(predict[:-1], max(1, repeat // 2), env)))
    rows.append(("load_predictor(shipped) (numpy part)", timed(load_cmd("load_predictor", SHIPPED), repeat, env)))
    rows.append(("load_model(shipped) (skops)", timed(load_cmd("load_model", SHIPPED), repeat, env)))
    return rows


def _median_times(fn, repeat: int) -> tuple[float, float]:
    """Median wall and CPU (this process) seconds of ``repeat`` calls of ``fn``."""
    walls, cpus = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus)


def physics_in_process(repeat: int) -> list[tuple[str, tuple[float, float]]]:
    """The physics torque's parts on the two protocol recordings, in this process (FMU loaded once)."""
    sys.path.insert(0, str(ROOT))
    from classifier.identify.fmu_sweep import FmuSweeper
    from classifier.identify.identification import check_curves, identify
    from classifier.identify.torque import physics_torque, law_model
    from classifier.rig.dispatch import load_curves

    curves = [c for name in ("protocol_1g_up.tdms", "protocol_2g_up.tdms") for c in load_curves(SAMPLES / name)]
    trimmed = check_curves(curves)
    with FmuSweeper() as sim:
        sim.transmissibility(law_model(3.0), trimmed)
        one = _median_times(lambda: sim.transmissibility(law_model(3.0), trimmed), repeat)
    ident = identify(curves)
    print(f"identification: {ident.fmu.message}")
    return [("one FMU evaluation (2 sweeps, 40 s each) (baseline)", one),
            ("identify (HB1 start, FMU Gauss-Newton)", _median_times(lambda: identify(curves), repeat)),
            ("physics_torque (identify, posterior, law curves)", _median_times(lambda: physics_torque(curves), repeat))]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=5, help="fresh processes per timing (median; default 5)")
    p.add_argument("--physics", action="store_true", help="also time clamp predict with the physics torque fit")
    a = p.parse_args(argv)
    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as tmp:
        rows = timings(a.repeat, a.physics, without_numpy_part(SHIPPED, Path(tmp) / "skops.clamp-model"), env)
    base, base_cpu = rows[0][1]
    print(f"{'what':48s} {'wall s':>8s} {'x baseline':>11s} {'CPU s':>7s} {'x baseline':>11s}")
    for name, (t, c) in rows:
        print(f"{name:48s} {t:8.3f} {t / base:11.1f} {c:7.3f} {c / base_cpu:11.1f}")
    if a.physics:
        rows = physics_in_process(a.repeat)
        base, base_cpu = rows[0][1]
        print(f"\nthe physics torque in this process, two protocol recordings ({'x one FMU evaluation'}):")
        for name, (t, c) in rows:
            print(f"  {name:46s} {t:8.3f} {t / base:11.1f} {c:7.3f} {c / base_cpu:11.1f}")
    print("\nimports alone (fresh process, minus the baseline):")
    for mod in IMPORTS:
        t, c = timed([PY, "-c", f"import {mod}"], a.repeat, env)
        print(f"  {mod:46s} {t - base:8.3f} {(t - base) / base:11.1f} {c - base_cpu:7.3f} "
              f"{(c - base_cpu) / base_cpu:11.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
