"""A synthetic calibration campaign written as real files: FMU-made recordings (the paper's protocol,
110-150 Hz at 1 Hz/s, 1 g and 2 g) of clamps drawn from a chosen world, in TDMS (1 g) and CSV (2 g), with their
manifest. For trying ``clamp calibrate`` without a rig, for the tests and for ``benchmarks/bench_calibrate.py``;
never a measurement.

    python -m classifier.campaign.synthetic --out out/campaign [--size small|day]

``small``: 6 clamp sessions (3 torques x 2 clamps, one of them measured twice), about a minute to write; ``day``:
the campaign issue 21 names, 24 labelled clamps at 6 torques (1-12 N m, 4 each) and the 8 tight ones (9 and 12 N m,
inside the baseline model's installation range) measured again (32 sessions).

Example
-------
>>> spec = world_spec("alternative", 0.3)           # the alternative law, a third of the default scatter
>>> spec.law, spec.scatter_scale
('alternative', 0.3)
>>> write_campaign("out/campaign", [("c1", 2.0, ["s1", "s2"]), ("c2", 9.0, ["s1"])])   # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ..fmu import ClampPipe
from ..generate.sampling import assembly_from_draws
from ..generate.simulate import drift_session
from ..generate.spec import SCATTERED, parse_spec
from ..physics.rig_law import identified_parameters
from ..resources import data_file
from ..rig.csv_io import write_csv
from ..rig.synthesize import synthesize_recording
from ..rig.tdms_io import write_tdms
from ..errors import InvalidArgumentError

__all__ = ["world_spec", "identified_of", "write_campaign", "campaign_clamps", "drifted", "DRIFT_KEYS"]

#: N m; the torques whose clamps the "day" campaign measures twice (the repeat pairs)
REPEATED_NM = (9.0, 12.0)
#: the session drift's sigmas, in the order their normals are drawn (the ``[pairs]`` names)
DRIFT_KEYS = ("stiffness_sigma", "damping_sigma", "cubic_sigma", "friction_sigma", "gain_sigma")


def world_spec(law: str = "calibrated", scale: float = 1.0):
    """The default training spec with another clamp law (a key of ``LAWS``) and scatter scale."""
    text = data_file("specs/default.toml").read_text(encoding="utf-8").replace("scale = 1.0", f"scale = {scale}")
    if law != "calibrated":
        text = text.replace('by = "torque"', f'by = "torque"\nlaw = "{law}"')
    return parse_spec(text, f"<world {law} x{scale}>")


def identified_of(a) -> dict:
    """The identified parameters (f_n Hz, zeta, alpha m^-2 s^-2, F_c N) of one drawn assembly, as floats."""
    return {k: float(v) for k, v in identified_parameters(a).items()}


def drifted(assembly, rng: np.random.Generator, drift: dict | None):
    """One session of ``assembly``: its k, c, b and F_c multiplied by lognormal factors of ``drift``'s sigmas
    (``stiffness_sigma``, ``damping_sigma``, ``cubic_sigma``, ``friction_sigma``; the ``[pairs]`` names) and the
    session's sensor gain (``gain_sigma``); without ``drift`` the assembly itself and gain 1."""
    if not drift:
        return assembly, 1.0
    return drift_session(assembly, drift, dict(zip(DRIFT_KEYS, rng.standard_normal(len(DRIFT_KEYS)))))


def write_campaign(folder, clamps: list[tuple[str, float, list[str]]], *, law: str = "alternative",
                   scale: float = 0.3, seed: int = 0, fleet: str | None = None, sample_rate: float = 2000.0,
                   noise: float = 0.002, spec=None, drift: dict | None = None,
                   session_truth: dict | None = None) -> tuple[Path, dict]:
    """Write a campaign into ``folder``.

    clamps : (clamp id, torque N m, sessions); each session of a clamp records the same assembly again (fresh
        sensor noise), 1 g as TDMS and 2 g as CSV, ``sample_rate`` Hz, relative ``noise``.
    fleet : a ``[fleet]`` table's TOML text to add to the manifest.
    spec : a generator spec (:class:`~classifier.generate.spec.Spec`) whose world the clamps come from, instead of
        ``law`` and ``scale``.
    drift : session drift (:func:`drifted`): each session of a clamp is its assembly with its own drift factors
        and sensor gain; None: every session records the same assembly.
    session_truth : a dict to fill with (clamp, session) -> that session's true identified parameters.

    Returns the manifest's path and, per clamp, its true identified parameters.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    world = f"{law} law, scatter x{scale:g}" if spec is None else spec.name
    spec = world_spec(law, scale) if spec is None else spec
    rng = np.random.default_rng(seed)
    truth = {}
    lines = ["[campaign]", f'name = "synthetic: {world} (not a rig)"', ""]
    lines += [fleet, ""] if fleet else []
    with ClampPipe() as fmu:
        for clamp, torque, sessions in clamps:
            a = assembly_from_draws(spec, 0, torque, dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED)))))
            truth[clamp] = identified_of(a)
            for s in sessions:
                session, gain = drifted(a, rng, drift)
                if session_truth is not None:
                    session_truth[(clamp, s)] = identified_of(session)
                for level, ext in ((1.0, "tdms"), (2.0, "csv")):
                    rec = synthesize_recording(session.fmu_parameters(), level, "up", sample_rate=sample_rate,
                                               noise=noise, seed=int(rng.integers(1 << 30)), fmu=fmu)
                    rec = dataclasses.replace(rec, response=rec.response * gain)
                    name = f"{clamp}_{s}_{level:g}g.{ext}"
                    (write_tdms if ext == "tdms" else write_csv)(rec, folder / name, units="g")
                    lines += ["[[recording]]", f'file = "{name}"', f'clamp = "{clamp}"', f'session = "{s}"',
                              f"torque_nm = {torque}", ""]
    manifest = folder / "campaign.toml"
    manifest.write_text("\n".join(lines), encoding="utf-8")
    return manifest, truth


def campaign_clamps(size: str = "small") -> list[tuple[str, float, list[str]]]:
    """The clamps of a synthetic campaign: ``"small"`` (6 sessions) or ``"day"`` (32 sessions; module docstring)."""
    if size == "small":
        return [("c1", 1.5, ["s1", "s2"]), ("c2", 1.5, ["s1"]), ("c3", 5.0, ["s1"]), ("c4", 5.0, ["s1"]),
                ("c5", 10.0, ["s1"])]
    if size == "day":
        return [(f"t{t:g}-{j}", t, ["s1", "s2"] if t in REPEATED_NM else ["s1"])
                for t in (1.0, 2.0, 4.0, 6.0, 9.0, 12.0) for j in range(4)]
    raise InvalidArgumentError(f"size must be 'small' or 'day', not {size!r}")


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m classifier.campaign.synthetic",
                                 description="write a synthetic calibration campaign (FMU-made files; not a rig)")
    ap.add_argument("--out", required=True, help="folder to write the recordings and campaign.toml into")
    ap.add_argument("--size", choices=("small", "day"), default="small")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    manifest, _ = write_campaign(args.out, campaign_clamps(args.size), seed=args.seed)
    print(f"wrote {manifest}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
