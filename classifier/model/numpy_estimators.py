"""The torque-bin estimators as plain arrays: prediction without scikit-learn.

A fitted :class:`~classifier.model.torque_model.TorqueBinClassifier` of family ``logistic`` (standardise,
multinomial logistic regression) or ``knn`` (standardise, k nearest neighbours, distance-weighted) is read
into plain arrays by :func:`export_bins` and predicted by :class:`NumpyTorqueBins` with the same arithmetic
as scikit-learn (softmax of the linear scores; inverse-distance votes of the k nearest training rows in the
standardised space), so the two agree to rounding (~1e-15); with one exception for ``knn``: when training
rows tie in distance at the k-th neighbour, scikit-learn's tree keeps one of them by its own order and this
module the lower training index, so the two can differ there (a tie needs exactly equal distances, which
continuous features from noisy curves do not give; features rounded to 0.5 moved a bin probability by 0.04).
Family ``hist_gb`` (tree ensembles) has no
numpy path: :func:`export_bins` raises :class:`NotExportable` and the model file's skops payload is used.

Reading the fitted estimators (:func:`export_bins`) touches only their attributes; this module imports
numpy alone, so a model read back from arrays predicts without importing scikit-learn.

Example
-------
>>> import numpy as np
>>> est = {"kind": "logistic", "classes": np.array([0, 13]), "mean": np.zeros(1), "scale": np.ones(1),
...        "coef": np.array([[2.0]]), "intercept": np.array([0.0])}
>>> m = NumpyTorqueBins(est, bins=np.array([0, 13]), bin_prior=np.full(14, 1 / 14), smoothing=0.0)
>>> [round(float(v), 3) for v in m.predict_proba([[0.0]])[0][[0, 13]]]
[0.5, 0.5]
"""
from __future__ import annotations

import numpy as np

from .predictive import TORQUE_EDGES_NM, TorqueDistribution

N_BINS = len(TORQUE_EDGES_NM) - 1
#: families with a numpy path.
NUMPY_FAMILIES = ("logistic", "knn")


class NotExportable(ValueError):
    """A fitted estimator this module cannot predict with (the skops payload is used instead)."""


def _scaler_arrays(scaler) -> dict:
    if type(scaler).__name__ != "StandardScaler":
        raise NotExportable(f"first pipeline step is {type(scaler).__name__}, not StandardScaler")
    p = int(scaler.n_features_in_)
    mean = np.asarray(scaler.mean_, float) if scaler.with_mean else np.zeros(p)
    scale = np.asarray(scaler.scale_, float) if scaler.with_std else np.ones(p)
    return {"mean": mean, "scale": scale}


def _clf_arrays(clf) -> dict:
    name = type(clf).__name__
    if name == "LogisticRegression":
        return {"kind": "logistic", "coef": np.asarray(clf.coef_, float),
                "intercept": np.asarray(clf.intercept_, float)}
    if name == "KNeighborsClassifier":
        if clf.weights != "distance" or clf.metric not in ("minkowski", "euclidean") or \
                (clf.metric == "minkowski" and clf.p != 2) or clf.outputs_2d_:
            raise NotExportable(f"k-NN with weights={clf.weights!r}, metric={clf.metric!r}, p={clf.p!r}: only "
                                "distance-weighted Euclidean k-NN has a numpy path")
        return {"kind": "knn", "train": np.asarray(clf._fit_X, float), "labels": np.asarray(clf._y, np.int64),
                "k": np.int64(clf.n_neighbors)}
    raise NotExportable(f"no numpy path for {name}")


def export_bins(bins_model) -> tuple[dict, dict]:
    """Plain parts of a fitted TorqueBinClassifier: (scalars: JSON-ready dict, arrays: name -> ndarray).
    Raises NotExportable for an estimator without a numpy path (e.g. hist_gb)."""
    scalars = {"smoothing": float(bins_model.smoothing)}
    arrays = {"bins": np.asarray(bins_model.bins_, np.int64), "bin_prior": np.asarray(bins_model.bin_prior_, float)}
    est = bins_model.estimator_
    if est is None:
        return {**scalars, "kind": "constant"}, arrays
    steps = getattr(est, "steps", None)
    if not steps or len(steps) != 2:
        raise NotExportable(f"no numpy path for {type(est).__name__}")
    clf_parts = _clf_arrays(steps[1][1])
    kind = clf_parts.pop("kind")
    arrays.update(_scaler_arrays(steps[0][1]), classes=np.asarray(est.classes_, np.int64), **clf_parts)
    return {**scalars, "kind": kind}, arrays


def _softmax(scores: np.ndarray) -> np.ndarray:
    """Row-wise softmax, the same steps as scikit-learn's (subtract the row max, exp, divide by the sum)."""
    s = scores - scores.max(axis=1).reshape(-1, 1)
    np.exp(s, out=s)
    s /= s.sum(axis=1).reshape(-1, 1)
    return s


def logistic_proba(Z: np.ndarray, coef: np.ndarray, intercept: np.ndarray) -> np.ndarray:
    """Class probabilities of (multinomial, or binary with one coefficient row) logistic regression on
    standardised rows Z (n, p)."""
    scores = Z @ coef.T + intercept
    if coef.shape[0] == 1:                      # two classes: the logistic of the one score
        p1 = 1.0 / (1.0 + np.exp(-scores[:, 0]))
        return np.stack([1 - p1, p1], axis=1)
    return _softmax(scores)


def knn_proba(Z: np.ndarray, train: np.ndarray, labels: np.ndarray, k: int, n_classes: int) -> np.ndarray:
    """Class probabilities of distance-weighted k-NN (Euclidean) on standardised rows Z (n, p): votes
    1/distance of the k nearest training rows, nearest first; a query on a training row takes the vote of
    the rows at distance 0 only (scikit-learn's rule)."""
    out = np.zeros((len(Z), n_classes))
    for i, z in enumerate(Z):
        d = np.sqrt(((train - z) ** 2).sum(axis=1))
        near = np.argpartition(d, k - 1)[:k] if k < len(d) else np.arange(len(d))
        near = near[np.lexsort((near, d[near]))]        # nearest first, ties by training index
        with np.errstate(divide="ignore"):
            w = 1.0 / d[near]
        if np.isinf(w).any():
            w = np.isinf(w).astype(float)
        for j, lab in zip(near, w):
            out[i, labels[j]] += lab
        out[i] /= out[i].sum()
    return out


class NumpyTorqueBins:
    """The torque distribution from features, as :meth:`TorqueBinClassifier.predict_distribution` gives it,
    from the arrays of :func:`export_bins`.

    est : dict with ``kind`` ("logistic", "knn" or "constant") and its arrays (``classes``, ``mean``,
        ``scale``; ``coef``, ``intercept`` or ``train``, ``labels``, ``k``).
    bins : the bins seen in training; bin_prior : (14,) add-one training frequencies; smoothing : their share.
    """

    def __init__(self, est: dict, bins, bin_prior, smoothing: float):
        self.est = est
        self.bins_ = np.asarray(bins, np.int64)
        self.bin_prior_ = np.asarray(bin_prior, float)
        self.smoothing = float(smoothing)

    @classmethod
    def from_parts(cls, scalars: dict, arrays: dict) -> "NumpyTorqueBins":
        est = {"kind": scalars["kind"], **{k: v for k, v in arrays.items() if k not in ("bins", "bin_prior")}}
        return cls(est, arrays["bins"], arrays["bin_prior"], scalars["smoothing"])

    def predict_proba(self, X) -> np.ndarray:
        """Probabilities of the torque bins, as :meth:`TorqueBinClassifier.predict_proba`.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)

        Returns
        -------
        ndarray of shape (n_samples, N_BINS)
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        full = np.zeros((len(X), N_BINS))
        e = self.est
        if e["kind"] == "constant":
            full[:, self.bins_[0]] = 1.0
        else:
            Z = (X - e["mean"]) / e["scale"]
            if e["kind"] == "logistic":
                proba = logistic_proba(Z, e["coef"], e["intercept"])
            else:
                proba = knn_proba(Z, e["train"], e["labels"], int(e["k"]), len(e["classes"]))
            full[:, e["classes"]] = proba
        return (1 - self.smoothing) * full + self.smoothing * self.bin_prior_

    def predict_distribution(self, X) -> TorqueDistribution:
        """:meth:`predict_proba` of X (n_samples, n_features) as a torque distribution."""
        return TorqueDistribution(self.predict_proba(X))
