"""Severity classifier and torque regressor trained on simulated assemblies.

Public API::

    from classifier.model import train, load_model, save_model, load_dataset
    model = train(["train.parquet"])             # TrainedModel
    p = model.predict(curves_or_feature_dict)    # Prediction: severity, probabilities, torque, interval, ood
    save_model(model, "clamp.clamp-model"); model = load_model("clamp.clamp-model")

The names are imported on first use (PEP 562), not with the package: importing one module of it (e.g.
``classifier.model.persistence`` to predict through a model file's numpy part) then costs that module's
imports only, not scikit-learn's and pandas' (about 1 s at start-up; ``benchmarks/bench_startup.py``).
"""
from __future__ import annotations

import sys
import types

from ..lazy import lazy_exports

#: public name -> the module of this package that defines it
_EXPORTS = {
    "SEVERITIES": "dataset", "SEVERITY_THRESHOLDS_NM": "dataset", "Dataset": "dataset",
    "load_dataset": "dataset", "severity_of": "dataset",
    "evaluate_model": "evaluate", "severity_metrics": "evaluate", "torque_metrics": "evaluate",
    "FORMAT_VERSION": "persistence", "ModelFileError": "persistence", "load_model": "persistence",
    "load_predictor": "persistence", "read_manifest": "persistence", "save_model": "persistence",
    "Prediction": "trained", "TrainedModel": "trained",
    "train": "train",
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)


class _Package(types.ModuleType):
    """``classifier.model.train`` stays the function when the submodule of the same name is first imported
    (the import system then sets the package attribute to the module; the eager package rebound it to the
    function right after, and code relies on ``from classifier.model import train`` being the function)."""

    def __setattr__(self, name, value):
        if name == "train" and isinstance(value, types.ModuleType) and hasattr(value, "train"):
            value = value.train
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
