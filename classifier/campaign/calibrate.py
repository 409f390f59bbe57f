"""The campaign's whole fit, from a manifest to a :class:`RigCalibration`: identify every clamp session, then
the scatter, the law, the repeatability and the prior, with the warnings of what the campaign cannot support.

Example
-------
>>> cal = calibrate_rows([], campaign=None)          # nothing measured: the shipped world, and why
>>> cal.law.n_clamps, cal.prior.name.startswith("training prior")
(0, True)
>>> [w.split(":")[0] for w in cal.warnings][:2]
['no labelled clamp', 'no repeat session']
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .identified import PARAMETERS, IdentifiedSession, identify_campaign
from .law_fit import LawFit, fit_law
from .manifest import Campaign
from .prior import TorquePrior
from .scatter import ScatterFit, fit_repeatability, fit_scatter, first_sessions

__all__ = ["RigCalibration", "calibrate", "calibrate_rows", "MIN_REPEAT_PAIRS", "MIN_LABELLED"]

#: repeat pairs below which the repeatability (and any false-alarm rate set from it) is stated as unsupported
MIN_REPEAT_PAIRS = 4
#: labelled clamps below which the law's departure from the shipped one is stated as resting on the prior
MIN_LABELLED = 6


@dataclass
class RigCalibration:
    """What a campaign taught: the identified rows, the rig's law, scatter, repeatability and prior, and the
    warnings naming what it could not support."""

    rows: list[IdentifiedSession]
    law: LawFit
    scatter: dict[str, ScatterFit]
    repeatability: dict
    prior: TorquePrior
    campaign: Campaign | None = None
    warnings: list[str] = field(default_factory=list)


def _warnings(rows, scatter, repeat, prior, campaign) -> list[str]:
    out = []
    labelled = first_sessions(rows)
    if not labelled:
        out.append("no labelled clamp: the law is the shipped one and its scatter the default world's "
                   "(give torque_nm for clamps tightened to known torques)")
    elif len(labelled) < MIN_LABELLED:
        out.append(f"only {len(labelled)} labelled clamps (fewer than {MIN_LABELLED}): the law's departure from the "
                   "shipped one rests mostly on its prior")
    if labelled and all(f.scale is None for f in scatter.values()):
        out.append("the assembly scatter cannot be estimated: no torque has two or more clamps; the default "
                   "world's scatter is used")
    pairs = sum(r.df for r in repeat["parameters"].values()) // max(len(PARAMETERS), 1)
    if repeat["n_clamps"] == 0:
        out.append("no repeat session: the session repeatability is the default world's assumption, not this rig's "
                   "(measure untouched clamps in two or more sessions)")
    elif pairs < MIN_REPEAT_PAIRS:
        out.append(f"only {pairs} repeat pairs (fewer than {MIN_REPEAT_PAIRS}): the repeatability's interval is wide")
    if campaign is None or campaign.fleet is None:
        out.append(f"no [fleet] prior: answers start from the {prior.name}")
    torques = sorted({r.torque_nm for r in labelled})
    if torques and (torques[0] > 3.0 or torques[-1] < 7.5):
        out.append(f"the labelled torques ({torques[0]:g}-{torques[-1]:g} N m) do not span 3 to 7.5 N m: the law "
                   "beyond them is the shipped one's shape")
    return out


def calibrate_rows(rows: list[IdentifiedSession], campaign: Campaign | None = None) -> RigCalibration:
    """The fits of an identified campaign (rows from :func:`.identified.identify_campaign`)."""
    scatter = fit_scatter(rows)
    law = fit_law(rows, scatter)
    repeat = fit_repeatability(rows)
    prior = TorquePrior.from_fleet(campaign.fleet) if campaign is not None and campaign.fleet else TorquePrior.training()
    return RigCalibration(rows, law, scatter, repeat, prior, campaign, _warnings(rows, scatter, repeat, prior, campaign))


def calibrate(campaign: Campaign, fmi_version: int = 2, workers: int = 1, progress=None) -> RigCalibration:
    """Identify every clamp session of ``campaign`` and fit the rig (module docstring)."""
    return calibrate_rows(identify_campaign(campaign, fmi_version, workers, progress), campaign)
