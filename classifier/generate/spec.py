"""The dataset spec: a TOML file (``datasets/specs/*.toml``, fields in ``datasets/specs/README.md``).

:func:`load_spec` reads and validates a spec; every mistake raises :class:`SpecError` with one line
naming the file, the field and the value. Units: SI throughout (Hz, s, m, N m), except the base
levels, given in g at the rig boundary (``levels_g``) with the value of one g in ``g_n`` (m/s^2).

Example
-------
>>> spec = load_spec("datasets/specs/small.toml")                     # doctest: +SKIP
>>> spec.samples, spec.excitation.levels_g, spec.curve_keys()         # doctest: +SKIP
(12, (1.0, 2.0), ['up_1g', 'up_2g'])
"""
from __future__ import annotations

import importlib

import hashlib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..units import G_PAPER
from .. import limits
from ..errors import ClampError
from ..physics.rig_law import RigLaw
from ..protocol import Protocol

SCATTERED = ("nut_factor", "k", "c", "b", "F_c", "m", "clearance")
DISTRIBUTIONS = ("uniform", "log-uniform", "choice")
PROTOCOLS = ("sweep", "stepped")
DIRECTIONS = {"up": ("up",), "down": ("down",), "both": ("up", "down")}
#: clamp laws a spec may name ([dataset] law): the calibrated default, and an alternative calibrated to the
#: same Tables 3-5 but different between and beyond them (a test set for "a law this project did not fit").
LAWS = {"calibrated": "classifier.physics.clamp_law", "alternative": "classifier.physics.clamp_law_alt",
        "rig": "classifier.physics.rig_law"}   # "rig": the [rig_law] table of the spec (clamp calibrate writes it)


class SpecError(ClampError, ValueError):
    """A spec that cannot be used; the message is one line naming file, field and value."""


@dataclass(frozen=True)
class Draw:
    """How one labelled quantity is drawn: ``uniform`` or ``log-uniform`` on [low, high], or
    ``choice`` among ``values`` (equal probability)."""

    distribution: str
    low: float = math.nan
    high: float = math.nan
    values: tuple[float, ...] = ()

    def sample(self, rng: np.random.Generator) -> float:
        """One value. Always consumes exactly one uniform variate of ``rng`` (keeps streams aligned)."""
        u = rng.random()
        if self.distribution == "uniform":
            return self.low + (self.high - self.low) * u
        if self.distribution == "log-uniform":
            return math.exp(math.log(self.low) + (math.log(self.high) - math.log(self.low)) * u)
        return self.values[min(int(u * len(self.values)), len(self.values) - 1)]


@dataclass(frozen=True)
class Excitation:
    levels_g: tuple[float, ...]  # base acceleration amplitudes, g
    g_n: float                   # m/s^2 per g


@dataclass(frozen=True)
class PairSpec:
    """Paired sessions (table ``[pairs]``): one assembly measured at installation and again after a
    preload loss, with the rig's repeatability between the sessions.

    unchanged_share : probability (0..1) that the clamp lost nothing between the sessions.
    loss : how the lost fraction of the preload is drawn when it did (a :class:`Draw` in (0, 1)); the
        remaining preload is the torque tau_now = tau_install (1 - loss) at the installation's nut factor.
    gain_sigma : lognormal sigma of each session's sensor gain (re-mounting), multiplying its
        transmissibility (-).
    stiffness_sigma : lognormal sigma of each session's stiffness factor on k (temperature) (-).
    damping_sigma, cubic_sigma, friction_sigma : lognormal sigmas of each session's drift of the viscous
        damping c, the cubic stiffness b (softening) and the Coulomb friction F_c (-; 0: no drift), drawn
        from the pair's own drift stream (:func:`classifier.generate.pairs.drift_factors`).
    """

    unchanged_share: float
    loss: Draw
    gain_sigma: float
    stiffness_sigma: float
    damping_sigma: float = 0.0
    cubic_sigma: float = 0.0
    friction_sigma: float = 0.0


#: the drift sigmas of one session (the [session] table of a single-session spec; the same names in [pairs])
SESSION_SIGMAS = ("gain_sigma", "stiffness_sigma", "damping_sigma", "cubic_sigma", "friction_sigma")

#: defaults of the [pairs] table (datasets/specs/README.md says where each comes from)
PAIR_DEFAULTS = {"unchanged_share": 0.3, "loss": Draw("uniform", 0.02, 0.93), "gain_sigma": 0.01,
                 "stiffness_sigma": 0.003, "damping_sigma": 0.0, "cubic_sigma": 0.0, "friction_sigma": 0.0}


@dataclass(frozen=True)
class Spec:
    """A validated spec. ``text`` is the file's exact content (hashed into the dataset's metadata)."""

    path: str
    text: str
    name: str
    samples: int
    seed: int
    by: str                      # "torque" or "clearance": which label is drawn
    torque: Draw | None          # N m
    clearance: Draw | None       # m
    scatter: dict                # parameter -> "law" or a lognormal sigma (float >= 0)
    scatter_scale: float         # multiplies every "law" sigma
    excitation: Excitation
    protocol: Protocol           # what the spec asks for: the grid's band, the drive's band as ``swept``
    grid: np.ndarray             # Hz, increasing
    noise_rel: float             # relative sensor noise on stored transmissibility (1 sigma)
    law: str = "calibrated"      # the clamp law the assemblies follow: a key of LAWS
    pairs: PairSpec | None = None  # paired sessions ([pairs]); None: one session per sample
    rig_law: object | None = None  # law "rig": the RigLaw of the [rig_law] table
    session: dict | None = None  # [session]: one session's own drift (SESSION_SIGMAS); None: none

    def law_module(self):
        """The clamp law this spec names: a module of :data:`LAWS` (imported on use), or for ``law = "rig"`` the
        :class:`~classifier.physics.rig_law.RigLaw` of its ``[rig_law]`` table."""
        if self.law == "rig":
            return self.rig_law
        return importlib.import_module(LAWS[self.law])

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.text.encode()).hexdigest()

    def curve_keys(self) -> list[str]:
        """Names of the stored curves, one per (direction, level), e.g. ``up_1g``."""
        return [curve_key(d, lv) for lv in self.excitation.levels_g for d in self.protocol.directions]


def curve_key(direction: str, level_g: float) -> str:
    """``curve_key("up", 1.0) == "up_1g"``; ``curve_key("down", 1.5) == "down_1.5g"``."""
    return f"{direction}_{level_g:g}g"


class _Reader:
    """Typed access to a TOML table with errors naming file and dotted field."""

    def __init__(self, path: str, data: dict, prefix: str = ""):
        self.path, self.data, self.prefix = path, data, prefix
        self.used: set[str] = set()

    def fail(self, key: str, why: str):
        raise SpecError(f"{self.path}: {self.prefix}{key}: {why}")

    def table(self, key: str, required: bool = True) -> "_Reader | None":
        self.used.add(key)
        if key not in self.data:
            if required:
                self.fail(key, "missing table")
            return None
        if not isinstance(self.data[key], dict):
            self.fail(key, f"expected a table [{self.prefix}{key}], got {self.data[key]!r}")
        return _Reader(self.path, self.data[key], f"{self.prefix}{key}.")

    def get(self, key: str, kind, default=None, required: bool = False):
        self.used.add(key)
        if key not in self.data:
            if required:
                self.fail(key, "missing")
            return default
        v = self.data[key]
        if kind is float and isinstance(v, int) and not isinstance(v, bool):
            v = float(v)
        if kind is int and isinstance(v, bool) or not isinstance(v, kind):
            self.fail(key, f"expected {getattr(kind, '__name__', kind)}, got {v!r}")
        return v

    def number(self, key, default=None, required=False, low=None, high=None, low_open=False):
        v = self.get(key, float, default, required)
        if v is None:
            return v
        if not math.isfinite(v):
            self.fail(key, f"{v!r} is not finite")
        if low is not None and (v < low or (low_open and v == low)):
            self.fail(key, f"{v!r} must be {'>' if low_open else '>='} {low}")
        if high is not None and v > high:
            self.fail(key, f"{v!r} must be <= {high}")
        return v

    def choice(self, key, options, default=None, required=False):
        v = self.get(key, str, default, required)
        if v is not None and v not in options:
            self.fail(key, f"{v!r} is not one of {', '.join(map(repr, options))}")
        return v

    def finish(self):
        extra = sorted(set(self.data) - self.used)
        if extra:
            self.fail(extra[0], "unknown field (see datasets/specs/README.md)")


def _draw(r: _Reader, low_limit: float, high_limit: float, unit: str) -> Draw:
    dist = r.choice("distribution", DISTRIBUTIONS, required=True)
    if dist == "choice":
        values = r.get("values", list, required=True)
        if not values:
            r.fail("values", "empty list")
        out = []
        for v in values:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (low_limit < v <= high_limit):
                r.fail("values", f"{v!r} is not a number in ({low_limit:g}, {high_limit:g}] {unit}")
            out.append(float(v))
        r.finish()
        return Draw(dist, values=tuple(out))
    low = r.number("min", required=True, low=low_limit, low_open=True, high=high_limit)
    high = r.number("max", required=True, low=low_limit, low_open=True, high=high_limit)
    if not high > low:
        r.fail("max", f"{high!r} must exceed min = {low!r}")
    r.finish()
    return Draw(dist, low, high)


def _scatter(r: _Reader | None) -> tuple[dict, float]:
    out = {name: "law" for name in SCATTERED}
    if r is None:
        return out, 1.0
    scale = r.number("scale", 1.0, low=0.0)
    for name in SCATTERED:
        v = r.get(name, (str, int, float), "law")
        if isinstance(v, bool):
            r.fail(name, f"expected \"law\" or a sigma >= 0, got {v!r}")
        if isinstance(v, str):
            if v != "law":
                r.fail(name, f"expected \"law\" or a sigma >= 0, got {v!r}")
        elif not (math.isfinite(v) and 0.0 <= v <= 3.0):
            r.fail(name, f"sigma {v!r} must be in [0, 3]")
        out[name] = v if isinstance(v, str) else float(v)
    r.finish()
    return out, scale


def parse_spec(text: str, path: str = "<spec>") -> Spec:
    """Validate spec ``text`` (TOML); ``path`` names it in error messages."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path}: not valid TOML: {exc}") from None
    top = _Reader(path, data)

    ds = top.table("dataset")
    name = ds.get("name", str, Path(path).stem)
    samples = ds.get("samples", int, required=True)
    if samples < 1:
        ds.fail("samples", f"{samples!r} must be >= 1")
    seed = ds.get("seed", int, required=True)
    if seed < 0:
        ds.fail("seed", f"{seed!r} must be >= 0")
    by = ds.choice("by", ("torque", "clearance"), "torque")
    law = ds.choice("law", tuple(LAWS), "calibrated")
    ds.finish()

    t = top.table("torque", required=by == "torque")
    torque = _draw(t, 0.0, 15.0, "N m") if t is not None else None
    c = top.table("clearance", required=by == "clearance")
    clearance = _draw(c, 0.0, 1e-2, "m") if c is not None else None
    scatter, scale = _scatter(top.table("scatter", required=False))

    ex = top.table("excitation")
    levels = ex.get("levels_g", list, [1.0, 2.0])
    if not levels:
        ex.fail("levels_g", "empty list")
    for v in levels:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0.0 < v <= 50.0):
            ex.fail("levels_g", f"{v!r} is not a level in (0, 50] g")
    if len(set(levels)) != len(levels):
        ex.fail("levels_g", f"{levels!r} repeats a level")
    g_n = ex.number("g_n", G_PAPER, low=1.0, high=100.0)
    ex.finish()

    pr = top.table("protocol")
    kind = pr.choice("kind", PROTOCOLS, "sweep")
    f_low = pr.number("f_low", 110.0, low=1.0, high=1e4)
    f_high = pr.number("f_high", 150.0, low=1.0, high=1e4)
    if not f_high > f_low:
        pr.fail("f_high", f"{f_high!r} must exceed f_low = {f_low!r}")
    direction = pr.choice("direction", tuple(DIRECTIONS), "up")
    rate = pr.number("rate", 1.0, low=0.0, low_open=True, high=100.0)
    step = pr.number("step", 0.1, low=0.0, low_open=True, high=f_high - f_low)
    dwell = pr.number("dwell", 0.5, low=0.0, low_open=True, high=100.0)
    resolution = pr.number("resolution", 0.05, low=0.0, low_open=True, high=f_high - f_low)
    tolerance = pr.number("tolerance", 3e-6, low=1e-12, high=1e-3)
    pr.finish()

    gr = top.table("grid")
    g_lo = gr.number("f_min", required=True)
    g_hi = gr.number("f_max", required=True)
    g_step = gr.number("step", required=True, low=0.0, low_open=True)
    if not (f_low <= g_lo < g_hi <= f_high):
        gr.fail("f_min", f"the grid [{g_lo:g}, {g_hi:g}] Hz must lie inside the protocol band "
                         f"[{f_low:g}, {f_high:g}] Hz with f_min < f_max")
    n = int(round((g_hi - g_lo) / g_step)) + 1
    if n < 5 or n > 100_000:
        gr.fail("step", f"{g_step!r} Hz gives {n} grid points; need 5..100000")
    if kind == "sweep" and g_step < resolution * 0.999:
        gr.fail("step", f"{g_step!r} Hz is finer than protocol.resolution = {resolution!r} Hz")
    gr.finish()
    grid = np.round(g_lo + g_step * np.arange(n), 9)
    grid = grid[grid <= g_hi + 1e-9]
    stepped = kind == "stepped"
    protocol = Protocol(kind, float(grid[0]), float(grid[-1]), direction, None if stepped else rate,
                        dwell if stepped else None, tuple(sorted(float(v) for v in levels)), g_n,
                        step=step if stepped else None, swept=(f_low, f_high), resolution=resolution,
                        tolerance=tolerance)

    no = top.table("noise", required=False)
    noise_rel = 0.0
    if no is not None:
        noise_rel = no.number("transmissibility_rel", 0.0, low=0.0, high=0.5)
        no.finish()
    pairs = _pairs(top.table("pairs", required=False), by, torque)
    session = _session(top.table("session", required=False), pairs)
    rig_law = _rig_law(top, law)
    top.finish()
    return Spec(path, text, name, samples, seed, by, torque, clearance, scatter, scale,
                Excitation(tuple(float(v) for v in levels), g_n), protocol, grid, noise_rel, law, pairs, rig_law,
                session)


def _session(r: _Reader | None, pairs: PairSpec | None) -> dict | None:
    """The [session] table: the drift of the one session each sample is (lognormal sigmas, 0 to 0.5)."""
    if r is None:
        return None
    if pairs is not None:
        raise SpecError(f"{r.path}: session: a paired spec's sessions drift by the [pairs] sigmas; "
                        "[session] is for single-session specs")
    out = {k: float(r.number(k, 0.0, low=0.0, high=0.5)) for k in SESSION_SIGMAS}
    r.finish()
    return out


def _rig_law(top: "_Reader", law: str):
    """The [rig_law] table: required with ``law = "rig"``, refused otherwise."""
    table = top.table("rig_law", required=law == "rig")
    if table is None:
        return None
    if law != "rig":
        top.fail("rig_law", 'a [rig_law] table needs dataset.law = "rig"')
    table.used.update(table.data)
    try:
        return RigLaw.from_dict(table.data)
    except ValueError as exc:
        raise SpecError(f"{top.path}: {exc}") from None


def _draw_range(d: Draw) -> tuple[float, float]:
    return (min(d.values), max(d.values)) if d.distribution == "choice" else (d.low, d.high)


def _pairs(r: _Reader | None, by: str, torque: Draw | None) -> PairSpec | None:
    """The [pairs] table: [torque] is then the installation torque."""
    if r is None:
        return None
    if by != "torque":
        raise SpecError(f"{r.path}: pairs: paired sessions need dataset.by = \"torque\" (the installation "
                        f"torque), got {by!r}")
    d = PAIR_DEFAULTS
    share = r.number("unchanged_share", d["unchanged_share"], low=0.0, high=1.0)
    lt = r.table("loss", required=False)
    loss = d["loss"] if lt is None else _draw(lt, 0.0, 1.0, "(fraction of the preload)")
    if _draw_range(loss)[1] >= 1.0:
        r.fail("loss.max", f"{_draw_range(loss)[1]!r}: a loss fraction must stay below 1 (no preload left)")
    gain = r.number("gain_sigma", d["gain_sigma"], low=0.0, high=0.5)
    stiff = r.number("stiffness_sigma", d["stiffness_sigma"], low=0.0, high=0.5)
    drift = [r.number(f"{n}_sigma", d[f"{n}_sigma"], low=0.0, high=0.5) for n in ("damping", "cubic", "friction")]
    r.finish()
    lowest = _draw_range(torque)[0] * (1.0 - _draw_range(loss)[1])
    if lowest < 0.5 - 1e-12:
        r.fail("loss", f"torque.min x (1 - loss max) = {lowest:.3g} N m is below the law's range (0.5 N m)")
    return PairSpec(float(share), loss, float(gain), float(stiff), *map(float, drift))


def spec_protocol(spec) -> Protocol:
    """The protocol a spec asks for (``spec.protocol``): of a :class:`Spec`, a spec file (path or bundled
    name) or a spec's TOML text. Raises :class:`SpecError` for a bad spec.

    >>> p = spec_protocol("datasets/specs/default.toml")
    >>> p.kind, p.f_low, p.f_high, p.direction, p.rate_hz_per_s, p.levels_g, p.g_n, p.swept
    ('sweep', 111.0, 149.0, 'up', 1.0, (1.0, 2.0), 9.8, (110.0, 150.0))
    """
    if not isinstance(spec, Spec):
        text = str(spec)
        spec = parse_spec(text) if "\n" in text or "[" in text else load_spec(text)
    return spec.protocol


def bundled_specs() -> list[str]:
    """Names of the specs that ship with the package (``datasets/specs/*.toml``: the checkout's or a
    wheel's copy), e.g. ``["default", "demo", ...]``."""
    from ..resources import data_file

    return sorted(f.stem for f in data_file("specs").glob("*.toml"))


def spec_path(spec: str | Path) -> Path:
    """The file of ``spec``: a path as given, or the name of a bundled spec (``"default"``, ``"demo.toml"``)
    when no such file exists and the name has no folder part.

    >>> spec_path("demo").name
    'demo.toml'
    """
    p = Path(spec)
    if p.exists() or len(p.parts) != 1:
        return p
    from ..resources import data_file

    bundled = data_file(f"specs/{p.stem}.toml")
    return bundled if p.suffix in ("", ".toml") and bundled.is_file() else p


def load_spec(path: str | Path) -> Spec:
    """Read and validate a spec file, or a bundled spec by name (:func:`spec_path`); raises
    :class:`SpecError` (one line) on any mistake, a missing spec with the names of the bundled ones."""
    p = spec_path(path)
    try:
        limits.check_file_size(p, limits.SPEC_BYTES, "the spec")
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError(f"{p}: cannot read the spec: no such file (the bundled specs, by name: "
                        f"{', '.join(bundled_specs())})") from None
    except limits.LimitError as exc:
        raise SpecError(f"{p}: {exc}") from None
    except OSError as exc:
        raise SpecError(f"{p}: cannot read the spec: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise SpecError(f"{p}: not a text (UTF-8) file: byte {exc.start} cannot be decoded") from None
    return parse_spec(text, str(p))
