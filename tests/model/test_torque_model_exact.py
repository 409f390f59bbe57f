"""The torque-bin estimator by hand: the smoothing and add-one prior on known bin counts, a stub classifier
whose probabilities are known, the single-bin case, the family-choice rule at its 1 % tie, and the families
as documented. Fast (no real fit beyond a few tiny ones): the tests the mutation run uses for
classifier/model/torque_model.py."""
import numpy as np
import pytest
from sklearn.base import BaseEstimator, ClassifierMixin

from classifier.model.predictive import TORQUE_EDGES_NM, TorqueDistribution
from classifier.model.torque_model import (DEFAULT_FAMILIES, FAMILY_ORDER, N_BINS, TorqueBinClassifier,
                                           choose_family, distribution_families)

#: a torque inside each of the 14 bins (the geometric middle of the documented edges 0.5 ... 12 N m)
MIDS = np.sqrt(np.asarray(TORQUE_EDGES_NM)[:-1] * np.asarray(TORQUE_EDGES_NM)[1:])


class Fixed(BaseEstimator, ClassifierMixin):
    """A classifier whose predict_proba is a fixed row per class set (the share of each training class)."""

    def __init__(self, tag=0):
        self.tag = tag

    def fit(self, X, y):
        self.classes_, counts = np.unique(y, return_counts=True)
        self.share_ = counts / counts.sum()
        self.X_dtype_ = np.asarray(X).dtype
        return self

    def predict_proba(self, X):
        self.seen_dtype_ = np.asarray(X).dtype
        return np.tile(self.share_, (len(X), 1))


def test_fourteen_bins():
    assert N_BINS == 14


def test_add_one_prior_and_bins_seen():
    t = np.concatenate([np.full(3, MIDS[0]), np.full(5, MIDS[4]), np.full(2, MIDS[13])])   # 10 assemblies
    m = TorqueBinClassifier(Fixed()).fit(np.zeros((10, 1), int), t)
    assert m.bins_.tolist() == [0, 4, 13]
    expected = np.ones(14)
    expected[[0, 4, 13]] += [3, 5, 2]
    np.testing.assert_allclose(m.bin_prior_, expected / 24.0, rtol=0, atol=1e-15)   # (count + 1) / (10 + 14)
    assert m.estimator_.X_dtype_ == np.float64 and m.estimator is not m.estimator_   # a fitted clone


def test_smoothing_mixes_the_classifier_with_the_prior():
    t = np.concatenate([np.full(6, MIDS[2]), np.full(2, MIDS[9])])
    m = TorqueBinClassifier(Fixed(), smoothing=0.1).fit(np.zeros((8, 2)), t)
    p = m.predict_proba([[1, 2], [3, 4], [5, 6]])
    prior = np.ones(14)
    prior[[2, 9]] += [6, 2]
    prior /= 22.0
    row = 0.1 * prior
    row[2] += 0.9 * 0.75
    row[9] += 0.9 * 0.25
    assert p.shape == (3, 14)
    np.testing.assert_allclose(p, np.tile(row, (3, 1)), rtol=0, atol=1e-15)
    assert m.estimator_.seen_dtype_ == np.float64
    d = m.predict_distribution([[0, 0]])
    assert isinstance(d, TorqueDistribution)
    np.testing.assert_allclose(d.cdf(12.0), 1.0, atol=1e-12)
    np.testing.assert_allclose(d.cdf(TORQUE_EDGES_NM[3]), row[:3].sum(), atol=1e-12)


def test_default_smoothing_is_one_percent():
    m = TorqueBinClassifier(Fixed()).fit(np.zeros((4, 1)), np.full(4, MIDS[5]))
    assert m.smoothing == 0.01
    assert m.estimator_ is None                               # one bin: nothing to classify
    p = m.predict_proba(np.zeros((2, 1)))
    prior = np.ones(14)
    prior[5] += 4
    prior /= 18.0
    row = 0.01 * prior
    row[5] += 0.99
    np.testing.assert_allclose(p, np.tile(row, (2, 1)), rtol=0, atol=1e-15)


def test_a_real_family_fits_and_sums_to_one():
    rng = np.random.default_rng(1)
    t = np.exp(rng.uniform(np.log(0.5), np.log(12.0), 200))
    X = np.log(t)[:, None] + rng.normal(0, 0.05, (200, 1))
    m = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, t)
    p = m.predict_proba(np.log([[1.0], [10.0]]))
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-12)
    mean_bin = p @ np.arange(14)
    assert mean_bin[0] < 4 < 10 < mean_bin[1]                  # 1 N m lies in bin 3, 10 N m in bin 13


@pytest.mark.parametrize("scores, chosen", [
    ({"logistic": 0.505, "knn": 0.5}, "logistic"),           # exactly 1 % above the best: tied, first listed
    ({"logistic": 0.5051, "knn": 0.5}, "knn"),
    ({"knn": 0.5, "logistic": 0.504}, "logistic"),           # the order is FAMILY_ORDER's, not the dict's
    ({"hist_gb": 0.40, "knn": 0.403, "logistic": 0.41}, "knn"),
    ({"hist_gb": 0.40, "knn": 0.41, "logistic": 0.42}, "hist_gb"),
    ({"mine": 0.30, "logistic": 0.302}, "logistic"),
    ({"mine": 0.30, "logistic": 0.31}, "mine"),              # an unlisted family, after the listed ones
    ({"zeta": 0.30, "alpha": 0.30}, "zeta"),                 # unlisted ones in their own order
])
def test_choose_family(scores, chosen):
    assert choose_family(scores) == chosen


def test_choose_family_with_another_tie():
    assert choose_family({"logistic": 0.55, "knn": 0.5}, tie=0.1) == "logistic"
    assert choose_family({"logistic": 0.56, "knn": 0.5}, tie=0.1) == "knn"
    assert choose_family({"logistic": 0.5001, "knn": 0.5}, tie=0.0) == "knn"


def test_families_as_documented():
    assert FAMILY_ORDER == ("logistic", "knn", "hist_gb") and DEFAULT_FAMILIES == ("logistic", "knn")
    fams = distribution_families(random_state=7)
    assert list(fams) == ["logistic", "knn", "hist_gb"]
    lo = fams["logistic"]
    assert [n for n, _ in lo.steps] == ["scale", "clf"] and type(lo.named_steps["scale"]).__name__ == "StandardScaler"
    clf = lo.named_steps["clf"].get_params()
    assert type(lo.named_steps["clf"]).__name__ == "LogisticRegression" and clf["C"] == 1.0
    assert clf["max_iter"] == 3000
    kn = fams["knn"]
    assert type(kn.named_steps["scale"]).__name__ == "StandardScaler"
    k = kn.named_steps["clf"].get_params()
    assert (k["n_neighbors"], k["weights"]) == (50, "distance")     # "50 nearest neighbours, distance-weighted"
    hg = fams["hist_gb"].get_params()
    assert type(fams["hist_gb"]).__name__ == "HistGradientBoostingClassifier"
    assert {k: hg[k] for k in ("max_iter", "learning_rate", "max_leaf_nodes", "min_samples_leaf",
                               "l2_regularization", "random_state")} == dict(
        max_iter=80, learning_rate=0.08, max_leaf_nodes=15, min_samples_leaf=40, l2_regularization=1.0,
        random_state=7)
    assert distribution_families()["hist_gb"].get_params()["random_state"] == 0
