"""Benchmark of the rig processing (issue 6). Run: ``python benchmarks/bench_rig.py [--fmu]``.

Start-up (not timed): two 40 s sine sweeps 110 -> 150 Hz at 1 Hz/s, 10 kHz, at 1 g and 2 g, base and
response with 0.005 g of noise, written as TDMS and CSV. Source: a linear SDOF (f_n 135 Hz, zeta 0.02) by
default, the ClampPipe FMU (calibrated clamp, 5 N m) with ``--fmu`` (about 4 s per recording to make).

Timed, per stage and in all for both recordings: read (TDMS; CSV on its own line), track (band + analytic
phase), fit (window least squares, frequency refinement, curve). Baseline for the ratio: the obvious way, a
``scipy.optimize.curve_fit`` of ``A sin(2 pi f t + phi) + d`` with ``f`` free per window and channel, over
the same windows (initial values from the window's FFT peak); its peak is printed to show it measures the same.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from classifier.curves import peak_of  # noqa: E402
from classifier.rig import add_sensor_effects, read_recording, sweep_to_curve, write_csv, write_tdms  # noqa: E402
from classifier.rig.recording import Recording  # noqa: E402
from classifier.rig.sdof import chirp_recording  # noqa: E402

DURATION, FS = 40.0, 10000.0


def make(level_g: float, use_fmu: bool) -> Recording:
    if use_fmu:
        from classifier.rig import synthesize_recording

        return synthesize_recording({"spring": 3, "torque": 5.0}, level_g, sample_rate=FS, noise=0.005, seed=int(level_g))
    rec = chirp_recording(135.0, 0.02, level_g, 110.0, 150.0, 1.0, FS)
    rec.base, rec.response = add_sensor_effects(rec.base, rec.response, noise=0.005, seed=int(level_g))
    return rec


def naive(rec: Recording, window: int, hop: int) -> tuple[float, float]:
    """Per-window curve_fit of both channels; returns the curve's peak."""
    t = rec.time
    model = lambda x, a, f, ph, d: a * np.sin(2 * np.pi * f * x + ph) + d  # noqa: E731
    f_out, T_out = [], []
    for s in range(window, rec.n - 2 * window, hop):
        sl = slice(s, s + window)
        tt = t[sl] - t[sl][0]
        amps = []
        for y in (rec.base[sl], rec.response[sl]):
            spec = np.abs(np.fft.rfft(y - y.mean(), 8 * window))
            f0 = np.argmax(spec) * FS / (8 * window)
            p, _ = curve_fit(model, tt, y, p0=[np.ptp(y) / 2, f0, 0.0, y.mean()])
            amps.append((abs(p[0]), p[1]))
        f_out.append(amps[0][1])
        T_out.append(amps[1][0] / amps[0][0])
    return peak_of(np.array(f_out), np.array(T_out))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", action="store_true", help="make the recordings with the FMU instead of an SDOF")
    ap.add_argument("--repeat", type=int, default=3, help="timed repetitions (best is reported)")
    ap.add_argument("--model", help="a model file: also time features + model load + predict (the rest of"
                                    " clamp predict; default: the shipped model if there is one)")
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="bench_rig_"))
    recs = [make(level, args.fmu) for level in (1.0, 2.0)]
    paths = []
    for i, rec in enumerate(recs):
        write_tdms(rec, tmp / f"sweep_{i}.tdms")
        write_csv(rec, tmp / f"sweep_{i}.csv")
        paths.append(tmp / f"sweep_{i}")
    sweep_to_curve(read_recording(f"{paths[0]}.tdms"))          # warm-up: imports, FFT plans
    best = None
    for _ in range(args.repeat):
        stages = {"read": 0.0, "track": 0.0, "fit": 0.0}
        curves = []
        for p in paths:
            t0 = time.perf_counter()
            rec = read_recording(f"{p}.tdms")
            stages["read"] += time.perf_counter() - t0
            tm = {}
            curves.append(sweep_to_curve(rec, timings=tm))
            stages["track"] += tm["track"]
            stages["fit"] += tm["fit"]
        if best is None or sum(stages.values()) < sum(best.values()):
            best = stages
    t0 = time.perf_counter()
    for p in paths:
        read_recording(f"{p}.csv")
    t_csv = time.perf_counter() - t0
    total = sum(best.values())
    src = "ClampPipe FMU" if args.fmu else "linear SDOF"
    print(f"rig processing: 2 recordings x {DURATION:g} s at {FS / 1e3:g} kHz ({src}), best of {args.repeat}")
    for k, v in best.items():
        print(f"  {k:<6} {v * 1e3:8.1f} ms   ({v / 2 * 1e3:.1f} ms per recording)")
    print(f"  total  {total * 1e3:8.1f} ms   (target < 1000 ms)")
    print(f"  read CSV instead of TDMS: {t_csv * 1e3:.1f} ms for both")
    model_path = args.model
    if model_path is None:
        from classifier.default_model import default_model_path

        shipped = default_model_path(build=False)
        model_path = str(shipped) if shipped.is_file() else None
    if model_path:
        from classifier.features import compute_features
        from classifier.model.persistence import load_model

        t0 = time.perf_counter()
        features = compute_features(curves)
        t_feat = time.perf_counter() - t0
        t0 = time.perf_counter()
        model = load_model(model_path)
        t_load = time.perf_counter() - t0
        from threadpoolctl import threadpool_limits

        t0 = time.perf_counter()
        with threadpool_limits(1):      # as clamp predict does
            pred = model.predict(features)
        t_pred = time.perf_counter() - t0
        print(f"  features {t_feat * 1e3:6.1f} ms, model load {t_load * 1e3:6.1f} ms, predict {t_pred * 1e3:6.1f} ms"
              f" -> severity {' or '.join(pred.severity_set)}, torque {pred.torque_nm:.2f} N m")
        print(f"  after start-up (model loaded): {(total + t_feat + t_pred) * 1e3:.1f} ms (target < 1000 ms);"
              f" with the model load {(total + t_feat + t_load + t_pred) * 1e3:.1f} ms")
    for c in curves:
        f, T = c.peak()
        print(f"  {c.level_g:g} g: peak {f:.3f} Hz, T {T:.3f}, {c.frequency.size} points, window {c.meta['window_s'] * 1e3:.1f} ms")
    window = int(round(curves[0].meta["window_s"] * FS))
    hop = int(round(curves[0].meta["hop_s"] * FS))
    t0 = time.perf_counter()
    fb, Tb = naive(recs[0], window, hop)
    t_naive = time.perf_counter() - t0
    t_ours = best["track"] / 2 + best["fit"] / 2
    print(f"baseline (curve_fit per window and channel, one recording): {t_naive * 1e3:.0f} ms, "
          f"peak {fb:.3f} Hz, T {Tb:.3f}")
    print(f"  track + fit vs baseline: {t_ours * 1e3:.1f} ms vs {t_naive * 1e3:.0f} ms = {t_naive / t_ours:.0f}x faster")
    for f in tmp.iterdir():
        os.remove(f)
    tmp.rmdir()
    return 0


if __name__ == "__main__":
    sys.exit(main())
