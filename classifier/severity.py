"""The severity vocabulary, defined once: class names, their order and the torque thresholds.

Severity is ordinal (brief, Sec. 3): ``severe`` tau < 3 N m <= ``loose`` < 7.5 N m <= ``tight``. Ranks count
from the worst: 0 severe, 1 loose, 2 tight. Every part of the package (generator labels, model, physics
torque, reports) takes its classes, order and thresholds from here.

Example
-------
Each threshold sits between two neighbours 0.01 N m apart, so moving either one moves an answer:

>>> severity_of([2.99, 3.0, 7.49, 7.5]).tolist()
['severe', 'loose', 'loose', 'tight']
>>> severity_name(3.01), severity_name(7.51), severity_rank(["tight", "loose", "severe"]).tolist()
('loose', 'tight', [2, 1, 0])
"""
from __future__ import annotations

import numpy as np
from .errors import InvalidArgumentError

#: Ordered severity classes (ordinal: rank 0 worst).
SEVERITIES: tuple[str, ...] = ("severe", "loose", "tight")
#: N m. Class boundaries: severe < 3 <= loose < 7.5 <= tight.
SEVERITY_THRESHOLDS_NM: tuple[float, float] = (3.0, 7.5)


def severity_of(torque_nm) -> np.ndarray:
    """Severity names for torques in N m (array of str)."""
    return np.asarray(SEVERITIES, dtype=object)[severity_index(torque_nm)]


def severity_index(torque_nm) -> np.ndarray:
    """Severity ranks (0 severe .. 2 tight) of torques in N m (int array shaped like ``torque_nm``): the one place
    that turns a torque into a class index.

    >>> severity_index([2.99, 3.0, 7.49, 7.5]).tolist()
    [0, 1, 1, 2]
    """
    return np.searchsorted(np.asarray(SEVERITY_THRESHOLDS_NM), np.asarray(torque_nm, dtype=float), side="right")


def severity_name(torque_nm: float) -> str:
    """The severity of one torque (N m)."""
    return str(severity_of([float(torque_nm)])[0])


def severity_rank(names) -> np.ndarray:
    """Ranks 0 (severe) .. 2 (tight) of severity names; ValueError for an unknown name."""
    lookup = {s: i for i, s in enumerate(SEVERITIES)}
    try:
        return np.array([lookup[str(n)] for n in names], dtype=int)
    except KeyError as exc:
        raise InvalidArgumentError(f"unknown severity {exc.args[0]!r}; expected one of {', '.join(SEVERITIES)}") from None
