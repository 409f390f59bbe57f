"""Fit the clamp model to transmissibility curves at two or more levels.

Estimated (modal form, m and v_eps fixed): f_n (Hz), zeta (-), alpha = b/m (1/(m^2 s^2)), F_c (N).

1. **HB1 fit** (:func:`fit_hb1`): relative residuals ``(T_model - T_data) / T_data`` of the steady-state
   single-harmonic balance (:mod:`classifier.physics.hb1_friction`) along every curve, minimised by
   ``scipy.optimize.least_squares`` (trust region, F_c >= 0, zeta > 0) from a closed-form start (peak shift
   between levels -> alpha; peak height at two levels -> viscous and Coulomb share) and from a
   friction-free start; the better one is kept.
   Behind the FMU stage (``method="fmu"``) it is fitted on at most HB1_START_POINTS = 200 points per
   curve, evenly thinned: it only starts and scales that stage.
2. **FMU refinement** (:func:`refine_fmu`): Gauss-Newton steps (finite-difference Jacobian, then Broyden
   updates, step halving) on the residual of the ClampPipe FMU run along the data's own sweeps, which
   corrects HB1's missing sweep lag and start transient; judged converged on a new finite-difference
   Jacobian. Variables are whitened by the HB1 standard errors, so the finite-difference steps are ~5 %
   of a standard error.

Uncertainty: ``cov = s^2 (J^T J)^-1`` with J the Jacobian of the residual at the solution and
``s^2 = SSR / (N - 4)``; derived k, c, b by the delta method. Goodness: RMS relative residual and
``R^2 = 1 - SSR_abs / SST_abs`` of T.

Example
-------
>>> ident = identify(curves, mass=0.162)                                   # doctest: +SKIP
>>> ident.estimates["f_n"].value, ident.linear, ident.method               # doctest: +SKIP
(135.6..., False, 'fmu')
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np
from scipy.optimize import least_squares

from ..curves import TransmissibilityCurve
from .fmu_sweep import FmuSweeper
from ..protocol import RATE_ASSUMED, RATE_DEFAULT, RATE_GIVEN, Protocol
from ..physics.clamp import V_EPS_DEFAULT, ClampParameters
from ..physics.clamp_law import M_PIPE as M_DEFAULT
from ..physics.hb1_friction import EPS_HB1_MAX, hb1_sweep
from ..physics.validity import nonlinearity_eps
from ..units import G_STANDARD as G_N
from ..errors import InvalidArgumentError, UnusableDataError

__all__ = ["PARAMETERS", "UNITS", "Estimate", "FitStage", "Identification", "check_curves", "completed", "initial_guess",
           "fit_hb1", "refine_fmu", "identify", "model_of", "relative_residuals"]

PARAMETERS = ("f_n", "zeta", "alpha", "F_c")
UNITS = {"f_n": "Hz", "zeta": "-", "alpha": "1/(m^2 s^2)", "F_c": "N", "k": "N/m", "c": "N s/m",
         "b": "N/m^3", "m": "kg", "v_eps": "m/s"}
_SCALE = np.array([1.0, 1e-3, 1e9, 1e-2])        # typical magnitudes of the four parameters
_SIGMA_FLOOR = np.array([2e-3, 2e-5, 1e8, 2e-4])  # whitening floor for the FMU stage
_SIGMA_CAP = np.array([1.0, 5e-3, 5e10, 0.1])     # whitening cap for the FMU stage
_ZETA_MIN = 1e-5
#: s, start of each sweep left out of the residual (start transient from rest).
SETTLE_S = 0.5
#: finite-difference step of the FMU stage, in HB1 standard errors.
FD_STEP = 0.05
#: finite-difference step of the HB1 stage, in units of _SCALE (1e-4 Hz, 1e-7, 1e5 m^-2 s^-2, 1e-6 N).
HB1_STEP = 1e-4
#: standard errors; the FMU stage has converged when the Gauss-Newton step left is smaller.
GN_REMAINING = 0.3
#: points per curve (evenly thinned) of the HB1 fits that only start and scale the FMU stage.
HB1_START_POINTS = 200


@dataclass(frozen=True)
class Estimate:
    """A value with its standard error (same unit)."""

    value: float
    sigma: float
    unit: str = ""

    def as_dict(self) -> dict:
        return {"value": self.value, "sigma": self.sigma, "unit": self.unit}


@dataclass
class FitStage:
    """One fit: method (``"hb1"`` or ``"fmu"``), theta = (f_n, zeta, alpha, F_c), covariance, goodness."""

    method: str
    theta: np.ndarray
    cov: np.ndarray
    rms_relative: float
    r2: float
    per_curve_rms: list
    n_points: int
    n_evaluations: int
    success: bool
    message: str = ""


@dataclass
class Identification:
    """Result of :func:`identify`.

    model : the identified :class:`ClampParameters` (the final stage's).
    method : ``"fmu"`` (HB1 start refined on FMU sweeps) or ``"hb1"``.
    estimates : name -> :class:`Estimate` for f_n, zeta, alpha, F_c, k, c, b (and m, v_eps fixed, sigma 0).
    covariance : 4x4 of (f_n, zeta, alpha, F_c).
    rms_relative, r2 : goodness of the final stage. fmu_rms_relative : FMU-vs-data RMS relative residual.
    hb1 : the HB1 stage; fmu : the FMU stage (None if not run).
    eps_max : largest |b/m| a^2 / w_n^2 along the data (HB1 amplitudes); hb1_valid : eps_max <= 0.3.
    linear : |b| < 2 sigma_b and F_c < 2 sigma_F. messages : plain-language findings.
    """

    model: ClampParameters
    method: str
    estimates: dict
    covariance: np.ndarray
    rms_relative: float
    r2: float
    fmu_rms_relative: float
    hb1: FitStage
    fmu: FitStage | None
    eps_max: float
    hb1_valid: bool
    linear: bool
    messages: list = field(default_factory=list)
    curves: list = field(default_factory=list)

    def as_dict(self) -> dict:
        """JSON-ready summary."""
        def stage(s):
            if s is None:
                return None
            return {"method": s.method, "theta": dict(zip(PARAMETERS, map(float, s.theta))),
                    "rms_relative": s.rms_relative, "r2": s.r2, "per_curve_rms": s.per_curve_rms,
                    "n_points": s.n_points, "n_evaluations": s.n_evaluations, "success": s.success,
                    "message": s.message}
        return {
            "method": self.method,
            "parameters": {k: v.as_dict() for k, v in self.estimates.items()},
            "covariance": {"names": list(PARAMETERS), "matrix": self.covariance.tolist()},
            "rms_relative": self.rms_relative, "r2": self.r2, "fmu_rms_relative": self.fmu_rms_relative,
            "eps_max": self.eps_max, "hb1_valid": self.hb1_valid, "linear": self.linear,
            "messages": list(self.messages), "curves": list(self.curves),
            "stages": {"hb1": stage(self.hb1), "fmu": stage(self.fmu)},
        }


def model_of(theta, mass: float, v_eps: float) -> ClampParameters:
    """:class:`ClampParameters` of theta = (f_n Hz, zeta, alpha 1/(m^2 s^2), F_c N) at mass (kg), v_eps (m/s)."""
    f_n, zeta, alpha, F_c = map(float, theta)
    return ClampParameters.from_modal(f_n, zeta, alpha, max(F_c, 0.0), m=mass, v_eps=v_eps)


def check_curves(curves: Sequence[TransmissibilityCurve], min_levels: int = 2, rate: float | None = None,
                 g_n: float | None = None) -> list[TransmissibilityCurve]:
    """Validate curves for identification and complete their protocol; raises ValueError naming the problem.

    Needs >= ``min_levels`` distinct levels, >= 8 finite positive points per curve, finite positive level_g.
    Each curve's protocol gets its sweep rate (its own, else ``rate`` Hz/s given, else the paper's 1 Hz/s
    assumed, :func:`completed`) and ``g_n`` (m/s^2) where it states none.
    Non-finite or non-positive points are dropped, and so are the points of the first SETTLE_S = 0.5 s of
    the sweep at that rate (its start transient, ~7 time constants at zeta = 0.017); the band before that cut
    is kept in ``protocol.swept`` so the FMU re-runs the whole sweep from rest.
    Returns copies (``meta["trimmed"] = True``); a curve already trimmed passes through (given a rate where
    its own was only assumed).
    """
    out = []
    for i, c in enumerate(curves):
        name = c.source or f"curve {i}"
        if c.meta.get("trimmed"):
            p = completed(c.protocol, rate, g_n) if c.protocol is not None else None
            out.append(c if p is c.protocol else replace(c, protocol=p))
            continue
        if not (np.isfinite(c.level_g) and c.level_g > 0):
            raise UnusableDataError(f"{name}: level_g must be a positive number of g, got {c.level_g!r}")
        ok = np.isfinite(c.frequency) & np.isfinite(c.transmissibility) & (c.transmissibility > 0) & (c.frequency > 0)
        f, T = c.frequency[ok], c.transmissibility[ok]
        meta = dict(c.meta or {})
        p = c.protocol
        if p is None:           # fewer than two frequencies: nothing is left after the settling time
            f, T = f[:0], T[:0]
        else:
            p = completed(p, rate, g_n)
            # the sweep re-run from its first point (a measured drive band, p.swept, is not used: as before)
            p = replace(p, swept=(float(f.min()), float(f.max())) if f.size and f.max() > f.min() else None)
            if p.swept is not None:
                start = p.swept[0] if c.direction == "up" else p.swept[1]
            else:
                start = float(f[0]) if f.size else 0.0
            keep = np.abs(f - start) > SETTLE_S * p.rate_hz_per_s
            f, T = f[keep], T[keep]
        if f.size < 8:
            raise UnusableDataError(f"{name}: needs at least 8 finite positive points after the first {SETTLE_S} s "
                             f"of the sweep, has {int(f.size)}")
        meta["trimmed"] = True
        out.append(TransmissibilityCurve(f, T, float(c.level_g), c.direction, c.source, meta, p))
    levels = sorted({round(c.level_g, 9) for c in out})
    if len(levels) < min_levels:
        raise UnusableDataError(f"identification needs curves at two or more base levels, got {levels} g")
    return out


def completed(p: Protocol, rate: float | None = None, g_n: float | None = None) -> Protocol:
    """``p`` with its sweep rate known (its own unless only assumed, else ``rate`` Hz/s given, else the paper's
    :data:`~classifier.protocol.RATE_DEFAULT`, assumed; ``rate_source`` says which) and ``g_n`` (m/s^2) where
    it states none."""
    changes = {}
    if rate is not None and (p.rate_hz_per_s is None or p.rate_source == RATE_ASSUMED):
        changes.update(rate_hz_per_s=float(rate), rate_source=RATE_GIVEN)
    elif p.rate_hz_per_s is None:
        changes.update(rate_hz_per_s=RATE_DEFAULT, rate_source=RATE_ASSUMED)
    elif p.rate_source is None:
        changes["rate_source"] = RATE_GIVEN
    if g_n is not None and p.g_n is None:
        changes["g_n"] = float(g_n)
    return replace(p, **changes) if changes else p


def initial_guess(curves, mass: float = M_DEFAULT, g_n: float = G_N) -> np.ndarray:
    """Closed-form start theta = (f_n, zeta, alpha, F_c) from the peaks of the lowest and highest level.

    Peak amplitude ``a_i ~ T_i A_i / W_i^2``; backbone ``W_i^2 = w_n^2 + 3/4 alpha a_i^2``; equivalent
    damping ``c_i = 2 m w_n / (2 sqrt(T_i^2 - 1)) = c + (4/pi) F_c / (a_i W_i)`` at both levels.
    """
    by_level = sorted(curves, key=lambda c: (c.level_g, c.direction != "up"))
    pts = []
    for c in (by_level[0], by_level[-1]):
        fp, Tp = c.peak()
        W = 2 * np.pi * fp
        A = c.level_g * float(c.g_n or g_n)
        pts.append((W, Tp, Tp * A / W**2))
    (W1, T1, a1), (W2, T2, a2) = pts
    if abs(a1**2 - a2**2) > 1e-30:
        alpha = (W1**2 - W2**2) / (0.75 * (a1**2 - a2**2))
    else:
        alpha = 0.0
    wn2 = W1**2 - 0.75 * alpha * a1**2
    if not wn2 > 0:
        alpha, wn2 = 0.0, W1**2
    w_n = np.sqrt(wn2)
    ce = [mass * w_n / np.sqrt(max(T * T - 1.0, 1.0)) for T in (T1, T2)]
    d = (4 / np.pi) * (1 / (a1 * W1) - 1 / (a2 * W2))
    F = (ce[0] - ce[1]) / d if abs(d) > 0 else 0.0
    c = ce[0] - (4 / np.pi) * F / (a1 * W1)
    if F < 0 or c <= 0.1 * min(ce):
        F, c = max(F, 0.0), min(ce) if F < 0 else 0.1 * min(ce)
        if F > 0:
            F = (ce[0] - c) * a1 * W1 / (4 / np.pi)
    zeta = max(c / (2 * mass * w_n), 10 * _ZETA_MIN)
    return np.array([w_n / (2 * np.pi), zeta, alpha, F])


def relative_residuals(models: list[np.ndarray], curves) -> np.ndarray:
    """(T_model - T_data) / T_data (-) over every curve, concatenated; a non-finite model value counts as -1."""
    r = np.concatenate([(Tm - c.transmissibility) / c.transmissibility for Tm, c in zip(models, curves)])
    return np.where(np.isfinite(r), r, -1.0)


def _goodness(models: list[np.ndarray], curves) -> tuple[float, float, list]:
    rel = relative_residuals(models, curves)
    T = np.concatenate([c.transmissibility for c in curves])
    Tm = np.concatenate(models)
    Tm = np.where(np.isfinite(Tm), Tm, 0.0)
    r2 = 1.0 - float(np.sum((Tm - T) ** 2) / np.sum((T - T.mean()) ** 2))
    per = [float(np.sqrt(np.mean(relative_residuals([m], [c]) ** 2))) for m, c in zip(models, curves)]
    return float(np.sqrt(np.mean(rel**2))), r2, per


def _covariance(jac_u: np.ndarray, residual: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """s^2 (J^T J)^-1 in the well-scaled variables u = theta / scale, returned for theta."""
    n, p = jac_u.shape
    s2 = float(residual @ residual) / max(n - p, 1)
    cov_u = s2 * np.linalg.pinv(jac_u.T @ jac_u, rcond=1e-12)
    return cov_u * np.outer(scale, scale)


def _hb1_curves(theta, curves, mass, v_eps, g_n):
    p = model_of(theta, mass, v_eps)
    return [hb1_sweep(c.frequency, c.level_g, c.direction, p, float(c.g_n or g_n))[0]
            for c in curves]



def _forward_jacobian(fun, u, ub, step):
    """Jacobian of ``fun`` at ``u`` by forward differences of absolute size ``step`` (backward where
    the step would cross the upper bound ``ub``)."""
    f0 = fun(u)
    J = np.empty((f0.size, u.size))
    for j in range(u.size):
        h = step if u[j] + step <= ub[j] else -step
        du = np.zeros(u.size)
        du[j] = h
        J[:, j] = (fun(u + du) - f0) / h
    return J

def _thin_index(curves, n: int) -> list[np.ndarray]:
    """Per curve, the indices of at most ``n`` points evenly spread over it, offset into the concatenated
    residual (both ends kept)."""
    out, offset = [], 0
    for c in curves:
        m = c.frequency.size
        idx = np.unique(np.round(np.linspace(0, m - 1, min(n, m))).astype(int))
        out.append(idx + offset)
        offset += m
    return out


def _thin_curves(curves, thin) -> list[TransmissibilityCurve]:
    """Copies of ``curves`` holding only the points ``thin`` (from :func:`_thin_index`)."""
    out, offset = [], 0
    for c, idx in zip(curves, thin):
        i = idx - offset
        out.append(TransmissibilityCurve(c.frequency[i], c.transmissibility[i], c.level_g, c.direction, c.source,
                                         c.meta, c.protocol))
        offset += c.frequency.size
    return out


def fit_hb1(curves, mass: float = M_DEFAULT, v_eps: float = V_EPS_DEFAULT, g_n: float = G_N,
            theta0=None, points: int | None = None) -> FitStage:
    """Least-squares HB1 fit of theta = (f_n, zeta, alpha, F_c) to ``curves`` (see module doc).

    points : fit on at most this many points per curve, evenly thinned (the start of the FMU stage); the covariance is then scaled by (points used / all points), the goodness is of all points.
    """
    curves = check_curves(curves)
    full = curves
    if points is not None:
        curves = _thin_curves(curves, _thin_index(curves, int(points)))
    fmin = min(float(c.frequency.min()) for c in curves)
    fmax = max(float(c.frequency.max()) for c in curves)
    lb = np.array([0.5 * fmin, _ZETA_MIN, -np.inf, 0.0]) / _SCALE
    ub = np.array([2.0 * fmax, 0.5, np.inf, np.inf]) / _SCALE

    def fun(u):
        return relative_residuals(_hb1_curves(u * _SCALE, curves, mass, v_eps, g_n), curves)

    def jac(u):  # forward differences with absolute steps (a relative step vanishes at F_c = 0)
        return _forward_jacobian(fun, u, ub, HB1_STEP)

    g0 = np.asarray(theta0, float) if theta0 is not None else initial_guess(curves, mass, g_n)
    starts = [g0, np.array([g0[0], max(g0[1], 1e-4), g0[2], 0.0])]
    best, nfev = None, 0
    for s in starts:
        u0 = np.clip(s / _SCALE, lb, ub)
        res = least_squares(fun, u0, jac=jac, bounds=(lb, ub), x_scale="jac", method="trf",
                            xtol=1e-8, ftol=1e-9, max_nfev=100)
        nfev += res.nfev
        if best is None or res.cost < best.cost:
            best = res
    theta = best.x * _SCALE
    n_all = sum(c.frequency.size for c in full)
    cov = _covariance(best.jac, best.fun, _SCALE) * (best.fun.size / n_all)
    rms, r2, per = _goodness(_hb1_curves(theta, full, mass, v_eps, g_n), full)
    return FitStage("hb1", theta, cov, rms, r2, per, int(n_all), nfev, bool(best.success),
                    f"{_STOPPED.get(int(best.status), 'the optimiser stopped')} after {nfev} evaluations")


def _free_step(J, r, u, lb, ub):
    """Gauss-Newton step (whitened units) of the parameters not held at a bound, and the free mask.

    A parameter at its lower or upper bound whose gradient pushes it further out is held (step 0)."""
    g = J.T @ r
    held = ((u <= lb + 1e-9) & (g > 0)) | ((u >= ub - 1e-9) & (g < 0))
    free = ~held
    step = np.zeros(u.size)
    if free.any():
        step[free] = -np.linalg.lstsq(J[:, free], r, rcond=None)[0]
    return step, free


def _remaining(step, free, cov, D) -> float:
    """Largest Gauss-Newton step still to go, in standard errors of the free parameters."""
    if not free.any():
        return 0.0
    sd = np.sqrt(np.clip(np.diag(cov)[free], 1e-300, None))
    return float(np.max(np.abs(step[free] * D[free] / sd)))


def _lower(cost, u, step, c0, lb, ub):
    """``u + step`` (within the bounds), halved up to 4 times until the sum of squares ``cost`` falls below
    ``c0``; None if it never does."""
    for k in range(5):
        trial = np.clip(u + step * 0.5**k, lb, ub)
        if cost(trial) < c0:
            return trial
    return None


#: why scipy's least_squares (the HB1 stage) stopped (its ``status``), in words
_STOPPED = {0: "the step budget ran out", 1: "the misfit's gradient became flat",
            2: "the misfit stopped falling", 3: "the steps became too small to change the parameters",
            4: "the misfit stopped falling and the steps became too small"}


def refine_fmu(curves, start: FitStage, mass: float = M_DEFAULT, v_eps: float = V_EPS_DEFAULT,
               fmi_version: int = 2, max_iterations: int = 10, sweeper: FmuSweeper | None = None,
               rate: float | None = None, g_n: float | None = None) -> FitStage:
    """Gauss-Newton steps on the FMU sweep residual from an HB1 stage (see module doc).

    The first Jacobian is by forward differences (FD_STEP standard errors of the HB1 stage: one FMU run per
    curve and parameter); after each step it is updated by Broyden's rank-one formula from the run at the
    new point (no extra runs). A step is halved up to 4 times until the sum of squares falls. Converged
    (``success``) when the Gauss-Newton step still to go is below GN_REMAINING = 0.3 standard errors in
    every free parameter, judged (and the covariance taken) on a new finite-difference Jacobian;
    at most ``max_iterations`` steps.
    """
    curves = check_curves(curves, rate=rate, g_n=g_n)
    sig = np.sqrt(np.clip(np.diag(start.cov), 0, None))
    D = np.clip(np.where(np.isfinite(sig), sig, _SIGMA_CAP), _SIGMA_FLOOR, _SIGMA_CAP)
    theta0 = np.asarray(start.theta, float).copy()
    theta0[3] = max(theta0[3], D[3])  # start F_c inside its bound
    lb = (np.array([0.5 * theta0[0], _ZETA_MIN, -np.inf, 0.0]) - theta0) / D
    ub = (np.array([2.0 * theta0[0], 0.5, np.inf, np.inf]) - theta0) / D
    own = sweeper is None
    sim = FmuSweeper(fmi_version) if own else sweeper
    cache = {}

    def curves_at(u):
        key = tuple(np.round(u, 12))
        if key not in cache:
            cache[key] = sim.transmissibility(model_of(theta0 + D * u, mass, v_eps), curves)
        return cache[key]

    def fun(u):
        return relative_residuals(curves_at(u), curves)

    def cost(u):
        r = fun(u)
        return float(r @ r)

    try:
        u, J, n_jac = np.zeros(4), None, 0
        for it in range(1, max_iterations + 1):
            r = fun(u)
            fresh = J is None
            if fresh:
                J, n_jac = _forward_jacobian(fun, u, ub, FD_STEP), n_jac + 1
            step, free = _free_step(J, r, u, lb, ub)
            remaining = _remaining(step, free, _covariance(J, r, D), D)
            trial = None if remaining < GN_REMAINING else _lower(cost, u, step, float(r @ r), lb, ub)
            if trial is None:   # converged, or no step lowers the sum of squares (the FMU's accuracy)
                if fresh:
                    break
                J = None        # ... on the updated Jacobian: judge again on a new one
                continue
            s_u = trial - u     # Broyden's update: the Jacobian along the step taken, from the runs made
            J = J + np.outer(fun(trial) - r - J @ s_u, s_u) / float(s_u @ s_u)
            u = trial
        if not fresh:           # out of steps on an updated Jacobian: judge on a new one
            r, J, n_jac = fun(u), _forward_jacobian(fun, u, ub, FD_STEP), n_jac + 1
            step, free = _free_step(J, r, u, lb, ub)
            remaining = _remaining(step, free, _covariance(J, r, D), D)
        cov = _covariance(J, r, D)
        theta = theta0 + D * u
        rms, r2, per = _goodness(curves_at(u), curves)
    finally:
        if own:
            sim.close()
    ok = remaining < GN_REMAINING
    msg = (f"{it} Gauss-Newton steps ({n_jac} finite-difference Jacobians, {len(cache)} FMU evaluations), with a "
           f"step of {remaining:.2f} standard errors still to go (converged means below {GN_REMAINING:g})")
    return FitStage("fmu", theta, cov, rms, r2, per, int(r.size), len(cache), ok, msg)


def _estimates(theta, cov, mass, v_eps) -> dict:
    f_n, zeta, alpha, F_c = map(float, theta)
    sd = np.sqrt(np.clip(np.diag(cov), 0, None))
    w_n = 2 * np.pi * f_n
    k = mass * w_n**2
    c = 2 * zeta * mass * w_n
    # delta method: rows = d(k, c, b)/d(theta)
    J = np.array([[2 * k / f_n, 0, 0, 0], [2 * zeta * mass * 2 * np.pi, 2 * mass * w_n, 0, 0], [0, 0, mass, 0]])
    sd_kcb = np.sqrt(np.clip(np.diag(J @ cov @ J.T), 0, None))
    e = {n: Estimate(v, float(s), UNITS[n]) for n, v, s in zip(PARAMETERS, (f_n, zeta, alpha, F_c), sd)}
    e["k"] = Estimate(k, float(sd_kcb[0]), UNITS["k"])
    e["c"] = Estimate(c, float(sd_kcb[1]), UNITS["c"])
    e["b"] = Estimate(alpha * mass, float(sd_kcb[2]), UNITS["b"])
    e["m"] = Estimate(float(mass), 0.0, UNITS["m"])
    e["v_eps"] = Estimate(float(v_eps), 0.0, UNITS["v_eps"])
    return e


def identify(curves: Sequence[TransmissibilityCurve], mass: float = M_DEFAULT, v_eps: float = V_EPS_DEFAULT,
             method: str = "fmu", fmi_version: int = 2, g_n: float | None = None,
             rate: float | None = None) -> Identification:
    """Identify the clamp model from transmissibility curves at two or more levels.

    Parameters
    ----------
    curves : TransmissibilityCurve list (>= 2 distinct level_g; any directions).
    mass : kg, fixed modal mass (default 0.162, Table 2).
    v_eps : m/s, fixed friction regularisation velocity (default 0.05, the calibrated law's).
    method : ``"fmu"`` (HB1 fit, then refined on FMU sweeps; final numbers from the FMU) or ``"hb1"``
        (HB1 numbers; the FMU is still run once to confirm them).
    fmi_version : FMU used for refinement / confirmation.
    g_n : m/s^2 per g if the curves' protocol does not say (default 9.80665).
    rate : Hz/s sweep rate if the curves' protocol does not say (default 1 Hz/s).

    Returns
    -------
    Identification
    """
    if method not in ("fmu", "hb1"):
        raise InvalidArgumentError(f"method must be 'fmu' or 'hb1', not {method!r}")
    if not (np.isfinite(mass) and mass > 0):
        raise InvalidArgumentError(f"mass must be a positive number of kg, got {mass!r}")
    if not (np.isfinite(v_eps) and v_eps > 0):
        raise InvalidArgumentError(f"v_eps must be a positive velocity in m/s, got {v_eps!r}")
    gn = G_N if g_n is None else float(g_n)
    curves = check_curves(curves, rate=rate, g_n=g_n)
    hb1 = fit_hb1(curves, mass, v_eps, gn, points=HB1_START_POINTS if method == "fmu" else None)
    with FmuSweeper(fmi_version) as sim:
        fmu_stage = refine_fmu(curves, hb1, mass, v_eps, sweeper=sim) if method == "fmu" else None
        final = fmu_stage or hb1
        if fmu_stage is not None:
            fmu_rms = fmu_stage.rms_relative
        else:
            fmu_rms = _goodness(sim.transmissibility(model_of(hb1.theta, mass, v_eps), curves), curves)[0]
    model = model_of(final.theta, mass, v_eps)
    est = _estimates(final.theta, final.cov, mass, v_eps)
    eps_max = 0.0
    for c in curves:
        _, a = hb1_sweep(c.frequency, c.level_g, c.direction, model, float(c.g_n or gn))
        eps_max = max(eps_max, float(np.nanmax(nonlinearity_eps(a, model.w_n, model.alpha))))
    b, F = est["b"], est["F_c"]
    b_zero = abs(b.value) < 2 * b.sigma
    F_zero = F.value < 2 * F.sigma
    msgs = []
    if b_zero and F_zero:
        msgs.append(f"linear clamp: b = {b.value:.3g} +- {b.sigma:.2g} N/m^3 and F_c = {F.value:.3g} +- "
                    f"{F.sigma:.2g} N are consistent with zero (< 2 sigma)")
    elif b_zero:
        msgs.append(f"no measurable cubic stiffness: b = {b.value:.3g} +- {b.sigma:.2g} N/m^3 is consistent with zero")
    elif F_zero:
        msgs.append(f"no measurable friction: F_c = {F.value:.3g} +- {F.sigma:.2g} N is consistent with zero")
    if b.value < 0 and not b_zero:
        msgs.append("softening (b < 0): the resonance falls as the level rises")
    elif b.value > 0 and not b_zero:
        msgs.append("hardening (b > 0): the resonance rises with the level")
    if eps_max > EPS_HB1_MAX:
        msgs.append(f"eps = |b/m| a^2 / w_n^2 reaches {eps_max:.2f} > {EPS_HB1_MAX}: HB1 is outside its range "
                    "(the FMU-refined numbers do not rely on it)")
    if not final.success:
        msgs.append(f"the {final.method} fit did not converge: {final.message}")
    info = []
    for c, s in zip(curves, sim.last_setups):
        info.append({"source": c.source, "level_g": c.level_g, "direction": c.direction,
                     "n_points": int(c.frequency.size), "f_low_hz": s.f_low, "f_high_hz": s.f_high,
                     "rate_hz_per_s": s.rate_hz_per_s, "g_n": s.g_n, "resolution_hz": s.resolution})
    return Identification(model, final.method, est, final.cov, final.rms_relative, final.r2, float(fmu_rms), hb1,
                          fmu_stage, eps_max, eps_max <= EPS_HB1_MAX, bool(b_zero and F_zero), msgs, info)
