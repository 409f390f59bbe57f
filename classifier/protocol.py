"""The rig protocol as a value: how a set of curves was (or is to be) measured.

A model is only valid for curves measured like its training data: the same kind of excitation (linear sine
sweep or stepped sine), the same sweep direction(s), a band that covers its curves' grid, a sweep rate close to
its own, and the same base levels. :class:`Protocol` holds exactly that, in SI units (Hz, Hz/s, s, m/s^2;
levels in g at the rig boundary, with the g_n that converts them). It is made from

- a generator spec (:meth:`Protocol.from_spec`, the ``[protocol]`` / ``[excitation]`` / ``[grid]`` sections of
  ``datasets/specs/*.toml``), or the spec a model file records for its training data
  (:meth:`Protocol.from_model`);
- a set of curves (:meth:`Protocol.from_curves`), from the ``meta["protocol"]`` that
  :mod:`classifier.rig` writes for every curve it reads (:mod:`classifier.rig.sweep_law`).

``f_low``/``f_high`` are the band the curves cover (a spec: its grid; curves: the band every curve covers),
``swept`` the band the drive swept (a spec: its protocol band; recordings: the fitted start and stop
frequencies, None when unknown).

Example
-------
>>> p = Protocol.from_spec("datasets/specs/default.toml")
>>> p.kind, p.f_low, p.f_high, p.direction, p.rate, p.levels_g, p.g_n, p.swept
('sweep', 111.0, 149.0, 'up', 1.0, (1.0, 2.0), 9.8, (110.0, 150.0))
>>> p.describe()
'sweep up 111-149 Hz at 1 Hz/s, 1 g and 2 g'
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Iterable

from .generate.spec import Spec, load_spec, parse_spec
from .model.persistence import read_manifest
from .rig.sweep_law import table_protocol

KINDS = ("sweep", "stepped")
DIRECTIONS = ("up", "down", "both")


@dataclass(frozen=True)
class Protocol:
    """A rig protocol (SI units).

    kind : ``"sweep"`` (linear sine sweep), ``"stepped"`` (stepped sine), or None (unknown: a curve table).
    f_low, f_high : Hz, the band the curves cover.
    direction : ``"up"``, ``"down"`` or ``"both"``.
    rate : Hz/s, sweep rate; None for a stepped sine or when unknown (a curve table without time).
    dwell : s at each frequency of a stepped sine (else None).
    step : Hz between the frequencies of a stepped sine (else None).
    levels_g : base acceleration amplitudes (g), increasing.
    g_n : m/s^2 per g (None when the curves do not say).
    swept : (start, stop) Hz of the drive's band, low to high, when known.
    """

    kind: str | None
    f_low: float
    f_high: float
    direction: str
    rate: float | None
    dwell: float | None
    levels_g: tuple[float, ...]
    g_n: float | None
    step: float | None = None
    swept: tuple[float, float] | None = None

    def __post_init__(self):
        if self.kind not in KINDS + (None,):
            raise ValueError(f"Protocol.kind must be one of {KINDS} or None, not {self.kind!r}")
        if self.direction not in DIRECTIONS:
            raise ValueError(f"Protocol.direction must be one of {DIRECTIONS}, not {self.direction!r}")
        if not self.f_high > self.f_low > 0:
            raise ValueError(f"Protocol band {self.f_low!r}-{self.f_high!r} Hz: need 0 < f_low < f_high")
        if self.rate is not None and not self.rate > 0:
            raise ValueError(f"Protocol.rate {self.rate!r} Hz/s must be > 0 (or None)")
        if not self.levels_g or any(not v > 0 for v in self.levels_g):
            raise ValueError(f"Protocol.levels_g {self.levels_g!r}: need one or more levels > 0 g")

    @property
    def directions(self) -> tuple[str, ...]:
        """The directions swept, e.g. ``("up",)`` or ``("up", "down")``."""
        return ("up", "down") if self.direction == "both" else (self.direction,)

    def as_dict(self) -> dict:
        """JSON-able dict (tuples as lists)."""
        d = asdict(self)
        d["levels_g"] = list(self.levels_g)
        d["swept"] = list(self.swept) if self.swept is not None else None
        return d

    def describe(self) -> str:
        """One line, e.g. ``sweep up 111-149 Hz at 1 Hz/s, 1 g and 2 g``."""
        how = {None: "kind unknown", "sweep": "sweep", "stepped": "stepped sine"}[self.kind]
        if self.kind == "stepped":
            pace = f"{_fmt(self.step)} Hz steps, {_fmt(self.dwell)} s dwell"
        else:
            pace = f"at {_fmt(self.rate)} Hz/s" if self.rate is not None else "rate unknown"
        lv = " and ".join(f"{v:g} g" for v in self.levels_g)
        return f"{how} {self.direction} {_fmt(self.f_low)}-{_fmt(self.f_high)} Hz {pace}, {lv}"

    # -- constructors ---------------------------------------------------------------------------------------

    @classmethod
    def from_spec(cls, spec) -> "Protocol":
        """From a generator spec: a :class:`classifier.generate.spec.Spec`, a path to a spec file, or a spec's
        TOML text. Raises :class:`classifier.generate.spec.SpecError` for a bad spec."""
        if not isinstance(spec, Spec):
            text = str(spec)
            spec = parse_spec(text) if "\n" in text or "[" in text else load_spec(text)
        p = spec.protocol
        direction = "both" if len(p.directions) == 2 else p.directions[0]
        stepped = p.kind == "stepped"
        return cls(kind=p.kind, f_low=float(spec.grid[0]), f_high=float(spec.grid[-1]), direction=direction,
                   rate=None if stepped else float(p.rate), dwell=float(p.dwell) if stepped else None,
                   levels_g=tuple(sorted(spec.excitation.levels_g)), g_n=float(spec.excitation.g_n),
                   step=float(p.step) if stepped else None, swept=(float(p.f_low), float(p.f_high)))

    @classmethod
    def from_model(cls, path: str | os.PathLike) -> "Protocol":
        """The training protocol recorded in a model file (the spec of its training data, stored in the
        manifest's ``info["data"]["sources"][i]["metadata"]["spec"]``).

        Raises ValueError when the manifest records no spec, or its sources were made with different
        protocols (one line naming the file).
        """
        info = read_manifest(path).get("info", {})
        found = []
        for src in info.get("data", {}).get("sources", []):
            text = (src.get("metadata") or {}).get("spec") if isinstance(src, dict) else None
            if text:
                found.append(cls.from_spec(text))
        if not found:
            raise ValueError(f"{path}: the model file records no training spec: its protocol is unknown")
        if any(p != found[0] for p in found[1:]):
            raise ValueError(f"{path}: the model was trained on data of different protocols: "
                             + "; ".join(sorted({p.describe() for p in found})))
        return found[0]

    @classmethod
    def from_curves(cls, curves: Iterable) -> "Protocol":
        """The protocol a set of curves was measured with (from each curve's ``meta["protocol"]``, else what
        the curve itself shows). The band is the one every curve covers; the rate the median of the curves'
        (None if any is unknown); the kind None if unknown or mixed. Raises ValueError for no curves or curves
        that share no band."""
        curves = list(curves)
        if not curves:
            raise ValueError("Protocol.from_curves needs at least one curve")
        ps = [curve_protocol(c) for c in curves]
        lo, hi = max(p["f_low_hz"] for p in ps), min(p["f_high_hz"] for p in ps)
        if not hi > lo:
            names = ", ".join(f"{c.source or '?'} {p['f_low_hz']:.2f}-{p['f_high_hz']:.2f} Hz"
                              for c, p in zip(curves, ps))
            raise ValueError(f"the curves share no frequency band ({names})")
        kinds = {p["kind"] for p in ps}
        kind = kinds.pop() if len(kinds) == 1 else None
        dirs = {p["direction"] for p in ps}
        rates = [p["rate_hz_s"] for p in ps]
        rate = None if kind == "stepped" or any(r is None for r in rates) else float(_median(rates))
        dwell = _median([p["dwell_s"] for p in ps]) if kind == "stepped" else None
        step = _median([p["step_hz"] for p in ps]) if kind == "stepped" else None
        g_ns = {p.get("g_n") for p in ps}
        starts = [p.get("f_start_hz") for p in ps]
        stops = [p.get("f_stop_hz") for p in ps]
        swept = None
        if all(v is not None for v in starts + stops):
            swept = (min(min(starts), min(stops)), max(max(starts), max(stops)))
        by_level: dict = {}
        for c, p in zip(curves, ps):
            by_level.setdefault(round(float(c.level_g), 3), []).append(p.get("level_g_measured") or c.level_g)
        # the measured level (3 significant digits) of each nominal level: what the base was really driven at
        levels = tuple(sorted(float(f"{_median(v):.3g}") for v in by_level.values()))
        return cls(kind=kind, f_low=float(lo), f_high=float(hi), direction=dirs.pop() if len(dirs) == 1 else "both",
                   rate=rate, dwell=dwell, levels_g=levels, g_n=g_ns.pop() if len(g_ns) == 1 else None, step=step,
                   swept=swept)

    def to_json(self) -> str:
        """Canonical JSON (sorted keys): the protocol's identity, e.g. for a cache key."""
        return json.dumps(self.as_dict(), sort_keys=True)


def curve_protocol(curve) -> dict:
    """The ``meta["protocol"]`` of a curve (:mod:`classifier.rig.sweep_law` keys); for a curve without one
    (the generator's, or made by hand) what it shows: its range, direction and level, and a rate stated in
    ``meta["rate_hz_per_s"]`` or ``meta["sweep_rate_hz_s"]`` (else None)."""
    meta = curve.meta or {}
    if isinstance(meta.get("protocol"), dict):
        return meta["protocol"]
    rate = meta.get("rate_hz_per_s", meta.get("sweep_rate_hz_s"))
    rate = float(rate) if rate is not None and math.isfinite(float(rate)) and float(rate) > 0 else None
    p = table_protocol(curve.frequency, curve.direction, float(curve.level_g), meta.get("g_n"), rate)
    if "dwell_s" in meta:
        p.update(kind="stepped", dwell_s=float(meta["dwell_s"]), step_hz=float(meta.get("step_hz", math.nan)))
    elif rate is not None:
        p["kind"] = "sweep"
    return p


def _median(values):
    vals = sorted(float(v) for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def _fmt(v) -> str:
    return "?" if v is None else f"{v:.4g}"


def load_protocol(path: str | os.PathLike) -> Protocol:
    """The protocol of a model file (``.clamp-model``) or a spec file (``.toml``)."""
    p = Path(path)
    return Protocol.from_spec(p) if p.suffix == ".toml" else Protocol.from_model(p)
