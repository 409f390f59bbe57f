"""The campaign's fits on identified tables drawn from known worlds: the alternative law with a third of the
default scatter (a rig unlike the default), and the default world itself."""
import numpy as np
import pytest

from classifier.campaign.law_fit import fit_law
from classifier.campaign.scatter import fit_repeatability, fit_scatter
from classifier.campaign.shipped_world import law_scale, scatter_sd

from .worlds import draw_rows, true_mean_scale

TORQUES = [1.0, 2.0, 4.0, 6.0, 9.0, 12.0]
CHECK = [1.0, 2.0, 4.0, 6.0, 9.0, 12.0]


@pytest.fixture(scope="module")
def alt_rig():
    rows = draw_rows(TORQUES, 4, law="alternative", scale=0.3, seed=1)
    scatter = fit_scatter(rows)
    return rows, scatter, fit_law(rows, scatter)


@pytest.mark.parametrize("name", ["f_n", "zeta", "alpha", "F_c"])
def test_the_scatter_of_a_rig_with_a_third_of_the_default_is_found(alt_rig, name):
    _, scatter, _ = alt_rig
    fit = scatter[name]
    assert fit.df == len(TORQUES) * 3 and fit.n_torques == len(TORQUES)
    lo, hi = fit.interval
    assert lo < 0.45 and hi > 0.2 and 0.12 < fit.scale < 0.55, (fit.scale, fit.interval)
    assert hi < 0.8                     # clearly less than the default world's 1


def test_the_alternative_law_is_recovered_where_the_campaign_measured(alt_rig):
    _, _, law = alt_rig
    z, closer, total, clear = [], 0, 0, set()
    for name in ["f_n", "zeta", "alpha", "F_c"]:
        for t in CHECK:
            truth = true_mean_scale(name, t, law="alternative", scale=0.3, n=1500)
            # the departure in standard errors of a 4-clamp mean at the truth's scatter (a third of the default)
            if abs(truth - float(law_scale(name, t))) > 5 * 0.3 * float(scatter_sd(name, t)) / 2:
                clear.add(name)
            m, s = float(law.mean_scale(name, t)), float(law.sd_scale(name, t))
            z.append((m - truth) / s)
            shipped = float(law_scale(name, t))
            if abs(shipped - truth) > 3 * s and law.refuted[name]:      # where the campaign tells the laws apart
                total += 1
                closer += abs(m - truth) < abs(shipped - truth)
    z = np.abs(z)
    assert np.mean(z < 1.645) >= 0.7 and np.mean(z < 2.6) >= 0.9, np.round(z, 2)
    assert total >= 5 and closer == total          # the fit moves toward the rig wherever it differs
    # a departure of more than 5 standard errors of a torque's mean somewhere is refuted (softening, friction)
    assert clear and all(law.refuted[p] for p in clear), (clear, law.refuted)


def test_a_thin_campaign_stays_near_the_shipped_law_with_a_wide_interval():
    rows = draw_rows([5.0], 1, law="alternative", scale=0.3, seed=2)
    scatter = fit_scatter(rows)
    assert all(f.scale is None and f.df == 0 for f in scatter.values())   # cannot estimate the scatter
    law = fit_law(rows, scatter)
    # far from the one labelled torque the law is the shipped one with the prior's width
    assert abs(float(law.mean_scale("f_n", 0.5)) - float(law_scale("f_n", 0.5))) < 0.01
    assert float(law.sd_scale("f_n", 0.5)) > 0.8 * 0.02
    assert float(law.sd_scale("f_n", 5.0)) < float(law.sd_scale("f_n", 0.5))


def test_the_default_world_scatter_is_one():
    rows = draw_rows([1.0, 3.0, 6.0, 10.0], 6, scale=1.0, seed=3)
    fit = fit_scatter(rows)
    for name in ["f_n", "zeta", "alpha", "F_c"]:
        lo, hi = fit[name].interval
        assert lo < 1.0 < hi * 1.05 and 0.6 < fit[name].scale < 1.5, (name, fit[name])


def test_repeatability_is_the_session_spread_beyond_the_identification_error():
    """10 clamps in three sessions whose f_n moves 0.3 % and zeta 5 % between them (relative, 1 sigma; the
    estimate's own spread at 20 degrees of freedom is about 16 %)."""
    rows = draw_rows([2.0, 8.0], 5, scale=0.5, seed=4, sessions=3, session_sd={"f_n": 3e-3, "zeta": 0.05})
    rep = fit_repeatability(rows)
    assert rep["n_clamps"] == 10
    f, z = rep["parameters"]["f_n"], rep["parameters"]["zeta"]
    assert f.df == 20 and f.interval[0] < 3e-3 < f.interval[1] and 0.65 < f.sd / 3e-3 < 1.35
    assert z.interval[0] < 0.05 < z.interval[1] and 0.65 < z.sd / 0.05 < 1.35
    feat = rep["features"]["f_peak_1g_hz"]  # no identification error: the exact chi-square interval
    assert feat.df == 20 and feat.interval[0] < feat.sd < feat.interval[1]


def test_no_repeat_sessions_gives_no_repeatability():
    rep = fit_repeatability(draw_rows([2.0], 3, seed=5))
    assert rep["n_clamps"] == 0 and rep["parameters"]["f_n"].sd is None


def test_the_departures_amplitude_is_what_the_campaign_supports():
    """Hierarchical Bayes on the prior's amplitude: a campaign of the shipped law's world leaves the law near the
    shipped one (small amplitudes); a campaign of the alternative law's world claims a departure."""
    from classifier.campaign.law_fit import AMPLITUDE_MAX

    torques = [1.0, 2.0, 4.0, 6.0, 9.0, 12.0]
    shipped = draw_rows(torques, 4, scale=0.3, seed=41)
    alternative = draw_rows(torques, 4, law="alternative", scale=0.3, seed=41)
    a_shipped = fit_law(shipped, fit_scatter(shipped)).amplitude
    a_alt = fit_law(alternative, fit_scatter(alternative)).amplitude
    assert max(a_shipped.values()) < 0.4, a_shipped                      # 0.07-0.18 for this draw
    assert max(a_alt.values()) > 0.7 and all(0 < v <= AMPLITUDE_MAX for v in a_alt.values()), a_alt
    assert np.mean(list(a_alt.values())) > 2 * np.mean(list(a_shipped.values()))
