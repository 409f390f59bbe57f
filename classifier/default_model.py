"""The model ``clamp predict`` uses when none is given.

A model trained on the default spec ships with the package (``classifier/shipped/default.clamp-model``).
Prediction uses it and never trains: if it is missing (a trimmed install) and none is cached,
:func:`default_model` raises :class:`MissingDefaultModel` saying how to get one, unless asked to build it
(``clamp predict --build-model``, explicit): then it is made from ``datasets/specs/default.toml`` (generate,
then train, with progress shown; tens of minutes) and cached in ``$CLAMP_CACHE`` (default ``~/.cache/clamp``).
"""
from __future__ import annotations

import sys
from pathlib import Path

from .errors import ClampError
from .resources import SHIPPED_MODEL as SHIPPED, data_file, installed_model, user_cache

DEFAULT_SPEC = data_file("specs/default.toml")


class MissingDefaultModel(ClampError):
    """No model was given and no default model is installed or cached."""


def cache_dir() -> Path:
    """``$CLAMP_CACHE``, default ``~/.cache/clamp``."""
    return user_cache()


def default_model_path(build: bool = False) -> Path:
    """Path of the default model file: the shipped one, else the cached one (which may not exist); with
    ``build``, a missing one is trained and cached first."""
    path = installed_model()
    if path.is_file() or not build:
        return path
    return _train_default(path)


def default_model(build: bool = False) -> Path:
    """The default model file, which exists; raises MissingDefaultModel (saying how to get one) when it is
    neither shipped nor cached and not ``build``."""
    path = default_model_path(build)
    if not path.is_file():
        raise MissingDefaultModel(
            f"no default model: {SHIPPED} is not installed and {path} does not exist; give a model with --model "
            f"MODEL (clamp train --data FILE --out MODEL), reinstall clamp-classifier, or let clamp predict "
            f"--build-model generate and train it once (tens of minutes, cached)")
    return path


def _train_default(target: Path) -> Path:
    # generation and training, only with --build-model: prediction never imports them otherwise
    from .generate.run import generate
    from .model import train
    from .model.persistence import save_model

    target.parent.mkdir(parents=True, exist_ok=True)
    data = target.with_name("default-train.parquet")
    print(f"no default model yet: generating {DEFAULT_SPEC.name} into {data} and training (once) ...", file=sys.stderr,
          flush=True)
    generate(str(DEFAULT_SPEC), str(data), resume=data.with_name(data.name + ".parts").exists())
    model = train([str(data)])
    save_model(model, target)
    return target
