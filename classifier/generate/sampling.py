"""Draw one simulated clamp assembly per sample index: labels, preload scatter, parameter scatter.

Every sample has its own random stream, ``SeedSequence(seed, spawn_key=(index,))`` (the ``index``-th
child of ``SeedSequence(seed).spawn``), so a sample's draws depend only on the spec's seed and its
index, never on workers, chunks or the order samples run in. Draw order within a sample: one uniform
for the label (torque or clearance), seven standard normals for the scatter (``SCATTERED`` order,
always drawn, used or not), then the sensor noise of each stored curve.

The clamp law (``classifier.physics.clamp_law``) gives the nominal parameters at a preload and the
assembly-to-assembly lognormal sigmas; torque-to-preload scatter is a lognormal nut factor K
(T = K D P) passed to the law.

Example
-------
>>> from classifier.generate.spec import load_spec
>>> a, rng = draw_assembly(load_spec("datasets/specs/small.toml"), 3)     # doctest: +SKIP
>>> a.severity, a.fmu_parameters()["spring"]                               # doctest: +SKIP
('tight', 1)
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..physics import clamp_law
from ..physics.clamp import ClampAtTorque
from ..severity import severity_name
from .spec import SCATTERED, Spec, SpecError

#: severity class of one torque in N m (classifier.severity: severe < 3 <= loose < 7.5 <= tight)
severity_of = severity_name


def sample_rng(seed: int, index: int) -> np.random.Generator:
    """The random stream of sample ``index``: the ``index``-th spawned child of ``SeedSequence(seed)``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


#: the order of an assembly's values in a dataset row (as_dict)
_ROW_ORDER = ("index", "torque", "clearance", "nut_factor", "preload", "unseated", "m", "k", "c", "b", "F_c",
              "v_eps")


@dataclass(frozen=True, kw_only=True)
class Assembly(ClampAtTorque):
    """One simulated clamp assembly (SI units): the law's state at its torque, its scattered parameters
    (:class:`~classifier.physics.clamp.ClampAtTorque`: torque N m, preload N, unseated -, m kg, k N/m,
    c N s/m, b N/m^3, F_c N, v_eps m/s, clearance m) and what only a sample has: its ``index`` in the
    dataset and the nut factor (-) it was tightened with; its severity follows from the torque.
    """

    index: int
    nut_factor: float

    @property
    def severity(self) -> str:
        return severity_of(self.torque)

    def as_dict(self) -> dict:
        """The dataset row's values: index, labels, parameters and severity."""
        d = {n: getattr(self, n) for n in _ROW_ORDER}
        d["severity"] = self.severity
        return d


def _law(spec: Spec | None = None):
    if spec is not None:
        return spec.law_module()
    return clamp_law


def nominal_nut_factor(spec: Spec | None = None) -> float:
    """The law's nominal nut factor K of T = K D P (its ``K_NUT``)."""
    return float(_law(spec).K_NUT)


def torque_for_clearance(clearance: float, spec: Spec | None = None) -> float:
    """Nominal torque (N m) whose law clearance is ``clearance`` (m), at the nominal nut factor.

    The law's clearance falls monotonically with torque; solved on log(torque) in [1e-3, 1e3] N m.
    Raises SpecError when no torque gives that clearance.
    """
    law = _law(spec)

    def gap(log_tau):
        return float(law.clamp_parameters(math.exp(log_tau)).clearance) - clearance

    lo, hi = math.log(1e-3), math.log(1e3)
    if not gap(lo) > 0.0 > gap(hi):
        s_max = float(law.clamp_parameters(1e-3).clearance)
        raise SpecError(f"clearance {clearance:.6g} m: the clamp law gives clearances in "
                        f"({float(law.clamp_parameters(1e3).clearance):.3g}, {s_max:.6g}) m only")
    return math.exp(brentq(gap, lo, hi, xtol=1e-12, rtol=1e-12))


def check_against_law(spec: Spec):
    """Raise SpecError if the spec asks for what the clamp law cannot give (e.g. clearances beyond
    the fully unseated liner)."""
    if spec.by == "clearance":
        d = spec.clearance
        for s in (d.values if d.distribution == "choice" else (d.low, d.high)):
            try:
                torque_for_clearance(s, spec)
            except SpecError as exc:
                raise SpecError(f"{spec.path}: clearance: {exc}") from None


def draw_assembly(spec: Spec, index: int) -> tuple[Assembly, np.random.Generator]:
    """Draw sample ``index`` of ``spec``; returns the assembly and its random stream (positioned for
    the sensor noise)."""
    rng = sample_rng(spec.seed, index)
    if spec.by == "torque":
        torque = spec.torque.sample(rng)
        clearance_given = None
    else:
        clearance_given = spec.clearance.sample(rng)
        torque = torque_for_clearance(clearance_given, spec)
    z = dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED))))
    return assembly_from_draws(spec, index, torque, z, clearance_given=clearance_given), rng


def assembly_from_draws(spec: Spec, index: int, torque: float, z: dict, *, clearance_given: float | None = None,
                        nut_factor: float | None = None, k_factor: float = 1.0) -> Assembly:
    """The assembly at ``torque`` (N m) whose scatter is the standard normals ``z`` (one per ``SCATTERED``
    name): X = X_law(torque, K) * exp(sigma_X(torque) * z_X).

    nut_factor : K of T = K D P to use instead of the one ``z["nut_factor"]`` gives (a paired session keeps
        its installation's K). k_factor : multiplies the scattered stiffness (a session's temperature).
    """
    law = _law(spec)
    law_sigma = law.scatter_parameters(torque)

    def sigma(name):
        v = spec.scatter[name]
        if v == "law":
            return float(getattr(law_sigma, name, 0.0)) * spec.scatter_scale
        return float(v)

    def scatter(name, value):
        return float(value) * math.exp(sigma(name) * z[name])

    k_nom = float(law.K_NUT)             # the law already in hand: its nominal nut factor
    if clearance_given is None:
        nut = scatter("nut_factor", k_nom) if nut_factor is None else float(nut_factor)
        p = law.clamp_parameters(torque, nut_factor=nut)
    else:  # a direct clearance sweep fixes the seating state: no preload scatter
        nut = k_nom
        p = law.clamp_parameters(torque)
    clearance = clearance_given if clearance_given is not None else scatter("clearance", p.clearance)
    return Assembly(index=index, torque=float(torque), clearance=float(clearance), nut_factor=float(nut),
                    preload=float(p.preload), unseated=float(p.unseated),
                    m=scatter("m", p.m), k=scatter("k", p.k) * float(k_factor), c=scatter("c", p.c),
                    b=scatter("b", p.b), F_c=scatter("F_c", p.F_c), v_eps=float(p.v_eps))
