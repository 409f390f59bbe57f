"""The protocol study's data: four generated files per candidate protocol, cached and resumable.

For each candidate (:mod:`classifier.studies.protocol_study_specs`) the study needs a single-session training
and test set and a paired training and test set. :func:`ensure_data` writes their specs and generates them
under ``ROOT/<candidate>/`` (``train.parquet``, ``test.parquet``, ``pairs_train.parquet``,
``pairs_test.parquet``, each beside its ``.toml``) with :func:`classifier.generate.run.generate`: a file
already made from the same spec is reused, an interrupted one is completed (``resume``), so the study can be
stopped and started again at no cost. The seeds are fixed (:data:`~classifier.studies.protocol_study_specs.SEEDS`):
every candidate's files hold the same assemblies.

Example
-------
>>> paths = ensure_data(CANDIDATES["paper"], Sizes(600, 400, 600, 400))          # doctest: +SKIP
>>> sorted(paths)                                                              # doctest: +SKIP
['pairs_test', 'pairs_train', 'test', 'train']
"""
from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..generate.run import generate
from ..generate.storage import parts_dir
from .protocol_study_specs import SEEDS, Candidate, spec_text

#: where the study caches its data (relative to the working directory)
ROOT = Path("datasets/generated/protocol_study")


@dataclass(frozen=True)
class Sizes:
    """Assemblies per file: single-session train and test, pairs train and test."""

    train: int
    test: int
    pairs_train: int
    pairs_test: int

    def __post_init__(self):
        for k, v in self.__dict__.items():
            if not (isinstance(v, int) and v >= 1):
                raise ValueError(f"Sizes.{k} = {v!r}: need an integer >= 1")


def _write_if_changed(path: Path, text: str) -> None:
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def ensure_data(c: Candidate, sizes: Sizes, root: Path | str = ROOT, workers: int = 2,
                seeds: dict | None = None, log: Callable[[str], None] | None = None) -> dict[str, Path]:
    """Generate (or reuse, or complete) the four files of candidate ``c``; returns {role: parquet path}.

    A cached file made from another spec (other sizes or seeds) is regenerated: its parts folder and file
    are replaced, never silently reused."""
    log = log or (lambda s: None)
    seeds = dict(SEEDS if seeds is None else seeds)
    folder = Path(root) / c.name
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for role, n in (("train", sizes.train), ("test", sizes.test), ("pairs_train", sizes.pairs_train),
                    ("pairs_test", sizes.pairs_test)):
        spec = folder / f"{role}.toml"
        parquet = folder / f"{role}.parquet"
        text = spec_text(c, n, seeds[role], paired=role.startswith("pairs"))
        if spec.is_file() and spec.read_text(encoding="utf-8") != text:
            _discard(parquet)
        _write_if_changed(spec, text)
        s = generate(spec, parquet, workers=workers, resume=True, progress=False)
        if s["resumed_from"] < s["samples"]:
            log(f"  {c.name}/{role}: {s['samples']} samples in {s['seconds']:.0f} s {s['status_counts']}")
        out[role] = parquet
    return out


def _discard(parquet: Path) -> None:
    """Remove a cached file and its parts folder (made from another spec)."""
    if parquet.is_file():
        parquet.unlink()
    parts = parts_dir(parquet)
    if parts.is_dir():
        shutil.rmtree(parts)
