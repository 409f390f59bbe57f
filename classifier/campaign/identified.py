"""Every clamp session of a campaign identified: its recordings read into curves (:mod:`classifier.rig`), the
clamp model fitted to them (:func:`classifier.identify.identification.identify`: f_n, zeta, alpha = b/m, F_c with
standard errors) and the features computed (:func:`classifier.features.compute_features`, for the per-feature
repeatability).

The fits of the campaign work on the identified parameters in the scales where their scatter is roughly
symmetric (:data:`classifier.physics.rig_law.SCALES`): ``log f_n``, ``log zeta``, ``alpha`` in 1e10 m^-2 s^-2 and
``F_c`` in N.

Example
-------
>>> row = IdentifiedSession("c1", "s1", 5.0, ("a.csv",), {"f_n": 135.0, "zeta": 0.02, "alpha": -4e10,
...     "F_c": 0.1}, {"f_n": 0.1, "zeta": 0.001, "alpha": 2e9, "F_c": 0.01}, {}, 0.01, [])
>>> round(row.y("f_n"), 4), round(row.y("alpha"), 2), round(row.y_se("zeta"), 3)
(4.9053, -4.0, 0.05)
"""
from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from typing import Callable

from ..errors import ClampError
from ..features import compute_features
from ..identify.identification import identify
from ..physics.rig_law import PARAMETERS, SCALES, from_scale, to_scale
from ..rig.dispatch import load_curves
from .manifest import Campaign, CampaignError, ClampSession

__all__ = ["PARAMETERS", "SCALES", "IdentifiedSession", "identify_session", "identify_campaign", "to_scale",
           "from_scale"]

@dataclass
class IdentifiedSession:
    """One clamp session identified: values and standard errors of f_n (Hz), zeta (-), alpha (m^-2 s^-2), F_c (N);
    the features of its curves; the fit's RMS relative residual; its messages."""

    clamp: str
    session: str
    torque_nm: float | None
    files: tuple[str, ...]
    value: dict
    sigma: dict
    features: dict
    rms_relative: float
    messages: list = field(default_factory=list)

    def y(self, name: str) -> float:
        """The parameter in its fit scale."""
        return float(to_scale(name, self.value[name]))

    def y_se(self, name: str) -> float:
        """Its standard error in the fit scale (delta method for the logarithms)."""
        s = float(self.sigma[name])
        if name in ("f_n", "zeta"):
            return s / max(abs(float(self.value[name])), 1e-300)
        return float(to_scale(name, s)) if name == "alpha" else s

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def of(cls, ident, clamp: str, session: str, torque_nm: float | None, files=(), features=None
           ) -> "IdentifiedSession":
        """The session's row from an :class:`~classifier.identify.identification.Identification`."""
        est = ident.estimates
        return cls(clamp, session, torque_nm, tuple(files), {p: float(est[p].value) for p in PARAMETERS},
                   {p: float(est[p].sigma) for p in PARAMETERS}, dict(features or {}), float(ident.rms_relative),
                   list(ident.messages))


def identify_session(session: ClampSession, fmi_version: int = 2) -> IdentifiedSession:
    """Read and identify one clamp session's recordings."""
    curves = []
    for e in session.entries:
        curves += load_curves(e.file, **({"level_g": e.level_g} if e.level_g is not None else {}))
    levels = sorted({round(c.level_g, 3) for c in curves})
    if len(levels) < 2:
        raise CampaignError(f"{session.entries[0].where}: clamp {session.clamp!r}, session {session.session!r} has "
                            f"recordings at one level only ({levels[0]:g} g); the identification needs two or more "
                            "(the rig protocol: 1 g and 2 g)")
    try:
        ident = identify(curves, fmi_version=fmi_version)
    except ClampError:
        raise
    except ValueError as exc:      # the identification's own checks of the curves
        raise CampaignError(f"clamp {session.clamp!r}, session {session.session!r}: {exc}") from None
    return IdentifiedSession.of(
        ident, session.clamp, session.session, session.torque_nm, tuple(str(f) for f in session.files),
        {k: float(v) for k, v in compute_features(curves).items() if v is not None and math.isfinite(v)})


def _one(args):
    session, fmi_version = args
    return identify_session(session, fmi_version)


def identify_campaign(campaign: Campaign, fmi_version: int = 2, workers: int = 1,
                      progress: Callable[[int, int, IdentifiedSession], None] | None = None) -> list[IdentifiedSession]:
    """Identify every clamp session of ``campaign`` (in ``workers`` processes); ``progress(done, total, row)``
    is called after each."""
    jobs = [(s, fmi_version) for s in campaign.sessions]
    out = []
    if workers <= 1:
        for i, job in enumerate(jobs):
            out.append(_one(job))
            if progress:
                progress(i + 1, len(jobs), out[-1])
        return out
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for i, row in enumerate(pool.map(_one, jobs)):
            out.append(row)
            if progress:
                progress(i + 1, len(jobs), row)
    return out
