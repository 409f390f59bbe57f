"""Severity classifier and torque regressor trained on simulated assemblies.

Public API::

    from classifier.model import train, load_model, save_model, load_dataset
    model = train(["train.parquet"])             # TrainedModel
    p = model.predict(curves_or_feature_dict)    # Prediction: severity, probabilities, torque, interval, ood
    save_model(model, "clamp.clamp-model"); model = load_model("clamp.clamp-model")
"""
from .dataset import SEVERITIES, SEVERITY_THRESHOLDS_NM, Dataset, load_dataset, severity_of
from .evaluate import evaluate_model, severity_metrics, torque_metrics
from .persistence import FORMAT_VERSION, ModelFileError, load_model, read_manifest, save_model
from .trained import Prediction, TrainedModel
from .train import train

__all__ = ["SEVERITIES", "SEVERITY_THRESHOLDS_NM", "Dataset", "load_dataset", "severity_of", "evaluate_model",
           "severity_metrics", "torque_metrics", "FORMAT_VERSION", "ModelFileError", "load_model", "read_manifest",
           "save_model", "Prediction", "TrainedModel", "train"]
