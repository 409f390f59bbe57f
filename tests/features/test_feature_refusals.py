"""The refusals of the feature functions with their exact messages, the peak table's order by torque, the
curves' g_n, and the derived features as their documented definitions (classifier.features.FEATURES:
dbw_rel = bw_hi / bw_lo - 1, dasym = asym_hi - asym_lo)."""
import numpy as np
import pandas as pd
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.features import compute_features, features_of_peak_table, peak_features

F = np.linspace(110.0, 160.0, 501)


def sdof(zeta, f_n=135.0, level=1.0, direction="up", **meta):
    r = F / f_n
    t = np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2))
    return TransmissibilityCurve(F, t, level, direction, meta=meta)


@pytest.mark.parametrize("levels, f, t, message", [
    ([], [], [], "a peak table needs at least one level"),
    ([1, 1], [130, 131], [20, 21], "a peak table needs one row per level"),
    ([0, 1], [130, 131], [20, 21], "levels must be > 0 g and all values finite"),
    ([-1, 1], [130, 131], [20, 21], "levels must be > 0 g and all values finite"),
    ([1, 2], [130, np.nan], [20, 21], "levels must be > 0 g and all values finite"),
    ([1, 2], [130, 131], [np.inf, 21], "levels must be > 0 g and all values finite"),
])
def test_peak_table_refusals(levels, f, t, message):
    with pytest.raises(ValueError) as err:
        peak_features(levels, f, t)
    assert str(err.value) == message


def test_a_small_positive_level_is_a_level():
    x = peak_features([0.01], [130.0], [20.0])
    assert x["f_res_lo_hz"] == 130.0 and x["T_peak_lo"] == 20.0


def test_peak_table_in_torque_order():
    table = pd.DataFrame({"torque_nm": [9.0, 9.0, 2.0, 2.0, 5.0, 5.0], "level_g": [1, 2] * 3,
                          "frequency_hz": [140, 138, 120, 117, 130, 128], "transmissibility": [30, 29, 15, 14, 22, 21]})
    out = features_of_peak_table(table)
    assert list(out) == [2.0, 5.0, 9.0]
    assert out[2.0]["f_res_lo_hz"] == 120.0 and out[9.0]["f_res_hi_hz"] == 138.0
    g = features_of_peak_table(table, g_n=1.0)[2.0]
    assert pd.Series(g).equals(pd.Series(peak_features([1, 2], [120, 117], [15, 14], g_n=1.0)))
    assert any(g[k] != out[2.0][k] for k in g if np.isfinite(g[k]))        # the default g_n is 9.8, not 1


@pytest.mark.parametrize("level", [0.0, -1.0, np.nan, np.inf])
def test_curve_level_refused(level):
    with pytest.raises(ValueError) as err:
        compute_features([sdof(0.05, level=level)])
    assert str(err.value) == f"curve level must be > 0 g, got {level!r}"


def test_no_curve():
    with pytest.raises(ValueError) as err:
        compute_features([])
    assert str(err.value) == "compute_features needs at least one curve"


def test_the_curves_g_n_is_used():
    a = compute_features([sdof(0.05, level=1.0, g_n=9.8), sdof(0.04, 132.0, level=2.0, g_n=9.8)])
    b = compute_features([sdof(0.05, level=1.0), sdof(0.04, 132.0, level=2.0)], g_n=9.8)
    c = compute_features([sdof(0.05, level=1.0), sdof(0.04, 132.0, level=2.0)])
    assert pd.Series(a).equals(pd.Series(b))
    assert any(a[k] != c[k] for k in a if np.isfinite(a[k]))                 # 9.8 is not 9.80665


def test_derived_curve_features_as_defined():
    x = compute_features([sdof(0.05, level=1.0), sdof(0.03, 131.0, level=2.0)])
    assert np.isfinite(x["bw_lo_hz"]) and np.isfinite(x["bw_hi_hz"]) and x["bw_hi_hz"] != x["bw_lo_hz"]
    assert x["dbw_rel"] == pytest.approx(x["bw_hi_hz"] / x["bw_lo_hz"] - 1.0, rel=1e-12)
    assert x["dasym"] == pytest.approx(x["asym_hi"] - x["asym_lo"], rel=1e-12, abs=1e-15)
    assert x["asym_hi"] != -x["asym_lo"] or x["asym_lo"] == 0


def test_a_down_sweep_alone_gives_the_shape():
    up = compute_features([sdof(0.05, direction="up")])
    down = compute_features([sdof(0.05, direction="down")])
    assert np.isfinite(down["f_res_lo_hz"]) and down["f_res_lo_hz"] == pytest.approx(up["f_res_lo_hz"])
