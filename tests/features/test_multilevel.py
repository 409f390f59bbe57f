"""The across-level features (backbone, damping's fall with amplitude) against closed forms: two levels give
the two-point formulas computed here by hand; more levels give the least-squares line through all of them
(scipy's linregress) and recover exact parameters from points lying on the model."""
import numpy as np
import pytest
from scipy.stats import linregress

from classifier.curves import TransmissibilityCurve
from classifier.features import compute_features, peak_features, zeta_from_peak

G = 9.8  # m/s^2 per g (the paper's)


def _amp(t_peak, level_g, f_hz):
    """Resonant relative displacement T level g_n / w^2 (m)."""
    return t_peak * level_g * G / (2 * np.pi * f_hz) ** 2


def test_two_levels_are_the_two_point_formulas():
    lv, f, t = (1.0, 2.0), (135.7, 132.8), (25.7, 26.87)   # the paper's 10 N m row (Tables 3-5)
    x = peak_features(lv, f, t, g_n=G)
    a = [_amp(t[i], lv[i], f[i]) for i in (0, 1)]
    w = [2 * np.pi * fi for fi in f]
    z = [zeta_from_peak(ti) for ti in t]
    assert x["backbone_hz_per_g"] == pytest.approx((f[1] - f[0]) / (lv[1] - lv[0]), rel=1e-12)
    assert x["backbone_hz_per_um"] == pytest.approx((f[1] - f[0]) / (1e6 * (a[1] - a[0])), rel=1e-10)
    alpha = (w[1] ** 2 - w[0] ** 2) / (a[1] ** 2 - a[0] ** 2) / 0.75           # 1/(m^2 s^2)
    assert x["backbone_alpha"] == pytest.approx(alpha / 1e9, rel=1e-10)
    f0 = np.sqrt(w[0] ** 2 - 0.75 * alpha * a[0] ** 2) / (2 * np.pi)
    assert x["f0_backbone_hz"] == pytest.approx(f0, rel=1e-12)
    k = (z[1] - z[0]) / (1 / a[1] - 1 / a[0])                                   # zeta = zeta_v + K / a
    assert x["zeta_viscous_est"] == pytest.approx(z[0] - k / a[0], rel=1e-9)
    assert x["friction_est"] == pytest.approx(k * np.pi * (0.5 * (w[0] + w[1])) ** 2 / 2, rel=1e-9)
    assert x["df_res_hz"] == pytest.approx(f[1] - f[0], rel=1e-12)


def test_more_levels_fit_a_least_squares_line_through_all():
    lv = np.array([0.5, 1.0, 2.0, 4.0])
    f = np.array([136.1, 135.2, 133.9, 130.4])             # not on one line: the fit is a compromise
    t = np.array([24.0, 25.1, 26.3, 27.9])
    x = peak_features(lv, f, t, g_n=G)
    a = _amp(t, lv, f)
    assert x["backbone_hz_per_g"] == pytest.approx(linregress(lv, f).slope, rel=1e-10)
    assert x["backbone_hz_per_um"] == pytest.approx(linregress(a * 1e6, f).slope, rel=1e-10)
    fit = linregress(a ** 2, (2 * np.pi * f) ** 2)
    assert x["backbone_alpha"] == pytest.approx(fit.slope / 0.75 / 1e9, rel=1e-10)
    assert x["f0_backbone_hz"] == pytest.approx(np.sqrt(fit.intercept) / (2 * np.pi), rel=1e-12)
    z = np.array([zeta_from_peak(v) for v in t])
    damp = linregress(1 / a, z)
    assert x["zeta_viscous_est"] == pytest.approx(damp.intercept, rel=1e-9)
    # the per-level features stay at the extremes; the shift is the extremes' difference
    assert (x["f_res_lo_hz"], x["f_res_hi_hz"], x["level_lo_g"], x["level_hi_g"]) == (136.1, 130.4, 0.5, 4.0)


def test_four_levels_on_the_friction_law_recover_it():
    """Peaks lying exactly on zeta(a) = zeta_v + 2 (F_c/m) / (pi w^2 a) at one frequency: the fit through
    all four levels returns zeta_v and F_c/m (m/s^2) themselves."""
    zeta_v, fc_m, f_n = 0.012, 3.0, 135.0
    w = 2 * np.pi * f_n
    a = np.array([3e-6, 6e-6, 12e-6, 25e-6])              # m, resonant amplitudes (~0.5-4 g)
    z = zeta_v + 2 * fc_m / (np.pi * w ** 2 * a)
    t = np.array([_solve_t(zi) for zi in z])
    lv = a * w ** 2 / (t * G)                              # the level that gives amplitude a at peak t
    x = peak_features(lv, np.full(4, f_n), t, g_n=G)
    assert x["zeta_viscous_est"] == pytest.approx(zeta_v, rel=1e-6)
    assert x["friction_est"] == pytest.approx(fc_m, rel=1e-6)
    assert x["backbone_hz_per_g"] == pytest.approx(0.0, abs=1e-9)


def _solve_t(zeta):
    """The peak transmissibility whose zeta_from_peak is ``zeta`` (bisection on the monotone inverse)."""
    lo, hi = 1.06, 500.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if zeta_from_peak(mid) > zeta else (lo, mid)
    return 0.5 * (lo + hi)


def test_curves_at_four_levels_use_every_level():
    """compute_features on curves: a middle level moved changes the fit, not the extreme levels' features."""
    f = np.linspace(110, 150, 1601)

    def curve(f_n, level):
        r, z = f / f_n, 0.02
        return TransmissibilityCurve(f, np.sqrt(1 + (2 * z * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * z * r) ** 2),
                                     level, "up", meta={"g_n": G})

    base = [curve(fn, lv) for fn, lv in ((136.0, 0.5), (135.0, 1.0), (133.0, 2.0), (129.0, 4.0))]
    moved = list(base)
    moved[2] = curve(131.0, 2.0)
    x, y = compute_features(base), compute_features(moved)
    assert y["backbone_hz_per_g"] != pytest.approx(x["backbone_hz_per_g"], rel=1e-3)
    for k in ("f_res_lo_hz", "f_res_hi_hz", "bw_lo_hz", "bw_hi_hz", "df_res_hz"):
        assert y[k] == x[k]
    fr = [compute_features([c])["f_res_lo_hz"] for c in base]
    assert x["backbone_hz_per_g"] == pytest.approx(linregress([0.5, 1, 2, 4], fr).slope, rel=1e-9)
