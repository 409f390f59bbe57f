"""A trained model (one sub-model per feature set) and its predictions.

Each sub-model gives a torque distribution (:mod:`classifier.model.predictive`); the class probabilities,
the torque estimate and interval, and the severity set of a :class:`Prediction` all come from it, so they
cannot contradict each other.

Example
-------
>>> from classifier.model import train                                     # doctest: +SKIP
>>> model = train(["train.parquet"])                                        # doctest: +SKIP
>>> p = model.predict({"f_res_lo_hz": 135.7, ...})                          # doctest: +SKIP
>>> p.severity_set, p.probabilities, p.torque_nm, p.torque_interval_nm      # doctest: +SKIP
(('severe', 'loose'), {...}, 2.1, (0.6, 6.3))
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

from ..curves import TransmissibilityCurve
from ..features import FEATURE_NAMES, FEATURE_UNITS, compute_features
from ..severity import SEVERITIES, SEVERITY_THRESHOLDS_NM
from .predictive import PredictiveCalibration, TorqueDistribution

if TYPE_CHECKING:
    import pandas as pd


def _num(v) -> float:
    """A feature value as float; NaN for None, missing or non-numeric."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


@dataclass
class Prediction:
    """What the model says about one assembly.

    severity_set : the classes that cannot be excluded at ``coverage`` (a conformal set: over new
        assemblies like the training ones it holds the true class that often), e.g. ("severe", "loose").
    severity : the one class when the set has one class and the features are in the training domain; else None.
    best_guess : within the set, the class with the highest probability relative to its training frequency
        (the rule that maximises balanced accuracy); "" when nothing could be predicted.
    probabilities : class -> probability under the training data's torque prior.
    p_loosened : probability that the torque is below the tight threshold (7.5 N m).
    torque_nm : median of the torque distribution (N m); torque_interval_nm : (low, high) at ``coverage``,
        inside the law's range 0.5-12 N m.
    coverage : the stated coverage of both the set and the interval (e.g. 0.9).
    ood : out of the training domain; reasons : one line each (which feature, how far).
    feature_set : the feature set (sub-model) used, chosen by which features are finite.
    confident : in domain and the set holds a single class.
    """

    severity: str | None
    severity_set: tuple[str, ...]
    best_guess: str
    probabilities: dict[str, float]
    p_loosened: float
    torque_nm: float
    torque_interval_nm: tuple[float, float]
    coverage: float
    ood: bool
    reasons: list[str] = field(default_factory=list)
    feature_set: str = ""
    confident: bool = False

    @property
    def interval_level(self) -> float:
        return self.coverage

    def to_dict(self) -> dict:
        d = asdict(self)
        d["severity_set"] = list(self.severity_set)
        d["torque_interval_nm"] = list(self.torque_interval_nm)
        return d


@dataclass
class SetModel:
    """Models for one feature set: torque distribution, its conformal calibration, domain guard, CV record.

    distribution : :class:`~classifier.model.torque_model.TorqueBinClassifier`.
    calibration : :class:`~classifier.model.predictive.PredictiveCalibration` (from out-of-fold predictions).
    class_prior : training frequency of each class (SEVERITIES order), for the balanced decision.
    """

    name: str
    features: list[str]
    distribution: object
    calibration: PredictiveCalibration
    guard: object
    family: str
    class_prior: np.ndarray
    cv: dict

    def to_payload(self) -> dict:
        return {"name": self.name, "features": list(self.features), "distribution": self.distribution,
                "calibration": self.calibration, "guard": self.guard, "family": self.family,
                "class_prior": np.asarray(self.class_prior, dtype=float)}

    @classmethod
    def from_payload(cls, payload: dict, cv: dict) -> "SetModel":
        return cls(payload["name"], list(payload["features"]), payload["distribution"], payload["calibration"],
                   payload["guard"], payload["family"], np.asarray(payload["class_prior"], dtype=float), cv)

    def manifest_entry(self) -> dict:
        return {"name": self.name, "family": self.family,
                "interval_level": self.calibration.interval_level_,
                "set_levels": [float(v) for v in self.calibration.set_levels_]}

    def answer(self, X: np.ndarray) -> dict:
        """Vectorised answer for rows X (n, p): arrays of everything a Prediction holds."""
        return self.answer_from(self.distribution.predict_distribution(X))

    def answer_from(self, dist: TorqueDistribution) -> dict:
        """The answer derived from given torque distributions (e.g. out-of-fold ones)."""
        proba = dist.class_probabilities()
        sets = self.calibration.sets(dist)
        lo, hi = self.calibration.interval(dist)
        score = np.where(sets, proba / self.class_prior, -np.inf)
        return {"proba": proba, "sets": sets, "best": np.argmax(score, axis=1), "median": dist.median(),
                "low": lo, "high": hi, "p_loosened": dist.cdf(SEVERITY_THRESHOLDS_NM[1])}


class TrainedModel:
    """Severity + torque model over nested feature sets (richest first).

    Parameters
    ----------
    set_models : list of :class:`SetModel`, richest feature set first.
    coverage : the stated coverage of the severity sets and torque intervals (e.g. 0.9).
    info : training provenance (data files, spec hashes, versions, protocol) and metrics (CV, held-out).
    """

    #: how predictions are computed: "fitted estimators" (trained or :func:`load_model`), "numpy" (a model
    #: file's plain arrays, :func:`~classifier.model.persistence.load_predictor`) or "skops ...: <why>".
    prediction_path: str = "fitted estimators"

    def __init__(self, set_models: Sequence[SetModel], coverage: float = 0.9, info: dict | None = None):
        self.set_models = list(set_models)
        self.coverage = coverage
        self.info = dict(info or {})

    @property
    def interval_level(self) -> float:
        return self.coverage

    @property
    def feature_sets(self) -> list[str]:
        return [s.name for s in self.set_models]

    def _choose(self, x: Mapping[str, float]) -> SetModel | None:
        for s in self.set_models:
            if all(np.isfinite(_num(x.get(n))) for n in s.features):
                return s
        return None

    def predict(self, x) -> Prediction:
        """Predict one assembly from a feature dict (names of FEATURE_NAMES) or from its curves."""
        if isinstance(x, TransmissibilityCurve):
            x = [x]
        if isinstance(x, (list, tuple)) and x and all(isinstance(c, TransmissibilityCurve) for c in x):
            x = compute_features(x)
        if not isinstance(x, Mapping) and hasattr(x, "to_dict"):      # a pandas Series
            x = x.to_dict()
        if not isinstance(x, Mapping):
            raise TypeError("predict takes a feature dict or a list of TransmissibilityCurve")
        s = self._choose(x)
        if s is None:
            have = [n for n in FEATURE_NAMES if np.isfinite(_num(x.get(n)))]
            missing = [n for n in self.set_models[-1].features if n not in have]
            nan3 = {c: float("nan") for c in SEVERITIES}
            return Prediction(None, (), "", nan3, float("nan"), float("nan"), (float("nan"), float("nan")),
                              self.coverage, True,
                              [f"no trained feature set is complete; the smallest ({self.set_models[-1].name}) "
                               f"misses {', '.join(missing)}"], "", False)
        v = np.array([[_num(x[n]) for n in s.features]])
        a = s.answer(v)
        reasons = s.guard.check(v[0])
        ood = bool(reasons)
        members = tuple(c for c, m in zip(SEVERITIES, a["sets"][0]) if m)
        single = len(members) == 1
        return Prediction(
            severity=members[0] if single and not ood else None, severity_set=members,
            best_guess=SEVERITIES[int(a["best"][0])],
            probabilities={c: float(p) for c, p in zip(SEVERITIES, a["proba"][0])},
            p_loosened=float(a["p_loosened"][0]), torque_nm=float(a["median"][0]),
            torque_interval_nm=(float(a["low"][0]), float(a["high"][0])), coverage=self.coverage,
            ood=ood, reasons=reasons, feature_set=s.name, confident=single and not ood)

    def predict_many(self, rows) -> list[Prediction]:
        """Predictions for a DataFrame (one row per assembly) or an iterable of feature dicts / curve lists."""
        if hasattr(rows, "to_dict") and hasattr(rows, "columns"):      # a pandas DataFrame
            rows = rows.to_dict(orient="records")
        return [self.predict(r) for r in rows]

    def predict_frame(self, frame: pd.DataFrame) -> pd.DataFrame:
        """Predictions as a frame: severity, best_guess, severity_set ('|'-joined), in_set_<class>,
        p_<class>, p_loosened, torque_nm, torque_low_nm, torque_high_nm, ood, reasons ('; '-joined),
        feature_set, confident. Vectorised per feature set."""
        import pandas as pd     # here, not at the top: predicting one clamp needs no pandas (0.25 s at start-up)

        out = pd.DataFrame(index=frame.index)
        out["severity"] = None
        out["best_guess"] = ""
        out["severity_set"] = ""
        for c in SEVERITIES:
            out[f"in_set_{c}"] = False
        for c in SEVERITIES:
            out[f"p_{c}"] = np.nan
        out["p_loosened"] = np.nan
        out["torque_nm"] = out["torque_low_nm"] = out["torque_high_nm"] = np.nan
        out["ood"] = True
        out["reasons"] = "no trained feature set is complete"
        out["feature_set"] = ""
        out["confident"] = False
        todo = np.ones(len(frame), dtype=bool)
        cols = {n: (frame[n].to_numpy(dtype=float) if n in frame else np.full(len(frame), np.nan))
                for n in FEATURE_NAMES}
        names = np.asarray(SEVERITIES, dtype=object)
        for s in self.set_models:
            X = np.column_stack([cols[n] for n in s.features])
            sel = todo & np.all(np.isfinite(X), axis=1)
            if not sel.any():
                continue
            todo &= ~sel
            Xs = X[sel]
            a = s.answer(Xs)
            reasons = ["; ".join(s.guard.check(r)) for r in Xs]
            ood = np.array([bool(r) for r in reasons])
            idx = frame.index[sel]
            single = a["sets"].sum(axis=1) == 1
            out.loc[idx, "best_guess"] = names[a["best"]]
            out.loc[idx, "severity"] = np.where(single & ~ood, names[np.argmax(a["sets"], axis=1)], None)
            out.loc[idx, "severity_set"] = ["|".join(names[m]) for m in a["sets"]]
            for j, c in enumerate(SEVERITIES):
                out.loc[idx, f"in_set_{c}"] = a["sets"][:, j]
                out.loc[idx, f"p_{c}"] = a["proba"][:, j]
            out.loc[idx, "p_loosened"] = a["p_loosened"]
            out.loc[idx, "torque_nm"] = a["median"]
            out.loc[idx, "torque_low_nm"] = a["low"]
            out.loc[idx, "torque_high_nm"] = a["high"]
            out.loc[idx, "ood"] = ood
            out.loc[idx, "reasons"] = reasons
            out.loc[idx, "feature_set"] = s.name
            out.loc[idx, "confident"] = single & ~ood
        for c in ["ood", "confident"] + [f"in_set_{c}" for c in SEVERITIES]:
            out[c] = out[c].astype(bool)
        return out

    def feature_units(self) -> dict[str, str]:
        """Unit of every feature any sub-model uses."""
        return {n: FEATURE_UNITS[n] for s in self.set_models for n in s.features}

    def __repr__(self) -> str:
        sets = ", ".join(f"{s.name}[{s.family}]" for s in self.set_models)
        return f"TrainedModel({sets})"
