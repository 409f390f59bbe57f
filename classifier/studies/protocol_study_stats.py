"""Statistical uncertainty of the protocol study: bootstrap intervals of a figure and of the paired
difference between two candidates measured on the same clamps.

Rows are any object with ``ids`` (one assembly id per test row) and ``figures(idx) -> {name: value}``
(:class:`~classifier.studies.protocol_study_eval.SingleRows`, ``PairRows``). :func:`bootstrap` resamples the
rows with replacement (``n_boot`` times, a seeded generator) and gives the percentile interval of every
figure. :func:`paired_difference` resamples the assemblies both candidates have (their test sets share
their seed, so the same id is the same clamp), with the same indices for both, and gives the interval of
the difference: the assembly-to-assembly scatter, common to both, largely cancels.

Example
-------
>>> import numpy as np
>>> class R:
...     ids = np.arange(200)
...     x = np.random.default_rng(0).normal(size=200)
...     def figures(self, idx=None):
...         return {"mean": float(np.mean(self.x if idx is None else self.x[idx]))}
>>> lo, hi = bootstrap(R(), n_boot=400)["mean"]
>>> lo < float(np.mean(R.x)) < hi
True
"""
from __future__ import annotations

import numpy as np

#: default bootstrap resamples and interval level
N_BOOT = 400
LEVEL = 0.9


def _interval(samples: np.ndarray, level: float) -> tuple[float, float]:
    a = (1 - level) / 2
    s = samples[np.isfinite(samples)]
    if s.size == 0:
        return float("nan"), float("nan")
    return float(np.quantile(s, a)), float(np.quantile(s, 1 - a))


def bootstrap(rows, n_boot: int = N_BOOT, level: float = LEVEL, seed: int = 0) -> dict[str, tuple[float, float]]:
    """Percentile ``level`` intervals {figure: (low, high)} of ``rows.figures`` over ``n_boot`` resamples."""
    rng = np.random.default_rng(seed)
    n = len(rows.ids)
    draws: dict[str, list[float]] = {}
    for _ in range(n_boot):
        for k, v in rows.figures(rng.integers(0, n, n)).items():
            draws.setdefault(k, []).append(v)
    return {k: _interval(np.asarray(v, float), level) for k, v in draws.items()}


def paired_difference(rows_a, rows_b, n_boot: int = N_BOOT, level: float = LEVEL,
                      seed: int = 0) -> dict[str, dict]:
    """Figures of ``rows_b`` minus ``rows_a`` on the assemblies both hold: {figure: {diff, low, high, n}}."""
    common = np.intersect1d(rows_a.ids, rows_b.ids)
    ia = _positions(rows_a.ids, common)
    ib = _positions(rows_b.ids, common)
    fa, fb = rows_a.figures(ia), rows_b.figures(ib)
    rng = np.random.default_rng(seed)
    draws: dict[str, list[float]] = {k: [] for k in fa}
    for _ in range(n_boot):
        j = rng.integers(0, len(common), len(common))
        ga, gb = rows_a.figures(ia[j]), rows_b.figures(ib[j])
        for k in draws:
            draws[k].append(gb[k] - ga[k])
    out = {}
    for k, v in draws.items():
        lo, hi = _interval(np.asarray(v, float), level)
        out[k] = {"diff": fb[k] - fa[k], "low": lo, "high": hi, "n": int(len(common))}
    return out


def _positions(ids: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """Index of each of ``wanted`` in ``ids`` (ids unique)."""
    order = np.argsort(ids, kind="stable")
    return order[np.searchsorted(ids[order], wanted)]
