"""An alternative clamp law: tightening torque tau (N m) -> clamp-pipe parameters, written to test the
classifier on "a law this project did not calibrate" (issue 14, item 7).

Pure numpy; imports only the data classes and the scatter sigmas of the default law
(classifier/physics/clamp_law.py), whose constants and results it leaves untouched. Same model, same
interface (``clamp_parameters``, ``scatter_parameters``, ``K_NUT``, ``D_BOLT``, ``TORQUE_MIN``,
``TORQUE_MAX``)::

    m x'' + c v + k x + b x**3 + F_c tanh(v / v_eps) = -m a_b(t)

The law (two seating curves instead of one; every evaluation: two exp, two pow)::

    P      = tau / (K_NUT * D_BOLT)                      bolt preload, N
    u      = exp(-(P / P_CONTACT) ** N_CONTACT)           liner contact still open, 1 loose -> 0 tight
    w      = exp(-(P / P_LOCK) ** N_LOCK)                 band not yet locked, 1 loose -> 0 tight
    k      = K_LOOSE * (1 + K_RISE * (1 - w))             N/m
    c      = C_TIGHT * (1 - C_DROP * u)                   N s/m
    b      = B_TIGHT + B_LOOSE * u                        N/m^3 (both < 0: softening)
    F_c    = MU_LINER * N_LOOSE * u                       N
    s      = S_LOOSE * u                                  m (full clearance, the paper's s)
    v_eps  = V_EPS,  m = M_PIPE

Physical reading. The liner's contact with the pipe closes early and gradually: a stretched-exponential
(here plain exponential) closure in the preload, with a scale P_CONTACT = 6 kN, so that the contact is
already 57 % closed at the paper's 5 N m (u = 0.43) and 81 % at 10 N m. While the contact is open the pipe
rests on the liner with its own weight (N_LOOSE = m g) and rubs on it: the dissipation of a loose clamp is
friction-dominated (Coulomb, whose equivalent damping falls as 1/amplitude, hence the transmissibility rise
with the level), and the viscous (material) damping of the liner is lower, rising by C_DROP as it seats.
The softening is mostly the assembly's own (B_TIGHT, present at every torque), with a small part that
closes with the contact. The support stiffness is set by the band itself, which locks late and steeply
(Weibull in the preload, P_LOCK = 13 kN, exponent 4): flat up to ~5 N m, 30 % locked at 10 N m and still
stiffening beyond (the locked asymptote, 139.3 Hz, is 1.9 % above the 10 N m value).

Where it differs from the default law (same calibration points, Tables 3-5, each row within +-1 Hz and
+-1.0; see docs/clamp-law.md for the tables):

- Interpolation in torque. The default has ONE seating curve (Hill, half seated at P_SEAT = 10 kN, on its
  prior bound, exponent 4), so it is nearly flat below ~5 N m. Here friction, clearance and the loose
  softening change over 0.5-5 N m (F_c falls by 1/2 between 1 and 5 N m), and the stiffness follows its own,
  later curve.
- Split of the dissipation. 1.8x the default's friction at 0.5-1 N m (1.3x at 3 N m) with ~7 % less
  viscous damping: at 1 N m the transmissibility rises ~2.6 from 1 g to 2 g (default ~1.1, paper 1.17); the
  friction fades exponentially (F_c(12 N m) is ~1/6 of F_c(1 N m); default ~1/3).
- Split of the softening. The loose part of the softening is small: the 1 g -> 2 g shift hardly depends on
  the torque (|b(10)| / |b(1)| = 0.94; the default's 0.72, set by its prior |b(1)|/|b(10)| >= 2.9/2.1).
- Beyond 10 N m. The stiffness keeps rising (f_n 0.7 Hz above the default's at 12 N m, 139.3 Hz locked
  against the default's 137.4 Hz); the softening stays (b/m at 12 N m 1.6x the default's).

Example
-------
>>> from classifier.physics.clamp_law_alt import clamp_parameters
>>> p = clamp_parameters([1.0, 5.0, 10.0])
>>> bool(p.F_c[0] > 1.9 * p.F_c[1]), bool(p.k[2] > p.k[1])
(True, True)
"""

from __future__ import annotations

import numpy as np

from .clamp import ClampAtTorque, ClampParameters
from .clamp_law import ScatterParameters, scatter_at

__all__ = [
    "ClampAtTorque",
    "ClampParameters",
    "ScatterParameters",
    "clamp_parameters",
    "scatter_parameters",
    "unseated_fraction",
    "preload",
    "constants",
    "evaluate",
    "K_NUT",
    "D_BOLT",
    "TORQUE_MIN",
    "TORQUE_MAX",
]

# --------------------------------------------------------------------------------------------------
# Constants. "fitted" = calibrated by classifier/calibration/alt_law.py against the paper's Tables 3-5
# through the FMU (spring 1, 110 -> 150 Hz up-sweep at 1 Hz/s, g = 9.8 m/s^2); "chosen" = set where the
# data say nothing (the fit's worst row hardly depends on it: see the profile in docs/clamp-law.md).
# --------------------------------------------------------------------------------------------------

#: -, 0.20. Nut factor (as the default law).
K_NUT = 0.20
#: m, 5.0e-3. Bolt diameter (as the default law).
D_BOLT = 5.0e-3
#: kg, 0.162. Pipe mass (paper, Table 2).
M_PIPE = 0.162
#: m/s^2. Standard gravity, for the pipe's weight on the liner (not the rig's g).
from ..units import G_STANDARD  # noqa: E402
from ..errors import InvalidArgumentError
#: N, 6.0e3. Preload scale of the liner contact's closure (chosen; u = exp(-P / P_CONTACT)).
P_CONTACT = 6.0e3
#: -, 1.0. Exponent of the contact closure (chosen: a plain exponential, no threshold).
N_CONTACT = 1.0
#: N, 1.3e4. Preload scale at which the band locks (chosen: 30 % locked at 10 N m).
P_LOCK = 1.3e4
#: -, 4.0. Exponent of the band's locking (chosen: steep, so the stiffness is flat below ~5 N m as the
#: 1 g resonances of 1 and 5 N m demand).
N_LOCK = 4.0
#: -, 0.20. Friction coefficient pipe / liner (literature 0.15-0.3).
MU_LINER = 0.20
#: N. Contact load of the loose pipe on its liner: its weight m g (chosen; the default fits 46 % of it).
N_LOOSE = M_PIPE * G_STANDARD
#: m/s, 0.05. Regularisation velocity of the tanh friction (as the default law).
V_EPS = 0.05
#: N/m. Support stiffness before the band locks (fitted).
K_LOOSE = 1.17610e5
#: -. Relative stiffness gained when the band is fully locked (fitted).
K_RISE = 5.5837e-2
#: N s/m. Viscous damping of the seated liner (fitted).
C_TIGHT = 5.25033
#: -. Fraction of C_TIGHT missing while the contact is open (fitted).
C_DROP = 0.209395
#: N/m^3. Softening at every torque (fitted).
B_TIGHT = -1.19300e10
#: N/m^3. Extra softening of the open contact (fitted).
B_LOOSE = -1.26042e9
#: m, 7.6e-5. Paper (Fig. 8): clearance at 5 N m relative to 10 N m.
S_PAPER_5_MINUS_10 = 7.6e-5
#: N m. Torque range over which the law is claimed valid (as the default law).
TORQUE_MIN = 0.5
TORQUE_MAX = 12.0

#: Names of the constants the law is evaluated with (``constants()`` returns them as a dict).
CONSTANT_NAMES = ("K_NUT", "D_BOLT", "M_PIPE", "P_CONTACT", "N_CONTACT", "P_LOCK", "N_LOCK", "MU_LINER",
                  "N_LOOSE", "V_EPS", "K_LOOSE", "K_RISE", "C_TIGHT", "C_DROP", "B_TIGHT", "B_LOOSE")


def constants() -> dict:
    """The stored constants, name -> value (the calibration module evaluates trial sets with ``evaluate``)."""
    g = globals()
    return {n: g[n] for n in CONSTANT_NAMES}


def _fractions(p, C):
    """(u, w) at preload p (N) for constants C; exp of -inf is 0, so any large preload is fine."""
    with np.errstate(over="ignore"):
        u = np.exp(-(p / C["P_CONTACT"]) ** C["N_CONTACT"])
        w = np.exp(-(p / C["P_LOCK"]) ** C["N_LOCK"])
    return u, w


def _s_loose(C) -> float:
    """m. Full clearance of the open contact, derived so that s(5) - s(10) = 7.6e-5 m at the nominal K."""
    u5, _ = _fractions(5.0 / (C["K_NUT"] * C["D_BOLT"]), C)
    u10, _ = _fractions(10.0 / (C["K_NUT"] * C["D_BOLT"]), C)
    return S_PAPER_5_MINUS_10 / float(u5 - u10)


def preload(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT):
    """Bolt preload P = tau / (K D) in N. ``torque`` in N m (scalar or array)."""
    return np.asarray(torque, dtype=float) / (nut_factor * bolt_diameter)


def _check_torque(torque):
    tau = np.asarray(torque, dtype=float)
    if not np.all(np.isfinite(tau)) or np.any(tau <= 0.0):
        raise InvalidArgumentError(f"torque must be finite and > 0 N m, got {torque!r}")
    return tau


def unseated_fraction(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT):
    """Open fraction of the liner contact u = exp(-(P / P_CONTACT)^N_CONTACT), in (0, 1]; 1 = fully loose."""
    tau = _check_torque(torque)
    return _fractions(preload(tau, nut_factor, bolt_diameter), constants())[0]


def evaluate(torque, C: dict, nut_factor=None, bolt_diameter=None) -> ClampAtTorque:
    """The law with constants C (a dict of CONSTANT_NAMES); ``clamp_parameters`` is ``evaluate`` with the
    stored constants. nut_factor / bolt_diameter default to C's K_NUT / D_BOLT. The clearance constant is
    derived from C at its nominal K_NUT."""
    tau = _check_torque(torque)
    K = C["K_NUT"] if nut_factor is None else nut_factor
    D = C["D_BOLT"] if bolt_diameter is None else bolt_diameter
    p = tau / (K * D)
    u, w = _fractions(p, C)
    ones = np.ones_like(tau)
    return ClampAtTorque(
        torque=tau,
        preload=p,
        unseated=u,
        m=C["M_PIPE"] * ones,
        k=C["K_LOOSE"] * (1.0 + C["K_RISE"] * (1.0 - w)),
        c=C["C_TIGHT"] * (1.0 - C["C_DROP"] * u),
        b=C["B_TIGHT"] + C["B_LOOSE"] * u,
        F_c=C["MU_LINER"] * C["N_LOOSE"] * u,
        v_eps=C["V_EPS"] * ones,
        clearance=_s_loose(C) * u,
    )


#: m. Full clearance of the fully open contact (derived: s(5) - s(10) = 7.6e-5 m at the nominal nut factor).
S_LOOSE = _s_loose(constants())


def clamp_parameters(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT) -> ClampAtTorque:
    """The alternative clamp law.

    Parameters
    ----------
    torque : float or array, N m, > 0. Calibrated on 1, 5, 10 N m; claimed valid 0.5-12 N m. Outside, the
        formulas stay finite, smooth and monotone: towards 0 N m the contact is fully open (u -> 1, the
        friction tends to mu m g), beyond 12 N m the friction and the loose softening vanish as exp(-P/6 kN)
        and the stiffness tends to K_LOOSE (1 + K_RISE); both are extrapolations without rig data.
    nut_factor, bolt_diameter : override K and D (torque-to-preload scatter). S_LOOSE is kept.

    Returns
    -------
    ClampAtTorque with m (kg), k (N/m), c (N s/m), b (N/m^3), F_c (N), v_eps (m/s), clearance (m),
    preload (N), unseated (-, the contact's open fraction u), torque (N m).

    Raises
    ------
    ValueError for non-finite or non-positive torque.
    """
    return evaluate(torque, constants(), nut_factor, bolt_diameter)


def scatter_parameters(torque) -> ScatterParameters:
    """Assembly-to-assembly scatter as lognormal sigmas: the default law's sigmas (classifier.physics.
    clamp_law: SIGMA_K, SIGMA_C, ...), interpolated by THIS law's open fraction u(tau):
    sigma_X = tight_X + (loose_X - tight_X) u. The scatter is thus the same assumption as the default's,
    applied to this law's seating state (a law's scatter is not measured either way; keeping the sigmas
    makes the two laws differ only in their nominal parameters). ``torque`` in N m (> 0).

    >>> s = scatter_parameters([1.0, 10.0]); bool(s.F_c[0] > s.F_c[1])
    True
    """
    return scatter_at(unseated_fraction(_check_torque(torque)))
