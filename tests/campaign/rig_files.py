"""A small campaign written as real files: FMU-made recordings (the paper's protocol, 110-150 Hz at 1 Hz/s, 1 g and
2 g) of clamps drawn from a chosen world, in TDMS and CSV, with its manifest."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from classifier.fmu import ClampPipe
from classifier.generate.sampling import assembly_from_draws
from classifier.generate.spec import SCATTERED
from classifier.rig.csv_io import write_csv
from classifier.rig.synthesize import synthesize_recording
from classifier.rig.tdms_io import write_tdms

from .worlds import identified_of, world_spec


def write_campaign(folder: Path, clamps: list[tuple[str, float, list[str]]], *, law="alternative", scale=0.3,
                   seed=0, fleet: str | None = None) -> tuple[Path, dict]:
    """``clamps``: (clamp id, torque N m, sessions). Each session: 1 g as TDMS, 2 g as CSV, 2 kHz, 0.2 % noise.
    Returns the manifest and, per clamp, its true identified parameters (f_n, zeta, alpha, F_c)."""
    spec = world_spec(law, scale)
    rng = np.random.default_rng(seed)
    truth = {}
    lines = ["[campaign]", 'name = "test rig"', ""] + ([fleet, ""] if fleet else [])
    with ClampPipe() as fmu:
        for clamp, torque, sessions in clamps:
            a = assembly_from_draws(spec, 0, torque, dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED)))))
            params = a.fmu_parameters()
            truth[clamp] = {k: float(v) for k, v in identified_of(a).items()}
            for s in sessions:
                for level, ext in ((1.0, "tdms"), (2.0, "csv")):
                    rec = synthesize_recording(params, level, "up", sample_rate=2000.0, noise=0.002,
                                               seed=int(rng.integers(1 << 30)), fmu=fmu)
                    name = f"{clamp}_{s}_{level:g}g.{ext}"
                    (write_tdms if ext == "tdms" else write_csv)(rec, folder / name, units="g")
                    lines += ["[[recording]]", f'file = "{name}"', f'clamp = "{clamp}"', f'session = "{s}"',
                              f"torque_nm = {torque}", ""]
    manifest = folder / "campaign.toml"
    manifest.write_text("\n".join(lines))
    return manifest, truth
