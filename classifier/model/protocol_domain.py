"""Is a set of curves measured the way a model's training data were? The protocol half of the domain.

:func:`trained_protocol` reads the :class:`~classifier.protocol.Protocol` a model file was trained on;
:func:`check_protocol` gives one line per reason the curves lie outside it (empty: inside), each curve's
protocol compared with the model's by the one comparison, :func:`classifier.protocol.refusals`;
:func:`protocol_warnings` the caveats that do not refuse an answer (a curve table states no sweep rate: the
answer then assumes the trained one, :func:`classifier.protocol.caveats`); :func:`assess_protocol` both, with
the measured protocol. Each line names the file and its value against the model's.

What is checked, per curve (its ``curve.protocol``, written by :mod:`classifier.rig`):

============  =========================================================================================
kind          stepped sine against sweep (either way), and a sweep that is not linear (log, irregular)
direction     a direction the model was not trained on (a down-sweep for an up-sweep model)
rate          outside +-:data:`RATE_TOL` of the trained rate (a sweep); unknown: a warning
band          not covering the model's curve band (its grid) to within :data:`BAND_TOL_HZ`
level         base amplitude (m/s^2: level x g_n) off every trained level by more than :data:`LEVEL_TOL`
stepped       dwell shorter than the trained one by more than :data:`DWELL_TOL`, steps coarser by
              more than :data:`STEP_TOL`
============  =========================================================================================

Why these tolerances (measured with ``python -m classifier.studies.rate_sensitivity --assemblies 60``: 60
assemblies of the default spec through the FMU, 1 and 2 g, one fixed draw of the spec's 0.5 % sensor noise
so that differences are the protocol's alone; median |change| against the same assembly at 1 Hz/s up, and the
change that redrawing the noise alone makes):

=============  =========  =========  ==========  ==========  ============  ===================
case           f_res 1 g  f_res 2 g  T_peak 1 g  T_peak 2 g  class flips   median |dtorque|
=============  =========  =========  ==========  ==========  ============  ===================
noise alone    0.078 Hz   0.038 Hz   0.24 %      0.30 %      16.7 %        0.25 N m
0.9 Hz/s       0.006 Hz   0.021 Hz   0.02 %      0.06 %      3.3 %         0.08 N m
1.1 Hz/s       0.006 Hz   0.025 Hz   0.02 %      0.06 %      1.7 %         0.09 N m
1.2 Hz/s       0.014 Hz   0.050 Hz   0.05 %      0.10 %      3.3 %         0.13 N m
1.5 Hz/s       0.037 Hz   0.147 Hz   0.12 %      0.19 %      13 %          0.22 N m
2 Hz/s         0.136 Hz   0.260 Hz   0.21 %      0.34 %      23 %          0.35 N m
4 Hz/s         0.474 Hz   0.741 Hz   0.91 %      1.39 %      40 %          1.49 N m
down-sweep     0.309 Hz   0.420 Hz   0.23 %      0.37 %      37 %          0.77 N m
level x0.99    0.006 Hz   0.041 Hz   0.10 %      0.09 %      0.0 %         0.13 N m
level x1.01    0.007 Hz   0.037 Hz   0.10 %      0.11 %      1.7 %         0.09 N m
level x0.98    0.012 Hz   0.089 Hz   0.20 %      0.19 %      5.0 %         0.15 N m
level x1.02    0.016 Hz   0.085 Hz   0.21 %      0.20 %      5.0 %         0.21 N m
level x1.05    0.056 Hz   0.247 Hz   0.49 %      0.35 %      17 %          0.26 N m
=============  =========  =========  ==========  ==========  ============  ===================

(90th percentiles: noise 0.17 / 0.18 Hz; 1.1 Hz/s 0.022 / 0.044 Hz; 2 Hz/s 0.35 / 0.36 Hz; a down-sweep at
2 g 3.9 Hz, where the softening clamp jumps.) Within +-10 % every main feature moves by less than 2/3 of what
the sensor noise alone moves it (the resonance at 2 g, the most rate-sensitive feature, 0.025 against 0.038
Hz), and the shipped model's class changes for 2-3 % of the assemblies, against 17 % from redrawing the
noise; at +-20 % the resonance at 2 g already moves more than the noise does. So the rate tolerance is
+-10 %. The direction is never tolerated (37 % class flips, jumps of several Hz at 2 g). The base level
matters more than the rate: 1 % off moves the resonance at 2 g as much as the noise does (0.04 Hz), 2 % off
2.3 times as much with 5 % class flips, so the level tolerance is +-1 % of the amplitude in m/s^2 (the reader
measures the level to better than 0.1 %); a recording outside it gets a model at its measured levels
(:mod:`classifier.model.on_demand`).

Example
-------
>>> from classifier.generate.spec import spec_protocol
>>> from classifier.rig import load_curves
>>> trained = spec_protocol("datasets/specs/default.toml")
>>> curves = load_curves("datasets/rig_samples/sweep_1g_down.mat")           # doctest: +SKIP
>>> check_protocol(curves, trained)                                           # doctest: +SKIP
['sweep_1g_down.mat: a down-sweep; the model was trained on up-sweeps only', ...]
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

from ..curves import TransmissibilityCurve
from ..errors import ClampError
from ..generate.spec import spec_protocol
from ..protocol import (BAND_TOL_HZ, DWELL_TOL, LEVEL_TOL, RATE_TOL, STEP_TOL, Protocol, caveats,  # noqa: F401
                        protocol_of, refusals)
from .persistence import read_manifest

__all__ = ["BAND_TOL_HZ", "DWELL_TOL", "LEVEL_TOL", "RATE_TOL", "STEP_TOL", "ProtocolCheck", "UnknownTraining",
           "assess_protocol", "check_protocol", "crop_to_band", "load_protocol", "protocol_warnings",
           "trained_protocol"]


class UnknownTraining(ClampError, ValueError):
    """A model file that records no training protocol, or several: the message names the file."""


def trained_protocol(path: str | os.PathLike) -> Protocol:
    """The protocol a model file was trained on: the spec of its training data (stored in the manifest's
    ``info["data"]["sources"][i]["metadata"]["spec"]``), the FMU's run settings left out.

    Raises :class:`UnknownTraining` when the manifest records no spec, or its sources were made with
    different protocols (one line naming the file); :class:`~classifier.generate.spec.SpecError` for a spec
    that no longer parses.
    """
    info = read_manifest(path).get("info", {})
    found = []
    for src in info.get("data", {}).get("sources", []):
        text = (src.get("metadata") or {}).get("spec") if isinstance(src, dict) else None
        if text:
            found.append(spec_protocol(text).without_run_settings())
    if not found:
        raise UnknownTraining(f"{path}: the model file records no training spec: its protocol is unknown")
    if any(p != found[0] for p in found[1:]):
        raise UnknownTraining(f"{path}: the model was trained on data of different protocols: "
                              + "; ".join(sorted({p.describe() for p in found})))
    return found[0]


def load_protocol(path: str | os.PathLike) -> Protocol:
    """The protocol of a model file (``.clamp-model``: :func:`trained_protocol`) or a spec file (``.toml``:
    what it asks for, the FMU's run settings left out)."""
    p = Path(path)
    return spec_protocol(p).without_run_settings() if p.suffix == ".toml" else trained_protocol(p)


def _name(curve: TransmissibilityCurve) -> str:
    src = curve.source or (curve.meta or {}).get("file") or "curve"
    return f"{src} ({curve.level_g:g} g, {curve.direction})"


def check_protocol(curves: Iterable[TransmissibilityCurve], trained: Protocol) -> list[str]:
    """Reasons (one line each, naming the file and its value against the model's) why the curves lie outside
    the model's training protocol ``trained``; empty when they lie inside. Warnings that do not refuse an
    answer are in :func:`protocol_warnings`."""
    return [r for c in curves for r in refusals(trained, protocol_of(c), _name(c), c.level_g)]


def protocol_warnings(curves: Iterable[TransmissibilityCurve], trained: Protocol) -> list[str]:
    """Caveats that leave the answer standing but must be said: a curve whose sweep rate is unknown (a curve
    table has no time) is taken to be swept at the trained rate."""
    return [w for c in curves for w in caveats(trained, protocol_of(c), _name(c))]


@dataclass
class ProtocolCheck:
    """Result of :func:`assess_protocol`: refusal ``reasons``, ``warnings``, the ``trained`` protocol and the
    ``measured`` one (None if the curves share no band)."""

    reasons: list[str]
    warnings: list[str]
    trained: Protocol
    measured: Protocol | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when nothing refuses the model's answer."""
        return not self.reasons

    def as_dict(self) -> dict:
        return {"ok": self.ok, "reasons": list(self.reasons), "warnings": list(self.warnings),
                "trained": self.trained.as_dict(),
                "measured": self.measured.as_dict() if self.measured is not None else None,
                "notes": list(self.notes)}


def assess_protocol(curves: Sequence[TransmissibilityCurve], trained: Protocol) -> ProtocolCheck:
    """:func:`check_protocol` and :func:`protocol_warnings` in one, with the measured protocol."""
    curves = list(curves)
    try:
        measured = Protocol.from_curves(curves)
        notes = []
    except ValueError as exc:            # ProtocolError: the curves share no band
        measured, notes = None, [str(exc)]
    return ProtocolCheck(check_protocol(curves, trained), protocol_warnings(curves, trained), trained, measured,
                         notes)


def crop_to_band(curves: Iterable[TransmissibilityCurve], trained: Protocol) -> list[TransmissibilityCurve]:
    """The curves cut to the model's curve band (``trained.f_low``-``f_high`` widened by :data:`BAND_TOL_HZ`),
    so that features are read on the band they were trained on (a recording swept wider than the model's
    grid would otherwise show the model a resonance outside its band). Metadata are kept; the cut is noted in
    ``meta["cropped_to_hz"]``."""
    out = []
    lo, hi = trained.f_low - BAND_TOL_HZ, trained.f_high + BAND_TOL_HZ
    for c in curves:
        keep = (c.frequency >= lo) & (c.frequency <= hi)
        if keep.all():
            out.append(c)
            continue
        meta = dict(c.meta or {})
        meta["cropped_to_hz"] = [lo, hi]
        out.append(TransmissibilityCurve(c.frequency[keep], c.transmissibility[keep], c.level_g, c.direction,
                                         c.source, meta, c.protocol))
    return out

