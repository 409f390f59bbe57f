"""The candidate rig protocols of the protocol study (issue 17) and the generator specs that run them.

A :class:`Candidate` is one protocol a rig can run: kind (linear sine sweep or stepped sine), band, sweep
direction(s), rate (Hz/s) or step (Hz) and dwell (s), and the base levels (g). :func:`spec_text` writes the
generator spec (TOML, ``datasets/specs/README.md``) of a candidate: a single-session set (torque log-uniform
0.5-12 N m, as ``default.toml``) or a paired set (installation 7.5-12 N m and a preload loss, as
``pairs.toml``). Everything else (scatter, noise, g_n, tolerance, the pair repeatability) is the default
specs', so the candidates differ in the protocol only; and the same seed gives the same assemblies in every
candidate's files (a sample is drawn from the seed and its index alone), so differences between protocols
are paired comparisons on the same clamps.

:func:`rig_minutes` is the rig time a candidate costs one session: the sum of the sweep durations (band /
rate) or of the stepped sine's points x dwell (each dwell rounded up to whole drive periods, as the
generator runs it), plus :data:`SETTLING_S` per curve (setting the level, the start-up transient before a
sweep, the shaker's settling before a stepped sine).

Example
-------
>>> c = CANDIDATES["paper"]
>>> c.describe(), round(rig_minutes(c), 2)
('sweep up 110-150 Hz at 1 Hz/s, 1 g and 2 g', 2.33)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

#: s of settling allowance per curve (level set, start-up transient, shaker settling); an assumption,
#: stated in docs/protocol-study.md
SETTLING_S = 30.0
#: Hz kept clear of each end of a sweep band in the stored grid (the sweep's start-up transient)
EDGE_HZ = 1.0
#: Hz between stored grid points (the default spec's)
GRID_STEP_HZ = 0.1

#: the default seeds of the study's four files per candidate (single-session train/test, pairs train/test)
SEEDS = {"train": 17001, "test": 17002, "pairs_train": 17003, "pairs_test": 17004}


@dataclass(frozen=True)
class Candidate:
    """One rig protocol (SI; levels in g at the rig boundary).

    kind : ``"sweep"`` or ``"stepped"``. f_low, f_high : Hz. direction : ``"up"``, ``"down"`` or ``"both"``.
    rate : Hz/s (sweep). step : Hz, dwell : s (stepped). levels_g : base acceleration amplitudes (g).
    why : one line, what the candidate tests.
    """

    name: str
    kind: str = "sweep"
    f_low: float = 110.0
    f_high: float = 150.0
    direction: str = "up"
    rate: float = 1.0
    step: float = 0.25
    dwell: float = 1.0
    levels_g: tuple[float, ...] = (1.0, 2.0)
    why: str = field(default="", compare=False)

    @property
    def directions(self) -> tuple[str, ...]:
        return ("up", "down") if self.direction == "both" else (self.direction,)

    def describe(self) -> str:
        """One line, e.g. ``sweep up 110-150 Hz at 1 Hz/s, 1 g and 2 g``."""
        pace = (f"at {self.rate:g} Hz/s" if self.kind == "sweep"
                else f"{self.step:g} Hz steps, {self.dwell:g} s dwell")
        how = "sweep" if self.kind == "sweep" else "stepped sine"
        lv = " and ".join(f"{v:g} g" for v in self.levels_g)
        return f"{how} {self.direction} {self.f_low:g}-{self.f_high:g} Hz {pace}, {lv}"


def _c(name, why, **kw) -> Candidate:
    return Candidate(name=name, why=why, **kw)


#: the candidates, the paper's rig protocol first (the reference of every paired comparison). ``why`` is written
#: into the spec text (and so its hash): changing it regenerates the cached data of the study
CANDIDATES: dict[str, Candidate] = {c.name: c for c in (
    _c("paper", "the paper's rig protocol (Sec. III): the reference"),
    _c("four_levels", "levels 0.5, 1, 2, 4 g: the backbone and the damping's amplitude law over a wider range",
       levels_g=(0.5, 1.0, 2.0, 4.0)),
    _c("up_down", "up and down sweeps: the jump and hysteresis of the softening support", direction="both"),
    _c("rate_0.5", "half the sweep rate: closer to steady state, twice the time", rate=0.5),
    _c("rate_2", "twice the sweep rate: half the time", rate=2.0),
    _c("stepped", "stepped sine, 0.25 Hz steps with 1 s dwell: steady-state points", kind="stepped"),
    _c("narrow", "a band 120-150 Hz around the resonances (1 g: 121-149 Hz over the training set) at "
       "0.5 Hz/s: the time spent near the peak", f_low=120.0, rate=0.5),
    _c("four_levels_rate_2", "four levels at twice the rate: the paper's time, twice the levels",
       levels_g=(0.5, 1.0, 2.0, 4.0), rate=2.0),
    _c("narrow_four_levels", "four levels on the narrow band at 1 Hz/s", f_low=120.0,
       levels_g=(0.5, 1.0, 2.0, 4.0)),
    _c("up_down_four_levels_rate_2", "up and down at four levels, 2 Hz/s", direction="both",
       levels_g=(0.5, 1.0, 2.0, 4.0), rate=2.0),
)}


def stepped_points(c: Candidate) -> np.ndarray:
    """The stepped sine's frequencies (Hz), as a stepped ``classifier.protocol.Protocol`` visits
    them going up: every ``step`` from f_low, f_high included."""
    n = int(math.floor((c.f_high - c.f_low) / c.step + 1e-9))
    f = c.f_low + c.step * np.arange(n + 1)
    return f if f[-1] >= c.f_high - 1e-9 else np.append(f, c.f_high)


def curve_seconds(c: Candidate) -> float:
    """s of excitation for one curve (one level, one direction), settling not included."""
    if c.kind == "sweep":
        return (c.f_high - c.f_low) / c.rate
    f = stepped_points(c)
    periods = np.maximum(2, np.ceil(c.dwell * f - 1e-9))   # the generator's whole drive periods per point
    return float(np.sum(periods / f))


def rig_minutes(c: Candidate, settling_s: float = SETTLING_S) -> float:
    """Minutes of rig time of one session: every curve's excitation plus ``settling_s`` per curve."""
    n_curves = len(c.levels_g) * len(c.directions)
    return n_curves * (curve_seconds(c) + settling_s) / 60.0


def _grid(c: Candidate) -> tuple[float, float]:
    """(f_min, f_max) Hz of the stored grid: the band with EDGE_HZ clear of each end of a sweep (a stepped
    sine has no sweep transient, but the same grid keeps candidates comparable)."""
    return c.f_low + EDGE_HZ, c.f_high - EDGE_HZ


def spec_text(c: Candidate, samples: int, seed: int, paired: bool = False) -> str:
    """The generator spec (TOML) of candidate ``c``: ``samples`` assemblies (pairs if ``paired``)."""
    g_lo, g_hi = _grid(c)
    lines = [f"# protocol study (issue 17), candidate {c.name!r}: {c.describe()}",
             f"# {c.why}" if c.why else "#", "# written by classifier.studies.protocol_study_specs.spec_text", "",
             "[dataset]", f'name = "{c.name}{"_pairs" if paired else ""}"', f"samples = {int(samples)}",
             f"seed = {int(seed)}", 'by = "torque"', "", "[torque]", 'distribution = "log-uniform"']
    if paired:
        lines += ["min = 7.5", "max = 12.0", "", "[pairs]", "unchanged_share = 0.3", "gain_sigma = 0.01",
                  "stiffness_sigma = 0.003", "", "[pairs.loss]", 'distribution = "uniform"', "min = 0.02",
                  "max = 0.93"]
    else:
        lines += ["min = 0.5", "max = 12.0"]
    levels = ", ".join(f"{v:g}" for v in c.levels_g)
    lines += ["", "[excitation]", f"levels_g = [{levels}]", "g_n = 9.8", "", "[protocol]",
              f'kind = "{c.kind}"', f"f_low = {c.f_low:g}", f"f_high = {c.f_high:g}", f'direction = "{c.direction}"']
    if c.kind == "sweep":
        lines += [f"rate = {c.rate:g}", "resolution = 0.05"]
    else:
        lines += [f"step = {c.step:g}", f"dwell = {c.dwell:g}"]
    lines += ["tolerance = 3e-6", "", "[grid]", f"f_min = {g_lo:g}", f"f_max = {g_hi:g}",
              f"step = {GRID_STEP_HZ:g}", "", "[noise]", "transmissibility_rel = 0.005", ""]
    return "\n".join(lines)


def with_changes(c: Candidate, **kw) -> Candidate:
    """A copy of ``c`` with fields changed (e.g. a test's shorter band)."""
    return replace(c, **kw)


#: the candidates of the default study (``python -m classifier.studies.protocol_study``), in table order
DEFAULT_CANDIDATES: tuple[str, ...] = ("paper", "rate_2", "four_levels_rate_2", "narrow", "rate_0.5",
                                       "four_levels", "up_down", "stepped")


def write_specs(folder="out/protocol_study_specs", samples: int = 400, pairs: int = 400) -> list[str]:
    """Write every candidate's single-session and paired training spec into ``folder`` (``NAME.toml``,
    ``NAME_pairs.toml``, the default study's sizes and seeds); returns the paths."""
    out = []
    Path(folder).mkdir(parents=True, exist_ok=True)
    for name, c in CANDIDATES.items():
        for suffix, text in (("", spec_text(c, samples, SEEDS["train"])),
                             ("_pairs", spec_text(c, pairs, SEEDS["pairs_train"], paired=True))):
            p = Path(folder) / f"{name}{suffix}.toml"
            p.write_text(text, encoding="utf-8")
            out.append(str(p))
    return out
