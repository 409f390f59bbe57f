"""The calibrated clamp law: tightening torque tau (N m) -> single-DOF clamp-pipe parameters.

Pure numpy; imports only the parameter type (:mod:`.clamp`) of ``classifier`` (the C FMU ports it 1:1, see docs/clamp-law.md).

Model the law feeds (relative coordinate x = pipe minus base, v = x')::

    m x'' + c v + k x + b x**3 + F_c tanh(v / v_eps) = -m a_b(t)
    a_abs = -(c v + k x + b x**3 + F_c tanh(v / v_eps)) / m

The law (every evaluation: one division, one pow; all smooth for tau > 0)::

    P      = tau / (K_NUT * D_BOLT)                      bolt preload, N
    lam    = 1 / (1 + (P / P_SEAT) ** N_SEAT)             unseated fraction of the liner, 1 loose -> 0 tight
    k      = K_TIGHT * (1 - K_LOOSE_DROP * lam)            N/m
    c      = C_TIGHT * (1 - C_LOOSE_DROP * lam)            N s/m
    b      = B_TIGHT + B_LOOSE * lam                       N/m^3  (both < 0: softening)
    F_c    = MU_LINER * N_LOOSE * lam                      N
    s      = S_LOOSE * lam                                 m      (full clearance, paper's s)
    v_eps  = V_EPS,  m = M_PIPE

Physical reading: a clamp band with a compliant liner. At low preload the liner is only partly seated
(``lam`` ~ 1): the pipe is supported on a partial arc (lower stiffness), a clearance opens on the unseated
arc, the pipe rubs on it (Coulomb friction ~ mu x a residual contact load) and the partly-separating contact
adds softening. As the preload rises the liner seats (Hill-type seating curve, half seated at P_SEAT),
the clearance closes, friction vanishes (as tau**-N_SEAT), and k, c, b tend to the tight values.

Example
-------
>>> from classifier.physics.clamp_law import clamp_parameters
>>> p = clamp_parameters(5.0)
>>> round(float(p.k)), round(float(p.clearance) * 1e6, 1)
(117753, 162.1)
>>> clamp_parameters([1.0, 5.0, 10.0]).F_c.shape
(3,)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidArgumentError
from .clamp import ClampAtTorque, ClampParameters, V_EPS_DEFAULT

__all__ = [
    "ClampAtTorque",
    "ClampParameters",
    "ScatterParameters",
    "clamp_parameters",
    "scatter_parameters",
    "scatter_at",
    "unseated_fraction",
    "preload",
    "TORQUE_MIN",
    "TORQUE_MAX",
]

# --------------------------------------------------------------------------------------------------
# Constants. Unit, value, origin. "fitted" = calibrated by classifier/calibration/default_law.py against
# the paper's Tables 3-5 (time-domain 1 Hz/s up-sweep 110->150 Hz, g = 9.8 m/s^2).
# --------------------------------------------------------------------------------------------------

#: -, 0.20. Nut factor of T = K D P (literature: 0.10-0.25 for dry/lightly oiled steel; 0.2 nominal).
K_NUT = 0.20
#: m, 5.0e-3. Clamp bolt nominal diameter (M5, typical for aero pipe P-clamps; assumption, brief).
D_BOLT = 5.0e-3
#: N, 1.0e4. Preload at which half of the liner is seated (fitted with the prior P_SEAT <= 10 kN, i.e. at least
#: half seated at the paper's nominal 10 N m; the fit sits on that bound: 10 N m at K_NUT, D_BOLT).
P_SEAT = 1.0e4
#: -, 4.0. Exponent of the Hill seating curve (chosen from a scan n = 2..5, max row error
#: 0.87/0.78/0.74/0.72 Hz; 4 is the compromise between fit and a gentle transition).
N_SEAT = 4.0
#: kg, 0.162. Pipe mass (paper, Table 2); torque independent.
M_PIPE = 0.162
#: N/m, 1.2074e5. Support stiffness of the fully seated clamp (fitted; tight f_n = sqrt(k/m)/2pi = 137.40 Hz;
#: Table 2's 1.129e5 N/m at 5 N m is a single-point identification at 136 Hz, 2 g).
K_TIGHT = 1.2074e5
#: -, 0.026281. Fraction of K_TIGHT lost when the liner is fully unseated (fitted; 1.3 % in f_n).
K_LOOSE_DROP = 2.6281e-2
#: N s/m, 5.5257. Viscous damping of the seated clamp (fitted; zeta_t = c/(2 sqrt(k m)) = 0.01975 vs Table 2's
#: 0.037, a single-point identification; the rig's peak transmissibility ~ 26 needs zeta_total ~ 0.019).
C_TIGHT = 5.5257
#: -, 0.15582. Fraction of the liner's viscous (material) damping lost when fully unseated (fitted; friction
#: takes over part of the dissipation, so friction's share of the damping grows as the clamp loosens).
C_LOOSE_DROP = 0.15582
#: N/m^3, -5.5345e9. Residual softening of the seated assembly (fitted; the paper's 10 N m rows still drop
#: 2.1 Hz from 1 g to 2 g, which the paper attributes to rig uncertainty [9]; b/m = -3.41e10 m^-2 s^-2).
B_TIGHT = -5.5345e9
#: N/m^3, -6.8069e9. Extra softening of the fully unseated liner (separating contact arc), proportional to
#: the unseated fraction, i.e. to the clearance: db/ds = B_LOOSE / S_LOOSE (fitted with the prior
#: |b(1)|/|b(10)| >= 2.9/2.1, the ratio of the paper's shifts at 1 and 10 N m; the fit sits on it).
B_LOOSE = -6.8069e9
#: -, 0.20. Friction coefficient pipe / liner (literature: steel on metal felt / elastomer 0.15-0.3).
MU_LINER = 0.20
#: N, 0.73885. Residual contact load of the pipe on the unseated liner arc (fitted as F_c = MU_LINER N_LOOSE
#: lam = 0.14467 N lam; about 46 % of the pipe weight m g = 1.59 N, the order of the load a loose pipe lays
#: on its liner).
N_LOOSE = 0.73885
#: m/s, 0.05. Regularisation velocity of tanh friction (chosen: 17 % of the 1 g and 8 % of the 2 g resonance
#: velocity amplitude, 0.3 and 0.6 m/s; the describing function then sits a few % below Coulomb's, which the
#: fitted N_LOOSE absorbs. 0.01 m/s fitted the rows as well but makes the FMU's integrator resolve a 5x
#: sharper transition at every velocity reversal, about 1.6x the cost of a sweep; refitted for 0.05).
V_EPS = V_EPS_DEFAULT
#: m, 7.6e-5. Paper (Fig. 8): clearance at 5 N m relative to 10 N m.
S_PAPER_5_MINUS_10 = 7.6e-5
#: N m. Torque range over which the law was calibrated / is claimed valid.
TORQUE_MIN = 0.5
TORQUE_MAX = 12.0


def preload(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT):
    """Bolt preload P = tau / (K D) in N. ``torque`` in N m (scalar or array)."""
    return np.asarray(torque, dtype=float) / (nut_factor * bolt_diameter)


def unseated_fraction(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT):
    """Liner unseated fraction lam = 1 / (1 + (P / P_SEAT)^N_SEAT), in (0, 1]; 1 = fully loose."""
    p = preload(torque, nut_factor, bolt_diameter)
    return 1.0 / (1.0 + (p / P_SEAT) ** N_SEAT)


def _lam_at(tau):
    return 1.0 / (1.0 + (tau / (K_NUT * D_BOLT) / P_SEAT) ** N_SEAT)


#: m, 1.72267e-4. Full clearance of a fully unseated liner; derived (not fitted) so that s(5) - s(10) equals
#: the paper's 7.6e-5 m at the nominal nut factor.
S_LOOSE = S_PAPER_5_MINUS_10 / (_lam_at(5.0) - _lam_at(10.0))


def _check_torque(torque):
    tau = np.asarray(torque, dtype=float)
    if not np.all(np.isfinite(tau)) or np.any(tau <= 0.0):
        raise InvalidArgumentError(f"torque must be finite and > 0 N m, got {torque!r}")
    return tau


def clamp_parameters(torque, nut_factor=K_NUT, bolt_diameter=D_BOLT) -> ClampAtTorque:
    """Calibrated clamp law.

    Parameters
    ----------
    torque : float or array, N m, > 0. Calibrated on 1, 5, 10 N m; claimed valid 0.5-12 N m. Outside,
        the formulas stay finite, smooth and monotone: below 0.5 N m they plateau at the fully-unseated
        values (lam -> 1), above 12 N m they approach the tight asymptote (friction ~ tau**-4 -> 0); both are
        extrapolations without rig data.
    nut_factor, bolt_diameter : override K and D (e.g. to sample torque-to-preload scatter, K ~ 0.10-0.25).
        The clearance constant S_LOOSE is kept, so s(5) - s(10) = 7.6e-5 m holds only at the nominal K.

    Returns
    -------
    :class:`~classifier.physics.clamp.ClampAtTorque` (arrays shaped like ``torque``, 0-d for a scalar)
    with m (kg), k (N/m), c (N s/m), b (N/m^3), F_c (N), v_eps (m/s), clearance (m),
    preload (N), unseated (-), torque (N m).

    Raises
    ------
    ValueError for non-finite or non-positive torque.
    """
    tau = _check_torque(torque)
    p = preload(tau, nut_factor, bolt_diameter)
    lam = 1.0 / (1.0 + (p / P_SEAT) ** N_SEAT)
    ones = np.ones_like(tau)
    return ClampAtTorque(
        torque=tau,
        preload=p,
        unseated=lam,
        m=M_PIPE * ones,
        k=K_TIGHT * (1.0 - K_LOOSE_DROP * lam),
        c=C_TIGHT * (1.0 - C_LOOSE_DROP * lam),
        b=B_TIGHT + B_LOOSE * lam,
        F_c=MU_LINER * N_LOOSE * lam,
        v_eps=V_EPS * ones,
        clearance=S_LOOSE * lam,
    )


# --------------------------------------------------------------------------------------------------
# Assembly-to-assembly scatter (lognormal sigmas, i.e. relative standard deviations for small values).
# sigma(tau) = SIG_TIGHT + (SIG_LOOSE - SIG_TIGHT) * lam(tau): wider when loose, tight value when seated.
# These are the scatter AT GIVEN PRELOAD; torque-to-preload scatter is applied separately by sampling the
# nut factor (SIGMA_NUT_FACTOR) and passing it to clamp_parameters(..., nut_factor=K).
# --------------------------------------------------------------------------------------------------

#: -, 0.25. Lognormal sigma of the nut factor K about 0.20 (literature: K spans 0.10-0.25 => ln(2.5) = 0.92
#: over the range; a uniform-in-log spread has sigma 0.92/sqrt(12) = 0.26; torque-controlled tightening is
#: commonly quoted as +-25-30 % preload).
SIGMA_NUT_FACTOR = 0.25
#: Stiffness: tight 0.02 (f_n spread ~1 %, the order of the paper's unexplained 10 N m shift), loose 0.06
#: (paper's ref [9], Guo et al. 2020: greater stiffness dispersion at low tightening torque, concentrating
#: as the torque rises; taken as 3x).
SIGMA_K = (0.02, 0.06)
#: Damping: tight 0.10, loose 0.20 (damping identification is notoriously scattered: Table 2's single-point
#: zeta = 0.037 vs the sweep's ~0.019; a loose contact adds variability).
SIGMA_C = (0.10, 0.20)
#: Softening coefficient b: tight 0.20, loose 0.30 (the shift 1 g -> 2 g is known only to +-0.5 Hz per row).
SIGMA_B = (0.20, 0.30)
#: Clearance: tight 0.20, loose 0.35 (liner thickness / compression set tolerance; a loose liner's gap
#: depends on wear and on how the band settles).
SIGMA_CLEARANCE = (0.20, 0.35)
#: Friction force: tight 0.30, loose 0.40 (friction coefficient 0.15-0.3 plus residual-load uncertainty).
SIGMA_FRICTION = (0.30, 0.40)
#: Mass: 0.015 at every torque (tube wall-thickness tolerance; the clamp does not change the mass).
SIGMA_M = (0.015, 0.015)


@dataclass(frozen=True)
class ScatterParameters:
    """Lognormal sigmas (dimensionless, ~ relative standard deviations) per parameter."""

    k: np.ndarray
    c: np.ndarray
    b: np.ndarray
    clearance: np.ndarray
    m: np.ndarray
    F_c: np.ndarray
    nut_factor: np.ndarray

    def as_dict(self) -> dict:
        return {f: getattr(self, f) for f in self.__dataclass_fields__}

    def __getitem__(self, key):
        return getattr(self, key)


def scatter_parameters(torque) -> ScatterParameters:
    """Assembly-to-assembly scatter as lognormal sigmas, wider when loose.

    sigma_X(tau) = tight_X + (loose_X - tight_X) * lam(tau) at the nominal nut factor. Sample an assembly as
    X = X_law * exp(sigma_X * N(0, 1)) (independent), after drawing K = K_NUT * exp(SIGMA_NUT_FACTOR * N(0,1))
    for the preload. ``torque`` in N m (> 0), scalar or array.

    >>> s = scatter_parameters([1.0, 10.0]); bool(s.k[0] > s.k[1])
    True
    """
    return scatter_at(unseated_fraction(_check_torque(torque)))


def scatter_at(loose_fraction) -> ScatterParameters:
    """The sigmas at a seating state: sigma_X = tight_X + (loose_X - tight_X) * ``loose_fraction`` (0 seated,
    1 fully loose; array or scalar). Any law that reads its own seating state into it shares this scatter.

    >>> float(scatter_at(1.0).k), float(scatter_at(0.0).k)
    (0.06, 0.02)
    """
    u = np.asarray(loose_fraction, dtype=float)

    def interp(pair):
        t, l = pair
        return t + (l - t) * u

    return ScatterParameters(k=interp(SIGMA_K), c=interp(SIGMA_C), b=interp(SIGMA_B),
                             clearance=interp(SIGMA_CLEARANCE), m=interp(SIGMA_M), F_c=interp(SIGMA_FRICTION),
                             nut_factor=SIGMA_NUT_FACTOR * np.ones_like(u))
