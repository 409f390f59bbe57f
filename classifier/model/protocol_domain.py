"""Is a set of curves measured the way a model's training data were? The protocol half of the domain.

:func:`check_protocol` gives one line per reason the curves lie outside a model's training
:class:`~classifier.protocol.Protocol` (empty: inside); :func:`protocol_warnings` the caveats that do not
refuse an answer (a curve table states no sweep rate: the answer then assumes the trained one);
:func:`assess_protocol` both, with the measured protocol. Each line names the file and its value against the
model's.

What is checked, per curve (its ``meta["protocol"]``, written by :mod:`classifier.rig`):

============  =========================================================================================
kind          stepped sine against sweep (either way), and a sweep that is not linear (log, irregular)
direction     a direction the model was not trained on (a down-sweep for an up-sweep model)
rate          outside +-:data:`RATE_TOL` of the trained rate (a sweep); unknown: a warning
band          not covering the model's curve band (its grid) to within :data:`BAND_TOL_HZ`
level         base amplitude (m/s^2: level x g_n) off every trained level by more than :data:`LEVEL_TOL`
stepped       dwell shorter than the trained one by more than :data:`DWELL_TOL`, steps coarser by
              more than :data:`STEP_TOL`
============  =========================================================================================

Why these tolerances (measured with ``python -m classifier.model.rate_sensitivity --assemblies 60``: 60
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
>>> from classifier.protocol import Protocol
>>> from classifier.rig import load_curves
>>> trained = Protocol.from_spec("datasets/specs/default.toml")
>>> curves = load_curves("datasets/rig_samples/sweep_1g_down.mat")           # doctest: +SKIP
>>> check_protocol(curves, trained)                                           # doctest: +SKIP
['sweep_1g_down.mat: a down-sweep; the model was trained on up-sweeps only', ...]
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from ..units import G_STANDARD
from ..curves import TransmissibilityCurve
from ..protocol import Protocol, curve_protocol

#: relative sweep-rate tolerance (see the module docstring for the measurement behind it)
RATE_TOL = 0.10
#: relative tolerance of the base amplitude (m/s^2) against the nearest trained level
LEVEL_TOL = 0.01
#: Hz a curve may fall short of each end of the model's curve band (the reader drops ~2 windows at the ends)
BAND_TOL_HZ = 0.15
#: stepped sine: relative shortfall of the dwell and excess of the step that are tolerated
DWELL_TOL = 0.2
STEP_TOL = 0.2


def _name(curve: TransmissibilityCurve) -> str:
    src = curve.source or (curve.meta or {}).get("file") or "curve"
    return f"{src} ({curve.level_g:g} g, {curve.direction})"


def _kind_word(kind: str | None) -> str:
    return {"sweep": "a sine sweep", "stepped": "a stepped sine"}.get(kind, "an unknown excitation")


def _level_reason(curve, p: dict, trained: Protocol) -> str | None:
    g_t = trained.g_n if trained.g_n is not None else (p.get("g_n") or G_STANDARD)
    g_c = p.get("g_n") or g_t                          # a curve without g_n is taken in the model's g
    level = p.get("level_g_measured") or p.get("level_g") or curve.level_g
    amp = float(level) * float(g_c)                    # m/s^2
    trained_amp = np.asarray(trained.levels_g, float) * g_t
    rel = np.abs(amp / trained_amp - 1.0)
    if float(rel.min()) <= LEVEL_TOL:
        return None
    names = " and ".join(f"{v:g} g" for v in trained.levels_g)
    return (f"{_name(curve)}: base level {level:.3g} g ({amp:.3g} m/s^2); the model was trained at {names} "
            f"({', '.join(f'{a:.3g}' for a in trained_amp)} m/s^2, tolerance +-{100 * LEVEL_TOL:.0f} %)")


def _curve_reasons(curve: TransmissibilityCurve, trained: Protocol) -> list[str]:
    p = curve_protocol(curve)
    name = _name(curve)
    out = []
    kind = p.get("kind")
    if kind is not None and trained.kind is not None and kind != trained.kind:
        out.append(f"{name}: {_kind_word(kind)}; the model was trained on {_kind_word(trained.kind)}")
    law = p.get("sweep_law")
    if kind == "sweep" and law not in (None, "linear"):
        extra = (f", {p['log_rate_per_s']:.3g} 1/s in ln f" if law == "log" and p.get("log_rate_per_s") else "")
        out.append(f"{name}: a {law} sweep (a straight line through frequency against time leaves "
                   f"{p['rate_fit_rms_hz']:.3g} Hz RMS{extra}); the model was trained on linear sweeps")
    if curve.direction not in trained.directions:
        out.append(f"{name}: a {curve.direction}-sweep; the model was trained on "
                   f"{' and '.join(trained.directions)}-sweeps only")
    rate = p.get("rate_hz_s")
    if (trained.kind == "sweep" and kind in ("sweep", None) and law in (None, "linear") and rate is not None
            and trained.rate is not None):                      # a log sweep has no one rate: said above
        if abs(rate / trained.rate - 1.0) > RATE_TOL:
            out.append(f"{name}: swept at {rate:.3g} Hz/s; the model was trained at {trained.rate:g} Hz/s "
                       f"(tolerance +-{100 * RATE_TOL:.0f} %)")
    if trained.kind == "stepped" and kind == "stepped":
        dwell, step = p.get("dwell_s"), p.get("step_hz")
        if dwell is not None and trained.dwell and dwell < trained.dwell * (1 - DWELL_TOL):
            out.append(f"{name}: dwells {dwell:.3g} s per frequency; the model was trained with "
                       f"{trained.dwell:g} s (at least {trained.dwell * (1 - DWELL_TOL):.3g} s tolerated)")
        if step is not None and trained.step and step > trained.step * (1 + STEP_TOL):
            out.append(f"{name}: steps of {step:.3g} Hz; the model was trained with {trained.step:g} Hz "
                       f"(at most {trained.step * (1 + STEP_TOL):.3g} Hz tolerated)")
    lo, hi = float(p["f_low_hz"]), float(p["f_high_hz"])
    if lo > trained.f_low + BAND_TOL_HZ or hi < trained.f_high - BAND_TOL_HZ:
        out.append(f"{name}: covers {lo:.2f}-{hi:.2f} Hz; the model's curves cover {trained.f_low:g}-"
                   f"{trained.f_high:g} Hz and its features are read on that band")
    level = _level_reason(curve, p, trained)
    if level:
        out.append(level)
    return out


def check_protocol(curves: Iterable[TransmissibilityCurve], trained: Protocol) -> list[str]:
    """Reasons (one line each, naming the file and its value against the model's) why the curves lie outside
    the model's training protocol ``trained``; empty when they lie inside. Warnings that do not refuse an
    answer are in :func:`protocol_warnings`."""
    return [r for c in curves for r in _curve_reasons(c, trained)]


def protocol_warnings(curves: Iterable[TransmissibilityCurve], trained: Protocol) -> list[str]:
    """Caveats that leave the answer standing but must be said: a curve whose sweep rate is unknown (a curve
    table has no time) is taken to be swept at the trained rate."""
    out = []
    for c in curves:
        p = curve_protocol(c)
        if trained.kind == "sweep" and p.get("kind") in ("sweep", None) and p.get("rate_hz_s") is None:
            out.append(f"{_name(c)}: sweep rate unknown (a curve table has no time); the answer assumes the "
                       f"model's {trained.rate:g} Hz/s")
        if p.get("kind") is None and trained.kind is not None:
            out.append(f"{_name(c)}: excitation unknown (a curve table); the answer assumes "
                       f"{_kind_word(trained.kind)} like the model's")
    return out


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
    except ValueError as exc:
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
                                         c.source, meta))
    return out

