"""Two models' figures on the same held-out clamps, with the standard error of their difference: per clamp the
loss of each (absolute torque error, set and interval misses, set size) is paired, so the difference's error is
that of the per-clamp differences, far smaller than either figure's own when the models agree on most clamps.
For the "no harm" check of a campaign drawn from the default world (:mod:`.study`).

Example
-------
>>> import pandas as pd
>>> a = pd.DataFrame({"true_torque_nm": [2.0, 5.0, 9.0], "torque_nm": [2.5, 5.0, 8.0], "torque_low_nm": [1, 4, 7],
...                   "torque_high_nm": [3, 6, 10], "in_set_severe": [1, 0, 0], "in_set_loose": [0, 1, 0],
...                   "in_set_tight": [0, 0, 1]})
>>> d = paired_differences(a, a)
>>> d["torque_mae_nm"]["a"], d["torque_mae_nm"]["difference"], d["torque_mae_nm"]["se"]
(0.5, 0.0, 0.0)
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..severity import SEVERITIES, severity_index

__all__ = ["paired_differences", "per_clamp"]


def per_clamp(frame: pd.DataFrame) -> dict[str, np.ndarray]:
    """Per clamp of an evaluation frame (:func:`classifier.model.evaluate.evaluate_model`): absolute torque
    error (N m), the set holding the true class (0/1), the interval holding the torque (0/1), the set's size."""
    t = frame["true_torque_nm"].to_numpy(float)
    sets = np.column_stack([frame[f"in_set_{c}"].to_numpy(bool) for c in SEVERITIES])
    return {"torque_mae_nm": np.abs(frame["torque_nm"].to_numpy(float) - t),
            "set_coverage": sets[np.arange(len(t)), severity_index(t)].astype(float),
            "interval_coverage": ((frame["torque_low_nm"].to_numpy(float) <= t + 1e-9)
                                  & (t <= frame["torque_high_nm"].to_numpy(float) + 1e-9)).astype(float),
            "set_mean_size": sets.sum(axis=1).astype(float)}


def paired_differences(a: pd.DataFrame, b: pd.DataFrame) -> dict[str, dict]:
    """Per figure: its value for ``a`` and ``b`` (the same clamps in the same order), ``b - a`` and the
    standard error of that difference; ``within_se`` says whether |b - a| <= 1 se."""
    pa, pb = per_clamp(a), per_clamp(b)
    out = {}
    for k in pa:
        d = pb[k] - pa[k]
        se = float(np.std(d, ddof=1) / np.sqrt(len(d))) if len(d) > 1 else float("nan")
        diff = float(np.mean(d))
        out[k] = {"a": float(np.mean(pa[k])), "b": float(np.mean(pb[k])), "difference": diff, "se": se,
                  "within_se": bool(abs(diff) <= se + 1e-12)}
    return out
