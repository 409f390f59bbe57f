"""A trained model (one sub-model per feature set) and its predictions.

Example
-------
>>> from classifier.model import train                                     # doctest: +SKIP
>>> model = train(["train.parquet"])                                        # doctest: +SKIP
>>> p = model.predict({"f_res_lo_hz": 135.7, ...})                          # doctest: +SKIP
>>> p.severity, p.probabilities, p.torque_nm, p.torque_interval_nm, p.ood   # doctest: +SKIP
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from ..curves import TransmissibilityCurve
from ..features import FEATURE_NAMES, FEATURE_UNITS, compute_features
from .dataset import SEVERITIES


def _num(v) -> float:
    """A feature value as float; NaN for None, missing or non-numeric."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


@dataclass
class Prediction:
    """What the model says about one assembly.

    severity : ``"severe"``, ``"loose"``, ``"tight"``, or None when the features are out of the training domain
        (no confident class is given then).
    best_guess : the most probable class, whatever the domain check says.
    probabilities : class -> probability (calibrated on held-out folds of the training data).
    torque_nm : torque estimate (N m); torque_interval_nm : (low, high) at ``interval_level``.
    ood : out of the training domain; reasons : one line each (which feature, how far).
    feature_set : the feature set (sub-model) used, chosen by which features are finite.
    confident : in domain and the top probability >= the model's ``min_confidence``.
    """

    severity: str | None
    best_guess: str
    probabilities: dict[str, float]
    torque_nm: float
    torque_interval_nm: tuple[float, float]
    interval_level: float
    ood: bool
    reasons: list[str] = field(default_factory=list)
    feature_set: str = ""
    confident: bool = False

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class SetModel:
    """Models for one feature set: ordinal classifier, conformal regressor, domain guard, CV record."""

    name: str
    features: list[str]
    classifier: object
    regressor: object
    guard: object
    classifier_family: str
    regressor_family: str
    cv: dict

    def to_payload(self) -> dict:
        return {"name": self.name, "features": list(self.features), "classifier": self.classifier,
                "regressor": self.regressor, "guard": self.guard, "classifier_family": self.classifier_family,
                "regressor_family": self.regressor_family}


class TrainedModel:
    """Severity + torque model over nested feature sets (richest first).

    Parameters
    ----------
    set_models : list of :class:`SetModel`, richest feature set first.
    interval_level : nominal coverage of the torque intervals (e.g. 0.9).
    min_confidence : top probability below which a prediction is marked not confident.
    info : training provenance (data files, spec hashes, versions) and metrics (CV, held-out).
    """

    def __init__(self, set_models: Sequence[SetModel], interval_level: float = 0.9, min_confidence: float = 0.6,
                 info: dict | None = None):
        self.set_models = list(set_models)
        self.interval_level = interval_level
        self.min_confidence = min_confidence
        self.info = dict(info or {})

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
        if isinstance(x, pd.Series):
            x = x.to_dict()
        if not isinstance(x, Mapping):
            raise TypeError("predict takes a feature dict or a list of TransmissibilityCurve")
        s = self._choose(x)
        if s is None:
            have = [n for n in FEATURE_NAMES if np.isfinite(_num(x.get(n)))]
            need = self.set_models[-1].features
            missing = [n for n in need if n not in have]
            nan3 = {c: float("nan") for c in SEVERITIES}
            return Prediction(None, "", nan3, float("nan"), (float("nan"), float("nan")), self.interval_level, True,
                              [f"no trained feature set is complete; the smallest ({self.set_models[-1].name}) "
                               f"misses {', '.join(missing)}"], "", False)
        v = np.array([[_num(x[n]) for n in s.features]])
        proba = s.classifier.predict_proba(v)[0]
        torque = float(s.regressor.predict(v)[0])
        lo, hi = s.regressor.predict_interval(v)
        reasons = s.guard.check(v[0])
        best = SEVERITIES[int(np.argmax(proba))]
        ood = bool(reasons)
        return Prediction(
            severity=None if ood else best, best_guess=best,
            probabilities={c: float(p) for c, p in zip(SEVERITIES, proba)},
            torque_nm=torque, torque_interval_nm=(float(lo[0]), float(hi[0])), interval_level=self.interval_level,
            ood=ood, reasons=reasons, feature_set=s.name,
            confident=(not ood) and float(np.max(proba)) >= self.min_confidence)

    def predict_many(self, rows) -> list[Prediction]:
        """Predictions for a DataFrame (one row per assembly) or an iterable of feature dicts / curve lists."""
        if isinstance(rows, pd.DataFrame):
            rows = rows.to_dict(orient="records")
        return [self.predict(r) for r in rows]

    def predict_frame(self, frame: pd.DataFrame) -> pd.DataFrame:
        """Predictions as a frame: severity, best_guess, p_<class>, torque_nm, torque_low_nm, torque_high_nm,
        ood, reasons ('; '-joined), feature_set, confident. Vectorised per feature set."""
        out = pd.DataFrame(index=frame.index)
        out["severity"] = None
        out["best_guess"] = ""
        for c in SEVERITIES:
            out[f"p_{c}"] = np.nan
        out["torque_nm"] = out["torque_low_nm"] = out["torque_high_nm"] = np.nan
        out["ood"] = True
        out["reasons"] = "no trained feature set is complete"
        out["feature_set"] = ""
        out["confident"] = False
        todo = np.ones(len(frame), dtype=bool)
        cols = {n: (frame[n].to_numpy(dtype=float) if n in frame else np.full(len(frame), np.nan))
                for n in FEATURE_NAMES}
        for s in self.set_models:
            X = np.column_stack([cols[n] for n in s.features])
            sel = todo & np.all(np.isfinite(X), axis=1)
            if not sel.any():
                continue
            todo &= ~sel
            Xs = X[sel]
            proba = s.classifier.predict_proba(Xs)
            lo, hi = s.regressor.predict_interval(Xs)
            reasons = ["; ".join(s.guard.check(r)) for r in Xs]
            idx = frame.index[sel]
            best = np.asarray(SEVERITIES, dtype=object)[np.argmax(proba, axis=1)]
            ood = np.array([bool(r) for r in reasons])
            out.loc[idx, "best_guess"] = best
            out.loc[idx, "severity"] = np.where(ood, None, best)
            for j, c in enumerate(SEVERITIES):
                out.loc[idx, f"p_{c}"] = proba[:, j]
            out.loc[idx, "torque_nm"] = s.regressor.predict(Xs)
            out.loc[idx, "torque_low_nm"] = lo
            out.loc[idx, "torque_high_nm"] = hi
            out.loc[idx, "ood"] = ood
            out.loc[idx, "reasons"] = reasons
            out.loc[idx, "feature_set"] = s.name
            out.loc[idx, "confident"] = (~ood) & (proba.max(axis=1) >= self.min_confidence)
        out["ood"] = out["ood"].astype(bool)
        out["confident"] = out["confident"].astype(bool)
        return out

    def feature_units(self) -> dict[str, str]:
        """Unit of every feature any sub-model uses."""
        return {n: FEATURE_UNITS[n] for s in self.set_models for n in s.features}

    def __repr__(self) -> str:
        sets = ", ".join(f"{s.name}[{s.classifier_family}/{s.regressor_family}]" for s in self.set_models)
        return f"TrainedModel({sets})"
