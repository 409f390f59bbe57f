"""Candidate model families (scikit-learn Pipelines) and the rule that chooses among them.

Severity (each family is the binary base of :class:`~classifier.model.ordinal.OrdinalClassifier`):
``logistic`` (standardised features, L2 logistic regression), ``svm_rbf`` (standardised, RBF SVC),
``hist_gb`` (histogram gradient boosting), ``random_forest``, ``knn`` (standardised, 15 nearest neighbours,
distance-weighted).
Torque: ``ridge_spline`` (standardised, cubic splines per feature, ridge), ``svr_rbf``, ``hist_gb``,
``random_forest``, ``knn``.

Selection rule (stated, applied by :func:`choose_classifier` / :func:`choose_regressor` to grouped-CV scores):
severity: the highest balanced accuracy; families within ``tie`` (0.005) of it are tied and the lowest ordinal
MAE, then the lowest log loss breaks the tie. Torque: the lowest MAE; families within 2 % of it are tied and the
one listed first (the simpler) wins.

Example
-------
>>> sorted(classifier_families())
['hist_gb', 'knn', 'logistic', 'random_forest', 'svm_rbf']
"""
from __future__ import annotations

from sklearn.ensemble import (HistGradientBoostingClassifier, HistGradientBoostingRegressor,
                              RandomForestClassifier, RandomForestRegressor)
from sklearn.linear_model import LogisticRegression, RidgeCV
from sklearn.neighbors import KNeighborsClassifier, KNeighborsRegressor
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import SplineTransformer, StandardScaler
from sklearn.svm import SVC, SVR

CLASSIFIER_ORDER = ("logistic", "knn", "svm_rbf", "hist_gb", "random_forest")
REGRESSOR_ORDER = ("ridge_spline", "knn", "svr_rbf", "hist_gb", "random_forest")


def classifier_families(random_state: int = 0, n_jobs: int = 1) -> dict:
    """Binary base classifiers by family name (unfitted)."""
    return {
        "logistic": Pipeline([("scale", StandardScaler()),
                              ("clf", LogisticRegression(C=10.0, max_iter=5000))]),
        "svm_rbf": Pipeline([("scale", StandardScaler()),
                             ("clf", SVC(C=10.0, gamma="scale", random_state=random_state))]),
        "hist_gb": HistGradientBoostingClassifier(max_iter=120, learning_rate=0.08, max_leaf_nodes=15,
                                                  min_samples_leaf=20, l2_regularization=1.0,
                                                  random_state=random_state),
        "random_forest": RandomForestClassifier(n_estimators=100, min_samples_leaf=3, random_state=random_state,
                                                n_jobs=n_jobs),
        "knn": Pipeline([("scale", StandardScaler()),
                         ("clf", KNeighborsClassifier(n_neighbors=15, weights="distance"))]),
    }


def regressor_families(random_state: int = 0, n_jobs: int = 1) -> dict:
    """Torque regressors (N m) by family name (unfitted)."""
    return {
        "ridge_spline": Pipeline([("scale", StandardScaler()),
                                  ("spline", SplineTransformer(n_knots=6, degree=3, extrapolation="linear")),
                                  ("reg", RidgeCV(alphas=(0.01, 0.1, 1.0, 10.0, 100.0)))]),
        "svr_rbf": Pipeline([("scale", StandardScaler()), ("reg", SVR(C=10.0, epsilon=0.1, gamma="scale"))]),
        "hist_gb": HistGradientBoostingRegressor(max_iter=150, learning_rate=0.08, max_leaf_nodes=15,
                                                 min_samples_leaf=20, l2_regularization=1.0,
                                                 random_state=random_state),
        "random_forest": RandomForestRegressor(n_estimators=100, min_samples_leaf=3, random_state=random_state,
                                               n_jobs=n_jobs),
        "knn": Pipeline([("scale", StandardScaler()),
                         ("reg", KNeighborsRegressor(n_neighbors=15, weights="distance"))]),
    }


def choose_classifier(scores: dict[str, dict], tie: float = 0.005) -> str:
    """Family name by the severity rule; ``scores[name]`` has balanced_accuracy, ordinal_mae, log_loss."""
    best = max(s["balanced_accuracy"] for s in scores.values())
    tied = [n for n in CLASSIFIER_ORDER if n in scores and scores[n]["balanced_accuracy"] >= best - tie]
    tied += [n for n in scores if n not in CLASSIFIER_ORDER and scores[n]["balanced_accuracy"] >= best - tie]
    return min(tied, key=lambda n: (scores[n]["ordinal_mae"], scores[n]["log_loss"]))


def choose_regressor(scores: dict[str, dict], tie: float = 0.02) -> str:
    """Family name by the torque rule; ``scores[name]`` has mae (N m)."""
    best = min(s["mae"] for s in scores.values())
    order = [n for n in REGRESSOR_ORDER if n in scores] + [n for n in scores if n not in REGRESSOR_ORDER]
    return next(n for n in order if scores[n]["mae"] <= best * (1 + tie))
