"""The rig's own world and model: a generator spec whose clamps follow the rig's fitted law and scatter
(:class:`~classifier.physics.rig_law.RigLaw` in a ``[rig_law]`` table), a dataset generated from it through the FMU
(local processes or a Dask cluster, resumable) and the single-session model trained on it, its conformal levels
set again on the campaign's own labelled clamps (:mod:`.recalibrate`).

The spec is the default training spec (``datasets/specs/default.toml``: the paper's protocol, the log-uniform
0.5-12 N m training prior, the sensor noise) with the rig's law and its own name, seed and sample count; the
answer's prior is the fleet's at prediction time, not the training prior.

Example
-------
>>> from classifier.physics.rig_law import RigLaw
>>> text = rig_spec_text(RigLaw.shipped(), name="rig-x", samples=100, seed=1)
>>> "law = \\"rig\\"" in text and "[rig_law.scatter]" in text and "samples = 100" in text
True
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Callable

from ..generate.run import generate
from ..generate.spec import parse_spec
from ..generate.storage import parts_dir
from ..physics.rig_law import PARAMETERS, RigLaw
from ..resources import data_file
from .recalibrate import recalibrate_model

__all__ = ["rig_spec_text", "train_rig_model", "RIG_FAMILIES"]

#: the model family trained for a rig (the shipped model's; one family: no comparison, minutes not hours)
RIG_FAMILIES = ("logistic",)


def _toml_list(values) -> str:
    return "[" + ", ".join(f"{float(v):.10g}" for v in values) + "]"


def rig_spec_text(law: RigLaw, *, name: str, samples: int, seed: int, pairs: dict | None = None,
                  session: dict | None = None) -> str:
    """The generator spec of the rig's world (module docstring); with ``pairs`` (the ``[pairs]`` sigmas,
    :func:`.rig_drift.pair_drift`) the paired world of the rig's baseline model instead: the shipped paired spec
    (``datasets/specs/pairs.toml``: installation torques 7.5-12 N m) with the rig's law and session drift; with
    ``session`` (the same sigmas) a single-session world whose every clamp is measured in a session of its own
    drift (the ``[session]`` table; a rig's campaign fit holds that drift inside its scatter, so the rig's own
    world has none: for the studies' true worlds)."""
    text = data_file("specs/pairs.toml" if pairs else "specs/default.toml").read_text(encoding="utf-8")
    header = (f"# The world of rig calibration {name!r} (clamp calibrate): the default training spec with the rig's\n"
              "# clamp law and scatter ([rig_law]: departures from the shipped law at the knots, fit scales of\n"
              "# classifier/physics/rig_law.py).\n")
    text = re.sub(r'(?m)^name = ".*"$', f'name = "{name}"', text, count=1)
    text = re.sub(r"(?m)^samples = \d+.*$", f"samples = {int(samples)}", text, count=1)
    text = re.sub(r"(?m)^seed = \d+.*$", f"seed = {int(seed)}", text, count=1)
    text = re.sub(r"(?m)^(seed = \d+.*)$", r'\1\nlaw = "rig"', text, count=1)
    for key, value in (pairs or {}).items():
        text, n = re.subn(rf"(?m)^{key} = [0-9.eE+-]+", f"{key} = {float(value):.6g}", text, count=1)
        if n != 1:
            raise ValueError(f"the paired spec has no {key} to set")
    d = law.as_dict()
    lines = ["", "[rig_law]", f'name = "{d["name"]}"', f"knots_nm = {_toml_list(d['knots_nm'])}"]
    lines += [f"{p} = {_toml_list(d[p])}" for p in PARAMETERS]
    lines += ["", "[rig_law.scatter]          # multiples of the default world's scatter"]
    lines += [f"{p} = {d['scatter'][p]:.6g}" for p in PARAMETERS]
    if session:
        lines += ["", "[session]"] + [f"{k} = {float(v):.6g}" for k, v in session.items()]
    out = header + text.rstrip("\n") + "\n" + "\n".join(lines) + "\n"
    parse_spec(out, f"<rig spec {name}>")        # the spec it writes is one the generator reads
    return out


def train_rig_model(spec_path: Path, data_path: Path, model_path: Path, *, rows=(), rig: dict | None = None,
                    workers: int | None = None, scheduler=None, log: Callable[[str], None] | None = None,
                    scores: dict | None = None) -> dict:
    """Generate the rig's dataset from ``spec_path`` (resuming a run cut short), train its model and set its
    conformal levels again on the campaign's labelled clamps ``rows`` (:mod:`.recalibrate`; with ``scores``, their
    cross-conformal scores, :mod:`.cross_conformal`, the levels may narrow); ``rig`` (the
    calibration's name and campaign sha256) goes into the model's info, so that its answers say what they rest on.

    Returns a summary: the dataset, the model file and the recalibration.
    """
    from ..model.persistence import save_model   # scikit-learn and skops: only when a model is trained
    from ..model.train import train

    log = log or (lambda s: None)
    resume = parts_dir(data_path).exists() or data_path.exists()
    summary = generate(spec_path, data_path, workers=workers, scheduler=scheduler, resume=resume, progress=False,
                       on_chunk=lambda i0, i1: log(f"generated samples {i0}-{i1}"))
    log(f"dataset: {summary['samples']} samples, {summary['seconds']:.0f} s; training")
    model = train([str(data_path)], families=list(RIG_FAMILIES), n_splits=5, log=log)
    recal = recalibrate_model(model, list(rows), scores=scores)
    model.info["rig_calibration"] = {**(rig or {}), "recalibration": recal}
    save_model(model, model_path)
    return {"dataset": {k: summary[k] for k in ("samples", "status_counts", "seconds")},
            "model": str(model_path), "families": list(RIG_FAMILIES), "recalibration": recal}
