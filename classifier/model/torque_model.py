"""The estimator of the torque distribution: a multi-class classifier over the torque bins.

:class:`TorqueBinClassifier` fits any scikit-learn classifier with ``predict_proba`` to the bin of
:data:`~classifier.model.predictive.TORQUE_EDGES_NM` each training assembly's torque falls in, and returns
a :class:`~classifier.model.predictive.TorqueDistribution` per feature vector. Bins the training data
never visit get a small share of the training bins' frequency (``smoothing``), so no torque in the range
has zero probability.

Families (:func:`distribution_families`): ``hist_gb`` (histogram gradient boosting, multinomial log loss),
``logistic`` (standardised features, multinomial logistic regression), ``knn`` (standardised, 50 nearest
neighbours, distance-weighted). The rule that chooses among them (:func:`choose_family`) takes the lowest
grouped-CV ranked probability score (a proper score of the whole distribution, ordinal by construction),
families within 1 % of it tied and the simpler (listed first) winning.

Example
-------
>>> import numpy as np
>>> rng = np.random.default_rng(0); t = np.exp(rng.uniform(np.log(0.5), np.log(12), 600))
>>> X = np.log(t)[:, None] + rng.normal(0, 0.2, (600, 1))
>>> m = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, t)
>>> d = m.predict_distribution(np.log([[1.0], [10.0]]))
>>> lo, hi = d.interval(0.9)           # N m: each interval holds its clamp's torque
>>> bool(lo[0] < 1.0 < hi[0] and lo[1] < 10.0 < hi[1])
True
>>> d.class_probabilities().argmax(axis=1)        # severe (< 3 N m), tight (>= 7.5 N m)
array([0, 2])
"""
from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, clone
from sklearn.ensemble import HistGradientBoostingClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.validation import check_array, check_is_fitted

from .predictive import TORQUE_EDGES_NM, TorqueDistribution, torque_bin

FAMILY_ORDER = ("logistic", "knn", "hist_gb")
#: compared unless others are named: on the default spec's 10,000 assemblies hist_gb scored no better
#: (ranked probability score 0.4690 against logistic's 0.4628, two-level curve set) at about 5x the time.
DEFAULT_FAMILIES = ("logistic", "knn")
N_BINS = len(TORQUE_EDGES_NM) - 1


def distribution_families(random_state: int = 0) -> dict:
    """Unfitted multi-class classifiers by family name."""
    return {
        "logistic": Pipeline([("scale", StandardScaler()), ("clf", LogisticRegression(C=1.0, max_iter=3000))]),
        "knn": Pipeline([("scale", StandardScaler()),
                         ("clf", KNeighborsClassifier(n_neighbors=50, weights="distance"))]),
        "hist_gb": HistGradientBoostingClassifier(max_iter=80, learning_rate=0.08, max_leaf_nodes=15,
                                                  min_samples_leaf=40, l2_regularization=1.0,
                                                  random_state=random_state),
    }


def choose_family(scores: dict[str, float], tie: float = 0.01) -> str:
    """Family with the lowest score (ranked probability score); within ``tie`` (relative) the first listed."""
    best = min(scores.values())
    order = [n for n in FAMILY_ORDER if n in scores] + [n for n in scores if n not in FAMILY_ORDER]
    return next(n for n in order if scores[n] <= best * (1 + tie))


def check_features(estimator, X) -> np.ndarray:
    """X as a float (n_samples, n_features) array, its width that of ``estimator``'s training features
    (``n_features_in_``; a model file written before it was recorded is not checked). Raises ValueError."""
    X = check_array(X, dtype=float)
    expected = getattr(estimator, "n_features_in_", None)
    if expected is not None and X.shape[1] != expected:
        raise ValueError(f"X has {X.shape[1]} features, but {type(estimator).__name__} is expecting {expected} "
                         f"features as input")
    return X


class TorqueBinClassifier(BaseEstimator):
    """Torque distribution from features: a classifier over the torque bins, trained on torques in N m.

    A scikit-learn estimator (``get_params``/``set_params``/``clone``; ``sklearn.utils.estimator_checks``
    passes, ``tests/model/test_sklearn_conventions.py``): ``fit(X, y)`` with ``y`` the torques in N m, and
    ``predict_proba`` gives the probabilities of all :data:`N_BINS` bins (:attr:`classes_`), whether or not the
    training torques visited them.

    Parameters
    ----------
    estimator : estimator
        A scikit-learn multi-class classifier (or Pipeline) with ``predict_proba``, cloned at ``fit``.
    smoothing : float, default=0.01
        Share of the probability spread over all bins in proportion to their (add-one) training frequency,
        so that no bin is impossible.

    Attributes
    ----------
    bins_ : ndarray of shape (n_seen,)
        The bins the training torques fell in.
    bin_prior_ : ndarray of shape (N_BINS,)
        Add-one training frequencies of the bins.
    estimator_ : estimator or None
        The fitted clone (None when every training torque fell in one bin).
    """

    def __init__(self, estimator, smoothing: float = 0.01):
        self.estimator = estimator
        self.smoothing = smoothing

    def fit(self, X, y) -> "TorqueBinClassifier":
        """Fit on features and torques.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
        y : array-like of shape (n_samples,)
            Tightening torques, N m.

        Returns
        -------
        self
        """
        X = check_array(X, dtype=float)
        self.n_features_in_ = X.shape[1]
        bins = torque_bin(y)
        self.bins_ = np.unique(bins)
        counts = np.bincount(bins, minlength=N_BINS).astype(float) + 1.0
        self.bin_prior_ = counts / counts.sum()
        if len(self.bins_) == 1:
            self.estimator_ = None
        else:
            self.estimator_ = clone(self.estimator).fit(X, bins)
        return self

    @property
    def classes_(self) -> np.ndarray:
        """The torque bins, the columns of :meth:`predict_proba`: ndarray of shape (N_BINS,)."""
        return np.arange(N_BINS)

    def predict_proba(self, X) -> np.ndarray:
        """Probabilities of the torque bins.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)

        Returns
        -------
        ndarray of shape (n_samples, N_BINS)
            Rows sum to 1; column j is the bin ``TORQUE_EDGES_NM[j] <= torque < TORQUE_EDGES_NM[j + 1]``.
        """
        check_is_fitted(self)
        X = check_features(self, X)
        full = np.zeros((len(X), N_BINS))
        if self.estimator_ is None:
            full[:, self.bins_[0]] = 1.0
        else:
            full[:, self.estimator_.classes_] = self.estimator_.predict_proba(X)
        return (1 - self.smoothing) * full + self.smoothing * self.bin_prior_

    def predict_distribution(self, X) -> TorqueDistribution:
        """The torque distribution of each row of X (n_samples, n_features): :meth:`predict_proba` as a
        :class:`~classifier.model.predictive.TorqueDistribution`."""
        return TorqueDistribution(self.predict_proba(X))
