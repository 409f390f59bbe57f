"""Which torque of the calibrated clamp law fits the curves best.

The law (:func:`classifier.physics.clamp_law.clamp_parameters`) maps the tightening torque tau (N m) to
m, k, c, b, F_c, v_eps; the only unknown is tau. The residual is the one of :mod:`.fit` (relative,
over every curve, the first 0.5 s of each sweep left out), computed with the FMU along the data's sweeps
(``method="fmu"``, default) or with HB1 (``"hb1"``). Its profile over tau is scanned on a log grid over the
law's range 0.5-12 N m, the minimum refined by Brent's method, and the 95 % interval is where

    SSR(tau) <= SSR_min (1 + 3.84 / (N - 1))      (profile likelihood, chi2_1(0.95) = 3.84,
                                                   sigma^2 estimated by SSR_min / (N - 1))

its ends located by root finding between grid points (open at 0.5 or 12 N m if the profile stays below).
The law's own mass (0.162 kg) is used.

Severity classes (brief, Sec. 3): severe tau < 3 N m, loose 3 <= tau < 7.5 N m, tight tau >= 7.5 N m.

Example
-------
>>> t = fit_torque(curves)                                   # doctest: +SKIP
>>> t.torque, t.interval, t.severity                         # doctest: +SKIP
(1.2..., (0.5, 3.4...), 'severe')
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.stats import chi2

from ..curves import TransmissibilityCurve
from .fit import _relative, check_curves
from .fmu_sweep import FmuSweeper, sweep_setup
from .hb1_friction import hb1_sweep
from .model import G_N, ClampModel

__all__ = ["TorqueFit", "fit_torque", "law_model", "severity", "TORQUE_RANGE", "SEVERITY_LIMITS"]

#: N m, the calibrated law's range.
TORQUE_RANGE = (0.5, 12.0)
#: N m, severe < 3 <= loose < 7.5 <= tight.
SEVERITY_LIMITS = (3.0, 7.5)


def severity(torque: float) -> str:
    """Severity class of a torque (N m).

    >>> [severity(t) for t in (1.0, 3.0, 7.5)]
    ['severe', 'loose', 'tight']
    """
    lo, hi = SEVERITY_LIMITS
    return "severe" if torque < lo else ("loose" if torque < hi else "tight")


def law_model(torque: float) -> ClampModel:
    """The calibrated law's clamp at ``torque`` (N m) as a :class:`ClampModel`.

    >>> round(law_model(5.0).k)
    117753
    """
    from ..physics.clamp_law import clamp_parameters

    p = clamp_parameters(float(torque))
    return ClampModel(float(p.m), float(p.k), float(p.c), float(p.b), float(p.F_c), float(p.v_eps))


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
    curves : transmissibility curves (>= 2 levels), as for :func:`classifier.identify.fit.identify`.
    method : ``"fmu"`` (residual of FMU sweeps) or ``"hb1"``.
    n_grid : points of the log-spaced scan.
    confidence : level of the profile interval.
    """
    if method not in ("fmu", "hb1"):
        raise ValueError(f"method must be 'fmu' or 'hb1', not {method!r}")
    curves = check_curves(curves)
    n = int(sum(c.frequency.size for c in curves))
    own = sweeper is None and method == "fmu"
    sim = FmuSweeper(fmi_version) if own else sweeper
    setups = [sweep_setup(c) for c in curves]
    cache: dict[float, float] = {}

    def ssr(tau: float) -> float:
        tau = float(np.clip(tau, *TORQUE_RANGE))
        if tau not in cache:
            p = law_model(tau)
            if method == "fmu":
                T = sim.transmissibility(p, curves, setups)
            else:
                T = [hb1_sweep(c.frequency, c.level_g, c.direction, p, float(c.meta.get("g_n", G_N)))[0]
                     for c in curves]
            r = _relative(T, curves)
            cache[tau] = float(r @ r)
        return cache[tau]

    try:
        grid = np.geomspace(*TORQUE_RANGE, n_grid)
        prof = np.array([ssr(t) for t in grid])
        i = int(np.argmin(prof))
        lo_b, hi_b = grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]
        opt = minimize_scalar(ssr, bounds=(lo_b, hi_b), method="bounded", options={"xatol": 5e-3})
        best, s_min = (float(opt.x), float(opt.fun)) if opt.fun <= prof[i] else (float(grid[i]), float(prof[i]))
        thr = s_min * (1.0 + chi2.ppf(confidence, 1) / max(n - 1, 1))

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
    classes = sorted({severity(t) for t in (t_lo, best, t_hi)} | {severity(x) for x in SEVERITY_LIMITS if t_lo <= x <= t_hi},
                     key=["severe", "loose", "tight"].index)
    return TorqueFit(best, float(np.sqrt(s_min / n)), (t_lo, t_hi), open_low, open_high, severity(best), classes,
                     method, n, taus, rms, confidence)
