"""Torque regression with a split-conformal (normalised, CV+) prediction interval.

A point regressor gives the torque estimate. Out-of-fold residuals r (grouped by assembly) train a
second model of the residual scale s(x) ~ |r|; the conformity scores |r| / s(x) (s also out-of-fold)
give the quantile q at level (1 - alpha)(1 + 1/n), so the interval ``y_hat +- q s(x)`` covers about
1 - alpha of new assemblies from the training distribution (marginally), wider where the features say
little about the torque (a tight clamp: the liner is seated, the curve no longer changes).

Example
-------
>>> import numpy as np
>>> from sklearn.linear_model import LinearRegression
>>> rng = np.random.default_rng(0); X = rng.uniform(0, 10, (400, 1)); y = X[:, 0] + rng.normal(0, 1, 400)
>>> m = ConformalRegressor(LinearRegression(), alpha=0.1).fit(X, y)
>>> lo, hi = m.predict_interval(np.array([[5.0]])); 2.5 < float(hi[0] - lo[0]) < 4.5
True
"""
from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin, clone
from sklearn.ensemble import HistGradientBoostingRegressor
from sklearn.model_selection import GroupKFold, KFold, cross_val_predict


def _folds(n_splits, X, groups):
    if groups is not None and len(np.unique(groups)) >= n_splits:
        return list(GroupKFold(n_splits=n_splits).split(X, groups=groups))
    return list(KFold(n_splits=n_splits, shuffle=True, random_state=0).split(X))


class ConformalRegressor(RegressorMixin, BaseEstimator):
    """Point regressor plus a normalised conformal interval.

    Parameters
    ----------
    estimator : scikit-learn regressor (or Pipeline) for the torque (N m).
    alpha : miscoverage; the interval aims at 1 - alpha coverage (0.1 -> 90 %).
    scale_estimator : regressor for |residual| (default: a small HistGradientBoostingRegressor).
    cv : folds for the out-of-fold residuals (grouped by ``groups`` when given).
    lower_bound : physical lower limit of the target (torque >= 0 N m); intervals are clipped to it.
    """

    def __init__(self, estimator, alpha: float = 0.1, scale_estimator=None, cv: int = 5,
                 lower_bound: float | None = 0.0):
        self.estimator = estimator
        self.alpha = alpha
        self.scale_estimator = scale_estimator
        self.cv = cv
        self.lower_bound = lower_bound

    def _scale_model(self):
        if self.scale_estimator is not None:
            return clone(self.scale_estimator)
        return HistGradientBoostingRegressor(max_iter=100, max_depth=3, learning_rate=0.1, min_samples_leaf=20,
                                             random_state=0)

    def fit(self, X, y, groups=None, oof_prediction=None):
        """Fit on X (n, p), torque y (n,) in N m. ``oof_prediction``: out-of-fold point predictions if
        already computed (saves refitting), else computed here with grouped folds."""
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float)
        folds = _folds(self.cv, X, groups)
        if oof_prediction is None:
            oof_prediction = cross_val_predict(clone(self.estimator), X, y, cv=folds)
        self.estimator_ = clone(self.estimator).fit(X, y)
        abs_res = np.abs(y - oof_prediction)
        floor = max(float(np.quantile(abs_res, 0.05)), 1e-6)
        scale_oof = np.maximum(cross_val_predict(self._scale_model(), X, abs_res, cv=folds), floor)
        self.scale_ = self._scale_model().fit(X, abs_res)
        self.scale_floor_ = floor
        scores = abs_res / scale_oof
        n = len(scores)
        level = min(1.0, (1 - self.alpha) * (n + 1) / n)
        self.quantile_ = float(np.quantile(scores, level, method="higher"))
        return self

    def predict(self, X) -> np.ndarray:
        """Torque estimate (N m)."""
        y = self.estimator_.predict(np.asarray(X, dtype=float))
        return np.maximum(y, self.lower_bound) if self.lower_bound is not None else y

    def predict_interval(self, X) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper ends (N m) of the 1 - alpha prediction interval."""
        X = np.asarray(X, dtype=float)
        y = self.estimator_.predict(X)
        half = self.quantile_ * np.maximum(self.scale_.predict(X), self.scale_floor_)
        lo, hi = y - half, y + half
        if self.lower_bound is not None:
            lo, hi = np.maximum(lo, self.lower_bound), np.maximum(hi, self.lower_bound)
        return lo, hi
