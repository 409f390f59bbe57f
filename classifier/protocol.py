"""The rig protocol as one value: how curves are, or were, measured (SI units; levels in g at the rig boundary).

One frozen :class:`Protocol` says all four things the package needs to say about a protocol:

- what a spec asks for (:func:`classifier.generate.spec.parse_spec` makes ``spec.protocol``);
- what the FMU runs (:func:`classifier.fmu.rig_protocol.run_sweep` / ``run_stepped`` take one, with its
  ``resolution`` and ``tolerance``; :meth:`Protocol.sweep` and :meth:`Protocol.stepped` make one for a run);
- what a recording measured (every curve of :mod:`classifier.rig` carries its own in ``curve.protocol``:
  one level, one direction; :meth:`Protocol.from_curves` combines a set of curves');
- what a model was trained on (the spec of its training data, :func:`classifier.model.protocol_domain.trained_protocol`).

They are compared in one place, :func:`refusals` (and :func:`caveats` for what does not refuse), with the
tolerances below. ``f_low``/``f_high`` are the band the curves cover (a spec: its grid; a set of curves: the
band every curve covers); ``swept`` the band the drive swept, low to high (a spec: its ``[protocol]`` band;
a recording: the fitted start and stop frequencies; None when unknown). A curve that states nothing (a curve
table without a rate, a curve made by hand) has the protocol its data show: :func:`protocol_of`.

Curves and files written before this type held the protocol in ``curve.meta`` (``"protocol"``,
``"rate_hz_per_s"``, ``"sweep_rate_hz_s"``, ``"g_n"``, ``"dwell_s"``, ...): :meth:`Protocol.from_meta` reads
those keys, and :class:`~classifier.curves.TransmissibilityCurve` does so for a curve made with them.

Tolerances of the comparison (measured with ``python -m classifier.studies.rate_sensitivity --assemblies 60``;
the table and the argument are in :mod:`classifier.model.protocol_domain`): the sweep rate +-:data:`RATE_TOL`,
the base amplitude (m/s^2) +-:data:`LEVEL_TOL`, the band :data:`BAND_TOL_HZ` short of each end, a stepped sine's
dwell :data:`DWELL_TOL` shorter and its step :data:`STEP_TOL` coarser; the direction never.

Example
-------
>>> p = Protocol("sweep", 111.0, 149.0, "up", 1.0, None, (1.0, 2.0), 9.8, swept=(110.0, 150.0))
>>> p.describe()
'sweep up 111-149 Hz at 1 Hz/s, 1 g and 2 g'
>>> Protocol.from_dict(p.as_dict()) == p
True
>>> q = Protocol("sweep", 111.0, 149.0, "up", 1.3, None, (1.0,), 9.8)
>>> refusals(p, q, "a.csv (1 g, up)")
['a.csv (1 g, up): swept at 1.3 Hz/s; the model was trained at 1 Hz/s (tolerance +-10 %)']
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields, replace
from typing import Iterable

import numpy as np

from .errors import ClampError
from .units import G_PAPER, G_STANDARD

KINDS = ("sweep", "stepped")
DIRECTIONS = ("up", "down", "both")
SWEEP_LAWS = ("linear", "log", "irregular")

#: relative sweep-rate tolerance
RATE_TOL = 0.10
#: relative tolerance of the base amplitude (m/s^2) against the nearest trained level
LEVEL_TOL = 0.01
#: Hz a curve may fall short of each end of the model's curve band (the reader drops ~2 windows at the ends)
BAND_TOL_HZ = 0.15
#: stepped sine: relative shortfall of the dwell and excess of the step that are tolerated
DWELL_TOL = 0.2
STEP_TOL = 0.2

#: Hz/s, the sweep rate taken for a curve that states none (the paper's protocol: 110-150 Hz at 1 Hz/s)
RATE_DEFAULT = 1.0
#: where a curve's sweep rate came from (``Protocol.rate_source``)
RATE_GIVEN = "given"
RATE_MEASURED = "measured by the rig reader"
RATE_STATED = "stated in the curve table"
RATE_ASSUMED = "assumed (the paper's protocol)"


class ProtocolError(ClampError, ValueError):
    """A protocol that cannot be: the message names the field and its value."""


@dataclass(frozen=True)
class Protocol:
    """A rig protocol (SI units).

    kind : ``"sweep"`` (linear sine sweep), ``"stepped"`` (stepped sine), or None (unknown: a curve table).
    f_low, f_high : Hz, the band the curves cover.
    direction : ``"up"``, ``"down"`` or ``"both"``.
    rate_hz_per_s : Hz/s, sweep rate; None for a stepped sine or when unknown (a curve table without time).
    dwell : s at each frequency of a stepped sine (else None).
    levels_g : base acceleration amplitudes (g), increasing; a curve's own: its measured level; empty: a run
        protocol, the level given per run.
    g_n : m/s^2 per g (None when the curves do not say).
    step : Hz between the frequencies of a stepped sine (else None).
    swept : (low, high) Hz of the drive's band, when known (else the drive swept ``f_low``-``f_high``).
    resolution : Hz between the points an FMU run records (a run protocol; else None).
    tolerance : relative tolerance of the FMU's integrator (a run protocol; else None).
    sweep_law : a measured sweep: ``"linear"``, ``"log"`` or ``"irregular"`` (:mod:`classifier.rig.sweep_law`).
    rate_fit_rms_hz : Hz, RMS residual of the straight line fitted to a measured sweep's frequency.
    log_rate_per_s : 1/s, d ln f / dt of a log sweep.
    rate_source : where ``rate_hz_per_s`` came from (:data:`RATE_GIVEN`, :data:`RATE_MEASURED`, ...).
    """

    kind: str | None
    f_low: float
    f_high: float
    direction: str
    rate_hz_per_s: float | None
    dwell: float | None
    levels_g: tuple[float, ...]
    g_n: float | None
    step: float | None = None
    swept: tuple[float, float] | None = None
    resolution: float | None = None
    tolerance: float | None = None
    sweep_law: str | None = None
    rate_fit_rms_hz: float | None = None
    log_rate_per_s: float | None = None
    rate_source: str | None = None

    def __post_init__(self):
        if self.kind not in KINDS + (None,):
            raise ProtocolError(f"Protocol.kind must be one of {KINDS} or None, not {self.kind!r}")
        if self.direction not in DIRECTIONS:
            raise ProtocolError(f"Protocol.direction must be one of {DIRECTIONS}, not {self.direction!r}")
        if not self.f_high > self.f_low > 0:
            raise ProtocolError(f"Protocol band {self.f_low!r}-{self.f_high!r} Hz: need 0 < f_low < f_high")
        if self.rate_hz_per_s is not None and not self.rate_hz_per_s > 0:
            raise ProtocolError(f"Protocol.rate_hz_per_s {self.rate_hz_per_s!r} Hz/s must be > 0 (or None)")
        if any(not v > 0 for v in self.levels_g):
            raise ProtocolError(f"Protocol.levels_g {self.levels_g!r}: every level must be > 0 g")
        if self.swept is not None and not self.swept[1] > self.swept[0]:
            raise ProtocolError(f"Protocol.swept {self.swept!r} Hz: need low < high")
        if self.sweep_law not in SWEEP_LAWS + (None,):
            raise ProtocolError(f"Protocol.sweep_law must be one of {SWEEP_LAWS} or None, not {self.sweep_law!r}")
        object.__setattr__(self, "levels_g", tuple(float(v) for v in self.levels_g))
        if self.swept is not None:
            object.__setattr__(self, "swept", (float(self.swept[0]), float(self.swept[1])))

    # -- what it says -------------------------------------------------------------------------------------

    @property
    def directions(self) -> tuple[str, ...]:
        """The directions swept, e.g. ``("up",)`` or ``("up", "down")``."""
        return ("up", "down") if self.direction == "both" else (self.direction,)

    @property
    def drive_band(self) -> tuple[float, float]:
        """(low, high) Hz the drive sweeps: ``swept``, else the curves' band."""
        return self.swept if self.swept is not None else (self.f_low, self.f_high)

    def start_stop(self, direction: str | None = None) -> tuple[float, float]:
        """(start, stop) Hz of the drive in ``direction`` (default: this protocol's, which must be one)."""
        direction = direction or self.direction
        if direction not in ("up", "down"):
            raise ProtocolError(f"direction must be 'up' or 'down', not {direction!r}")
        lo, hi = self.drive_band
        return (lo, hi) if direction == "up" else (hi, lo)

    def stepped_frequencies(self, direction: str = "up") -> np.ndarray:
        """A stepped sine's points in the order visited (Hz): every ``step`` Hz from the drive band's low end,
        the high end included."""
        lo, hi = self.drive_band
        n = int(np.floor((hi - lo) / self.step + 1e-9))
        f = lo + self.step * np.arange(n + 1)
        if f[-1] < hi - 1e-9:
            f = np.append(f, hi)
        return f if direction == "up" else f[::-1]

    def describe(self) -> str:
        """One line, e.g. ``sweep up 111-149 Hz at 1 Hz/s, 1 g and 2 g``."""
        how = {None: "kind unknown", "sweep": "sweep", "stepped": "stepped sine"}[self.kind]
        if self.kind == "stepped":
            pace = f"{_fmt(self.step)} Hz steps, {_fmt(self.dwell)} s dwell"
        else:
            pace = f"at {_fmt(self.rate_hz_per_s)} Hz/s" if self.rate_hz_per_s is not None else "rate unknown"
        lv = " and ".join(f"{v:g} g" for v in self.levels_g)
        return f"{how} {self.direction} {_fmt(self.f_low)}-{_fmt(self.f_high)} Hz {pace}, {lv}"

    def as_dict(self) -> dict:
        """JSON-able dict (tuples as lists); :meth:`from_dict` reads it back."""
        d = asdict(self)
        d["levels_g"] = list(self.levels_g)
        d["swept"] = list(self.swept) if self.swept is not None else None
        return d

    def to_json(self) -> str:
        """Canonical JSON (sorted keys): the protocol's identity."""
        return json.dumps(self.as_dict(), sort_keys=True)

    def without_run_settings(self) -> "Protocol":
        """The rig's protocol alone: the FMU's ``resolution`` and ``tolerance`` left out."""
        return replace(self, resolution=None, tolerance=None)

    # -- constructors ---------------------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, d: dict) -> "Protocol":
        """From :meth:`as_dict`'s dict; also from one written before the rate was ``rate_hz_per_s`` (``rate``).
        ProtocolError naming an unknown key."""
        d = dict(d)
        if "rate" in d:
            d.setdefault("rate_hz_per_s", d.pop("rate"))
        names = {f.name for f in fields(cls)}
        extra = sorted(set(d) - names)
        if extra:
            raise ProtocolError(f"a protocol has no field {extra[0]!r} (fields: {', '.join(sorted(names))})")
        d["levels_g"] = tuple(d.get("levels_g") or ())
        if d.get("swept") is not None:
            d["swept"] = tuple(d["swept"])
        return cls(**d)

    @classmethod
    def sweep(cls, f_low: float = 110.0, f_high: float = 150.0, rate_hz_per_s: float = 1.0,
              resolution: float = 0.05, g_n: float | None = None, tolerance: float = 1e-7,
              direction: str = "up") -> "Protocol":
        """A sine sweep for the FMU to run (the paper's 110-150 Hz at 1 Hz/s by default; ``g_n`` default
        the paper's 9.8 m/s^2 per g, to reproduce its tables); the level is given per run."""
        return cls("sweep", f_low, f_high, direction, rate_hz_per_s, None, (), G_PAPER if g_n is None else g_n,
                   resolution=resolution, tolerance=tolerance, rate_source=RATE_GIVEN)

    @classmethod
    def stepped(cls, f_low: float = 110.0, f_high: float = 150.0, step: float = 0.1, dwell: float = 0.5,
                g_n: float | None = None, tolerance: float = 3e-6, direction: str = "up") -> "Protocol":
        """A stepped sine for the FMU to run: points every ``step`` Hz, ``dwell`` s at each (rounded up to
        whole drive periods by the run); the level is given per run."""
        return cls("stepped", f_low, f_high, direction, None, dwell, (), G_PAPER if g_n is None else g_n,
                   step=step, tolerance=tolerance)

    @classmethod
    def from_meta(cls, meta: dict, frequency, direction: str, level_g: float) -> "Protocol":
        """The protocol of a curve written before curves carried one: from ``meta["protocol"]`` (the rig
        readers' dict: ``rate_hz_s``, ``f_low_hz``, ``f_start_hz``, ``level_g_measured``, ...), else from
        ``meta["rate_hz_per_s"]`` (given) or ``meta["sweep_rate_hz_s"]`` (measured or stated),
        ``meta["dwell_s"]``/``meta["step_hz"]`` (a stepped sine) and ``meta["g_n"]``, over the band the
        curve's ``frequency`` covers."""
        meta = meta or {}
        old = meta.get("protocol")
        if isinstance(old, dict):
            return _from_rig_dict(old, meta, frequency, direction, level_g)
        rate, source = _stated_rate(meta)
        lo, hi = _band(frequency)
        kind, dwell, step = ("sweep" if rate is not None else None), None, None
        if "dwell_s" in meta:
            kind, dwell, step = "stepped", float(meta["dwell_s"]), float(meta.get("step_hz", math.nan))
        g_n = meta.get("g_n")
        return cls(kind, lo, hi, direction, rate, dwell, (float(level_g),), None if g_n is None else float(g_n),
                   step=step, swept=_swept(meta.get("f_start_hz"), meta.get("f_stop_hz")), rate_source=source)

    @classmethod
    def from_curves(cls, curves: Iterable) -> "Protocol":
        """The protocol a set of curves was measured with (each curve's :func:`protocol_of`). The band is the one
        every curve covers; the rate the median of the curves' (None if any is unknown); the kind None if
        unknown or mixed; the levels the median measured level of each nominal one (3 significant digits).
        ProtocolError for no curves or curves that share no band."""
        curves = list(curves)
        if not curves:
            raise ProtocolError("Protocol.from_curves needs at least one curve")
        ps = [protocol_of(c) for c in curves]
        lo, hi = max(p.f_low for p in ps), min(p.f_high for p in ps)
        if not hi > lo:
            names = ", ".join(f"{c.source or '?'} {p.f_low:.2f}-{p.f_high:.2f} Hz" for c, p in zip(curves, ps))
            raise ProtocolError(f"the curves share no frequency band ({names})")
        kinds = {p.kind for p in ps}
        kind = kinds.pop() if len(kinds) == 1 else None
        dirs = {p.direction for p in ps}
        rates = [p.rate_hz_per_s for p in ps]
        rate = None if kind == "stepped" or any(r is None for r in rates) else float(_median(rates))
        dwell = _median([p.dwell for p in ps]) if kind == "stepped" else None
        step = _median([p.step for p in ps]) if kind == "stepped" else None
        g_ns = {p.g_n for p in ps}
        swept = None
        if all(p.swept is not None for p in ps):
            swept = (min(p.swept[0] for p in ps), max(p.swept[1] for p in ps))
        by_level: dict = {}
        for c, p in zip(curves, ps):
            by_level.setdefault(round(float(c.level_g), 3), []).append(p.levels_g[0] if p.levels_g else c.level_g)
        levels = tuple(sorted(float(f"{_median(v):.3g}") for v in by_level.values()))
        return cls(kind=kind, f_low=float(lo), f_high=float(hi), direction=dirs.pop() if len(dirs) == 1 else "both",
                   rate_hz_per_s=rate, dwell=dwell, levels_g=levels, g_n=g_ns.pop() if len(g_ns) == 1 else None,
                   step=step, swept=swept)


def protocol_of(curve) -> Protocol:
    """The protocol ``curve`` was measured with: the one it carries (``curve.protocol``), else what its data
    show (the band it covers, its direction and level; kind, rate and g_n unknown); ProtocolError for a curve
    whose data show no band (fewer than two frequencies) or no level."""
    if getattr(curve, "protocol", None) is not None:
        return curve.protocol
    return Protocol.from_meta({}, curve.frequency, curve.direction, curve.level_g)


def shown_by(frequency, direction: str, level_g: float) -> Protocol | None:
    """What a curve's data alone show of its protocol (its band, direction and level; nothing else known), or
    None when they show no protocol: fewer than two distinct finite frequencies > 0, or no level > 0."""
    f = np.asarray(frequency, float)
    f = f[np.isfinite(f) & (f > 0)]
    level = float(level_g)
    if f.size < 2 or not f.max() > f.min() or not (math.isfinite(level) and level > 0):
        return None
    return Protocol(None, float(f.min()), float(f.max()), direction, None, None, (level,), None)


def _band(frequency) -> tuple[float, float]:
    f = np.asarray(frequency, float)
    return float(np.nanmin(f)), float(np.nanmax(f))


def _swept(start, stop) -> tuple[float, float] | None:
    if start is None or stop is None:
        return None
    lo, hi = sorted((float(start), float(stop)))
    return (lo, hi) if hi > lo else None


def _positive(v) -> float | None:
    try:
        v = abs(float(v))
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) and v > 0 else None


def _stated_rate(meta: dict) -> tuple[float | None, str | None]:
    """(rate Hz/s, where it came from) from the old meta keys, else (None, None)."""
    read = RATE_STATED if meta.get("format") == "curve_table" else RATE_MEASURED
    for key, where in (("rate_hz_per_s", meta.get("rate_source", RATE_GIVEN)), ("sweep_rate_hz_s", read)):
        v = _positive(meta.get(key))
        if v is not None:
            return v, where
    return None, None


def _from_rig_dict(p: dict, meta: dict, frequency, direction: str, level_g: float) -> Protocol:
    """An old ``meta["protocol"]`` dict (:mod:`classifier.rig.sweep_law` keys) as a Protocol."""
    lo, hi = (float(p["f_low_hz"]), float(p["f_high_hz"])) if "f_low_hz" in p else _band(frequency)
    rate = _positive(p.get("rate_hz_s"))
    source = None
    if rate is not None:
        source = RATE_STATED if meta.get("format") == "curve_table" else RATE_MEASURED
    level = p.get("level_g_measured") or p.get("level_g") or level_g
    g_n = p.get("g_n")
    return Protocol(p.get("kind"), lo, hi, direction, rate, p.get("dwell_s"),
                    (float(level),), None if g_n is None else float(g_n), step=p.get("step_hz"),
                    swept=_swept(p.get("f_start_hz"), p.get("f_stop_hz")), sweep_law=p.get("sweep_law"),
                    rate_fit_rms_hz=p.get("rate_fit_rms_hz"), log_rate_per_s=p.get("log_rate_per_s"),
                    rate_source=source)


def _median(values):
    vals = sorted(float(v) for v in values if v is not None)
    if not vals:
        return None
    n = len(vals)
    return vals[n // 2] if n % 2 else 0.5 * (vals[n // 2 - 1] + vals[n // 2])


def _fmt(v) -> str:
    return "?" if v is None else f"{v:.4g}"


# -- the one comparison -----------------------------------------------------------------------------------

def _kind_word(kind: str | None) -> str:
    return {"sweep": "a sine sweep", "stepped": "a stepped sine"}.get(kind, "an unknown excitation")


def _level_refusal(trained: Protocol, measured: Protocol, name: str, level_g: float) -> str | None:
    if not trained.levels_g:
        return None
    g_t = trained.g_n if trained.g_n is not None else (measured.g_n or G_STANDARD)
    g_c = measured.g_n or g_t                          # a curve without g_n is taken in the model's g
    level = measured.levels_g[0] if measured.levels_g else level_g
    amp = float(level) * float(g_c)                    # m/s^2
    trained_amp = np.asarray(trained.levels_g, float) * g_t
    rel = np.abs(amp / trained_amp - 1.0)
    if float(rel.min()) <= LEVEL_TOL:
        return None
    names = " and ".join(f"{v:g} g" for v in trained.levels_g)
    return (f"{name}: base level {level:.3g} g ({amp:.3g} m/s^2); the model was trained at {names} "
            f"({', '.join(f'{a:.3g}' for a in trained_amp)} m/s^2, tolerance +-{100 * LEVEL_TOL:.0f} %)")


def _pace_refusals(trained: Protocol, m: Protocol, name: str) -> list[str]:
    """The rate of a sweep, the dwell and step of a stepped sine."""
    out = []
    law, rate = m.sweep_law, m.rate_hz_per_s
    if (trained.kind == "sweep" and m.kind in ("sweep", None) and law in (None, "linear") and rate is not None
            and trained.rate_hz_per_s is not None):              # a log sweep has no one rate: said apart
        if abs(rate / trained.rate_hz_per_s - 1.0) > RATE_TOL:
            out.append(f"{name}: swept at {rate:.3g} Hz/s; the model was trained at {trained.rate_hz_per_s:g} "
                       f"Hz/s (tolerance +-{100 * RATE_TOL:.0f} %)")
    if trained.kind == "stepped" and m.kind == "stepped":
        if m.dwell is not None and trained.dwell and m.dwell < trained.dwell * (1 - DWELL_TOL):
            out.append(f"{name}: dwells {m.dwell:.3g} s per frequency; the model was trained with "
                       f"{trained.dwell:g} s (at least {trained.dwell * (1 - DWELL_TOL):.3g} s tolerated)")
        if m.step is not None and trained.step and m.step > trained.step * (1 + STEP_TOL):
            out.append(f"{name}: steps of {m.step:.3g} Hz; the model was trained with {trained.step:g} Hz "
                       f"(at most {trained.step * (1 + STEP_TOL):.3g} Hz tolerated)")
    return out


def refusals(trained: Protocol, measured: Protocol, name: str, level_g: float | None = None) -> list[str]:
    """Why one curve measured with ``measured`` (one direction; a ``"both"`` is held direction by direction)
    lies outside the protocol a model was ``trained`` on: one line per reason, each starting with ``name`` and giving the curve's value against
    the model's (empty: inside). ``level_g`` is the curve's nominal level, used when ``measured`` has none."""
    out = []
    kind, law = measured.kind, measured.sweep_law
    if kind is not None and trained.kind is not None and kind != trained.kind:
        out.append(f"{name}: {_kind_word(kind)}; the model was trained on {_kind_word(trained.kind)}")
    if kind == "sweep" and law not in (None, "linear"):
        extra = (f", {measured.log_rate_per_s:.3g} 1/s in ln f" if law == "log" and measured.log_rate_per_s
                 else "")
        out.append(f"{name}: a {law} sweep (a straight line through frequency against time leaves "
                   f"{measured.rate_fit_rms_hz:.3g} Hz RMS{extra}); the model was trained on linear sweeps")
    outside = [d for d in measured.directions if d not in trained.directions]     # a "both" measured: each
    if outside:
        out.append(f"{name}: a {' and '.join(outside)}-sweep; the model was trained on "
                   f"{' and '.join(trained.directions)}-sweeps only")
    out += _pace_refusals(trained, measured, name)
    lo, hi = measured.f_low, measured.f_high
    if lo > trained.f_low + BAND_TOL_HZ or hi < trained.f_high - BAND_TOL_HZ:
        out.append(f"{name}: covers {lo:.2f}-{hi:.2f} Hz; the model's curves cover {trained.f_low:g}-"
                   f"{trained.f_high:g} Hz and its features are read on that band")
    level = _level_refusal(trained, measured, name, level_g)
    if level:
        out.append(level)
    return out


def caveats(trained: Protocol, measured: Protocol, name: str) -> list[str]:
    """What leaves a curve's answer standing but must be said: its sweep rate or its excitation unknown (a
    curve table has no time), taken to be the model's."""
    out = []
    if trained.kind == "sweep" and measured.kind in ("sweep", None) and measured.rate_hz_per_s is None:
        out.append(f"{name}: sweep rate unknown (a curve table has no time); the answer assumes the "
                   f"model's {trained.rate_hz_per_s:g} Hz/s")
    if measured.kind is None and trained.kind is not None:
        out.append(f"{name}: excitation unknown (a curve table); the answer assumes "
                   f"{_kind_word(trained.kind)} like the model's")
    return out
