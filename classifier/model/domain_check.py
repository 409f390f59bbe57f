"""The training-domain check of one feature set as plain arrays (numpy only, no scikit-learn).

:class:`DomainCheck` holds what :class:`classifier.model.ood.DomainGuard` fitted and applies its two checks
(per-feature range, joint Mahalanobis distance). ``DomainGuard.check`` delegates here, so the fitted guard
and a guard read back from a model file's plain arrays (:mod:`classifier.model.numpy_file`) give the same
reasons by construction.

Example
-------
>>> import numpy as np
>>> c = DomainCheck(["a_hz"], ["Hz"], low=np.array([0.0]), high=np.array([1.0]), scale=np.array([0.5]),
...                 center=np.array([0.5]), mean_z=np.array([0.0]), precision=np.array([[1.0]]),
...                 tolerance=1.0, joint_factor=1.5, joint_limit=10.0)
>>> c.check(np.array([0.2]))
[]
>>> c.check(np.array([3.0]))[0]
'a_hz = 3 Hz is above the training range [0, 1] Hz by 2 Hz (4.0 robust sd)'
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: the array fields of a DomainCheck (stored in a model file's arrays member), in the units of the features.
ARRAY_FIELDS = ("low", "high", "scale", "center", "mean_z", "precision")
#: the scalar fields.
SCALAR_FIELDS = ("tolerance", "joint_factor", "joint_limit")


@dataclass
class DomainCheck:
    """The fitted training domain of one feature set.

    feature_names, units : the features (order of the vectors checked) and their units.
    low, high : per-feature training range (the 0.1 % and 99.9 % quantiles), feature units.
    scale : robust standard deviation per feature (IQR / 1.349), feature units.
    center : per-feature median, feature units. mean_z, precision : location and inverse covariance
        (Ledoit-Wolf) of the robustly standardised features (dimensionless).
    tolerance : robust standard deviations allowed beyond the range. joint_factor : the multiple of the
        training distances' 99.5 % quantile allowed; joint_limit : that limit (dimensionless distance).
    """

    feature_names: list[str]
    units: list[str]
    low: np.ndarray
    high: np.ndarray
    scale: np.ndarray
    center: np.ndarray
    mean_z: np.ndarray
    precision: np.ndarray
    tolerance: float
    joint_factor: float
    joint_limit: float

    def check(self, x) -> list[str]:
        """Reasons (one line each) why the feature vector x (p,) is out of domain; [] when in domain."""
        x = np.asarray(x, dtype=float).ravel()
        reasons = []
        for i, name in enumerate(self.feature_names):
            v, u = x[i], self.units[i]
            unit = f" {u}" if u and u != "-" else ""
            lo = self.low[i] - self.tolerance * self.scale[i]
            hi = self.high[i] + self.tolerance * self.scale[i]
            if not np.isfinite(v):
                reasons.append(f"{name} is not finite")
            elif v < lo or v > hi:
                side, edge = ("below", self.low[i]) if v < lo else ("above", self.high[i])
                far = abs(v - edge)
                reasons.append(f"{name} = {v:.4g}{unit} is {side} the training range "
                               f"[{self.low[i]:.4g}, {self.high[i]:.4g}]{unit} by {far:.3g}{unit} "
                               f"({far / self.scale[i]:.1f} robust sd)")
        if not reasons:
            reasons += self._joint(x)
        return reasons

    def _joint(self, x: np.ndarray) -> list[str]:
        z = (x - self.center) / self.scale - self.mean_z
        contrib = z * (self.precision @ z)
        d = float(np.sqrt(max(contrib.sum(), 0.0)))
        if d <= self.joint_limit:
            return []
        top = np.argsort(contrib)[::-1][:3]
        names = ", ".join(f"{self.feature_names[j]} ({contrib[j] / d ** 2:.0%})" for j in top)
        return [f"unusual combination of features: Mahalanobis distance {d:.2f} > {self.joint_limit:.2f}"
                f" ({self.joint_factor:g} x the training 99.5 % quantile); largest shares: {names}"]

    def arrays(self) -> dict[str, np.ndarray]:
        """The array fields by name (float64)."""
        return {k: np.asarray(getattr(self, k), dtype=float) for k in ARRAY_FIELDS}

    def scalars(self) -> dict:
        """Names, units and scalar fields (JSON-ready)."""
        return {"feature_names": list(self.feature_names), "units": list(self.units),
                **{k: float(getattr(self, k)) for k in SCALAR_FIELDS}}

    @classmethod
    def from_parts(cls, scalars: dict, arrays: dict) -> "DomainCheck":
        """Inverse of :meth:`scalars` + :meth:`arrays`."""
        return cls(list(scalars["feature_names"]), list(scalars["units"]),
                   **{k: np.asarray(arrays[k], dtype=float) for k in ARRAY_FIELDS},
                   **{k: float(scalars[k]) for k in SCALAR_FIELDS})
