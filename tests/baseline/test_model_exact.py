"""The baseline model (classifier/model/baseline.py) by hand: the answer's arithmetic on given sub-models
(loss interval clipping, the strict change threshold, the best guess relative to the prior, rows with a
missing input), a tiny fit whose conformal thresholds are checked rank by rank (the change threshold is
the ceil((n_u + 1)(1 - false_alarm))-th smallest unchanged statistic, the loss widening the
ceil((n + 1) coverage)-th smallest conformity score), and every refusal with its message. Fast (fits of
40 pairs): the tests the mutation run uses for the module."""
import math

import numpy as np
import pandas as pd
import pytest

from classifier.model import baseline as bm
from classifier.model.baseline import BaselineModel, conformal_quantile
from classifier.model.baseline_data import view_columns
from classifier.model.predictive import TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution
from classifier.model.torque_model import TorqueBinClassifier, torque_bin

from .synthetic_pairs import synthetic_pairs

COLS = ["x_change", "x_install"]


def pairs(n, seed, unchanged_share=0.4):
    """Paired rows (:mod:`.synthetic_pairs`): a share unchanged, else a loss fraction 0.05-0.9; two inputs."""
    return synthetic_pairs(n, seed, unchanged_share, loss=(0.05, 0.9))

def kth(values, k):
    """The k-th smallest (1-based) of values, +inf beyond n."""
    s = np.sort(np.asarray(values, float))
    return math.inf if k > len(s) else float(s[k - 1])


# --- construction ------------------------------------------------------------------------------------------

def test_defaults_as_documented():
    m = BaselineModel()
    assert (m.view, m.coverage, m.false_alarm, m.families, m.n_splits, m.random_state, m.columns, m.detector) == (
        "measured", 0.9, 0.02, None, 5, 0, None, "loss")
    assert m.input_names == view_columns("measured")
    assert BaselineModel("measured+install").input_names == view_columns("measured") + ["log_torque_install"]
    assert BaselineModel("any name", columns=("a", "b")).columns == ["a", "b"]


@pytest.mark.parametrize("kwargs, message", [
    (dict(view="sideways"), "unknown view 'sideways'; known: measured, noise_free, true_parameters, current_only"),
    (dict(coverage=0.0), "coverage 0.0 and false_alarm 0.02 must be in (0, 1)"),
    (dict(coverage=1.0), "coverage 1.0 and false_alarm 0.02 must be in (0, 1)"),
    (dict(false_alarm=0.0), "coverage 0.9 and false_alarm 0.0 must be in (0, 1)"),
    (dict(false_alarm=1.0), "coverage 0.9 and false_alarm 1.0 must be in (0, 1)"),
    (dict(detector="guess"), "unknown detector 'guess'; known: loss, classifier, frequency"),
])
def test_refused_settings(kwargs, message):
    with pytest.raises(ValueError) as err:
        BaselineModel(**kwargs)
    assert str(err.value) == message


def test_settings_just_inside_are_accepted():
    m = BaselineModel(coverage=1e-9, false_alarm=1 - 1e-9, detector="frequency")
    assert (m.coverage, m.false_alarm, m.detector) == (1e-9, 1 - 1e-9, "frequency")
    assert BaselineModel("noise_free+install").view == "noise_free+install"


def test_inputs_of_columns():
    f = pd.DataFrame({"a": [1, 2], "b": [3, 4], "c": [5, 6]})
    x = BaselineModel("v", columns=["c", "a"]).inputs(f)
    assert x.dtype == np.float64 and x.tolist() == [[5.0, 1.0], [6.0, 2.0]]
    with pytest.raises(ValueError) as err:
        BaselineModel("v", columns=["a", "p", "q", "r", "s", "t"]).inputs(f)
    assert str(err.value) == "the paired data lack column(s) p, q, r, s"


def test_groups():
    f = pd.DataFrame({"sample": [0, 1, 2], "group": ["a", "b", "c"]})
    assert bm._groups(f).tolist() == [0, 1, 2]                     # one pair per sample: the sample index
    f = pd.DataFrame({"sample": [0, 1, 0], "group": [7, 8, 9]})
    assert bm._groups(f).tolist() == ["7", "8", "9"]               # a repeated index: the assembly key, as text
    f = pd.DataFrame({"sample": [0, 1, 0]})
    assert bm._groups(f).tolist() == [0, 1, 0]


def test_estimators_as_stated():
    c = bm._change_classifier(3).get_params()
    assert {k: c[k] for k in ("max_iter", "learning_rate", "max_leaf_nodes", "min_samples_leaf", "random_state")} \
        == dict(max_iter=100, learning_rate=0.1, max_leaf_nodes=15, min_samples_leaf=30, random_state=3)
    r = bm._quantile_regressor(0.05, 4).get_params()
    assert {k: r[k] for k in ("loss", "quantile", "max_iter", "learning_rate", "max_leaf_nodes", "min_samples_leaf",
                              "random_state")} == dict(loss="quantile", quantile=0.05, max_iter=100, learning_rate=0.1,
                                                       max_leaf_nodes=15, min_samples_leaf=30, random_state=4)


def test_conformal_quantile_edges():
    assert conformal_quantile([3, 1, 2], 0.0) == 1.0          # rank ceil(0) = 0: the smallest
    assert conformal_quantile([], 0.5) == math.inf
    assert conformal_quantile([5], 0.5) == 5.0                # ceil(2 x 0.5) = 1st of 1


# --- the answer on given sub-models ------------------------------------------------------------------------

class Const:
    """A fitted regressor or classifier stand-in: predict(X) = X @ w + b, decision_function(X) = its own."""

    def __init__(self, w, b=0.0, d=None):
        self.w, self.b, self.d = np.asarray(w, float), b, d
        self.seen = []

    def predict(self, X):
        self.seen.append(np.asarray(X).shape)
        return np.asarray(X) @ self.w + self.b

    def decision_function(self, X):
        return np.full(len(X), self.d)


class FixedDistribution:
    def __init__(self, proba):
        self.proba = np.asarray(proba, float)

    def predict_distribution(self, X):
        return TorqueDistribution(np.tile(self.proba, (len(X), 1)))


def _bins(spec):
    """A 14-bin row: {bin: mass}."""
    row = np.zeros(14)
    for k, v in spec.items():
        row[k] = v
    return row


def _stub(widen=0.5, threshold=0.2, prior=(1 / 3, 1 / 3, 1 / 3), levels=(0.9, 0.9, 0.9)):
    m = BaselineModel("stub", columns=COLS)
    m.calibration_ = PredictiveCalibration.from_levels(0.9, 0.9, list(levels))
    m.class_prior_ = np.asarray(prior, float)
    m.loss_widen_nm_ = widen
    m.change_threshold_ = threshold
    m.change_model_ = None
    return m


def test_answer_arithmetic():
    m = _stub(widen=0.5, threshold=0.2)
    dist = TorqueDistribution(np.vstack([_bins({2: 1.0}), _bins({11: 0.5, 12: 0.5}), _bins({13: 1.0})]))
    loss_q = np.array([[1.0, 2.0, 3.0], [-1.0, -0.5, 0.2], [2.5, 2.0, 1.0]])
    stat = np.array([0.1, 0.3, 0.2])
    a = m._answer(dist, loss_q, stat)
    np.testing.assert_allclose(a["p_loosened"], [1.0, 0.5, 0.0], atol=1e-12)     # P(torque now < 7.5 N m)
    np.testing.assert_allclose(a["loss_nm"], [2.0, 0.0, 2.0])                    # the median, at least 0
    np.testing.assert_allclose(a["loss_low_nm"], [0.5, 0.0, 2.0])                # q05 - w, in [0, median]
    np.testing.assert_allclose(a["loss_high_nm"], [3.5, 0.7, 2.0])               # q95 + w, at least the median
    assert a["change"].tolist() == [False, True, False]                          # strictly above the threshold
    assert a["change_statistic"] is stat
    lo, hi = dist.interval(0.9)
    np.testing.assert_array_equal(a["torque_now_low_nm"], lo)
    np.testing.assert_array_equal(a["torque_now_high_nm"], hi)
    np.testing.assert_array_equal(a["torque_now_nm"], dist.median())
    np.testing.assert_allclose(a["proba"], [[1, 0, 0], [0, 0.5, 0.5], [0, 0, 1]], atol=1e-12)
    assert a["sets"][[0, 2]].tolist() == [[True, False, False], [False, False, True]]
    assert a["best"][[0, 2]].tolist() == [0, 2]


def test_best_guess_is_relative_to_the_prior_and_inside_the_set():
    # class masses severe 0.3, loose 0.3, tight 0.4; against a prior 0.1 / 0.5 / 0.4 severe is the most
    # over-represented (3 against 0.6 and 1)
    row = _bins({5: 0.3, 10: 0.3, 13: 0.4})
    dist = TorqueDistribution(row[None, :])
    m = _stub(prior=(0.1, 0.5, 0.4), levels=(0.99, 0.99, 0.99))
    m.calibration_.interval_level_ = 0.99
    a = m._answer(dist, np.zeros((1, 3)), np.zeros(1))
    assert a["sets"].tolist() == [[True, True, True]] and a["best"].tolist() == [0]
    # a set without severe: the best guess is the most over-represented class inside it
    m2 = _stub(prior=(0.1, 0.5, 0.4), levels=(0.0, 0.0, 0.0))
    m2.calibration_.interval_level_ = 0.0
    a2 = m2._answer(dist, np.zeros((1, 3)), np.zeros(1))
    inside = a2["sets"][0]
    assert not inside[0]
    assert a2["best"][0] == max((k for k in range(3) if inside[k]), key=lambda k: [3.0, 0.6, 1.0][k])


def test_change_statistic_of_each_detector():
    X = np.array([[1.0, 2.0], [3.0, 4.0]])
    loss_q = np.array([[0.0, 5.0, 9.0], [0.0, 6.0, 9.0]])
    m = _stub()
    assert m.change_statistic(X, loss_q).tolist() == [5.0, 6.0]                 # "loss": the median loss
    m.change_model_, m.change_columns_ = Const([10.0], 1.0), [1]
    assert m.change_statistic(X, loss_q).tolist() == [21.0, 41.0]               # "frequency": its columns only
    m.change_model_, m.change_columns_ = Const([0.0, 0.0], d=-2.5), None
    assert m.change_statistic(X, loss_q).tolist() == [-2.5, -2.5]               # "classifier": its log-odds
    del m.change_columns_                                                       # a file from before the field
    assert m.change_statistic(X, loss_q).tolist() == [-2.5, -2.5]


def test_predict_with_missing_inputs():
    m = _stub(widen=0.25, threshold=1.0)
    m.distribution_ = FixedDistribution(_bins({3: 1.0}))
    m.loss_models_ = [Const([1.0, 0.0], -1.0), Const([1.0, 0.0]), Const([1.0, 0.0], 1.0)]
    f = pd.DataFrame({"x_change": [0.5, np.nan, 2.0], "x_install": [1, 1, 1]})
    out = m.answer(f)
    assert out["complete"].tolist() == [True, False, True]
    np.testing.assert_allclose(out["loss_nm"], [0.5, np.nan, 2.0])
    np.testing.assert_allclose(out["loss_low_nm"], [0.0, np.nan, 0.75])
    np.testing.assert_allclose(out["loss_high_nm"], [1.75, np.nan, 3.25])
    assert out["change"].tolist() == [False, False, True] and out["change"].dtype == bool
    assert out["best"].tolist() == [0, 0, 0] and out["best"].dtype.kind == "i"
    assert out["sets"].shape == (3, 3) and not out["sets"][1].any() and out["sets"][0].tolist() == [True, False, False]
    assert out["proba"].shape == (3, 3) and np.isnan(out["proba"][1]).all()
    np.testing.assert_allclose(out["p_loosened"], [1.0, np.nan, 1.0])
    assert [s for s in m.loss_models_[0].seen] == [(2, 2)]                    # only the complete rows predicted
    none = m.answer(f.assign(x_change=np.nan))
    assert list(none) == ["complete"] and not none["complete"].any()
    direct = m.answer_matrix([[2, 1]])
    assert direct["loss_nm"].tolist() == [2.0] and direct["change"].tolist() == [True]


# --- a tiny fit --------------------------------------------------------------------------------------------

def tiny():
    f = pairs(130, 1)
    bad = pairs(2, 9).assign(sample=[130, 131])
    bad.loc[0, "status"] = "escape"
    bad.loc[1, "x_change"] = np.nan
    bad["torque_install"] = [100.0, 0.1]                 # outside the kept rows' range: must not count
    frame = pd.concat([f, bad], ignore_index=True)
    lines = []
    m = BaselineModel("tiny", columns=COLS, families=["logistic"], n_splits=2, false_alarm=0.2).fit(frame, log=lines.append)
    return m, f, lines


def test_a_tiny_fit():
    """One fit of 130 pairs (plus 2 dropped), checked whole: one test, so that every check runs against each
    mutant of the fit (mutmut credits a shared fixture only to the first test that uses it)."""
    fit = tiny()
    _fit_counts_and_ranges(fit)
    _fit_torque_model(fit)
    _fit_loss_interval_and_change_threshold_by_rank(fit)
    _fit_cv_record_and_log(fit)


def _fit_counts_and_ranges(tiny):
    m, f, _ = tiny
    assert (m.dropped_, m.n_, m.n_unchanged_) == (2, 130, int(f["unchanged"].sum()))
    assert m.install_range_ == (f["torque_install"].min(), f["torque_install"].max())
    assert m.oof_["index"].tolist() == list(range(130))
    tau = f["torque_now"].to_numpy()
    counts = np.array([(tau < 3).sum(), ((tau >= 3) & (tau < 7.5)).sum(), (tau >= 7.5).sum()]) + 1.0
    np.testing.assert_allclose(m.class_prior_, counts / (130 + 3), rtol=0, atol=1e-15)
    assert m.prior_loosened_ == pytest.approx(np.mean(tau < 7.5), abs=0)
    assert m.guard_.feature_names_ == COLS and m.guard_.center_.shape == (2,)


def _fit_torque_model(tiny):
    m, f, _ = tiny
    assert m.family_ == "logistic" and list(m.family_scores_) == ["logistic"]
    assert isinstance(m.distribution_, TorqueBinClassifier)
    assert m.distribution_.bins_.tolist() == np.unique(torque_bin(f["torque_now"])).tolist()   # refitted on all
    assert m.calibration_.coverage == 0.9 and m.calibration_.n_ == 130
    assert m.oof_["torque_bin_proba"].shape == (130, 14)
    np.testing.assert_allclose(m.oof_["torque_bin_proba"].sum(axis=1), 1.0, atol=1e-12)
    # the scores are the mean ranked probability score of the out-of-fold distributions
    want = float(np.mean(TorqueDistribution(m.oof_["torque_bin_proba"]).crps_log(f["torque_now"].to_numpy())))
    assert m.family_scores_["logistic"] == pytest.approx(want, rel=1e-12)


def _fit_loss_interval_and_change_threshold_by_rank(tiny):
    m, f, _ = tiny
    loss = f["preload_loss"].to_numpy()
    q = m.oof_["loss"]
    assert q.shape == (130, 3)
    assert np.mean(q[:, 0] <= q[:, 2]) > 0.9 and np.std(q[:, 1]) > 0.05          # real (not constant) quantiles
    assert [r.get_params()["quantile"] for r in m.loss_models_] == pytest.approx([0.05, 0.5, 0.95])
    assert all(r.n_features_in_ == 2 for r in m.loss_models_)
    scores = np.maximum(q[:, 0] - loss, loss - q[:, 2])
    assert m.loss_widen_nm_ == kth(scores, 118)                      # ceil(131 x 0.9) = 118th of 130
    unchanged = f["unchanged"].to_numpy().astype(bool)
    n_u = int(unchanged.sum())
    np.testing.assert_array_equal(m.oof_change_, q[:, 1])            # detector "loss": the median loss
    assert m.change_model_ is None and m.change_columns_ is None
    assert m.change_threshold_ == kth(m.oof_change_[unchanged], math.ceil((n_u + 1) * 0.8))
    assert math.isfinite(m.change_threshold_)


def _fit_cv_record_and_log(tiny):
    m, _, lines = tiny
    assert m.cv_["false_alarm_rate"] == pytest.approx(
        float(np.mean(m.oof_change_[m.oof_change_ > -np.inf][tiny[1]["unchanged"].to_numpy().astype(bool)]
                      > m.change_threshold_)))
    assert lines[0].startswith("  tiny: logistic: ranked probability score ")
    assert lines[-1] == (f"  tiny: chose logistic; loss interval widened by {m.loss_widen_nm_:.3f} N m; change "
                         f"threshold (loss) {m.change_threshold_:.3f} from {m.n_unchanged_} unchanged pairs")


def test_frequency_detector():
    f = pairs(130, 2).assign(a_feat_f_res_hi_hz=lambda d: d["x_install"] * 3, pair_rel_f_res_lo_hz=lambda d: d["x_change"] + np.random.default_rng(0).normal(0, 0.3, len(d)))
    cols = ["x_install", "pair_rel_f_res_lo_hz", "x_change", "a_feat_f_res_hi_hz"]
    m = BaselineModel("f", columns=cols, families=["logistic"], n_splits=2, false_alarm=0.2,
                      detector="frequency").fit(f)
    assert m.change_columns_ == [1, 3]                               # in FREQUENCY_INPUTS' order
    assert m.change_model_.n_features_in_ == 2 and m.change_model_.get_params()["quantile"] == 0.5
    unchanged = f["unchanged"].to_numpy().astype(bool)
    n_u = int(unchanged.sum())
    assert m.change_threshold_ == kth(m.oof_change_[unchanged], math.ceil((n_u + 1) * 0.8))
    assert not np.array_equal(m.oof_change_, m.oof_["loss"][:, 1])
    with pytest.raises(ValueError) as err:
        BaselineModel("f", columns=COLS, families=["logistic"], n_splits=2, detector="frequency").fit(pairs(40, 2))
    assert str(err.value) == ("detector 'frequency' needs some of pair_rel_f_res_lo_hz, pair_rel_f_res_hi_hz, "
                              "pair_rel_f0_backbone_hz, a_feat_f_res_lo_hz, a_feat_f_res_hi_hz among the inputs")


def test_classifier_detector():
    f = pairs(130, 3)
    m = BaselineModel("c", columns=COLS, families=["logistic"], n_splits=2, false_alarm=0.2,
                      detector="classifier").fit(f)
    assert type(m.change_model_).__name__ == "HistGradientBoostingClassifier" and m.change_columns_ is None
    X = f[COLS].to_numpy()
    unchanged = f["unchanged"].to_numpy().astype(bool)
    assert m.change_model_.classes_.tolist() == [False, True]        # the label is "changed"
    changed_stat = m.change_model_.decision_function(X)
    assert np.mean(changed_stat[~unchanged]) > np.mean(changed_stat[unchanged])
    n_u = int(unchanged.sum())
    assert m.change_threshold_ == kth(m.oof_change_[unchanged], math.ceil((n_u + 1) * 0.8))
    np.testing.assert_array_equal(m.answer(f)["change_statistic"], changed_stat)


@pytest.mark.parametrize("n, unchanged, ok", [(10, 4, True), (9, 4, False), (10, 1, False), (10, 9, False),
                                               (10, 2, True), (10, 8, True)])
def test_fewest_pairs(n, unchanged, ok):
    f = pairs(n, 5)
    f["unchanged"] = [1] * unchanged + [0] * (n - unchanged)
    model = BaselineModel("s", columns=COLS, families=["logistic"], n_splits=2, false_alarm=0.5)
    if ok:
        assert model.fit(f).n_ == n
        return
    with pytest.raises(ValueError) as err:
        model.fit(f)
    assert str(err.value) == (f"{n} complete pairs ({unchanged} unchanged): the baseline model needs at least 10 "
                              "with both unchanged and changed clamps")


def test_rows_without_status_are_all_used():
    f = pairs(12, 6).drop(columns="status")
    assert BaselineModel("s", columns=COLS, families=["logistic"], n_splits=2, false_alarm=0.5).fit(f).dropped_ == 0
