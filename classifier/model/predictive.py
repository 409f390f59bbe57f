"""One predictive distribution of the torque, and everything a prediction states derived from it.

The model's answer for one assembly is a distribution of its tightening torque: probabilities of
:data:`TORQUE_EDGES_NM`'s bins (log-spaced, aligned with the severity thresholds 3 and 7.5 N m), uniform in
log torque inside each bin. From it, and from nothing else, come

* the class probabilities (the mass of each severity band),
* the torque estimate (the median) and its interval (an equal-tailed interval, its level set by conformal
  calibration so that it covers the stated fraction of new assemblies),
* the severity set (class c is in it when an equal-tailed interval at a level calibrated for class c
  touches its band: class-conditional coverage).

The calibrated levels belong to one distribution and no set level is above the interval's, so the classes
printed always lie inside the torque interval, the median's class is always in the set, and every interval
lies inside the law's range [0.5, 12] N m. Severity is ordinal, so a set is a contiguous range of classes
(:func:`ordinal_range`: the per-class sets filled between their lowest and highest member).

Example
-------
>>> import numpy as np
>>> p = np.zeros(len(TORQUE_EDGES_NM) - 1); p[:8] = 1 / 8          # "somewhere below 3 N m"
>>> d = TorqueDistribution(p[None, :])
>>> [round(float(v), 3) for v in d.class_probabilities()[0]]
[1.0, 0.0, 0.0]
>>> round(float(d.quantile(0.5)[0]), 3)                             # median of log-uniform 0.5-3 N m
1.225
"""
from __future__ import annotations

import numpy as np

from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_index

#: N m, the calibrated law's range: every distribution, interval and set lives inside it.
TORQUE_RANGE_NM: tuple[float, float] = (0.5, 12.0)


def _edges() -> np.ndarray:
    lo, (t1, t2), hi = TORQUE_RANGE_NM[0], SEVERITY_THRESHOLDS_NM, TORQUE_RANGE_NM[1]
    # about 0.22-0.24 in ln(torque) per bin (22-26 % steps); thresholds are edges
    return np.concatenate([np.geomspace(lo, t1, 9)[:-1], np.geomspace(t1, t2, 5)[:-1], np.geomspace(t2, hi, 3)])


#: N m, the 15 edges of the 14 torque bins (8 severe, 4 loose, 2 tight).
TORQUE_EDGES_NM: np.ndarray = _edges()
#: index range of the bins of each severity class, in SEVERITIES order.
CLASS_BINS: tuple[slice, ...] = (slice(0, 8), slice(8, 12), slice(12, 14))
_LOG_EDGES = np.log(TORQUE_EDGES_NM)


def torque_bin(torque_nm) -> np.ndarray:
    """Bin index (0..13) of torques in N m; torques outside the range go to the end bins."""
    t = np.asarray(torque_nm, dtype=float)
    return np.clip(np.searchsorted(TORQUE_EDGES_NM, t, side="right") - 1, 0, len(TORQUE_EDGES_NM) - 2)


class TorqueDistribution:
    """Piecewise log-uniform torque distributions, one per row of ``bin_proba`` (n, 14), rows summing to 1."""

    def __init__(self, bin_proba):
        p = np.atleast_2d(np.asarray(bin_proba, dtype=float))
        if p.shape[1] != len(TORQUE_EDGES_NM) - 1:
            raise ValueError(f"bin_proba needs {len(TORQUE_EDGES_NM) - 1} columns, got {p.shape[1]}")
        p = np.clip(p, 0.0, None)
        self.p = p / p.sum(axis=1, keepdims=True)
        self._cum = np.column_stack([np.zeros(len(p)), np.cumsum(self.p, axis=1)])
        self._cum[:, -1] = 1.0

    def __len__(self) -> int:
        return len(self.p)

    def cdf(self, torque_nm) -> np.ndarray:
        """P(torque <= t) per row; ``torque_nm`` scalar or one value per row (N m)."""
        t = np.broadcast_to(np.asarray(torque_nm, dtype=float), (len(self),))
        lt = np.log(np.clip(t, *TORQUE_RANGE_NM))
        j = np.clip(np.searchsorted(_LOG_EDGES, lt, side="right") - 1, 0, len(_LOG_EDGES) - 2)
        frac = (lt - _LOG_EDGES[j]) / (_LOG_EDGES[j + 1] - _LOG_EDGES[j])
        rows = np.arange(len(self))
        return self._cum[rows, j] + self.p[rows, j] * frac

    def quantile(self, u) -> np.ndarray:
        """Torque (N m) at cumulative probability ``u`` (scalar or one per row)."""
        u = np.clip(np.broadcast_to(np.asarray(u, dtype=float), (len(self),)), 0.0, 1.0)
        out = np.empty(len(self))
        for i in range(len(self)):
            cum = self._cum[i]
            j = int(np.clip(np.searchsorted(cum, u[i], side="left") - 1, 0, len(cum) - 2))
            while j < len(cum) - 2 and self.p[i, j] <= 0.0:     # skip empty bins
                j += 1
            frac = 0.0 if self.p[i, j] <= 0 else (u[i] - cum[j]) / self.p[i, j]
            out[i] = np.exp(_LOG_EDGES[j] + np.clip(frac, 0.0, 1.0) * (_LOG_EDGES[j + 1] - _LOG_EDGES[j]))
        return out

    def median(self) -> np.ndarray:
        """Median torque, N m."""
        return self.quantile(0.5)

    def interval(self, level) -> tuple[np.ndarray, np.ndarray]:
        """Equal-tailed interval (N m) holding ``level`` of the probability."""
        level = np.clip(np.asarray(level, dtype=float), 0.0, 1.0)
        return self.quantile((1 - level) / 2), self.quantile((1 + level) / 2)

    def class_probabilities(self) -> np.ndarray:
        """(n, 3) probabilities of severe, loose, tight."""
        return np.column_stack([self.p[:, s].sum(axis=1) for s in CLASS_BINS])

    def class_scores(self) -> np.ndarray:
        """(n, 3) the smallest central level whose equal-tailed interval touches each class band:
        max(0, 1 - 2 F(upper edge), 2 F(lower edge) - 1)."""
        cols = []
        for s in CLASS_BINS:
            f_lo = self._cum[:, s.start]
            f_hi = self._cum[:, s.stop]
            cols.append(np.maximum.reduce([np.zeros(len(self)), 1 - 2 * f_hi, 2 * f_lo - 1]))
        return np.column_stack(cols)

    def torque_score(self, torque_nm) -> np.ndarray:
        """The smallest central level whose equal-tailed interval holds ``torque_nm``: |2 F(t) - 1|."""
        return np.abs(2 * self.cdf(torque_nm) - 1)

    def class_sets(self, level) -> np.ndarray:
        """(n, 3) booleans: the classes touched by the equal-tailed interval at ``level`` (one level, or one
        per class)."""
        return self.class_scores() <= np.asarray(level, dtype=float) + 1e-12

    def crps_log(self, torque_nm) -> np.ndarray:
        """Ranked probability score over the bins, weighted by bin width in ln(torque) (a proper score of
        the whole distribution; lower is better)."""
        t = np.asarray(torque_nm, dtype=float)
        step = (np.asarray(TORQUE_EDGES_NM)[None, 1:-1] >= t[:, None]).astype(float)
        width = np.diff(_LOG_EDGES)
        mid_w = (width[:-1] + width[1:]) / 2
        return ((self._cum[:, 1:-1] - step) ** 2 * mid_w).sum(axis=1)


def conformal_level(scores, coverage: float) -> float:
    """Split-conformal level: the ceil((n + 1) coverage) / n empirical quantile of ``scores`` (<= 1)."""
    s = np.sort(np.asarray(scores, dtype=float))
    n = len(s)
    if n == 0:
        return 1.0
    k = int(np.ceil((n + 1) * coverage)) - 1
    return 1.0 if k >= n else float(min(1.0, s[max(k, 0)]))


class PredictiveCalibration:
    """Conformal levels for the torque interval and the severity set, from out-of-fold distributions.

    The interval's level is split-conformal over all calibration rows (marginal coverage). The set is
    class-conditional (Mondrian): class c enters a row's set when the equal-tailed interval at level
    ``set_levels_[c]`` touches its band, each level calibrated on the rows of true class c, so the set holds
    the true class that often for every class, not only on average (under a log-uniform prior the rare tight
    clamps would otherwise be covered far less often). Each set level is capped at the interval's level, so
    a class in the set always lies inside the torque interval.

    Parameters
    ----------
    coverage : the stated coverage of both the interval and the set (0.9: 90 % of new assemblies).

    Attributes after :meth:`fit`: ``interval_level_``, ``set_levels_`` (one per class, SEVERITIES order;
    a class without calibration rows gets the interval's level), ``set_capped_`` (classes whose level was
    capped), ``n_`` (calibration rows).

    >>> import numpy as np
    >>> rng = np.random.default_rng(1); t = np.exp(rng.uniform(np.log(0.5), np.log(12), 400))
    >>> p = np.tile(np.diff(np.log(TORQUE_EDGES_NM)), (400, 1))             # the prior itself
    >>> cal = PredictiveCalibration(0.9).fit(TorqueDistribution(p), t)
    >>> 0.85 < cal.interval_level_ < 0.95 and max(cal.set_levels_) <= cal.interval_level_
    True
    """

    def __init__(self, coverage: float = 0.9):
        self.coverage = coverage

    def fit(self, dist: TorqueDistribution, torque_nm) -> "PredictiveCalibration":
        t = np.asarray(torque_nm, dtype=float)
        self.interval_level_ = conformal_level(dist.torque_score(t), self.coverage)
        true_class = severity_index(t)
        scores = dist.class_scores()[np.arange(len(t)), true_class]
        levels, capped = [], []
        for k, name in enumerate(SEVERITIES):
            sel = true_class == k
            q = conformal_level(scores[sel], self.coverage) if sel.any() else self.interval_level_
            if q > self.interval_level_:
                capped.append(name)
            levels.append(min(q, self.interval_level_))
        self.set_levels_ = levels
        self.set_capped_ = capped
        self.n_ = int(len(t))
        return self

    @classmethod
    def from_levels(cls, coverage: float, interval_level: float, set_levels) -> "PredictiveCalibration":
        """A calibration with given levels (as :meth:`fit` left them; e.g. read back from a model file)."""
        cal = cls(float(coverage))
        cal.interval_level_ = float(interval_level)
        cal.set_levels_ = [float(v) for v in set_levels]
        return cal

    @property
    def set_level_(self) -> float:
        """The largest of the class-conditional set levels."""
        return float(max(self.set_levels_))

    def interval(self, dist: TorqueDistribution) -> tuple[np.ndarray, np.ndarray]:
        return dist.interval(self.interval_level_)

    def sets(self, dist: TorqueDistribution) -> np.ndarray:
        """(n, 3) the severity sets: the Mondrian classes (:meth:`TorqueDistribution.class_sets` at the
        per-class levels) filled to a contiguous range of classes, with the median's class in it."""
        mondrian = dist.class_sets(np.asarray(self.set_levels_, dtype=float))
        return ordinal_range(mondrian, median_class(dist))


def median_class(dist: TorqueDistribution) -> np.ndarray:
    """(n,) the severity rank (0 severe .. 2 tight) of each distribution's median."""
    return severity_index(dist.median())


def ordinal_range(mask, include=None) -> np.ndarray:
    """(n, k) boolean sets filled to contiguous ranges: every class between the lowest and the highest
    member is a member (severity is ordinal: a set {severe, tight} without loose says nothing an engineer
    can use). ``include`` (n,) class indices added first (e.g. the median's class). Filling only adds
    classes, so each class keeps at least the coverage its Mondrian level was calibrated for.

    >>> ordinal_range(np.array([[True, False, True], [False, False, False]]), np.array([0, 1])).tolist()
    [[True, True, True], [False, True, False]]
    """
    m = np.array(mask, dtype=bool, copy=True)
    if include is not None:
        m[np.arange(len(m)), np.asarray(include, dtype=int)] = True
    idx = np.arange(m.shape[1])
    lo = np.where(m.any(axis=1), np.argmax(m, axis=1), m.shape[1])
    hi = np.where(m.any(axis=1), m.shape[1] - 1 - np.argmax(m[:, ::-1], axis=1), -1)
    return (idx[None, :] >= lo[:, None]) & (idx[None, :] <= hi[:, None])


def set_names(mask_row) -> tuple[str, ...]:
    """Class names of one boolean row of :meth:`TorqueDistribution.class_sets`."""
    return tuple(c for c, m in zip(SEVERITIES, mask_row) if m)
