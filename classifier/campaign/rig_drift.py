"""The rig's session repeatability as the drift of a paired world: the campaign's repeat sessions
(:func:`.scatter.fit_repeatability`, per identified parameter) turned into the ``[pairs]`` sigmas of a generator
spec (:class:`~classifier.generate.spec.PairSpec`), so that the rig's baseline model is trained on sessions that
differ as much as this rig's re-measured clamps do.

Per session, in the identified parameters' fit scales (:data:`classifier.physics.rig_law.SCALES`):

* ``log f_n`` = 0.5 log k + const: the stiffness factor's sigma is twice the repeatability of log f_n;
* ``log zeta`` = log c - 0.5 log k + const: the damping's sigma is what remains of the repeatability of log zeta
  once the stiffness part is taken out;
* ``alpha`` = b / m and ``F_c``: the default world's drift, always, with a note giving the spread the pairs
  show: measured on simulated rigs, the identification's errors of these two are 8 to 33 times those it states
  (0.03-0.06 N of F_c), so their session spread measures the identification more than the clamp (on the default
  world it read a friction drift of 0.60 for a truth of 0.05, and the paired world built on it detected 0.45 of
  the large losses the shipped model detects at 0.65). A rig whose friction drifts more than the default is then
  caught by the threshold's check against the measured unchanged pairs (:mod:`.false_alarm`).

A stiffness or damping drift whose interval holds the default world's keeps the default (the campaign does not
refute it). Otherwise each sigma is the predictive spread of a new session given the repeatability estimated from the campaign's pairs
(:func:`.scatter.predictive_sd`: the estimate inflated by its degrees of freedom, the interval's upper end when
they are 2 or fewer), capped at the spec's 0.5: the campaign's few pairs can understate the drift, and a world too
repeatable flags unchanged clamps of the rig (the confidently wrong answer), which the threshold's check against the
measured unchanged pairs (:mod:`.false_alarm`) guards as well. (The first design took the intervals' upper ends:
on the default world that made the paired world more than twice as drifting as the truth, and the rig's baseline
model detected 0.34 of the losses the shipped one detects at 0.65, ``docs/rig-calibration-no-harm.md``.)
The sensor gain's sigma is the default's (1 %): the identification cannot tell a gain from damping, so a gain
drift of the rig is already inside the damping's sigma. Without repeat sessions the default world's drift is
kept, and the result says so.

Example
-------
>>> drift, notes = pair_drift({"n_clamps": 0, "parameters": {}}, [])
>>> drift["damping_sigma"], notes[0].startswith("no repeat session")
(0.03, True)
"""
from __future__ import annotations

import math

import numpy as np

from ..generate.spec import PAIR_DEFAULTS
from .identified import SCALES, IdentifiedSession
from .scatter import predictive_sd

__all__ = ["pair_drift", "DEFAULT_DRIFT", "MAX_SIGMA"]

#: the shipped paired world's drift (datasets/specs/pairs.toml): kept where the campaign measured none
DEFAULT_DRIFT = {"gain_sigma": 0.01, "stiffness_sigma": 0.003, "damping_sigma": 0.03, "cubic_sigma": 0.05,
                 "friction_sigma": 0.05}
#: the generator's largest drift sigma (a [pairs] sigma above it is refused)
MAX_SIGMA = 0.5


def _new_session(rep) -> float | None:
    """The predictive spread of a new session (:func:`.scatter.predictive_sd`), or None."""
    if rep is None or rep.sd is None:
        return None
    return predictive_sd(rep.sd, rep.interval, rep.df)


def _holds(rep, value: float) -> bool:
    """Whether the repeatability's interval holds ``value`` (the campaign does not refute it)."""
    return rep is not None and rep.interval is not None and rep.interval[0] <= value <= rep.interval[1]


def _median_abs(rows: list[IdentifiedSession], name: str) -> float:
    vals = [abs(r.y(name)) for r in rows if math.isfinite(r.y(name))]
    return float(np.median(vals)) if vals else math.nan


def pair_drift(repeatability: dict, rows: list[IdentifiedSession]) -> tuple[dict, list[str]]:
    """The ``[pairs]`` sigmas of the rig's paired world (module docstring) and notes of what was assumed.

    repeatability : :func:`.scatter.fit_repeatability`'s result. rows : the campaign's identified sessions (the
    re-measured clamps' median alpha and F_c make their absolute repeatabilities relative).
    """
    drift = dict(DEFAULT_DRIFT)
    if not repeatability.get("n_clamps"):
        return drift, ["no repeat session: the baseline model's session drift is the default world's assumption "
                       "(gain 1 %, stiffness 0.3 %, damping 3 %, softening 5 %, friction 5 %), not this rig's"]
    par = repeatability["parameters"]
    repeated = {r.clamp for r in rows if sum(x.clamp == r.clamp for x in rows) >= 2}
    again = [r for r in rows if r.clamp in repeated]
    notes = []
    fn, zeta = _new_session(par.get("f_n")), _new_session(par.get("zeta"))
    if fn is not None and not _holds(par.get("f_n"), DEFAULT_DRIFT["stiffness_sigma"] / 2.0):
        drift["stiffness_sigma"] = 2.0 * fn
    if zeta is not None:
        drift["damping_sigma"] = math.sqrt(max(zeta ** 2 - (fn or 0.0) ** 2, 0.0))
    for name, key, what in (("alpha", "cubic_sigma", "softening"), ("F_c", "friction_sigma", "friction")):
        up, scale = _new_session(par.get(name)), _median_abs(again, name)
        if up is None:
            continue
        spread = f"{up / scale:.2g} of their median" if scale > up else f"{up:.3g} in {SCALES[name][0]}'s unit"
        notes.append(f"the {what} drift is the default world's {DEFAULT_DRIFT[key]:g}: the session spread the "
                     f"repeat sessions show ({spread}) measures the identification more than the clamp (its "
                     "errors of alpha and F_c are many times those it states, docs/rig-calibration.md); the "
                     "threshold is held against the measured unchanged pairs instead")
    if zeta is not None and _holds(par.get("zeta"), DEFAULT_DRIFT["damping_sigma"]):
        drift["damping_sigma"] = DEFAULT_DRIFT["damping_sigma"]     # not refuted by the pairs: the default stands
    for key, v in drift.items():
        if v > MAX_SIGMA:
            notes.append(f"the measured {key.split('_')[0]} drift ({v:.2f}) exceeds the generator's {MAX_SIGMA}: "
                         f"capped (the rig's sessions differ more than any paired world can say)")
            drift[key] = MAX_SIGMA
    missing = [k for k, p in (("stiffness", "f_n"), ("damping", "zeta"), ("softening", "alpha"), ("friction", "F_c"))
               if _new_session(par.get(p)) is None]
    if missing:
        notes.append(f"the repeat sessions give no repeatability of {', '.join(missing)}: the default world's drift "
                     "is kept for it")
    assert set(drift) == set(k for k in PAIR_DEFAULTS if k.endswith("_sigma"))
    return {k: float(v) for k, v in drift.items()}, notes
