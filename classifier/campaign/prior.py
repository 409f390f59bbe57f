"""The torque prior an answer starts from: the fleet's (what the inspected clamps are expected to be), else the
shipped model's training prior, stated as such.

Fleet prior: a mixture of the clamps still as installed (lognormal about the specification with the
installation's scatter) and the loosened ones (log-uniform from ``loosened_min_nm`` to the specification), with
weights ``1 - loosened_share`` and ``loosened_share``.

Example
-------
>>> from classifier.campaign.manifest import Fleet
>>> prior = TorquePrior.from_fleet(Fleet(10.0, 0.1, 0.1, 0.5))
>>> round(prior.p_below(7.5), 3), TorquePrior.training().name
(0.092, 'training prior: log-uniform 0.5-12 N m')
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM
from .manifest import Fleet

__all__ = ["TorquePrior"]


@dataclass(frozen=True)
class TorquePrior:
    """A torque prior: a mixture of a lognormal (``median_nm``, ``sigma``) with weight ``1 - share`` and a
    log-uniform on [``low_nm``, ``high_nm``] with weight ``share``; ``name`` says where it comes from."""

    name: str
    share: float
    low_nm: float
    high_nm: float
    median_nm: float | None = None
    sigma: float | None = None

    @classmethod
    def training(cls, low_nm: float = 0.5, high_nm: float = 12.0) -> "TorquePrior":
        """The shipped model's training prior (log-uniform; ``datasets/specs/default.toml``)."""
        return cls(f"training prior: log-uniform {low_nm:g}-{high_nm:g} N m", 1.0, low_nm, high_nm)

    @classmethod
    def from_fleet(cls, fleet: Fleet) -> "TorquePrior":
        return cls(f"fleet prior: {1 - fleet.loosened_share:.0%} as installed ({fleet.installation_torque_nm:g} N m, "
                   f"scatter {fleet.installation_scatter:.0%}), {fleet.loosened_share:.0%} loosened "
                   f"(log-uniform {fleet.loosened_min_nm:g}-{fleet.installation_torque_nm:g} N m)",
                   fleet.loosened_share, fleet.loosened_min_nm, fleet.installation_torque_nm,
                   fleet.installation_torque_nm, max(fleet.installation_scatter, 1e-6))

    def cdf(self, torque_nm) -> np.ndarray:
        t = np.asarray(torque_nm, float)
        lu = np.clip((np.log(np.maximum(t, 1e-300)) - np.log(self.low_nm)) / np.log(self.high_nm / self.low_nm), 0, 1)
        if self.share >= 1.0 or self.median_nm is None:
            return lu
        ln = stats.norm.cdf((np.log(np.maximum(t, 1e-300)) - np.log(self.median_nm)) / self.sigma)
        return self.share * lu + (1 - self.share) * ln

    def p_below(self, torque_nm: float) -> float:
        """P(torque < ``torque_nm``) under this prior."""
        return float(self.cdf(torque_nm))

    def classes(self) -> dict[str, float]:
        """Prior probability of each severity class."""
        c = [0.0, *(float(self.cdf(t)) for t in SEVERITY_THRESHOLDS_NM), 1.0]
        return {s: c[i + 1] - c[i] for i, s in enumerate(SEVERITIES)}

    def on_bins(self, edges_nm) -> np.ndarray:
        """Prior mass of each torque bin between ``edges_nm`` (normalised over the bins)."""
        m = np.diff(self.cdf(np.asarray(edges_nm, float)))
        return m / m.sum() if m.sum() > 0 else np.full(len(m), 1.0 / len(m))

    def as_dict(self) -> dict:
        return {"name": self.name, "share_loosened": self.share, "low_nm": self.low_nm, "high_nm": self.high_nm,
                "median_nm": self.median_nm, "sigma": self.sigma, "classes": self.classes()}
