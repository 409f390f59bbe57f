"""The rig's baseline model from a campaign: the measured session drift turned into the paired world's sigmas,
the change threshold held against measured unchanged pairs (binomial closed forms, scipy's exact interval), and
the paired spec the generator reads."""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import binomtest

from classifier.campaign.false_alarm import check_threshold, clopper_pearson
from classifier.campaign.rig_drift import DEFAULT_DRIFT, MAX_SIGMA, pair_drift
from classifier.campaign.scatter import Repeatability, fit_repeatability

from .worlds import draw_rows


@pytest.mark.parametrize("k,n", [(0, 8), (1, 8), (3, 20), (8, 8), (0, 150), (4, 150)])
def test_the_false_alarm_interval_is_the_exact_binomial_one(k, n):
    ci = binomtest(k, n).proportion_ci(confidence_level=0.9, method="exact")
    assert np.allclose(clopper_pearson(k, n, 0.9), (ci.low, ci.high), atol=1e-9)


def test_a_few_pairs_none_flagged_bound_the_rate_but_do_not_confirm_it():
    r = check_threshold([0.1] * 8, threshold=1.0, false_alarm=0.02)
    assert r["flagged"] == 0 and r["status"] == "consistent" and r["threshold"] == 1.0
    assert math.isclose(r["interval"][1], 1 - 0.05 ** (1 / 8), abs_tol=5e-4)         # 0.312
    assert r["false_alarm_stated"] == 0.02 and "too few pairs to confirm (at least 49" in r["statement"]


def test_one_of_eight_flagged_is_within_chance_two_refute_the_stated_rate():
    one = check_threshold([0.1] * 7 + [2.0], threshold=1.0, false_alarm=0.02)
    assert one["status"] == "consistent" and math.isclose(one["p_value"], 1 - 0.98 ** 8, abs_tol=1e-4)
    two = check_threshold([0.1] * 6 + [2.0, 3.0], threshold=1.0, false_alarm=0.02)
    p2 = 1 - 0.98 ** 8 - 8 * 0.02 * 0.98 ** 7                       # P(K >= 2), 0.0103
    assert two["status"] == "raised" and math.isclose(two["p_value"], p2, abs_tol=1e-4)
    # too few pairs for a 2 % quantile of their own: above every measured change, and the rate withdrawn
    assert 3.0 < two["threshold"] < 3.001 and two["false_alarm_stated"] is None
    assert "false-alarm rate is unknown" in two["statement"]


def test_with_enough_pairs_the_threshold_is_their_conformal_quantile_when_higher():
    rng = np.random.default_rng(3)
    s = np.sort(rng.normal(0.0, 1.0, 60))
    # 60 pairs at 2 %: the ceil(61 x 0.98) = 60th smallest, the largest
    low = check_threshold(s, threshold=s[-3] + 1e-9, false_alarm=0.02)           # 2 above: P(K >= 2) = 0.34
    assert low["status"] == "consistent" and low["threshold"] == s[-1] and low["false_alarm_stated"] == 0.02
    high = check_threshold(s, threshold=10.0, false_alarm=0.02)
    assert high["threshold"] == 10.0                                          # never lowered
    many = check_threshold(s, threshold=s[-7] + 1e-9, false_alarm=0.02)         # 6 of 60 above: refuted
    assert many["status"] == "raised" and many["threshold"] == s[-1] and many["false_alarm_stated"] == 0.02


def test_no_measured_pair_says_the_rate_is_the_simulated_worlds():
    r = check_threshold([], threshold=1.0, false_alarm=0.02)
    assert r["status"] == "none" and r["threshold"] == 1.0 and "simulated world alone" in r["statement"]


def _rep(name, new):
    """A repeatability from 8 pairs whose predictive spread of a new session is ``new``: the estimate times the
    Student t(8)'s standard deviation (scipy's)."""
    from scipy import stats

    sd = new / float(stats.t(8).std())
    return Repeatability(name, sd, (sd / 2, sd * 1.5), 8, 8)


def test_the_repeatability_becomes_the_paired_worlds_drift_by_the_parameters_definitions():
    from classifier.campaign.identified import IdentifiedSession

    rows = [IdentifiedSession(c, s, 9.0, (), {"f_n": 135.0, "zeta": 0.02, "alpha": a, "F_c": f}, {}, {}, 0.0)
            for c, a, f in (("a", -3e10, 0.1), ("b", -5e10, 0.3)) for s in ("s1", "s2")]
    rows.append(IdentifiedSession("lone", "s1", 1.0, (), {"f_n": 120.0, "zeta": 0.05, "alpha": -9e10, "F_c": 2.0},
                                  {}, {}, 0.0))
    rep = {"n_clamps": 2, "parameters": {"f_n": _rep("f_n", 0.004), "zeta": _rep("zeta", 0.09),
                                         "alpha": _rep("alpha", 0.2), "F_c": _rep("F_c", 0.01)}}
    drift, notes = pair_drift(rep, rows)
    assert math.isclose(drift["stiffness_sigma"], 0.008)                 # k ~ f_n^2
    assert math.isclose(drift["damping_sigma"], math.sqrt(0.09 ** 2 - 0.004 ** 2))   # zeta ~ c / sqrt(k)
    # softening and friction: the default world's, the pairs' spread said (0.2 / 4e10 median |alpha|, 0.01 / 0.2 N)
    assert drift["cubic_sigma"] == DEFAULT_DRIFT["cubic_sigma"]
    assert drift["friction_sigma"] == DEFAULT_DRIFT["friction_sigma"]
    assert "softening drift is the default world's 0.05" in notes[0] and "(0.05 of their median)" in notes[0]
    assert "friction drift is the default world's 0.05" in notes[1] and "(0.05 of their median)" in notes[1]
    assert drift["gain_sigma"] == DEFAULT_DRIFT["gain_sigma"] and len(notes) == 2
    rep["parameters"]["f_n"] = _rep("f_n", 0.0015)             # intervals holding the default: the default stands
    rep["parameters"]["zeta"] = _rep("zeta", 0.03)
    kept, _ = pair_drift(rep, rows)
    assert kept["stiffness_sigma"] == DEFAULT_DRIFT["stiffness_sigma"] and kept["damping_sigma"] == 0.03
    rep["parameters"]["zeta"] = _rep("zeta", 0.9)                       # a damping drift beyond the generator's
    capped, notes = pair_drift(rep, rows)
    assert capped["damping_sigma"] == MAX_SIGMA and any("exceeds the generator's" in n for n in notes)


def test_a_measured_drift_is_recovered_by_the_repeat_sessions():
    """Clamps at 9 N m measured in three sessions whose damping and friction move by 8 % and 6 % (the draw's own
    sd): the paired world's damping drift is the truth's within 20 % (an sd from 80 degrees of freedom has a
    standard error of 8 %); the friction's is the default world's (the identification cannot measure it)."""
    truth = {"zeta": 0.08, "F_c": 0.06, "f_n": 0.0005, "alpha": 0.03}
    rows = draw_rows([9.0], 40, scale=0.3, seed=5, sessions=3, session_sd=truth)
    drift, _ = pair_drift(fit_repeatability(rows), rows)
    assert abs(drift["damping_sigma"] / 0.08 - 1) < 0.2, drift
    assert drift["friction_sigma"] == DEFAULT_DRIFT["friction_sigma"]


def test_the_paired_spec_carries_the_rigs_law_and_drift():
    from classifier.campaign.calibrate import calibrate_rows
    from classifier.campaign.rig_baseline import rig_pairs_spec_text
    from classifier.generate.spec import parse_spec

    rows = draw_rows([9.0, 12.0], 3, scale=0.3, seed=2, sessions=2, session_sd={"zeta": 0.04, "F_c": 0.06})
    text, drift, _ = rig_pairs_spec_text(calibrate_rows(rows), name="x", samples=300, seed=4)
    spec = parse_spec(text, "<pairs>")
    assert spec.law == "rig" and spec.samples == 300 and spec.seed == 4
    assert (spec.torque.low, spec.torque.high) == (7.5, 12.0)
    for k, v in drift.items():
        assert math.isclose(getattr(spec.pairs, k), v, rel_tol=1e-5), k
    assert drift != DEFAULT_DRIFT


def test_a_session_of_a_drifting_clamp_is_its_assembly_times_lognormal_factors():
    from classifier.campaign.synthetic import DRIFT_KEYS, drifted, world_spec
    from classifier.generate.sampling import assembly_from_draws
    from classifier.generate.spec import SCATTERED

    a = assembly_from_draws(world_spec(), 0, 9.0, {k: 0.0 for k in SCATTERED})
    sig = dict(zip(DRIFT_KEYS, (0.01, 0.1, 0.2, 0.3, 0.05)))
    b, gain = drifted(a, np.random.default_rng(11), sig)
    z = np.random.default_rng(11).standard_normal(5)
    f = dict(zip(DRIFT_KEYS, np.exp(np.array([sig[k] for k in DRIFT_KEYS]) * z)))
    assert math.isclose(b.k, a.k * f["stiffness_sigma"]) and math.isclose(b.c, a.c * f["damping_sigma"])
    assert math.isclose(b.b, a.b * f["cubic_sigma"]) and math.isclose(b.F_c, a.F_c * f["friction_sigma"])
    assert math.isclose(gain, f["gain_sigma"]) and (b.m, b.torque) == (a.m, a.torque)
    assert drifted(a, np.random.default_rng(1), None) == (a, 1.0)


def test_cross_conformal_scores_each_clamp_by_a_world_fitted_without_it():
    """Folds by torque (6 torques in 3 folds: two torques each, every clamp with its torque); each fold's model
    comes from a calibration that never saw the fold's torques; the pooled scores are those of every labelled
    clamp once, and they set the levels (closed form: 24 clamps, 20 inside the range at 90 % -> the
    ceil(21 x 0.9) = 19th smallest torque score)."""
    from classifier.campaign.calibrate import calibrate_rows
    from classifier.campaign.cross_conformal import cross_conformal_scores
    from classifier.campaign.recalibrate import recalibrate_model
    from classifier.model.predictive import PredictiveCalibration, TorqueDistribution
    from classifier.model.trained import SetModel, TrainedModel

    rows = draw_rows([1.0, 2.0, 4.0, 6.0, 9.0, 12.0], 4, scale=0.3, seed=8)
    noise = np.random.default_rng(4).normal(0.0, 1.0, len(rows))
    for r, e in zip(rows, noise):                # the torque's bin position (14 log bins over 0.5-12 N m), noisy
        r.features = {"x": float(14 * np.log(r.torque_nm / 0.5) / np.log(24.0) - 0.5 + e)}
    seen = []

    class Shifted:                     # a distribution model: the torque prior shifted by the first feature
        def predict_distribution(self, X):
            p = np.exp(-0.5 * ((np.arange(14)[None, :] - X[:, :1]) / 1.5) ** 2)
            return TorqueDistribution(p / p.sum(axis=1, keepdims=True))

    def fold_model(sub, name, j, samples, seed, work, workers, scheduler, log, *, scales):
        seen.append({r.clamp for r in sub.rows})
        assert scales == cal.law.world_scales(cal.scatter)          # every fold's world is as wide as the final
        return TrainedModel([SetModel("f", ["x"], Shifted(), PredictiveCalibration.from_levels(0.9, 0.5, [0.5] * 3),
                                      None, "fixed", np.ones(3) / 3, {})], coverage=0.9)

    cal = calibrate_rows(rows)
    scores, done = cross_conformal_scores(cal, name="t", folds=3, samples=10, seed=1, work=Path("/nonexistent"),
                                          fold_model=fold_model)
    assert done["folds"] == 3 and all(len(f) == 8 for f in done["clamps"])
    fold_torques = [sorted({float(c.split("-")[0][1:]) for c in fold}) for fold in done["clamps"]]
    assert fold_torques == [[1.0, 6.0], [2.0, 9.0], [4.0, 12.0]]
    for fold, saw, torques in zip(done["clamps"], seen, fold_torques):
        assert not set(fold) & saw and len(saw) == 16            # the fold's clamps were not in its fit
        assert not {r.torque_nm for r in rows if r.clamp in saw} & set(torques)     # nor any clamp of its torques
    sc = scores["f"]
    assert len(sc.torque) == 24 and sorted(sc.torque) == sorted(r.torque_nm for r in rows)
    inside = sc.torque < 12.0
    expected = np.sort(sc.torque_score[inside])[18]
    # the pooled scores set a level they refute (0.1 covers almost none of them), and keep one they do not (0.99
    # covers all 20: for 20 clamps at 90 %, P(20 of 20) = 0.9^20 = 0.12, not below the test's 0.10)
    final = TrainedModel([SetModel("f", ["x"], Shifted(), PredictiveCalibration.from_levels(0.9, 0.1, [0.1] * 3),
                                   None, "fixed", np.ones(3) / 3, {})], coverage=0.9)
    out = recalibrate_model(final, rows, scores=scores)
    assert 0.1 < expected < 0.99 and np.isclose(final.set_models[0].calibration.interval_level_, expected)
    assert out["method"].startswith("cross-conformal") and out["sets"]["f"]["spread"] == (0.78, 0.98)
    wide = TrainedModel([SetModel("f", ["x"], Shifted(), PredictiveCalibration.from_levels(0.9, 0.99, [0.99] * 3),
                                  None, "fixed", np.ones(3) / 3, {})], coverage=0.9)
    kept_wide = recalibrate_model(wide, rows, scores=scores)["sets"]["f"]["refuted"]
    assert out["sets"]["f"]["refuted"]["interval"] and not kept_wide["interval"]
    assert kept_wide["interval_covered"] == [20, 20] and wide.set_models[0].calibration.interval_level_ == 0.99
    # without them the clamps of the law fit only widen: a wider simulated level stays
    kept = TrainedModel([SetModel("f", ["x"], Shifted(), PredictiveCalibration.from_levels(0.9, 0.99, [0.99] * 3),
                                  None, "fixed", np.ones(3) / 3, {})], coverage=0.9)
    assert recalibrate_model(kept, rows)["method"].startswith("split conformal")
    assert kept.set_models[0].calibration.interval_level_ == 0.99
    few, note = cross_conformal_scores(calibrate_rows(rows[:8]), name="t", folds=4, samples=10, seed=1,
                                       work=Path("/nonexistent"), fold_model=fold_model)
    assert few is None and "needs 9 clamps" in note["note"]
