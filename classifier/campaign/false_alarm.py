"""The rig baseline model's change threshold held against the campaign's own unchanged pairs: clamps measured
twice, untouched between the sessions, are what a false alarm is made of.

The threshold of a :class:`~classifier.model.baseline.BaselineModel` is the split-conformal ``1 - false_alarm``
quantile of its simulated unchanged pairs' statistic. The campaign's ``n`` measured unchanged pairs then give

* ``k`` of them flagged, and the Clopper-Pearson interval of the rig's false-alarm rate (at :data:`LEVEL`): with
  8 pairs and none flagged it is 0-0.31, so a few pairs can refute a stated 2 % but never confirm it, and the
  result says so;
* a test of the stated rate: ``P(K >= k)`` under Binomial(n, false_alarm). Below :data:`REFUTED_BELOW` the rig's
  sessions differ more than the model's world: the threshold is raised, to the measured pairs' own conformal
  quantile when there are enough of them (``n >= 1 / false_alarm - 1``, 49 at 2 %) and else to just above their
  largest statistic, and the stated rate is withdrawn (unknown), with a warning;
* with enough pairs and no refutation, the threshold becomes the larger of the simulated one and the measured
  pairs' conformal quantile (the rig's drift was fitted to these same pairs, so they may look more repeatable
  than new ones: they can only raise the threshold).

Example
-------
>>> r = check_threshold([0.1, 0.2, 0.15, 0.3], threshold=1.0, false_alarm=0.02)
>>> r["flagged"], r["interval"], r["status"]
(0, [0.0, 0.527], 'consistent')
>>> check_threshold([2.0, 3.0, 0.1], threshold=1.0, false_alarm=0.02)["status"]
'raised'
"""
from __future__ import annotations

import math

import numpy as np
from scipy.stats import beta, binom

from ..model.baseline import conformal_quantile

__all__ = ["check_threshold", "clopper_pearson", "LEVEL", "REFUTED_BELOW"]

#: coverage of the false-alarm rate's interval
LEVEL = 0.9
#: the stated false-alarm rate is refuted when P(K >= k) under it falls below this
REFUTED_BELOW = 0.05


def clopper_pearson(k: int, n: int, level: float = LEVEL) -> tuple[float, float]:
    """The exact (Clopper-Pearson) interval of a rate from ``k`` events in ``n`` trials."""
    a = (1 - level) / 2
    low = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    high = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return low, high


def check_threshold(statistics, threshold: float, false_alarm: float) -> dict:
    """The threshold against the measured unchanged pairs' ``statistics`` (module docstring).

    Returns ``{"n", "flagged", "interval", "p_value", "status", "threshold_simulated", "threshold",
    "false_alarm_stated", "statement"}``; ``status`` is ``"none"`` (no measured pair), ``"consistent"`` or
    ``"raised"``; ``false_alarm_stated`` is None when the rate was withdrawn.
    """
    s = np.asarray([v for v in statistics if v is not None and math.isfinite(v)], float)
    n, thr = int(len(s)), float(threshold)
    out = {"n": n, "threshold_simulated": thr, "threshold": thr, "false_alarm_stated": float(false_alarm)}
    if n == 0:
        return {**out, "flagged": 0, "interval": None, "p_value": None, "status": "none",
                "statement": "no measured unchanged pair: the false-alarm rate rests on the simulated world alone"}
    k = int(np.sum(s > thr))
    low, high = clopper_pearson(k, n)
    p = float(binom.sf(k - 1, n, false_alarm)) if k > 0 else 1.0
    enough = n >= math.ceil(1 / false_alarm) - 1
    out.update(flagged=k, interval=[round(low, 3), round(high, 3)], p_value=round(p, 4))
    if p < REFUTED_BELOW:
        new = conformal_quantile(s, 1 - false_alarm) if enough else float(np.max(s)) * (1 + 1e-6) + 1e-12
        out.update(status="raised", threshold=max(thr, new), false_alarm_stated=float(false_alarm) if enough else None,
                   statement=f"{k} of {n} measured unchanged pairs exceed the threshold (p = {p:.3g} under the stated "
                             f"{false_alarm:.0%}): the rig's sessions differ more than its world; the threshold is "
                             + ("their conformal quantile" if enough else
                                "raised above their largest change and the false-alarm rate is unknown"))
        return out
    if enough:
        out["threshold"] = max(thr, conformal_quantile(s, 1 - false_alarm))
    out.update(status="consistent",
               statement=f"{k} of {n} measured unchanged pairs flagged: the rig's false-alarm rate lies in "
                         f"{low:.2f}-{high:.2f} ({LEVEL:.0%} interval); "
                         + ("consistent with" if enough else f"too few pairs to confirm (at least "
                            f"{math.ceil(1 / false_alarm) - 1} would) but not against") + f" the stated {false_alarm:.0%}")
    return out
