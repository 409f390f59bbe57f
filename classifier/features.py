"""Features of transmissibility curves: what the classifier sees of a clamp.

One assembly is measured as a few :class:`~classifier.curves.TransmissibilityCurve` s (one per base level and
sweep direction). :func:`compute_features` turns them into one flat ``dict[str, float]`` keyed by the names
in :data:`FEATURES` (in that order); a feature that the curves cannot give is ``NaN``.
:func:`feature_set` says which of the nested feature sets the curves support, and
:func:`peak_features` builds the same dict from a peak table (resonance and peak per level, the paper's
Tables 3-5), with every curve-shape feature ``NaN``.

Levels. The lowest level present is ``lo``, the highest ``hi`` (the rig: 1 g and 2 g); per-level features and
the ``d*`` changes are taken at those two. The across-level fits (the backbone ``backbone_*`` and
``f0_backbone_hz``, the damping's fall with amplitude ``friction_est`` and ``zeta_viscous_est``) are
least-squares lines through every level measured, which through two levels are the two-point formulas
(tests/features/test_multilevel.py). Per-level features are read from the up-sweep where there is one, else
from the down-sweep; up- vs down-sweep differences go into the hysteresis features. Curves at the same level
(within 1e-3 g) and direction are averaged on a common grid before anything is measured.

Which features travel from simulation to a rig. Ratios, shifts and damping ratios (``*_rel``, ``zeta_*``,
``d*``) depend far less on the particular pipe than absolute frequencies do; absolute values
(``f_res_*_hz``, ``T_peak_*``) are kept because they carry information within one rig; the model picks.

Example
-------
>>> import numpy as np
>>> from classifier.curves import TransmissibilityCurve
>>> f = np.linspace(110, 150, 801); r = f / 135.0; z = 0.02
>>> T = np.sqrt(1 + (2*z*r)**2) / np.sqrt((1 - r**2)**2 + (2*z*r)**2)
>>> x = compute_features([TransmissibilityCurve(f, T, 1.0, "up")])
>>> round(x["zeta_peak_lo"], 4), round(x["f_res_lo_hz"]), bool(np.isnan(x["df_res_hz"]))
(0.02, 135, True)
>>> feature_set([TransmissibilityCurve(f, T, 1.0, "up")]).name
'one_level_curve'
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from .curves import TransmissibilityCurve, peak_of
from .errors import InvalidArgumentError, UnusableDataError

__all__ = [
    "Feature", "FEATURES", "FEATURE_NAMES", "FEATURE_UNITS", "FeatureSet", "FEATURE_SETS", "EXTRA_FEATURE_SETS",
    "compute_features", "feature_set", "peak_features", "features_of_peak_table", "zeta_from_peak",
    "G_STANDARD",
]

from .units import G_PAPER, G_STANDARD  # noqa: E402 (m/s^2: the paper's g; the standard one when a curve does not say)
_SQRT2 = np.sqrt(2.0)
_LEVEL_TOL = 1e-3  # g: curves closer than this in level are the same level


@dataclass(frozen=True)
class Feature:
    """One feature: name, unit, one-line description, and what it needs.

    needs : ``"peak"`` (resonance and peak per level: a peak table suffices), ``"curve"`` (the curve's
        shape around the peak), ``"hysteresis"`` (up- and down-sweep at a level).
    levels : 1 (one level suffices) or 2 (needs two levels).
    context : True for descriptors of the measurement (the levels themselves), not of the clamp; models do
        not use them as inputs.
    """

    name: str
    unit: str
    description: str
    needs: str
    levels: int
    context: bool = False


def _per_level(stub: str, unit: str, text: str, needs: str, suffix: str = "") -> list[Feature]:
    return [Feature(f"{stub}_{tag}{suffix}", unit, f"{text} at the {word} level", needs, 1 if tag == "lo" else 2)
            for tag, word in (("lo", "lowest"), ("hi", "highest"))]


FEATURES: list[Feature] = [
    Feature("level_lo_g", "g", "lowest base acceleration amplitude measured", "peak", 1, context=True),
    Feature("level_hi_g", "g", "highest base acceleration amplitude measured", "peak", 2, context=True),
    *_per_level("f_res", "Hz", "resonance frequency (interpolated peak of the smoothed curve)", "peak", "_hz"),
    *_per_level("T_peak", "-", "peak transmissibility (absolute over base acceleration amplitude)", "peak"),
    *_per_level("zeta_peak", "-", "damping ratio of the linear oscillator with that peak transmissibility",
                "peak"),
    *_per_level("amp_res", "um", "relative displacement amplitude at resonance, T_peak level g_n / w_res^2",
                "peak", "_um"),
    *_per_level("bw", "Hz", "half-power bandwidth (width where T >= T_peak / sqrt 2)", "curve", "_hz"),
    *_per_level("zeta_bw", "-", "damping ratio from the bandwidth, bw / (2 f_res)", "curve"),
    *_per_level("asym", "-", "(upper minus lower half-power half-width) / bw; < 0 leans to low frequency",
                "curve"),
    *_per_level("steep", "-", "max |dT/df| x bw / T_peak; ~0.77 for a linear resonance, large at a jump", "curve"),
    *_per_level("hyst_df_rel", "-", "(f_res up-sweep - f_res down-sweep) / bw", "hysteresis"),
    *_per_level("hyst_area", "-", "integral |T_up - T_down| df / (T_peak bw)", "hysteresis"),
    Feature("df_res_hz", "Hz", "resonance shift f_res_hi - f_res_lo", "peak", 2),
    Feature("df_res_rel", "-", "relative resonance shift (f_res_hi - f_res_lo) / f_res_lo", "peak", 2),
    Feature("dT_peak", "-", "peak transmissibility change T_peak_hi - T_peak_lo", "peak", 2),
    Feature("dT_peak_rel", "-", "relative peak transmissibility change dT_peak / T_peak_lo", "peak", 2),
    Feature("dzeta_peak_rel", "-", "relative change of the peak damping ratio, hi over lo minus 1", "peak", 2),
    Feature("backbone_hz_per_g", "Hz/g",
            "resonance shift per g of base level (least-squares slope through every level)", "peak", 2),
    Feature("backbone_hz_per_um", "Hz/um",
            "resonance shift per um of resonant response amplitude (least-squares slope through every level)",
            "peak", 2),
    Feature("backbone_alpha", "1e9/(m^2 s^2)",
            "cubic coefficient b/m of the backbone w^2 = w0^2 + 3/4 alpha a^2, least squares through every level",
            "peak", 2),
    Feature("f0_backbone_hz", "Hz", "backbone extrapolated to zero amplitude (linear natural frequency)",
            "peak", 2),
    Feature("friction_est", "m/s^2",
            "Coulomb friction over mass F_c/m from the damping's fall with amplitude, zeta = zeta_v + K / a, least "
            "squares through every level",
            "peak", 2),
    Feature("zeta_viscous_est", "-", "amplitude-independent part zeta_v of that damping fit",
            "peak", 2),
    Feature("dbw_rel", "-", "relative bandwidth change bw_hi / bw_lo - 1", "curve", 2),
    Feature("dasym", "-", "asymmetry change asym_hi - asym_lo", "curve", 2),
]
FEATURE_NAMES: list[str] = [f.name for f in FEATURES]
FEATURE_UNITS: dict[str, str] = {f.name: f.unit for f in FEATURES}
_BY_NAME = {f.name: f for f in FEATURES}
_NEEDS_ORDER = {"peak": 0, "curve": 1, "hysteresis": 2}


@dataclass(frozen=True)
class FeatureSet:
    """A feature set: its name and the (non-context) features it contains, in FEATURES order: every
    feature needing at most ``levels`` levels and at most ``needs``, or exactly ``only`` when given."""

    name: str
    levels: int
    needs: str
    only: tuple[str, ...] = ()

    @property
    def features(self) -> list[str]:
        if self.only:
            return [f.name for f in FEATURES if f.name in self.only]
        return [f.name for f in FEATURES if not f.context and f.levels <= self.levels
                and _NEEDS_ORDER[f.needs] <= _NEEDS_ORDER[self.needs]]


#: From richest to poorest. A model for a set uses only that set's features.
FEATURE_SETS: list[FeatureSet] = [
    FeatureSet("two_level_hysteresis", 2, "hysteresis"),
    FeatureSet("two_level_curve", 2, "curve"),
    FeatureSet("two_level_peak", 2, "peak"),
    FeatureSet("one_level_hysteresis", 1, "hysteresis"),
    FeatureSet("one_level_curve", 1, "curve"),
    FeatureSet("one_level_peak", 1, "peak"),
]

#: Sets trained only when asked for by name (``train(feature_sets=[...])``), not chosen at prediction
#: unless the model holds nothing richer. ``two_level_physical``: the clamp's physical parameters as the
#: two levels identify them (linear natural frequency, viscous damping, cubic coefficient b/m, friction
#: F_c/m) and the paper's loosening signature (resonance shift, transmissibility rise, damping change):
#: quantities that mean the same on any rig, unlike raw curve shapes.
EXTRA_FEATURE_SETS: list[FeatureSet] = [
    FeatureSet("two_level_physical", 2, "peak", only=("f0_backbone_hz", "zeta_viscous_est", "backbone_alpha",
                                                      "friction_est", "df_res_rel", "dT_peak_rel",
                                                      "dzeta_peak_rel")),
]


def feature_set(curves_or_features) -> FeatureSet:
    """The richest :data:`FEATURE_SETS` entry whose features are all finite.

    Accepts curves (features are computed) or a feature dict (e.g. from :func:`peak_features`).
    Raises ValueError when not even one level's resonance and peak are available.

    >>> feature_set(peak_features([1, 2], [135.7, 132.8], [25.7, 26.87])).name
    'two_level_peak'
    """
    x = curves_or_features
    if not isinstance(x, Mapping):
        x = compute_features(x)
    for fs in FEATURE_SETS:
        if all(np.isfinite(x.get(n, np.nan)) for n in fs.features):
            return fs
    raise UnusableDataError("no feature set is complete: the curves give no resonance and peak at any level")


# ---------------------------------------------------------------------------------------------------------
# damping from the peak of the linear base-excitation transmissibility
# ---------------------------------------------------------------------------------------------------------

def _t_max(zeta: float) -> float:
    """Peak of T(r) = sqrt(1+(2 z r)^2)/sqrt((1-r^2)^2+(2 z r)^2), at r^2 = (sqrt(1+8 z^2)-1)/(4 z^2)."""
    z2 = zeta * zeta
    r2 = (np.sqrt(1.0 + 8.0 * z2) - 1.0) / (4.0 * z2)
    q = 4.0 * z2 * r2
    return float(np.sqrt((1.0 + q) / ((1.0 - r2) ** 2 + q)))


def zeta_from_peak(t_peak: float) -> float:
    """Damping ratio of the linear base-excited oscillator whose peak transmissibility is ``t_peak`` (-).

    Exact inversion of the closed form (brief, Sec. 4), ~ 1 / (2 T) for light damping; NaN for T <= 1.05
    (no resonance to speak of) or non-finite input.

    >>> round(zeta_from_peak(_t_max(0.019)), 6)
    0.019
    """
    t = float(t_peak)
    if not np.isfinite(t) or t <= 1.05:
        return float("nan")
    lo, hi = 1e-5, 2.0
    if t >= _t_max(lo):
        return lo
    if t <= _t_max(hi):
        return float("nan")
    return _bisect(lambda z: _t_max(z) - t, lo, hi, xtol=1e-12)


# scipy.optimize's brentq and scipy.signal's savgol_filter would cost 0.9 s of imports (scipy.signal pulls in
# scipy.stats), most of `clamp predict`'s start-up (benchmarks/bench_startup.py); the two small numerical jobs
# below stand in for them, tested against scipy in tests/features/test_numerics.py.

def _bisect(fn, lo: float, hi: float, xtol: float) -> float:
    """Root of ``fn`` on [lo, hi] (fn(lo) and fn(hi) of opposite signs) by bisection to ``xtol``."""
    f_lo = fn(lo)
    while hi - lo > xtol:
        mid = 0.5 * (lo + hi)
        f_mid = fn(mid)
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return float(0.5 * (lo + hi))


def savgol(x: np.ndarray, window: int, order: int) -> np.ndarray:
    """Savitzky-Golay smoothing of ``x`` (odd ``window`` > ``order`` points), the same as
    ``scipy.signal.savgol_filter(x, window, order)`` (its default ``mode="interp"``: the first and last
    ``window // 2`` points from the polynomial fitted to the first and last window).

    >>> x = np.arange(10.0) ** 2
    >>> np.allclose(savgol(x, 5, 2), x)      # a polynomial of the filter's order passes unchanged
    True
    """
    x = np.asarray(x, float)
    half = window // 2
    pos = np.arange(-half, half + 1, dtype=float)
    weights = np.linalg.pinv(pos[:, None] ** np.arange(order + 1))[0]      # value at the window's centre
    y = np.convolve(x, weights[::-1], mode="same")
    j = np.arange(window, dtype=float)
    y[:half] = np.polyval(np.polyfit(j, x[:window], order), j[:half])
    y[-half:] = np.polyval(np.polyfit(j, x[-window:], order), j[-half:])
    return y


# ---------------------------------------------------------------------------------------------------------
# one curve
# ---------------------------------------------------------------------------------------------------------

@dataclass
class _Shape:
    f_res: float
    t_peak: float
    bw: float = np.nan
    asym: float = np.nan
    steep: float = np.nan


def _sorted_finite(f: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = np.isfinite(f) & np.isfinite(t)
    f, t = f[ok], t[ok]
    order = np.argsort(f, kind="stable")
    f, t = f[order], t[order]
    keep = np.concatenate([[True], np.diff(f) > 0])
    return f[keep], t[keep]


def _crossing(f: np.ndarray, t: np.ndarray, i_peak: int, level: float, step: int) -> float:
    """Frequency where t first falls below ``level`` walking from i_peak by ``step`` (+1/-1); NaN if never."""
    i = i_peak
    while 0 <= i + step < len(t):
        j = i + step
        if t[j] < level:
            return float(f[i] + (level - t[i]) * (f[j] - f[i]) / (t[j] - t[i]))
        i = j
    return float("nan")


def _half_power(f, t, f_res, t_peak):
    i_peak = int(np.argmin(np.abs(f - f_res)))
    half = t_peak / _SQRT2
    f1 = _crossing(f, t, i_peak, half, -1)
    f2 = _crossing(f, t, i_peak, half, +1)
    return f1, f2


def _smooth(f: np.ndarray, t: np.ndarray, width_hz: float) -> np.ndarray:
    """Savitzky-Golay (cubic) over ~width_hz on the (near-uniform) grid; unchanged if too few points."""
    step = float(np.median(np.diff(f)))
    n = int(round(width_hz / step)) | 1
    if n < 5 or n >= len(t):
        return t
    return savgol(t, n, 3)


def _shape(curve: TransmissibilityCurve, smooth_fraction: float) -> _Shape | None:
    f, t = _sorted_finite(curve.frequency, curve.transmissibility)
    if len(f) < 5:
        return None
    f_res, t_peak = peak_of(f, t)
    f1, f2 = _half_power(f, t, f_res, t_peak)
    if smooth_fraction > 0 and np.isfinite(f2 - f1):
        ts = _smooth(f, t, smooth_fraction * (f2 - f1))
        f_res, t_peak = peak_of(f, ts)
        f1, f2 = _half_power(f, ts, f_res, t_peak)
    else:
        ts = t
    out = _Shape(f_res, t_peak)
    i_max = int(np.argmax(ts))
    if i_max == 0 or i_max == len(ts) - 1:  # the peak is at the band edge: no resonance inside the band
        out.f_res = out.t_peak = np.nan
        return out
    bw = f2 - f1
    if np.isfinite(bw) and bw > 0:
        out.bw = bw
        out.asym = ((f2 - f_res) - (f_res - f1)) / bw
        slope = np.abs(np.gradient(ts, f))
        out.steep = float(np.max(slope) * bw / t_peak)
    return out


def _hysteresis(up: TransmissibilityCurve, down: TransmissibilityCurve, up_shape: _Shape,
                down_shape: _Shape) -> tuple[float, float]:
    bw = up_shape.bw if np.isfinite(up_shape.bw) else down_shape.bw
    if not (np.isfinite(bw) and bw > 0):
        return np.nan, np.nan
    df_rel = (up_shape.f_res - down_shape.f_res) / bw
    fu, tu = _sorted_finite(up.frequency, up.transmissibility)
    fd, td = _sorted_finite(down.frequency, down.transmissibility)
    lo, hi = max(fu[0], fd[0]), min(fu[-1], fd[-1])
    if hi <= lo:
        return float(df_rel), np.nan
    grid = np.union1d(fu[(fu >= lo) & (fu <= hi)], fd[(fd >= lo) & (fd <= hi)])
    gap = np.abs(np.interp(grid, fu, tu) - np.interp(grid, fd, td))
    area = float(np.sum(0.5 * (gap[1:] + gap[:-1]) * np.diff(grid)))
    t_peak = max(up_shape.t_peak, down_shape.t_peak)
    return float(df_rel), area / (t_peak * bw)


def _merge(curves: Sequence[TransmissibilityCurve]) -> TransmissibilityCurve:
    """Average repeated curves of one level and direction on the first one's grid."""
    if len(curves) == 1:
        return curves[0]
    f0, _ = _sorted_finite(curves[0].frequency, curves[0].transmissibility)
    stack = np.vstack([c.on_grid(f0) for c in curves])
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns stay NaN
        mean = np.nanmean(stack, axis=0)
    c = curves[0]
    return TransmissibilityCurve(f0, mean, c.level_g, c.direction, c.source, dict(c.meta), c.protocol)


# ---------------------------------------------------------------------------------------------------------
# public
# ---------------------------------------------------------------------------------------------------------

def _empty() -> dict[str, float]:
    return {n: float("nan") for n in FEATURE_NAMES}


def _line(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Least-squares line y = a + b x through every point: (a, b); through two points, exactly them."""
    b, a = np.polyfit(x, y, 1)
    return float(a), float(b)


def _fill_peaks(x: dict, levels: list[float], f_res: list[float], t_peak: list[float], g_n: float) -> None:
    """Per-level peak features (lowest and highest level) and the across-level ones (in place). The
    across-level fits (backbone, friction's fall with amplitude) use every level measured: least-squares
    lines, which through two levels are the two-point formulas."""
    tags = ["lo"] if len(levels) == 1 else ["lo", "hi"]
    picks = [0] if len(levels) == 1 else [0, len(levels) - 1]
    lv, fr, tp = (np.asarray(v, dtype=float) for v in (levels, f_res, t_peak))
    w = 2 * np.pi * fr
    amp = tp * lv * g_n / w ** 2                                  # m, resonant relative displacement
    zeta = np.array([zeta_from_peak(t) for t in tp])
    for tag, i in zip(tags, picks):
        x[f"level_{tag}_g"] = float(lv[i])
        x[f"f_res_{tag}_hz"] = float(fr[i])
        x[f"T_peak_{tag}"] = float(tp[i])
        x[f"zeta_peak_{tag}"] = float(zeta[i])
        x[f"amp_res_{tag}_um"] = float(amp[i] * 1e6)
    if len(levels) < 2:
        return
    f1, f2, t1, t2 = x["f_res_lo_hz"], x["f_res_hi_hz"], x["T_peak_lo"], x["T_peak_hi"]
    x["df_res_hz"] = f2 - f1
    x["df_res_rel"] = (f2 - f1) / f1
    x["dT_peak"] = t2 - t1
    x["dT_peak_rel"] = (t2 - t1) / t1
    x["dzeta_peak_rel"] = x["zeta_peak_hi"] / x["zeta_peak_lo"] - 1.0
    x["backbone_hz_per_g"] = _line(lv, fr)[1]
    x["backbone_hz_per_um"] = _line(amp * 1e6, fr)[1]
    w0sq, slope = _line(amp ** 2, w ** 2)                         # backbone w^2 = w0^2 + 3/4 alpha a^2
    x["backbone_alpha"] = float(slope / 0.75 / 1e9)
    # equivalent viscous damping of Coulomb friction: zeta_f = 2 F_c / (pi m w^2 a), so
    # zeta(a) = zeta_v + K / a with K = 2 (F_c/m) / (pi w^2): a line in 1 / a through every level
    zeta_v, kf = _line(1.0 / amp, zeta)
    w_mean = float(np.mean(w))                                    # rad/s; two levels: (w_lo + w_hi) / 2
    x["friction_est"] = float(kf * np.pi * w_mean ** 2 / 2.0)
    x["zeta_viscous_est"] = float(zeta_v)
    x["f0_backbone_hz"] = float(np.sqrt(w0sq) / (2 * np.pi)) if w0sq > 0 else float("nan")


def peak_features(levels_g: Iterable[float], f_res_hz: Iterable[float], t_peak: Iterable[float],
                  g_n: float = G_STANDARD) -> dict[str, float]:
    """Features from a peak table: one resonance frequency (Hz) and peak transmissibility (-) per level (g).

    Only the ``"peak"`` features are finite; with one level only the ``_lo`` ones. ``g_n`` (m/s^2) converts
    levels to m/s^2 for the response amplitude (the paper's tables: 9.8).

    >>> x = peak_features([1, 2], [135.7, 132.8], [25.7, 26.87], g_n=9.8)
    >>> round(x["df_res_hz"], 2), round(x["dT_peak"], 2), bool(np.isnan(x["bw_lo_hz"]))
    (-2.9, 1.17, True)
    """
    rows = sorted(zip(map(float, levels_g), map(float, f_res_hz), map(float, t_peak)))
    if not rows:
        raise UnusableDataError("a peak table needs at least one level")
    if len({round(r[0] / _LEVEL_TOL) for r in rows}) != len(rows):
        raise UnusableDataError("a peak table needs one row per level")
    if any(r[0] <= 0 or not all(np.isfinite(r)) for r in rows):
        raise UnusableDataError("levels must be > 0 g and all values finite")
    x = _empty()
    lv, fr, tp = map(list, zip(*rows))
    _fill_peaks(x, lv, fr, tp, g_n)
    return x


def features_of_peak_table(table, g_n: float = G_PAPER) -> dict[float, dict[str, float]]:
    """Feature dicts per torque from a table with columns torque_nm, level_g, frequency_hz, transmissibility
    (e.g. :func:`classifier.paper_data.rig_tables`, whose g is 9.8 m/s^2). Returns {torque_nm: features}."""
    out = {}
    for torque, rows in table.groupby("torque_nm", sort=True):
        out[float(torque)] = peak_features(rows["level_g"], rows["frequency_hz"], rows["transmissibility"], g_n)
    return out


def compute_features(curves: Sequence[TransmissibilityCurve], g_n: float | None = None,
                     smooth_fraction: float = 0.125) -> dict[str, float]:
    """Features of one assembly's curves, a dict over :data:`FEATURE_NAMES` (NaN where unavailable).

    Parameters
    ----------
    curves : one or more curves (any levels, 'up' and/or 'down'). Per-level features use the up-sweep
        if present; the hysteresis features need both directions at that level.
    g_n : m/s^2 per g for the response amplitude; default: the curves' ``protocol.g_n``, else 9.80665.
    smooth_fraction : Savitzky-Golay window as a fraction of the half-power bandwidth before measuring
        (suppresses measurement noise; 0 = raw samples).

    Returns
    -------
    dict name -> float. A curve whose peak lies at the sweep's edge gives NaN for its level.

    Example: see the module docstring.
    """
    curves = list(curves)
    if not curves:
        raise InvalidArgumentError("compute_features needs at least one curve")
    if g_n is None:
        g_n = float(next((c.g_n for c in curves if c.g_n is not None), G_STANDARD))
    groups: dict[tuple[int, str], list[TransmissibilityCurve]] = {}
    for c in curves:
        if not (np.isfinite(c.level_g) and c.level_g > 0):
            raise UnusableDataError(f"curve level must be > 0 g, got {c.level_g!r}")
        groups.setdefault((round(c.level_g / _LEVEL_TOL), c.direction), []).append(c)
    keys = sorted({k for k, _ in groups})
    per_level = []  # (level, primary shape, hysteresis tuple)
    for k in keys:
        shapes = {}
        merged = {}
        for d in ("up", "down"):
            if (k, d) in groups:
                merged[d] = _merge(groups[(k, d)])
                shapes[d] = _shape(merged[d], smooth_fraction)
        primary = shapes.get("up") or shapes.get("down")
        if primary is None or not np.isfinite(primary.f_res):
            continue
        hyst = (np.nan, np.nan)
        if shapes.get("up") and shapes.get("down") and np.isfinite(shapes["down"].f_res):
            hyst = _hysteresis(merged["up"], merged["down"], shapes["up"], shapes["down"])
        per_level.append((float(np.mean([c.level_g for d in ("up", "down") for c in groups.get((k, d), [])])),
                          primary, hyst))
    x = _empty()
    if not per_level:
        return x
    _fill_peaks(x, [p[0] for p in per_level], [p[1].f_res for p in per_level],
                [p[1].t_peak for p in per_level], g_n)
    tags = ["lo"] if len(per_level) == 1 else ["lo", "hi"]
    picks = [per_level[0]] if len(per_level) == 1 else [per_level[0], per_level[-1]]
    for tag, (_, s, (hdf, harea)) in zip(tags, picks):
        x[f"bw_{tag}_hz"] = float(s.bw)
        x[f"zeta_bw_{tag}"] = float(s.bw / (2 * s.f_res))
        x[f"asym_{tag}"] = float(s.asym)
        x[f"steep_{tag}"] = float(s.steep)
        x[f"hyst_df_rel_{tag}"] = float(hdf)
        x[f"hyst_area_{tag}"] = float(harea)
    if len(per_level) >= 2:
        x["dbw_rel"] = x["bw_hi_hz"] / x["bw_lo_hz"] - 1.0
        x["dasym"] = x["asym_hi"] - x["asym_lo"]
    return x
