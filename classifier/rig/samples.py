"""The example files of ``datasets/rig_samples/``: short FMU sweeps in every format, and one clamp measured
with the rig protocol the shipped model was trained for.

Run ``python -m classifier.rig.samples [OUT_DIR]`` to (re)make them (a few seconds; needs the FMU).

* Format examples: each is a 2 s sweep at 5 kHz through the resonance of the calibrated clamp law at 5 N m
  (2 Hz/s, faster than the rig's 1 Hz/s so that 2 s cross the peak), with 0.002 g of sensor noise and small
  DC offsets, so a reader and the sweep processing can be tried in a second. They are examples of the
  layouts, not of the protocol: ``clamp predict`` refuses them with the shipped model (other rate, band).
* ``protocol_1g_up.tdms``, ``protocol_2g_up.tdms``: the paper's protocol (110-150 Hz up-sweep at 1 Hz/s, 1 g
  and 2 g) at 2 kHz, the same clamp: what ``clamp predict`` answers with the shipped model.

None of them is a rig measurement.

Example
-------
>>> paths = write_samples("/tmp/rig_samples")                                   # doctest: +SKIP
>>> sorted(p.name for p in paths)[:2]                                           # doctest: +SKIP
['curves.csv', 'sweep_1g_down.mat']
"""
from __future__ import annotations

import sys
from pathlib import Path

from ..fmu_enums import Spring
from .csv_io import write_csv
from .curve_table import write_curve_table
from .mat_io import write_mat
from .sweep import sweep_to_curve
from .synthesize import synthesize_recording
from .tdms_io import write_tdms
from .uff_io import write_uff58

CLAMP = {"spring": Spring.CLAMP_LAW, "torque": 5.0}
FS = 5000.0


def _rec(level_g, direction, f_low, f_high, fmu, seed):
    return synthesize_recording(CLAMP, level_g, direction, sample_rate=FS, f_low=f_low, f_high=f_high, rate=2.0,
                                noise=0.002, dc_offset=(0.01, -0.02), seed=seed, fmu=fmu)


def write_samples(out_dir) -> list[Path]:
    """Write the example files into ``out_dir``; returns their paths."""
    from ..fmu import ClampPipe  # fmpy and the FMU build: only when samples are made

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with ClampPipe() as fmu:
        up1 = _rec(1.0, "up", 133.0, 137.0, fmu, 1)
        up2 = _rec(2.0, "up", 131.0, 135.0, fmu, 2)
        down1 = _rec(1.0, "down", 133.0, 137.0, fmu, 3)
        full = {lv: synthesize_recording(CLAMP, lv, "up", sample_rate=2000.0, noise=0.002, dc_offset=(0.01, -0.02),
                                         seed=10 + int(lv), fmu=fmu) for lv in (1.0, 2.0)}
    note = {"source": "synthetic: ClampPipe FMU, calibrated clamp law, torque 5 N m (not a rig measurement)",
            "level_g": 1.0, "direction": "up", "sweep_rate_hz_s": 2.0}
    paths = {
        "sweep_1g_up.csv": lambda p: write_csv(up1, p, units="g", digits=6, extra_meta=note),
        "sweep_2g_up.tdms": lambda p: write_tdms(up2, p, units="m/s^2"),
        "sweep_2g_up.uff": lambda p: write_uff58(up2, p, units="g", single=True),
        "sweep_1g_down.mat": lambda p: write_mat(down1, p, units="g", version="5"),
        "sweep_1g_up_v73.mat": lambda p: write_mat(up1, p, units="m/s^2", version="7.3"),
        "protocol_1g_up.tdms": lambda p: write_tdms(full[1.0], p, units="g"),
        "protocol_2g_up.tdms": lambda p: write_tdms(full[2.0], p, units="g"),
    }
    written = []
    for name, write in paths.items():
        write(out / name)
        written.append(out / name)
    curves = [sweep_to_curve(r, source="sample") for r in (up1, up2, down1)]
    write_curve_table(curves, out / "curves.csv")
    written.append(out / "curves.csv")
    return written


if __name__ == "__main__":  # pragma: no cover
    for p in write_samples(sys.argv[1] if len(sys.argv) > 1 else "datasets/rig_samples"):
        print(p, f"{p.stat().st_size / 1e3:.0f} kB")
