"""Benchmark of the dataset generator (issue 4). Run: ``python benchmarks/bench_generator.py``.

Prints, for the same spec (default: ``datasets/specs/default.toml`` cut to ``--samples`` samples):
1. samples/s of ``clamp generate`` at 1 and 2 workers, and the scaling ratio;
2. the time the full spec (its own sample count) would take at 2 workers;
3. a naive baseline generator on the same samples (the way a researcher would script it: scipy
   ``solve_ivp`` per stepped-sine point on the spec's grid, state carried, dwell = the time the sweep
   spends per grid point, fundamental by least squares over the last period), as a ratio.
Also the load average: the machine may be shared, and then every figure is a lower bound.

Options: --spec FILE, --samples N (default 40), --baseline-samples N (default 1), --skip-baseline.
"""
from __future__ import annotations

import argparse
import os
import re
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from classifier.generate.run import generate  # noqa: E402
from classifier.generate.sampling import draw_assembly  # noqa: E402
from classifier.generate.spec import load_spec  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def cut_spec(path: Path, samples: int, folder: Path) -> Path:
    """A copy of the spec with ``samples`` samples (everything else, seed included, unchanged)."""
    text = re.sub(r"(?m)^samples\s*=\s*\d+", f"samples = {samples}", path.read_text(), count=1)
    out = folder / f"{path.stem}-{samples}.toml"
    out.write_text(text)
    return out


def time_generator(spec: Path, workers: int, folder: Path) -> tuple[float, float]:
    """Wall seconds of one ``generate`` run (pool start-up included), and CPU seconds of this process
    and its workers."""
    out = folder / f"bench-{workers}.parquet"

    def cpu_now():
        return time.process_time() + resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime + \
            resource.getrusage(resource.RUSAGE_CHILDREN).ru_stime

    t, cpu = time.perf_counter(), cpu_now()
    generate(spec, out, workers=workers, progress=False)
    seconds, cpu = time.perf_counter() - t, cpu_now() - cpu
    out.unlink()
    return seconds, cpu


def naive_curve(p: dict, level_g: float, g_n: float, freqs: np.ndarray, dwell: float) -> np.ndarray:
    """The baseline: one solve_ivp per stepped-sine point, the state carried between points."""
    m, k, c, b, Fc, ve = p["m"], p["k"], p["c"], p["b"], p["F_c"], p["v_eps"]
    A = level_g * g_n
    y, T = np.zeros(2), []
    for f in freqs:
        w = 2 * np.pi * f
        n = max(2, int(np.ceil(dwell * f)))

        def rhs(t, s):
            x, v = s
            return [v, -A * np.sin(w * t) - (c * v + k * x + b * x ** 3 + Fc * np.tanh(v / ve)) / m]

        t_eval = np.linspace((n - 1) / f, n / f, 65)        # the last period, its end included
        sol = solve_ivp(rhs, (0.0, n / f), y, rtol=1e-6, atol=1e-10, t_eval=t_eval)
        x, v = sol.y[:, :-1]
        a = -(c * v + k * x + b * x ** 3 + Fc * np.tanh(v / ve)) / m
        M = np.column_stack([np.cos(w * t_eval[:-1]), np.sin(w * t_eval[:-1])])
        T.append(np.hypot(*np.linalg.lstsq(M, a, rcond=None)[0]) / A)
        y = sol.y[:, -1]
    return np.array(T)


def time_baseline(spec_path: Path, samples: int) -> float:
    """Wall seconds per sample of the naive baseline (one process)."""
    spec = load_spec(spec_path)
    proto = spec.protocol
    step = float(spec.grid[1] - spec.grid[0])
    dwell = step / proto.rate_hz_per_s if proto.kind == "sweep" else proto.dwell
    t = time.perf_counter()
    for i in range(samples):
        a, _ = draw_assembly(spec, i)
        for level in spec.excitation.levels_g:
            for direction in proto.directions:
                freqs = spec.grid if direction == "up" else spec.grid[::-1]
                naive_curve(a.fmu_parameters(), level, spec.excitation.g_n, freqs, dwell)
    return (time.perf_counter() - t) / samples


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", default=str(REPO / "datasets" / "specs" / "default.toml"))
    ap.add_argument("--samples", type=int, default=40)
    ap.add_argument("--baseline-samples", type=int, default=1)
    ap.add_argument("--skip-baseline", action="store_true")
    args = ap.parse_args(argv)
    full = load_spec(args.spec)
    print(f"spec {args.spec}: {full.samples} samples, levels {full.excitation.levels_g} g, "
          f"{full.protocol.kind} {full.protocol.swept[0]:g}-{full.protocol.swept[1]:g} Hz, tolerance {full.protocol.tolerance:g}")
    print(f"cores {os.cpu_count()}, load average before {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        spec = cut_spec(Path(args.spec), args.samples, folder)
        generate(cut_spec(Path(args.spec), 2, folder), folder / "warm.parquet", workers=1, progress=False)
        rate, cpu = {}, {}
        for workers in (1, 2):
            wall, cpu[workers] = time_generator(spec, workers, folder)
            rate[workers] = args.samples / wall
            print(f"generator, {workers} worker{'s' if workers > 1 else ''}: {rate[workers]:.2f} samples/s "
                  f"({args.samples} samples; CPU {cpu[workers] / args.samples * 1e3:.0f} ms per sample, "
                  f"all processes)")
        # CPU time does not depend on what else runs on the machine: with idle cores, wall = CPU / workers
        print(f"CPU-bound estimate on idle cores: 1 -> 2 workers {2 * cpu[1] / cpu[2]:.2f}x; "
              f"full spec at 2 workers {full.samples * cpu[2] / args.samples / 2 / 60:.1f} min")
        print(f"scaling 1 -> 2 workers: {rate[2] / rate[1]:.2f}x (target >= 1.8x)")
        eta = full.samples / rate[2]
        print(f"full spec ({full.samples} samples) at 2 workers: {eta / 60:.1f} min (target < 5 min)")
        if not args.skip_baseline:
            per = time_baseline(spec, args.baseline_samples)
            print(f"naive baseline (solve_ivp per stepped-sine point, 1 process): {1 / per:.4f} samples/s "
                  f"({per:.1f} s per sample, {args.baseline_samples} sample(s))")
            print(f"generator / baseline: {rate[2] * per:.0f}x at 2 workers, {rate[1] * per:.0f}x per core "
                  f"(target >= 100x)")
    print(f"load average after {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
