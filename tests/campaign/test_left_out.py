"""The campaign's left-out figures: the Bayes ceiling on identified parameters under a fitted world
(classifier/campaign/left_out.py) against scipy's multivariate normal, and its calibration on new clamps of the
world it knows."""
import numpy as np
import pytest
from scipy import stats

from classifier.campaign.law_fit import fit_law
from classifier.campaign.left_out import (FINE_CELLS, bayes_distribution, figures, paired_mae,
                                          residual_correlation)
from classifier.campaign.prior import TorquePrior
from classifier.campaign.scatter import fit_scatter
from classifier.campaign.shipped_world import scatter_sd
from classifier.model.predictive import TORQUE_EDGES_NM

from .worlds import draw_rows

PARAMS = ("f_n", "zeta", "alpha", "F_c")


@pytest.fixture(scope="module")
def fitted():
    rows = draw_rows([1.0, 2.0, 4.0, 6.0, 9.0, 12.0], 4, scale=0.3, seed=21)
    scatter = fit_scatter(rows)
    return rows, fit_law(rows, scatter), scatter, residual_correlation(rows, scatter)


def test_the_posterior_is_the_gaussian_world_times_the_prior_summed_into_bins(fitted):
    rows, law, scatter, corr = fitted
    prior = TorquePrior.training()
    r = rows[5]
    got = bayes_distribution([r], law, scatter, prior, corr).p[0]
    edges = np.geomspace(0.5, 12.0, FINE_CELLS + 1)
    want = np.zeros(14)
    for lo, hi in zip(edges[:-1], edges[1:]):
        t = np.sqrt(lo * hi)
        s = np.array([scatter[p].scale * float(scatter_sd(p, t)) for p in PARAMS])
        cov = np.outer(s, s) * corr + np.diag([float(law.sd_scale(p, t)) ** 2 + r.y_se(p) ** 2 for p in PARAMS])
        dens = stats.multivariate_normal(mean=[float(law.mean_scale(p, t)) for p in PARAMS], cov=cov).pdf(
            [r.y(p) for p in PARAMS])
        want[np.searchsorted(TORQUE_EDGES_NM, t, side="right") - 1] += dens * (prior.cdf(hi) - prior.cdf(lo))
    assert np.allclose(got, want / want.sum(), atol=1e-9)
    assert np.allclose(np.diag(corr), 1.0) and np.all(np.abs(corr) <= 1.0 + 1e-12)


def test_on_new_clamps_of_the_world_it_knows_the_ceiling_is_calibrated_and_sharp(fitted):
    _, law, scatter, corr = fitted
    rng = np.random.default_rng(3)
    torques = np.exp(rng.uniform(np.log(0.6), np.log(11.5), 150))
    new = [draw_rows([t], 1, scale=0.3, seed=100 + i)[0] for i, t in enumerate(torques)]
    dist = bayes_distribution(new, law, scatter, TorquePrior.training(), corr)
    lo, hi = dist.interval(0.9)
    covered = np.mean((lo <= torques) & (torques <= hi))
    assert 0.8 <= covered <= 0.98, covered
    f = figures(dist, torques)
    # the prior's median alone (the log-uniform's, sqrt(0.5 x 12) N m) is far worse; a world that believes the
    # default scatter (three times the truth's, no correlation) knows less
    assert f["torque_mae_nm"] < 0.7 * np.mean(np.abs(np.sqrt(0.5 * 12.0) - torques)), f["torque_mae_nm"]
    wide = figures(bayes_distribution(new, law, {p: None for p in PARAMS}, TorquePrior.training(), np.eye(4)),
                   torques)
    assert f["torque_mae_nm"] <= wide["torque_mae_nm"] + 0.02
    d = paired_mae(f, wide)
    assert d["difference_nm"] == pytest.approx(wide["torque_mae_nm"] - f["torque_mae_nm"])
    assert d["se_nm"] > 0


def test_too_few_clamps_for_a_correlation_give_the_identity():
    rows = draw_rows([2.0, 9.0], 3, scale=0.3, seed=2)           # 6 clamps, 2 torques: 4 degrees of freedom
    assert np.array_equal(residual_correlation(rows, fit_scatter(rows)), np.eye(4))


def test_before_after_pairs_the_models_on_their_common_clamps_and_the_report_shows_them():
    from classifier.campaign.left_out import before_after, records
    from classifier.campaign.report import _left_out_section
    from classifier.model.predictive import PredictiveCalibration, TorqueDistribution

    torque = np.array([1.0, 2.0, 9.0, 10.0])
    near = TorqueDistribution(np.eye(14)[[3, 5, 12, 13]])           # bins holding each truth
    far = TorqueDistribution(np.eye(14)[[13, 13, 0, 0]])
    cal = PredictiveCalibration.from_levels(0.9, 0.9, [0.9] * 3)
    recs = {"rig model": records(near, torque, ["a", "b", "c", "d"], cal),
            "shipped model": records(far, torque, ["a", "b", "c", "d"], cal),
            "ceiling": records(TorqueDistribution(near.p[:3]), torque[:3], ["a", "b", "c"])}   # the common three count
    out = before_after(recs)
    assert {f["clamps"] for f in out["figures"].values()} == {3}
    d = out["paired"]["rig model - shipped model"]
    assert d["difference_nm"] == pytest.approx(out["figures"]["rig model"]["torque_mae_nm"]
                                               - out["figures"]["shipped model"]["torque_mae_nm"])
    assert d["difference_nm"] < -5 and out["figures"]["rig model"]["set_coverage"] == 1.0
    assert out["figures"]["shipped model"]["set_coverage"] == 0.0
    text = "\n".join(_left_out_section(out))
    assert "ceiling: Bayes on the identified parameters" in text and "rig model - shipped model" in text
