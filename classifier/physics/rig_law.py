"""A rig's clamp law: the shipped calibrated law (:mod:`.clamp_law`) moved by departures a calibration campaign
measured (``clamp calibrate``, :mod:`classifier.campaign`), with the rig's own assembly scatter. It has the names
of a law module (``clamp_parameters(torque, nut_factor=)``, ``scatter_parameters(torque)``, ``K_NUT``, ``D_BOLT``,
``M_PIPE``), so the generator, the ceiling and the torque posterior take it as they take the shipped law.

The departures live in the identified parameters' fit scales (:data:`SCALES`: log f_n, log zeta, alpha in 1e10
m^-2 s^-2, F_c in N), as values at :data:`KNOTS` interpolated linearly in ln(torque) (constant beyond them).
The mean clamp at torque tau and nut factor K is the shipped law's at the effective torque
``tau_eff = tau K_NUT / K`` (the same preload), moved by the departures at tau_eff, and turned back into the
FMU's cubic-with-friction parameters with the pipe mass fixed: ``k = (2 pi f_n)^2 m``, ``c = 2 zeta sqrt(k m)``,
``b = alpha m``. The scatter is the shipped law's lognormal sigmas times the rig's scale of the parameter each
one drives (k, m <- f_n; c <- zeta; b <- alpha; F_c <- F_c; the nut factor and the clearance <- the geometric
mean of the four): the campaign measures the scatter of the identified parameters, not of each cause, so this
split is an assumption, checked by drawing from the law and fitting the campaign's scatter again
(``tests/campaign/test_rig_law.py``).

Example
-------
>>> law = RigLaw.shipped()                       # no departure, the default scatter: the shipped law
>>> from classifier.physics.clamp_law import clamp_parameters
>>> bool(abs(float(law.clamp_parameters(5.0).k) / float(clamp_parameters(5.0).k) - 1) < 1e-12)
True
>>> law.scale_of("c"), law.K_NUT
(1.0, 0.2)
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ClampError
from . import clamp_law
from .clamp import ClampAtTorque

__all__ = ["KNOTS", "SCALES", "PARAMETERS", "RigLaw", "to_scale", "from_scale", "hat_basis", "shipped_scale",
           "identified_parameters"]

PARAMETERS = ("f_n", "zeta", "alpha", "F_c")
#: parameter -> (its fit scale, the scale's unit)
SCALES = {"f_n": ("log f_n", "-"), "zeta": ("log zeta", "-"), "alpha": ("alpha", "1e10 m^-2 s^-2"),
          "F_c": ("F_c", "N")}
#: N m; knots of the departures (log-spaced over the shipped law's calibrated range)
KNOTS = np.array([0.5, 1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 12.0])
_ALPHA_UNIT = 1e10
#: N; the least Coulomb friction a rig law gives (a departure may ask for less than none: a seated clamp with
#: 0.1 mN of friction is friction-free to the FMU, and the torque posterior works in log F_c)
F_C_MIN = 1e-4
#: physical parameter -> the identified parameter whose scatter scale it takes
_DRIVES = {"k": "f_n", "m": "f_n", "c": "zeta", "b": "alpha", "F_c": "F_c"}

K_NUT = clamp_law.K_NUT
D_BOLT = clamp_law.D_BOLT
M_PIPE = clamp_law.M_PIPE
TORQUE_MIN, TORQUE_MAX = clamp_law.TORQUE_MIN, clamp_law.TORQUE_MAX


def to_scale(name: str, value):
    """A parameter's value in its fit scale (:data:`SCALES`); arrays too."""
    v = np.asarray(value, float)
    if name in ("f_n", "zeta"):
        return np.log(v)
    return v / _ALPHA_UNIT if name == "alpha" else v


def from_scale(name: str, y):
    """Inverse of :func:`to_scale`."""
    y = np.asarray(y, float)
    if name in ("f_n", "zeta"):
        return np.exp(y)
    return y * _ALPHA_UNIT if name == "alpha" else y


def hat_basis(torque) -> np.ndarray:
    """(n, len(KNOTS)) hat functions in ln(torque) at the :data:`KNOTS` (constant beyond the end knots)."""
    x = np.log(np.clip(np.atleast_1d(np.asarray(torque, float)), KNOTS[0], KNOTS[-1]))
    return np.column_stack([np.interp(x, np.log(KNOTS), np.eye(len(KNOTS))[k]) for k in range(len(KNOTS))])


def identified_parameters(clamp) -> dict:
    """The identified (modal, per unit mass) parameters of a clamp with ``k, m, c, b, F_c`` (scalars or arrays):
    f_n (Hz), zeta (-), alpha = b/m (m^-2 s^-2), F_c (N)."""
    k, m, c = (np.asarray(getattr(clamp, n), float) for n in ("k", "m", "c"))
    return {"f_n": np.sqrt(k / m) / (2 * np.pi), "zeta": c / (2 * np.sqrt(k * m)),
            "alpha": np.asarray(clamp.b, float) / m, "F_c": np.asarray(clamp.F_c, float)}


def shipped_scale(name: str, torque):
    """The shipped law's identified parameter ``name`` at ``torque`` (nominal nut factor), in its fit scale."""
    return to_scale(name, identified_parameters(clamp_law.clamp_parameters(np.asarray(torque, float)))[name])


class RigLawError(ClampError, ValueError):
    """A ``[rig_law]`` table (of a spec or a rig file) that is not a rig law; the message names the field."""


@dataclass(frozen=True)
class RigLaw:
    """The shipped law moved by ``departures`` (parameter -> values at :data:`KNOTS` in its fit scale) with the
    scatter ``scales`` (parameter -> multiple of the default world's scatter); ``name`` says where it comes from."""

    departures: dict
    scales: dict
    name: str = "rig law"
    K_NUT: float = field(default=K_NUT)
    D_BOLT: float = field(default=D_BOLT)
    M_PIPE: float = field(default=M_PIPE)

    @classmethod
    def shipped(cls) -> "RigLaw":
        return cls({p: np.zeros(len(KNOTS)) for p in PARAMETERS}, {p: 1.0 for p in PARAMETERS}, "shipped law")

    @classmethod
    def from_dict(cls, data: dict) -> "RigLaw":
        """From :meth:`as_dict` (the ``[rig_law]`` table of a generator spec); raises :class:`RigLawError` naming a
        field."""
        if [float(x) for x in data.get("knots_nm", [])] != KNOTS.tolist():
            raise RigLawError(f"rig_law.knots_nm must be {KNOTS.tolist()}")
        dep, scales = {}, {}
        for p in PARAMETERS:
            v = np.asarray(data.get(p, ()), float)
            if v.shape != KNOTS.shape or not np.all(np.isfinite(v)):
                raise RigLawError(f"rig_law.{p} must be {len(KNOTS)} finite departures, got {data.get(p)!r}")
            dep[p] = v
            s = data.get("scatter", {}).get(p, 1.0)
            if isinstance(s, bool) or not isinstance(s, (int, float)) or not (0.0 <= float(s) <= 10.0):
                raise RigLawError(f"rig_law.scatter.{p} must be a number in 0-10, got {s!r}")
            scales[p] = float(s)
        return cls(dep, scales, str(data.get("name", "rig law")))

    def as_dict(self) -> dict:
        return {"name": self.name, "knots_nm": KNOTS.tolist(),
                **{p: [float(x) for x in self.departures[p]] for p in PARAMETERS},
                "scatter": {p: float(self.scales[p]) for p in PARAMETERS}}

    def mean_scale(self, name: str, torque) -> np.ndarray:
        """The rig's mean of identified parameter ``name`` at ``torque`` (nominal nut factor), fit scale."""
        tau = np.asarray(torque, float)
        return shipped_scale(name, tau) + (hat_basis(tau.ravel()) @ self.departures[name]).reshape(tau.shape)

    def scale_of(self, physical: str) -> float:
        """The scatter scale applied to the shipped sigma of a physical parameter (module docstring)."""
        if physical in _DRIVES:
            return float(self.scales[_DRIVES[physical]])
        return float(np.exp(np.mean(np.log(np.maximum([self.scales[p] for p in PARAMETERS], 1e-6)))))

    def clamp_parameters(self, torque, nut_factor=None, bolt_diameter=None) -> ClampAtTorque:
        """The rig's clamp at ``torque`` (N m) and nut factor (module docstring); arrays like ``torque``."""
        tau = np.asarray(torque, float)
        nut = self.K_NUT if nut_factor is None else np.asarray(nut_factor, float)
        bolt = self.D_BOLT if bolt_diameter is None else bolt_diameter
        base = clamp_law.clamp_parameters(tau, nut_factor=nut, bolt_diameter=bolt)
        tau_eff = tau * self.K_NUT / nut * (self.D_BOLT / bolt)
        v = {p: from_scale(p, self.mean_scale(p, tau_eff)) for p in PARAMETERS}
        m = self.M_PIPE * np.ones_like(tau_eff)
        k = (2 * np.pi * v["f_n"]) ** 2 * m
        return ClampAtTorque(torque=tau * np.ones_like(tau_eff), preload=base.preload, unseated=base.unseated, m=m, k=k,
                             c=2 * v["zeta"] * np.sqrt(k * m), b=v["alpha"] * m, F_c=np.maximum(v["F_c"], F_C_MIN),
                             v_eps=base.v_eps, clearance=base.clearance)

    def scatter_parameters(self, torque) -> clamp_law.ScatterParameters:
        """The shipped lognormal sigmas at ``torque``, each times its rig scale (module docstring)."""
        s = clamp_law.scatter_parameters(torque)
        return clamp_law.ScatterParameters(
            k=s.k * self.scale_of("k"), c=s.c * self.scale_of("c"), b=s.b * self.scale_of("b"),
            clearance=s.clearance * self.scale_of("clearance"), m=s.m * self.scale_of("m"),
            F_c=s.F_c * self.scale_of("F_c"), nut_factor=s.nut_factor * self.scale_of("nut_factor"))
