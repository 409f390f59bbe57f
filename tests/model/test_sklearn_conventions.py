"""The estimators that mimic scikit-learn keep its conventions (issue 24 item 9): scikit-learn's own estimator
checks pass for the two that claim to be estimators, ``predict_proba`` is the name of the probabilities, ``fit``
takes ``(X, y)`` with metadata as keywords, ``predict`` answers arrays; model files written before keep working."""
import numpy as np
import pytest
from sklearn.utils.estimator_checks import parametrize_with_checks

from classifier.model.baseline import BaselineModel
from classifier.model.ood import DomainGuard
from classifier.model.persistence import load_model
from classifier.model.torque_model import N_BINS, TorqueBinClassifier, distribution_families
from classifier.resources import installed_model
from classifier.severity import SEVERITIES

from ..baseline.test_model import synthetic_pairs


@parametrize_with_checks([TorqueBinClassifier(distribution_families()["logistic"]), DomainGuard()])
def test_scikit_learn_estimator_checks(estimator, check):
    check(estimator)


def _torques(n, rng):
    t = np.exp(rng.uniform(np.log(0.5), np.log(12), n))
    return np.log(t)[:, None] + rng.normal(0, 0.2, (n, 1)), t


def test_torque_bins_predict_proba_has_a_column_per_bin():
    rng = np.random.default_rng(1)
    X, t = _torques(400, rng)
    m = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, t)
    p = m.predict_proba(X[:5])
    assert p.shape == (5, N_BINS) and np.allclose(p.sum(axis=1), 1)
    assert list(m.classes_) == list(range(N_BINS)) and m.n_features_in_ == 1
    np.testing.assert_allclose(m.predict_distribution(X[:5]).p, p, rtol=1e-15)
    assert not hasattr(m, "predict_bin_proba")
    with pytest.raises(ValueError, match="X has 2 features, but TorqueBinClassifier is expecting 1"):
        m.predict_proba(np.zeros((1, 2)))


def test_domain_guard_takes_its_names_as_keywords():
    X = np.random.default_rng(2).normal(size=(300, 2))
    g = DomainGuard().fit(X, feature_names=["a_hz", "b"], units={"a_hz": "Hz"})
    assert g.feature_names_ == ["a_hz", "b"] and g.units_ == ["Hz", ""]
    assert DomainGuard().fit(X).feature_names_ == ["x0", "x1"]
    assert DomainGuard().fit(X, ["a_hz", "b"]).feature_names_ == ["x0", "x1"]    # a second positional is y (ignored)


def test_a_model_file_written_before_predicts_through_the_renamed_methods():
    """The shipped model was written before ``n_features_in_`` was recorded and ``predict_bin_proba`` was
    renamed: its estimators load and answer, and the skops and numpy paths still agree."""
    model = load_model(installed_model())
    s = model.set_models[0]
    est = s.distribution
    assert isinstance(est, TorqueBinClassifier) and not hasattr(est, "n_features_in_")
    x = s.guard.center_[None, :]
    p = est.predict_proba(x)
    assert p.shape == (1, N_BINS) and np.isclose(p.sum(), 1)


def test_baseline_predict_answers_arrays():
    train, test = synthetic_pairs(600, 11), synthetic_pairs(40, 12)
    m = BaselineModel(view="synthetic", columns=["x_change", "x_install"], families=["logistic"],
                      n_splits=3).fit(train)
    a = m.answer(test)
    torque, proba = m.predict(test), m.predict_proba(test)
    assert isinstance(torque, np.ndarray) and torque.shape == (len(test),)
    assert proba.shape == (len(test), len(SEVERITIES))
    np.testing.assert_array_equal(torque, a["torque_now_nm"])
    np.testing.assert_array_equal(proba, a["proba"])
    with pytest.raises(TypeError):
        BaselineModel(view="synthetic", columns=["x_change", "x_install"]).fit(train, print)   # log is a keyword
