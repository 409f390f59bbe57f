"""Out-of-domain guard: is a feature vector like the ones the model was trained on?

Two checks, both fitted on the training features of one feature set:

* per feature: the value must lie within the training range [q(0.1 %), q(99.9 %)] widened by ``tolerance``
  robust standard deviations (IQR / 1.349) on each side;
* jointly: the Mahalanobis distance (Ledoit-Wolf covariance of robustly standardised features) must not
  exceed ``joint_factor`` times the training distances' 99.5 % quantile (catches combinations the
  simulation never produces, e.g. a resonance shift without the matching transmissibility rise).

A flagged vector comes with reasons naming the features and how far out they are.

Example
-------
>>> import numpy as np
>>> rng = np.random.default_rng(0); X = rng.normal(size=(500, 2))
>>> g = DomainGuard().fit(X, feature_names=["a_hz", "b"], units={"a_hz": "Hz", "b": "-"})
>>> g.check(np.array([0.1, -0.2]))
[]
>>> g.check(np.array([9.0, 0.0]))[0].startswith("a_hz = 9 Hz is above the training range")
True
"""
from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.covariance import LedoitWolf
from sklearn.utils.validation import check_array

from .domain_check import DomainCheck


class DomainGuard(BaseEstimator):
    """Training-domain check for feature vectors.

    A scikit-learn estimator (``fit(X, y=None)``, the names and units as keywords; ``sklearn.utils.
    estimator_checks`` passes, ``tests/model/test_sklearn_conventions.py``); it answers with
    :meth:`distances` and :meth:`check`, not ``predict``.

    Parameters
    ----------
    tolerance : float, default=1.0
        Robust standard deviations allowed beyond the training range per feature.
    joint_factor : float, default=1.5
        Multiple of the training Mahalanobis distances' 99.5 % quantile allowed.
    quantile : float, default=0.001
        Tail probability defining the per-feature training range (0.001: the 0.1 % - 99.9 % range).
    """

    def __init__(self, tolerance: float = 1.0, joint_factor: float = 1.5, quantile: float = 0.001):
        self.tolerance = tolerance
        self.joint_factor = joint_factor
        self.quantile = quantile

    def fit(self, X, y=None, *, feature_names=None, units=None) -> "DomainGuard":
        """Fit on training features.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
        y : None
            Ignored (the domain is of the features alone).
        feature_names : sequence of str of length n_features, optional
            The features' names, for the reasons; default: a DataFrame's columns, else ``x0``, ``x1``, ...
        units : dict of str to str, optional
            Unit of each named feature, for the reasons.

        Returns
        -------
        self
        """
        columns = [str(c) for c in X.columns] if hasattr(X, "columns") else None
        X = check_array(X, dtype=float)
        if feature_names is None:
            feature_names = columns or [f"x{j}" for j in range(X.shape[1])]
        self.n_features_in_ = X.shape[1]
        self.feature_names_ = list(feature_names)
        self.units_ = [str((units or {}).get(n, "")) for n in self.feature_names_]
        self.center_ = np.median(X, axis=0)
        q25, q75 = np.quantile(X, [0.25, 0.75], axis=0)
        scale = (q75 - q25) / 1.349
        std = X.std(axis=0)
        self.scale_ = np.where(scale > 0, scale, np.where(std > 0, std, 1.0))
        self.low_, self.high_ = np.quantile(X, [self.quantile, 1 - self.quantile], axis=0)
        Z = (X - self.center_) / self.scale_
        cov = LedoitWolf().fit(Z)
        self.mean_z_ = cov.location_
        self.precision_ = cov.precision_
        d = np.sqrt(self._d2(Z))
        self.joint_limit_ = float(self.joint_factor * np.quantile(d, 0.995))
        return self

    def _d2(self, Z):
        D = Z - self.mean_z_
        return np.einsum("ij,jk,ik->i", D, self.precision_, D)

    def distances(self, X) -> np.ndarray:
        """Mahalanobis distances of rows of X, array-like of shape (n_samples, n_features), in robustly
        standardised units: ndarray of shape (n_samples,)."""
        Z = (np.atleast_2d(np.asarray(X, dtype=float)) - self.center_) / self.scale_
        return np.sqrt(self._d2(Z))

    def domain_check(self) -> DomainCheck:
        """The fitted domain as plain arrays (what a model file stores for the numpy prediction path)."""
        return DomainCheck(list(self.feature_names_), list(self.units_), self.low_, self.high_, self.scale_,
                           self.center_, self.mean_z_, self.precision_, float(self.tolerance),
                           float(self.joint_factor), float(self.joint_limit_))

    def check(self, x) -> list[str]:
        """Reasons (one line each) why the feature vector x (p,) is out of domain; [] when in domain
        (:meth:`classifier.model.domain_check.DomainCheck.check`)."""
        return self.domain_check().check(x)
