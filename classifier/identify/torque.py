"""The clamp's torque from its curves: the physics torque with the law's real uncertainty, and the legacy
profile fit of the nominal law.

:func:`physics_torque` (what ``clamp predict`` and ``clamp identify`` report): identify the clamp's parameters
(:func:`classifier.identify.identification.identify`: f_n, zeta, alpha = b/m, F_c with their covariance; the mass is fixed,
so only the per-unit-mass quantities k/m = omega_n^2, c/m, b/m, F_c/m are used), then the posterior over torque
under the generator's scatter model given them (:mod:`classifier.physics.torque_posterior`: the assembly
scatter at fixed preload, the nut factor's scatter, the identification's own standard errors), with a
law-misfit check (how improbable these parameters are under the law at any torque, p-value by simulation)
and, for information, the RMS of the law's nominal curves at the posterior median against the free fit's.
Every sweep is re-run at the curve's own rate (:func:`classifier.identify.fmu_sweep.sweep_rate`: given, else
measured by the rig reader, else 1 Hz/s), the same in every command.

:func:`fit_torque` (legacy): which torque of the *nominal* law fits the curves best.

The law (:func:`classifier.physics.clamp_law.clamp_parameters`) maps the tightening torque tau (N m) to
m, k, c, b, F_c, v_eps; the only unknown is tau. The residual is the one of :mod:`.identification` (relative,
over every curve, the first 0.5 s of each sweep left out), computed with the FMU along the data's sweeps
(``method="fmu"``, default) or with HB1 (``"hb1"``). Its profile over tau is scanned on a log grid over the
law's range 0.5-12 N m, the minimum refined by Brent's method, and the 95 % interval is where

    SSR(tau) <= SSR_min (1 + 3.84 / (N - 1))      (profile likelihood, chi2_1(0.95) = 3.84,
                                                   sigma^2 estimated by SSR_min / (N - 1))

its ends located by root finding between grid points (open at 0.5 or 12 N m if the profile stays below).
The law's own mass (0.162 kg) is used.

Severity classes (brief, Sec. 3): severe tau < 3 N m, loose 3 <= tau < 7.5 N m, tight tau >= 7.5 N m.

Its interval is a profile-likelihood interval of a single law with no scatter: far too narrow for a real
clamp (it ignores the assembly scatter); kept for comparison and for curves made by the nominal law itself.

Example
-------
>>> t = physics_torque(curves)                               # doctest: +SKIP
>>> t.torque, t.interval, t.probabilities, t.law_misfit["flag"]   # doctest: +SKIP
(3.1..., (0.9..., 9.8...), {'severe': 0.47.., 'loose': 0.35.., 'tight': 0.17..}, False)
>>> t = fit_torque(curves)                                   # doctest: +SKIP
>>> t.torque, t.interval, t.severity                         # doctest: +SKIP
(1.2..., (0.5, 3.4...), 'severe')
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.special import chdtri   # the chi2 quantile, without scipy.stats' 0.4 s import

from ..curves import TransmissibilityCurve
from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_name
from ..physics.clamp import ClampParameters
from ..physics.clamp_law import clamp_parameters
from ..physics.hb1_friction import hb1_sweep
from ..physics.torque_posterior import TorquePosterior, observation_from_modal
from ..units import G_STANDARD as G_N
from .fmu_sweep import FmuSweeper
from .identification import PARAMETERS, check_curves, identify, relative_residuals
from ..errors import InvalidArgumentError, UnusableDataError

__all__ = ["PhysicsTorque", "physics_torque", "TorqueFit", "fit_torque", "law_model", "severity", "TORQUE_RANGE",
           "MISFIT_ALPHA"]

#: N m, the calibrated law's range.
TORQUE_RANGE = (0.5, 12.0)
#: N m, severe < 3 <= loose < 7.5 <= tight (classifier.severity).
severity = severity_name


def law_model(torque: float) -> ClampParameters:
    """The calibrated law's clamp at ``torque`` (N m) as a scalar :class:`ClampParameters`.

    >>> round(law_model(5.0).k)
    117753
    """
    return clamp_parameters(float(torque)).scalar()


@dataclass
class TorqueFit:
    """Best-fitting torque of the calibrated law.

    torque : N m. rms_relative : RMS relative residual there. interval : (lo, hi) N m, the 95 % profile
    interval; open_low / open_high : the profile stays under the threshold down to 0.5 / up to 12 N m.
    severity : class of ``torque``; interval_classes : classes the interval overlaps.
    profile_torque, profile_rms : the scanned profile. method : "fmu" or "hb1".
    """

    torque: float
    rms_relative: float
    interval: tuple
    open_low: bool
    open_high: bool
    severity: str
    interval_classes: list
    method: str
    n_points: int
    profile_torque: np.ndarray = field(repr=False)
    profile_rms: np.ndarray = field(repr=False)
    confidence: float = 0.95

    def as_dict(self) -> dict:
        return {"torque_nm": self.torque, "rms_relative": self.rms_relative, "interval_nm": list(self.interval),
                "open_low": self.open_low, "open_high": self.open_high, "severity": self.severity,
                "interval_classes": list(self.interval_classes), "method": self.method,
                "confidence": self.confidence, "n_points": self.n_points,
                "profile": {"torque_nm": self.profile_torque.tolist(), "rms_relative": self.profile_rms.tolist()}}


def fit_torque(curves: Sequence[TransmissibilityCurve], method: str = "fmu", n_grid: int = 16,
               fmi_version: int = 2, confidence: float = 0.95, sweeper: FmuSweeper | None = None) -> TorqueFit:
    """Scan and optimise the law's torque over 0.5-12 N m (see module doc).

    Parameters
    ----------
    curves : transmissibility curves (>= 2 levels), as for :func:`classifier.identify.identification.identify`.
    method : ``"fmu"`` (residual of FMU sweeps) or ``"hb1"``.
    n_grid : points of the log-spaced scan.
    confidence : level of the profile interval.
    """
    if method not in ("fmu", "hb1"):
        raise InvalidArgumentError(f"method must be 'fmu' or 'hb1', not {method!r}")
    curves = check_curves(curves)
    n = int(sum(c.frequency.size for c in curves))
    own = sweeper is None and method == "fmu"
    sim = FmuSweeper(fmi_version) if own else sweeper
    cache: dict[float, float] = {}

    def ssr(tau: float) -> float:
        tau = float(np.clip(tau, *TORQUE_RANGE))
        if tau not in cache:
            p = law_model(tau)
            if method == "fmu":
                T = sim.transmissibility(p, curves)
            else:
                T = [hb1_sweep(c.frequency, c.level_g, c.direction, p, float(c.g_n or G_N))[0]
                     for c in curves]
            r = relative_residuals(T, curves)
            cache[tau] = float(r @ r)
        return cache[tau]

    try:
        grid = np.geomspace(*TORQUE_RANGE, n_grid)
        prof = np.array([ssr(t) for t in grid])
        i = int(np.argmin(prof))
        lo_b, hi_b = grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]
        opt = minimize_scalar(ssr, bounds=(lo_b, hi_b), method="bounded", options={"xatol": 5e-3})
        best, s_min = (float(opt.x), float(opt.fun)) if opt.fun <= prof[i] else (float(grid[i]), float(prof[i]))
        thr = s_min * (1.0 + chdtri(1, 1.0 - confidence) / max(n - 1, 1))

        def edge(a, b):  # threshold crossing between a (inside) and b (outside)
            return float(brentq(lambda t: ssr(t) - thr, a, b, xtol=5e-3))

        below = grid[grid < best]
        above = grid[grid > best]
        out_lo = below[np.array([ssr(t) > thr for t in below], bool)] if below.size else below
        out_hi = above[np.array([ssr(t) > thr for t in above], bool)] if above.size else above
        open_low, open_high = out_lo.size == 0, out_hi.size == 0
        t_lo = TORQUE_RANGE[0] if open_low else edge(best, float(out_lo.max()))
        t_hi = TORQUE_RANGE[1] if open_high else edge(best, float(out_hi.min()))
    finally:
        if own:
            sim.close()
    taus = np.array(sorted(cache))
    rms = np.sqrt(np.array([cache[t] for t in taus]) / n)
    classes = sorted({severity(t) for t in (t_lo, best, t_hi)} | {severity(x) for x in SEVERITY_THRESHOLDS_NM if t_lo <= x <= t_hi},
                     key=SEVERITIES.index)
    return TorqueFit(best, float(np.sqrt(s_min / n)), (t_lo, t_hi), open_low, open_high, severity(best), classes,
                     method, n, taus, rms, confidence)


# --------------------------------------------------------------------------------------------------
# The physics torque: identified parameters -> posterior over torque under the scatter model
# --------------------------------------------------------------------------------------------------

#: p-value below which the law is said not to describe the clamp.
MISFIT_ALPHA = 0.01


@dataclass
class PhysicsTorque:
    """The physics torque of one clamp (SI units, torques in N m).

    torque : posterior median. interval : equal-tailed interval at ``level``, inside the prior's range
    (0.5-12 N m by default). probabilities : severe / loose / tight. severity : the class of the median
    (always inside the interval); classes_in_interval : the classes the interval overlaps.
    quantity : what the torque is (installation torque, or remaining preload as the torque at K = 0.2).
    law_misfit : statistic (min augmented Mahalanobis distance squared over torque and nut factor), p_value
    (by simulation from the same model), flag (p < alpha or a sign the law cannot give), alpha, reasons,
    rms_law (RMS relative residual of the law's nominal curves at the median torque; None if not run),
    rms_free (the free identification's), rms_ratio.
    parameters : the identified f_n, zeta, alpha, F_c (and k, c, b at the fixed mass) with standard errors.
    observed : the per-unit-mass quantities the posterior used; notes : what was left out and why.
    sweeps : per curve: level, direction, rate (Hz/s) and where the rate came from.
    method : one line on how the answer was made. seconds : wall time (identification, posterior).
    """

    torque: float
    interval: tuple
    level: float
    probabilities: dict
    severity: str
    classes_in_interval: list
    quantity: str
    law_misfit: dict
    parameters: dict
    observed: list
    notes: list
    sweeps: list
    method: str
    seconds: dict
    identification: object = field(default=None, repr=False)
    posterior: object = field(default=None, repr=False)

    def as_dict(self) -> dict:
        """JSON-ready (plain floats, lists and dicts)."""
        return {"torque_nm": self.torque, "interval_nm": list(self.interval), "interval_level": self.level,
                "probabilities": dict(self.probabilities), "severity": self.severity,
                "classes_in_interval": list(self.classes_in_interval), "quantity": self.quantity,
                "law_misfit": dict(self.law_misfit), "parameters": {k: dict(v) for k, v in self.parameters.items()},
                "observed": list(self.observed), "notes": list(self.notes), "sweeps": [dict(s) for s in self.sweeps],
                "method": self.method, "seconds": dict(self.seconds)}


def _law_curve_rms(law, torque, nut, curves, fmi_version, sweeper=None):
    """RMS relative residual of the law's nominal clamp at (torque, nut factor) along the data's sweeps."""
    p = law.clamp_parameters(float(torque), nut_factor=nut) if nut is not None else law.clamp_parameters(float(torque))
    model = p.scalar()
    own = sweeper is None
    sim = FmuSweeper(fmi_version) if own else sweeper
    try:
        T = sim.transmissibility(model, curves)
    finally:
        if own:
            sim.close()
    r = relative_residuals(T, curves)
    return float(np.sqrt(np.mean(r * r)))


def _classes(median: float, lo: float, hi: float, thr) -> tuple[str, list]:
    """The class of the median torque (N m) and the classes the interval (lo, hi) overlaps, for class
    boundaries ``thr`` (N m, severe < thr[0] <= loose < thr[1] <= tight)."""
    median_class = SEVERITIES[int(np.searchsorted(np.asarray(thr), median, side="right"))]
    in_iv = [c for i, c in enumerate(SEVERITIES)
             if (i == 0 and lo < thr[0]) or (i == 1 and lo < thr[1] and hi >= thr[0]) or (i == 2 and hi >= thr[1])]
    return median_class, in_iv


def _method(law, posterior, quantity: str) -> str:
    """One line on how the physics torque was made."""
    return (f"identified parameters (FMU-refined fit) -> posterior over {quantity} under the law "
            f"{getattr(law, '__name__', 'law')!r} with its assembly scatter (x{posterior.scatter_scale:g}) and "
            f"nut-factor scatter, prior {posterior.prior} {posterior.torque_range[0]:g}-"
            f"{posterior.torque_range[1]:g} N m")


def physics_torque(curves: Sequence[TransmissibilityCurve], law=None, level: float = 0.9,
                   label: str = "torque", misfit_alpha: float = MISFIT_ALPHA, posterior=None,
                   rate: float | None = None, g_n: float | None = None, fmi_version: int = 2,
                   law_curves: bool = True, identification=None, n_sim: int = 2000) -> PhysicsTorque:
    """The clamp's torque from its curves with the law's real uncertainty (module doc).

    Parameters
    ----------
    curves : transmissibility curves of one clamp at two or more levels (rig curves or curve tables).
    law : a clamp-law module (default ``classifier.physics.clamp_law``; ``clamp_law_alt`` works the same).
    level : level of the interval (default 0.9).
    label : ``"torque"`` (installation torque) or ``"preload"`` (remaining preload as torque at K = 0.2).
    misfit_alpha : flag the law as not describing the clamp below this p-value (default 0.01).
    posterior : a ready :class:`classifier.physics.torque_posterior.TorquePosterior` (its law, prior, scatter
        and label are used; build once when predicting many clamps).
    rate, g_n : Hz/s and m/s^2 for curves that do not say (default: measured by the rig reader, else 1 Hz/s;
        9.80665).
    law_curves : also run the law's nominal curves at the median torque (one FMU sweep per curve) for the
        RMS comparison.
    identification : an :class:`~classifier.identify.identification.Identification` of these curves already made.

    Raises ValueError (too few levels or points, bad level) like :func:`classifier.identify.identification.identify`.
    """
    t0 = time.perf_counter()
    curves = check_curves(curves, rate=rate)
    if posterior is None:
        posterior = TorquePosterior(law=law, label=label)
    law = posterior.law
    mass = float(getattr(law, "M_PIPE", 0.162))
    ident = identification if identification is not None else identify(curves, mass=mass, method="fmu",
                                                                        fmi_version=fmi_version, g_n=g_n)
    t1 = time.perf_counter()
    theta = np.array([ident.estimates[n].value for n in PARAMETERS])
    m_id = float(ident.estimates["m"].value)
    y, R, mask, notes = observation_from_modal(theta, ident.covariance, m_id)
    reasons = []
    alpha_e = ident.estimates["alpha"]
    if alpha_e.value > 2 * alpha_e.sigma:
        reasons.append(f"hardening identified (b/m = {alpha_e.value:.3g} +- {alpha_e.sigma:.2g} m^-2 s^-2): "
                       "the law only softens")
    if not mask.any():
        raise UnusableDataError("physics torque: none of k/m, c/m, b/m, F_c/m could be used: " + "; ".join(notes))
    res = posterior.posterior(y, cov=R, mask=mask)
    stat = float(res.misfit[0])
    pval = float(posterior.misfit_pvalue(res.misfit, cov=R, mask=mask, n_sim=n_sim)[0])
    if pval < misfit_alpha:
        reasons.append(f"the identified parameters are improbable under the law at every torque and nut factor "
                       f"(p = {pval:.3g} < {misfit_alpha:g})")
    t2 = time.perf_counter()
    med = float(res.median()[0])
    lo, hi = (float(v) for v in res.interval(level)[0])
    P = res.class_probabilities()[0]
    median_class, in_iv = _classes(med, lo, hi, posterior.thresholds)
    rms_law = _law_curve_rms(law, med, posterior.k_nominal, curves, fmi_version) if law_curves else None
    t3 = time.perf_counter()
    rms_free = float(ident.fmu_rms_relative)
    misfit = {"statistic": stat, "p_value": pval, "flag": bool(reasons), "alpha": float(misfit_alpha),
              "reasons": reasons, "rms_law": rms_law, "rms_free": rms_free,
              "rms_ratio": (rms_law / rms_free) if rms_law is not None and rms_free > 0 else None}
    params = {n: e.as_dict() for n, e in ident.estimates.items()}
    names = ("omega_n^2 = k/m", "c/m", "b/m", "F_c/m")
    observed = [names[i] for i in range(4) if mask[i]]
    sweeps = [{"level_g": float(c.level_g), "direction": c.direction, "rate_hz_per_s": c.protocol.rate_hz_per_s,
               "rate_source": c.protocol.rate_source or ""} for c in curves]
    seconds = {"identification": t1 - t0, "posterior": t2 - t1, "law_curves": t3 - t2, "total": t3 - t0}
    return PhysicsTorque(med, (lo, hi), float(level), dict(zip(SEVERITIES, map(float, P))), median_class, in_iv,
                         res.quantity, misfit, params, observed, notes, sweeps, _method(law, posterior, res.quantity),
                         seconds, ident, res)
