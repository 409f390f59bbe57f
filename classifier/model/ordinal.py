"""Ordinal severity classifier: cumulative binary classifiers (Frank & Hall, 2001), calibrated.

For K ordered classes 0 < 1 < ... < K-1 it fits K-1 binary classifiers for "y > k", each wrapped in
:class:`sklearn.calibration.CalibratedClassifierCV` (probabilities calibrated on held-out folds, grouped by
assembly when ``groups`` are given). The cumulative probabilities are made monotone
(P(y > k) non-increasing in k) and differenced into class probabilities, which therefore respect the order:
a "severe vs tight" confusion needs both thresholds wrong. By default the probabilities are then re-weighted
to equal class priors (see ``prior``).

Example
-------
>>> import numpy as np
>>> from sklearn.linear_model import LogisticRegression
>>> X = np.linspace(0, 3, 300)[:, None]; y = np.minimum(X[:, 0].astype(int), 2)
>>> clf = OrdinalClassifier(LogisticRegression(), calibration="sigmoid", cv=3).fit(X, y)
>>> clf.predict(np.array([[0.2], [1.5], [2.8]])).tolist()
[0, 1, 2]
"""
from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.calibration import CalibratedClassifierCV
from sklearn.model_selection import GroupKFold, StratifiedKFold


class OrdinalClassifier(ClassifierMixin, BaseEstimator):
    """Cumulative-threshold ordinal classifier.

    Parameters
    ----------
    estimator : a binary scikit-learn classifier (or Pipeline) with ``predict_proba`` or ``decision_function``.
    calibration : ``"sigmoid"``, ``"isotonic"`` or ``None`` (use the estimator's own probabilities).
    cv : number of calibration folds (grouped by ``groups`` when given, else stratified).
    n_classes : number of ordered classes; labels are the integers 0 .. n_classes-1 (rank order).
    prior : ``"uniform"``: probabilities are re-weighted (Bayes' rule, p_k / pi_k renormalised) to equal class
        frequencies, because the training mix only reflects the data spec's torque distribution; the argmax
        then maximises balanced accuracy. ``"training"``: posteriors under the training class frequencies.
    """

    def __init__(self, estimator, calibration: str | None = "sigmoid", cv: int = 3, n_classes: int = 3,
                 prior: str = "uniform"):
        self.estimator = estimator
        self.calibration = calibration
        self.cv = cv
        self.n_classes = n_classes
        self.prior = prior

    def fit(self, X, y, groups=None):
        """Fit on features X (n, p) and integer ranks y in 0 .. n_classes-1; ``groups`` for grouped folds."""
        X = np.asarray(X, dtype=float)
        y = np.asarray(y).astype(int)
        if y.min() < 0 or y.max() >= self.n_classes:
            raise ValueError(f"labels must be ranks 0..{self.n_classes - 1}")
        if self.prior not in ("uniform", "training"):
            raise ValueError("prior must be 'uniform' or 'training'")
        self.classes_ = np.arange(self.n_classes)
        counts = np.bincount(y, minlength=self.n_classes).astype(float)
        self.class_prior_ = (counts + 1.0) / (counts.sum() + self.n_classes)
        self.estimators_ = []
        for k in range(self.n_classes - 1):
            target = (y > k).astype(int)
            if target.min() == target.max():  # one side empty: a constant
                self.estimators_.append(float(target[0]))
                continue
            if self.calibration is None:
                est = clone(self.estimator).fit(X, target)
            else:
                if groups is not None and len(np.unique(groups)) >= self.cv:
                    splits = list(GroupKFold(n_splits=self.cv).split(X, target, groups))
                else:
                    splits = list(StratifiedKFold(n_splits=self.cv, shuffle=True, random_state=0).split(X, target))
                splits = [(tr, te) for tr, te in splits if np.unique(target[tr]).size == 2]
                est = CalibratedClassifierCV(clone(self.estimator), method=self.calibration, cv=splits)
                est.fit(X, target)
            self.estimators_.append(est)
        return self

    def cumulative_proba(self, X) -> np.ndarray:
        """P(y > k) for k = 0 .. n_classes-2, shape (n, n_classes-1), non-increasing along axis 1."""
        X = np.asarray(X, dtype=float)
        cols = []
        for est in self.estimators_:
            if isinstance(est, float):
                cols.append(np.full(len(X), est))
            else:
                cols.append(est.predict_proba(X)[:, 1])
        p = np.column_stack(cols)
        return np.minimum.accumulate(p, axis=1)

    def predict_proba(self, X) -> np.ndarray:
        """Class probabilities (n, n_classes), rows sum to 1."""
        c = self.cumulative_proba(X)
        n = len(c)
        full = np.column_stack([np.ones(n), c, np.zeros(n)])
        p = np.clip(full[:, :-1] - full[:, 1:], 0.0, 1.0)
        if self.prior == "uniform":
            p = p / self.class_prior_
        return p / p.sum(axis=1, keepdims=True)

    def predict(self, X) -> np.ndarray:
        """Most probable rank."""
        return np.argmax(self.predict_proba(X), axis=1)
