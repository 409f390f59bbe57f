"""The model ``clamp predict`` uses when none is given.

A model trained on the default spec ships with the package (``classifier/shipped/``). If it is
missing (a trimmed install), it is made on first use from ``datasets/specs/default.toml``
(generate, then train, with progress shown) and cached in ``$CLAMP_CACHE`` (default
``~/.cache/clamp``).
"""
from __future__ import annotations

from pathlib import Path

from .resources import data_file, user_cache

SHIPPED = Path(__file__).resolve().parent / "shipped" / "default.clamp-model"
#: The baseline model ``clamp predict --baseline`` uses (2,500 pairs of datasets/specs/pairs.toml).
SHIPPED_BASELINE = Path(__file__).resolve().parent / "shipped" / "baseline.clamp-baseline"
DEFAULT_SPEC = data_file("specs/default.toml")


def cache_dir() -> Path:
    """``$CLAMP_CACHE``, default ``~/.cache/clamp``."""
    return user_cache()


def default_model_path(build: bool = True) -> Path:
    """Path of the default model file; trains and caches it first if it ships nowhere and ``build``."""
    if SHIPPED.is_file():
        return SHIPPED
    cached = cache_dir() / "default.clamp-model"
    if cached.is_file() or not build:
        return cached
    return _train_default(cached)


def _train_default(target: Path) -> Path:
    from .generate.run import generate
    from .model import train
    from .model.persistence import save_model

    target.parent.mkdir(parents=True, exist_ok=True)
    data = target.with_name("default-train.parquet")
    print(f"no default model yet: generating {DEFAULT_SPEC.name} into {data} and training (once) ...", flush=True)
    generate(str(DEFAULT_SPEC), str(data), resume=data.with_name(data.name + ".parts").exists())
    model = train([str(data)])
    save_model(model, target)
    return target
