"""Every figure of issue 24 item 1 (the protocol as one type), old tree against new: run this file once with
each tree first on the path and compare the two JSON files it writes (``--compare OLD NEW``).

    PYTHONPATH=/tmp/old python benchmarks/compare_protocol_trees.py --out /tmp/old.json
    PYTHONPATH=$PWD python benchmarks/compare_protocol_trees.py --out /tmp/new.json
    python benchmarks/compare_protocol_trees.py --compare /tmp/old.json /tmp/new.json

What it records, each as a SHA-256 of the exact float64 bytes (and a few numbers in clear): FMU sine sweeps and
stepped sines of five clamps (the law at 1, 5, 10 N m, a cubic clamp, the default identified one); the
columns of ``clamp generate --spec small``; the curves the rig readers make of every sample recording and
their protocol as measured (rate, band, level, g_n); ``clamp predict --json`` of the shipped model on the
sample recordings and on two FMU recordings in the model's protocol; the HB1 identification and the physics
torque of the sample up-sweeps; the protocol check's lines for each sample file.
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = ROOT / "datasets" / "rig_samples"
FILES = ("sweep_1g_up.csv", "sweep_2g_up.tdms", "sweep_2g_up.uff", "sweep_1g_down.mat", "sweep_1g_up_v73.mat",
         "protocol_1g_up.tdms", "protocol_2g_up.tdms", "curves.csv")


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return h.hexdigest()[:16]


def run_protocols():
    """(sweep protocol, stepped protocol) in whichever spelling the tree has."""
    try:
        from classifier.protocol import Protocol

        return (Protocol.sweep(110.0, 150.0, 1.0, 0.05, 9.8, 1e-7),
                Protocol.stepped(125.0, 145.0, step=0.5, dwell=0.3, g_n=9.8, tolerance=1e-7))
    except AttributeError:
        from classifier.fmu.rig_protocol import SteppedSineProtocol, SweepProtocol

        return (SweepProtocol(110.0, 150.0, 1.0, 0.05, 9.8, 1e-7),
                SteppedSineProtocol(125.0, 145.0, step=0.5, dwell=0.3, g_n=9.8, tolerance=1e-7))


def fmu_runs() -> dict:
    from classifier.fmu import ClampPipe
    from classifier.fmu.rig_protocol import run_stepped, run_sweep
    from classifier.fmu_enums import Spring
    from classifier.physics.clamp import ClampParameters

    sweep, stepped = run_protocols()
    clamps = {f"law {t} N m": {"spring": Spring.CLAMP_LAW, "torque": t} for t in (1.0, 5.0, 10.0)}
    clamps["identified"] = ClampParameters(0.162, 1.2e5, 5.0).fmu_parameters()
    out = {}
    with ClampPipe(2) as fmu:
        for name, clamp in clamps.items():
            for level, direction in ((1.0, "up"), (2.0, "down")):
                c, status, _ = run_sweep(fmu, clamp, level, direction, sweep)
                out[f"sweep {name} {level:g} g {direction}"] = [status, digest(c.frequency, c.transmissibility),
                                                                 list(c.peak())]
            c, status, _ = run_stepped(fmu, clamp, 1.0, "up", stepped)
            out[f"stepped {name}"] = [status, digest(c.frequency, c.transmissibility), list(c.peak())]
    return out


def generated(tmp: Path) -> dict:
    import pyarrow.parquet as pq

    out = tmp / "small.parquet"
    subprocess.run([sys.executable, "-m", "classifier.cli", "generate", "--spec", "small", "--out", str(out),
                    "--workers", "1"], check=True, capture_output=True)
    t = pq.read_table(out).to_pandas()
    cols = {}
    for name in sorted(t.columns):
        v = t[name]
        if v.dtype == object and len(v) and isinstance(v.iloc[0], (list, np.ndarray)):
            cols[name] = digest(np.concatenate([np.asarray(x, float) for x in v]))
        elif v.dtype.kind in "fiub":
            cols[name] = digest(v.to_numpy(dtype=float))
        else:
            cols[name] = hashlib.sha256("\n".join(map(str, v)).encode()).hexdigest()[:16]
    return cols


def curves_read() -> dict:
    from classifier.rig import load_curves

    out = {}
    for name in FILES:
        for i, c in enumerate(load_curves(SAMPLES / name)):
            p = c.protocol if hasattr(c, "protocol") and c.protocol is not None else None
            if p is not None:
                said = [p.kind, p.rate_hz_per_s, p.f_low, p.f_high, p.levels_g[0] if p.levels_g else None, p.g_n,
                        list(p.swept) if p.swept else None, p.dwell, p.step]
            else:
                q = (c.meta or {}).get("protocol", {})
                start, stop = q.get("f_start_hz"), q.get("f_stop_hz")
                said = [q.get("kind"), q.get("rate_hz_s"), q.get("f_low_hz"), q.get("f_high_hz"),
                        q.get("level_g_measured") or q.get("level_g"), q.get("g_n"),
                        sorted([start, stop]) if start is not None and stop is not None else None,
                        q.get("dwell_s"), q.get("step_hz")]
            out[f"{name}[{i}]"] = [c.level_g, c.direction, digest(c.frequency, c.transmissibility), said]
    return out


def checks() -> dict:
    from classifier.model.protocol_domain import check_protocol, protocol_warnings
    from classifier.rig import load_curves
    from classifier.resources import installed_model

    try:
        from classifier.model.protocol_domain import trained_protocol
    except ImportError:
        from classifier.protocol import Protocol

        trained_protocol = Protocol.from_model
    trained = trained_protocol(installed_model())
    out = {"trained": trained.describe()}
    for name in FILES:
        curves = load_curves(SAMPLES / name)
        out[name] = check_protocol(curves, trained) + protocol_warnings(curves, trained)
    return out


def predictions(tmp: Path) -> dict:
    from classifier.fmu import ClampPipe
    from classifier.fmu_enums import Spring
    from classifier.rig import synthesize_recording, write_csv

    paths = []
    with ClampPipe(2) as fmu:
        for level in (1.0, 2.0):
            rec = synthesize_recording({"spring": Spring.CLAMP_LAW, "torque": 4.0}, level, "up", sample_rate=2000.0,
                                       f_low=110.0, f_high=150.0, rate=1.0, noise=0.002, seed=int(level), fmu=fmu)
            paths.append(tmp / f"fmu_{level:g}g.csv")
            write_csv(rec, paths[-1])
    out = {}
    runs = {"fmu recordings": [str(p) for p in paths],
            "samples up": [str(SAMPLES / "sweep_1g_up.csv"), str(SAMPLES / "sweep_2g_up.tdms")],
            "sample curve table": [str(SAMPLES / "curves.csv")]}
    for name, files in runs.items():
        r = subprocess.run([sys.executable, "-m", "classifier.cli", "predict", "--json", *files],
                           capture_output=True, text=True)
        out[name] = [r.returncode, _without_times(r.stdout), r.stderr.strip().splitlines()[-1:] if r.stderr else []]
    return out


def _without_times(text: str):
    try:
        data = json.loads(text)
    except ValueError:
        return text

    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ("seconds", "elapsed_s", "timings")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    return strip(data)


def identification() -> dict:
    from classifier.identify import identify_files
    from classifier.identify.torque import physics_torque

    files = [SAMPLES / "sweep_1g_up.csv", SAMPLES / "sweep_2g_up.tdms"]
    ident, curves = identify_files(files, method="hb1")
    with contextlib.redirect_stderr(io.StringIO()):
        t = physics_torque(list(curves), identification=ident)
    return {"theta": [ident.estimates[n].value for n in ("f_n", "zeta", "alpha", "F_c")],
            "sigma": [ident.estimates[n].sigma for n in ("f_n", "zeta", "alpha", "F_c")],
            "fmu_rms": ident.fmu_rms_relative, "curves": ident.curves,
            "torque": [t.torque, list(t.interval), t.probabilities, t.law_misfit["statistic"]],
            "sweeps": t.sweeps}


def record(out: Path) -> None:
    import classifier

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        data = {"package": classifier.__file__, "fmu": fmu_runs(), "curves": curves_read(), "checks": checks(),
                "identification": identification(), "predict": predictions(tmp), "generate": generated(tmp)}
    out.write_text(json.dumps(data, indent=1, sort_keys=True, default=str))


def compare(a: Path, b: Path) -> int:
    old, new = json.loads(a.read_text()), json.loads(b.read_text())
    differ = 0
    for part in sorted(set(old) | set(new)):
        if part == "package":
            continue
        o, n = old.get(part), new.get(part)
        keys = sorted(set(o or {}) | set(n or {}))
        bad = [k for k in keys if (o or {}).get(k) != (n or {}).get(k)]
        print(f"{part}: {len(keys) - len(bad)} of {len(keys)} identical")
        for k in bad:
            differ += 1
            print(f"  DIFFERS {k}:\n    old {json.dumps((o or {}).get(k))[:600]}\n    new {json.dumps((n or {}).get(k))[:600]}")
    return 1 if differ else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--compare", nargs=2, type=Path)
    a = ap.parse_args(argv)
    if a.compare:
        return compare(*a.compare)
    record(a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
