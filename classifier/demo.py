"""``clamp demo``: the main job.

Builds the FMU (if needed), runs the paper's rig protocol (base sine sweep 110-150 Hz at
1 Hz/s, 1 g and 2 g, up) through it with the calibrated clamp law at 1, 5 and 10 N m,
compares the resonances and peak transmissibilities with the paper's Tables 3-5, and
leaves pictures and a summary in the output folder.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np


def run_demo(out: Path) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from tqdm import tqdm

    from .fmu import ClampPipe, fmu_identity, fmu_path
    from .generate.protocol import SweepProtocol, run_sweep
    from .paper_data import rig_tables

    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    print("building / locating the ClampPipe FMU ...", flush=True)
    path = fmu_path(2)
    table = rig_tables()
    protocol = SweepProtocol()
    rows, curves = [], {}
    with ClampPipe(2, path) as fmu:
        for _, row in tqdm(list(table.iterrows()), desc="rig protocol", unit="sweep",
                           disable=not sys.stderr.isatty()):
            torque, level = float(row.torque_nm), float(row.level_g)
            curve, status, message = run_sweep(fmu, {"spring": 3, "torque": torque}, level, "up", protocol)
            if curve is None:
                rows.append(dict(torque_nm=torque, level_g=level, status=status, message=message))
                continue
            f, T = curve.peak()
            curves[(torque, level)] = curve
            rows.append(dict(torque_nm=torque, level_g=level, status=status,
                             frequency_hz=round(f, 2), paper_frequency_hz=float(row.frequency_hz),
                             transmissibility=round(T, 2), paper_transmissibility=float(row.transmissibility)))

    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    for ax, torque in zip(axes, (1.0, 5.0, 10.0)):
        for level, style in ((1.0, "-"), (2.0, "--")):
            c = curves.get((torque, level))
            if c is not None:
                ax.plot(c.frequency, c.transmissibility, style, label=f"{level:g} g (FMU)")
        paper = table[table.torque_nm == torque]
        ax.plot(paper.frequency_hz, paper.transmissibility, "ko", label="paper, Tables 3-5")
        ax.set_title(f"{torque:g} N m")
        ax.set_xlabel("frequency (Hz)")
        ax.set_xlim(120, 145)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("transmissibility (-)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(out / "transmissibility_per_torque.png", dpi=120)
    plt.close(fig)

    summary = {"fmu": fmu_identity(path), "protocol": protocol.__dict__, "rows": rows,
               "seconds": round(time.time() - t0, 1)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    lines = ["| torque (N m) | level | f FMU (Hz) | f paper | T FMU | T paper |", "|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] == "ok":
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['frequency_hz']:.2f} | "
                         f"{r['paper_frequency_hz']:.1f} | {r['transmissibility']:.2f} | {r['paper_transmissibility']:.2f} |")
        else:
            lines.append(f"| {r['torque_nm']:g} | {r['level_g']:g} g | {r['status']}: {r['message']} | | | |")
    text = "\n".join(lines)
    (out / "summary.md").write_text("# clamp demo\n\nRig protocol through the ClampPipe FMU (calibrated clamp law):\n\n"
                                    + text + "\n")
    print(text)
    print(f"pictures and summary in {out}/ ({summary['seconds']} s)")
    return 0
