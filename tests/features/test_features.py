"""Features against independent references: closed-form linear and HB1 Duffing curves, Coulomb damping."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from classifier.curves import TransmissibilityCurve
from classifier.features import (FEATURE_NAMES, FEATURE_SETS, FEATURES, compute_features, feature_set,
                                 features_of_peak_table, peak_features, zeta_from_peak)

F = np.linspace(110.0, 150.0, 1601)
G = 9.80665


def linear_T(f, f_n, zeta):
    r = f / f_n
    return np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)


def hb1_T(f, f_n, zeta, alpha, level_g):
    """Base-excited Duffing by single-harmonic balance (largest stable root, no fold in the band used)."""
    wn = 2 * np.pi * f_n
    A = level_g * G
    out = []
    for W in 2 * np.pi * f:
        # [(wn^2 - W^2 + 3/4 alpha u)^2 + (2 zeta wn W)^2] u = A^2, cubic in u = a^2
        p, q = wn ** 2 - W ** 2, 0.75 * alpha
        roots = np.roots([q * q, 2 * p * q, p * p + (2 * zeta * wn * W) ** 2, -A * A])
        u = max(r.real for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)
        a = np.sqrt(u)
        keq = wn ** 2 + 0.75 * alpha * u  # per unit mass, fundamental of k x + b x^3
        out.append(np.hypot(keq, 2 * zeta * wn * W) * a / A)
    return np.array(out)


def test_names_units_descriptions():
    assert len(set(FEATURE_NAMES)) == len(FEATURE_NAMES)
    assert all(f.unit and f.description and f.needs in ("peak", "curve", "hysteresis") for f in FEATURES)
    x = compute_features([TransmissibilityCurve(F, linear_T(F, 135.0, 0.02), 1.0)])
    assert list(x) == FEATURE_NAMES and all(isinstance(v, float) for v in x.values())


@pytest.mark.parametrize("zeta", [0.01, 0.019, 0.04])
def test_linear_curve_gives_back_zeta_and_fn(zeta):
    f_n = 134.0
    x = compute_features([TransmissibilityCurve(F, linear_T(F, f_n, zeta), 1.0, "up")])
    r_peak = np.sqrt((np.sqrt(1 + 8 * zeta ** 2) - 1) / (4 * zeta ** 2))  # exact peak of T(r)
    assert x["f_res_lo_hz"] == pytest.approx(f_n * r_peak, abs=0.01)
    assert x["zeta_peak_lo"] == pytest.approx(zeta, rel=2e-3)
    assert x["zeta_bw_lo"] == pytest.approx(zeta, rel=0.03)  # half-power: 2 zeta f_n to O(zeta)
    assert x["bw_lo_hz"] == pytest.approx(2 * zeta * f_n, rel=0.03)
    assert abs(x["asym_lo"]) < 0.05
    assert x["steep_lo"] == pytest.approx(0.77, abs=0.05)  # Lorentzian: max |dT/df| = 0.77 T_peak / bw
    assert np.isnan(x["df_res_hz"]) and np.isnan(x["hyst_area_lo"])


def test_linear_two_levels_show_no_nonlinearity():
    T = linear_T(F, 136.0, 0.02)
    x = compute_features([TransmissibilityCurve(F, T, 1.0), TransmissibilityCurve(F, T, 2.0)])
    assert x["df_res_hz"] == pytest.approx(0, abs=1e-9) and x["dT_peak_rel"] == pytest.approx(0, abs=1e-9)
    assert x["backbone_alpha"] == pytest.approx(0, abs=1e-6)
    assert x["friction_est"] == pytest.approx(0, abs=1e-6)
    assert x["f0_backbone_hz"] == pytest.approx(x["f_res_lo_hz"])
    assert x["amp_res_hi_um"] == pytest.approx(2 * x["amp_res_lo_um"])
    assert feature_set(x).name == "two_level_curve"


def test_duffing_backbone_recovers_alpha():
    f_n, zeta, alpha = 136.0, 0.02, -8e10  # weakly softening: eps = |alpha| a^2 / w_n^2 ~ 0.01
    curves = [TransmissibilityCurve(F, hb1_T(F, f_n, zeta, alpha, lv), lv, "up", meta={"g_n": G})
              for lv in (1.0, 2.0)]
    x = compute_features(curves)
    assert x["df_res_hz"] < 0 and x["dT_peak"] < 0  # a softening cubic alone lowers T (brief, Sec. 1)
    assert x["backbone_alpha"] * 1e9 == pytest.approx(alpha, rel=0.1)
    assert x["f0_backbone_hz"] == pytest.approx(f_n, abs=0.15)
    assert x["asym_hi"] < x["asym_lo"] + 1 and x["dasym"] != 0


def test_coulomb_damping_recovers_friction():
    """zeta(a) = zeta_v + 2 (F_c/m) / (pi w^2 a): peaks built self-consistently, then inverted."""
    from classifier.features import _t_max

    f, zeta_v, fc_m = 135.0, 0.017, 0.8
    w = 2 * np.pi * f
    tp = []
    for lv in (1.0, 2.0):
        z = zeta_v
        for _ in range(200):
            a = _t_max(z) * lv * G / w ** 2
            z = zeta_v + 2 * fc_m / (np.pi * w ** 2 * a)
        tp.append(_t_max(z))
    x = peak_features([1.0, 2.0], [f, f], tp, g_n=G)
    assert x["dT_peak"] > 0  # friction: transmissibility rises with level
    assert x["friction_est"] == pytest.approx(fc_m, rel=1e-3)
    assert x["zeta_viscous_est"] == pytest.approx(zeta_v, rel=1e-3)


def test_jump_and_hysteresis_between_sweeps():
    lin = linear_T(F, 135.0, 0.02)
    down = lin.copy()
    up = np.where(F < 133.0, lin, np.minimum(lin, 3.0))  # up-sweep drops off its branch at 133 Hz
    up[F < 133.0] = lin[F < 133.0]
    cu, cd = TransmissibilityCurve(F, up, 1.0, "up"), TransmissibilityCurve(F[::-1], down[::-1], 1.0, "down")
    x = compute_features([cu, cd])
    assert x["steep_lo"] > 5  # a jump, not a resonance flank
    assert x["hyst_area_lo"] > 0.1 and x["hyst_df_rel_lo"] < 0
    same = compute_features([TransmissibilityCurve(F, lin, 1.0, "up"), TransmissibilityCurve(F, lin, 1.0, "down")])
    assert same["hyst_area_lo"] == pytest.approx(0, abs=1e-12)
    assert feature_set([cu, cd]).name == "one_level_hysteresis"


def test_noise_is_smoothed():
    rng = np.random.default_rng(0)
    T = linear_T(F, 135.0, 0.02) * (1 + 0.01 * rng.standard_normal(F.size))
    x = compute_features([TransmissibilityCurve(F, T, 1.0)])
    assert x["zeta_peak_lo"] == pytest.approx(0.02, rel=0.03)
    assert x["f_res_lo_hz"] == pytest.approx(135.0, abs=0.15)


def test_peak_at_band_edge_is_nan_and_bad_input_raises():
    x = compute_features([TransmissibilityCurve(F, linear_T(F, 160.0, 0.02), 1.0)])
    assert np.isnan(x["f_res_lo_hz"])
    with pytest.raises(ValueError):
        feature_set(x)
    with pytest.raises(ValueError):
        compute_features([])
    with pytest.raises(ValueError):
        peak_features([1, 1], [135, 134], [25, 26])


def test_paper_tables_give_peak_features():
    from classifier.paper_data import rig_tables

    feats = features_of_peak_table(rig_tables(), g_n=9.8)
    assert sorted(feats) == [1.0, 5.0, 10.0]
    assert feats[1.0]["df_res_hz"] == pytest.approx(-2.9)
    assert feats[10.0]["dT_peak"] == pytest.approx(0.26)
    assert all(feature_set(v).name == "two_level_peak" for v in feats.values())
    assert np.isnan(feats[5.0]["bw_lo_hz"])


def test_feature_sets_are_nested():
    sets = [set(fs.features) for fs in FEATURE_SETS]
    assert sets[0] > sets[1] > sets[2] and sets[3] > sets[4] > sets[5] and sets[2] > sets[5]


@settings(max_examples=30, deadline=None)
@given(st.floats(0.003, 0.4))
def test_zeta_from_peak_inverts_closed_form(zeta):
    T = linear_T(np.linspace(0.5, 1.5, 200001), 1.0, zeta).max()
    assert zeta_from_peak(T) == pytest.approx(zeta, rel=1e-3)


def test_across_level_fits_use_every_level():
    """Issue 17: the backbone and friction fits use all levels (least squares), not only the extremes."""
    from classifier.features import peak_features

    g_n, w0, alpha = 9.80665, 2 * np.pi * 136.0, -3e10        # rad/s, 1/(m^2 s^2)
    levels, f_res, t_peak = [], [], []
    for lv in (0.5, 1.0, 1.5, 2.0):                            # points exactly on w^2 = w0^2 + 3/4 alpha a^2
        t = 26.0
        # amplitude a = T level g_n / w^2 depends on w: solve the backbone by fixed-point iteration
        w = w0
        for _ in range(50):
            a = t * lv * g_n / w ** 2
            w = np.sqrt(w0 ** 2 + 0.75 * alpha * a ** 2)
        levels.append(lv); f_res.append(w / (2 * np.pi)); t_peak.append(t)
    x = peak_features(levels, f_res, t_peak, g_n=g_n)
    assert x["backbone_alpha"] * 1e9 == pytest.approx(alpha, rel=1e-6)
    assert x["f0_backbone_hz"] == pytest.approx(136.0, rel=1e-9)
    moved = list(f_res)
    moved[1] += 0.5                                            # a middle level now changes the fit
    y = peak_features(levels, moved, t_peak, g_n=g_n)
    assert y["backbone_alpha"] != pytest.approx(x["backbone_alpha"], rel=1e-3)
    assert y["f_res_lo_hz"] == x["f_res_lo_hz"] and y["f_res_hi_hz"] == x["f_res_hi_hz"]
