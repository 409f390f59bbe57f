"""Make a dataset (Parquet) from a spec: :func:`generate`, the library side of ``clamp generate``.

Every sample is run through the ClampPipe FMU on the spec's rig protocol. Local processes by default (one
per core), or a Dask cluster (``scheduler``). Finished chunks are saved as they come (``FILE.parts/``);
after an interruption (Ctrl-C, kill) ``resume=True`` completes the run with no sample lost or repeated.
The FMU is copied into ``FILE.parts/`` when the run starts, so a resumed run uses the very same FMU.
One writer per output: the run holds ``FILE.lock`` (:mod:`classifier.locks`); a second run or ``--resume``
of the same output while it writes is refused with one line naming it; the lock of a killed run is taken over.
Bad input raises :class:`GenerateError` or :class:`classifier.generate.spec.SpecError` (both
:class:`classifier.errors.ClampError`, one line); the command line is :mod:`classifier.cli.generate`.

Example
-------
>>> summary = generate("datasets/specs/small.toml", "out/small.parquet", workers=2)   # doctest: +SKIP
>>> summary["status_counts"]                                                        # doctest: +SKIP
{'ok': 12}
"""
from __future__ import annotations

import json
import os
import shutil
import sys
import time
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable

from tqdm import tqdm

from .. import __version__
from ..errors import ClampError
from ..fmu import fmu_identity, fmu_path
from ..locks import writer_lock
from .execute import run_dask, run_local
from .sampling import check_against_law
from .progress import ProgressLines
from .spec import Spec, load_spec
from .storage import (done_chunks, merge, parts_dir, read_manifest, read_metadata, schema_for, write_manifest,
                      write_part)


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def default_chunk_size(samples: int) -> int:
    """Samples per part file: about 64 chunks, 1..50 samples each."""
    return max(1, min(50, -(-samples // 64)))


class GenerateError(ClampError, ValueError):
    """A bad argument of :func:`generate` or a run that cannot go on as asked (one line)."""


def _user_error(message: str) -> GenerateError:
    return GenerateError(message)


def _start(folder: Path, spec: Spec, chunk_size: int) -> dict:
    """A new run: copy the FMU in, write the manifest."""
    source = fmu_path(2)     # FmuBuildError (a ClampError) if it cannot be built
    folder.mkdir(parents=True, exist_ok=True)
    fmu_copy = folder / "ClampPipe-fmi2.fmu"
    shutil.copyfile(source, fmu_copy)
    ident = fmu_identity(fmu_copy)
    manifest = {"spec_sha256": spec.sha256, "seed": spec.seed, "samples": spec.samples, "chunk_size": chunk_size,
                "fmu_file": fmu_copy.name, "fmu_sha256": ident["fmu_sha256"], "fmu_guid": ident["guid"],
                "fmi_version": ident["fmi_version"], "package_version": __version__,
                "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds")}
    write_manifest(folder, manifest)
    return manifest


def generate(spec_path: str | os.PathLike, out: str | os.PathLike, *, workers: int | None = None,
             scheduler=None, resume: bool = False, chunk_size: int | None = None,
             progress: bool | None = None,
             on_chunk: Callable[[int, int], None] | None = None) -> dict:
    """Make (or, with ``resume``, complete) the dataset ``out`` from the spec file ``spec_path``.

    workers : local processes (default: one per core; 1 runs in this process). scheduler : a Dask
    scheduler address (or Cluster) instead. chunk_size : samples per part file (default
    :func:`default_chunk_size`; a resumed run keeps its own). progress : ``None`` (default) or ``True``: a
    tqdm bar on a terminal, else progress lines on stderr with counts and the time left
    (:class:`~classifier.generate.progress.ProgressLines`); ``False``: none. on_chunk : called with
    (i0, i1) after each chunk is saved.

    Returns a summary: out, samples, status_counts, seconds, samples_per_s, resumed_from.
    out : the Parquet file; its folder is created if missing.

    Raises SpecError for a bad spec, GenerateError for bad arguments, FmuBuildError if the FMU cannot
    be built (all :class:`classifier.errors.ClampError`).
    """
    spec = load_spec(spec_path)          # SpecError, one line
    check_against_law(spec)
    out = Path(out)
    _check_arguments(out, workers, chunk_size)
    with writer_lock(out):               # one writer per output: a second run (or --resume) is refused
        return _generate(spec, spec_path, out, workers, scheduler, resume, chunk_size, progress, on_chunk)


def _generate(spec: Spec, spec_path, out: Path, workers, scheduler, resume: bool, chunk_size, progress,
              on_chunk) -> dict:
    """:func:`generate` once the output's writer lock is held."""
    folder = parts_dir(out)
    manifest = _manifest(spec, spec_path, out, folder, resume, chunk_size)
    if manifest is None:                 # a finished run, asked to resume: nothing to do
        counts = json.loads(read_metadata(out).get("status_counts", "{}"))
        return {"out": str(out), "samples": spec.samples, "status_counts": counts, "seconds": 0.0,
                "samples_per_s": float("nan"), "resumed_from": spec.samples}
    size = manifest["chunk_size"]
    chunks = [(i, min(i + size, spec.samples)) for i in range(0, spec.samples, size)]
    done = done_chunks(folder)
    todo = [c for c in chunks if c not in done]
    resumed_from = sum(i1 - i0 for i0, i1 in done)
    fmu_file = str(folder / manifest["fmu_file"])
    if scheduler is not None:
        stream = run_dask(spec.text, spec.path, fmu_file, todo, scheduler)
    else:
        stream = run_local(spec.text, spec.path, fmu_file, todo, workers or default_workers())
    seconds = _save_chunks(stream, spec, folder, resumed_from, progress, on_chunk)
    counts = merge(folder, out, spec, manifest)
    ran = spec.samples - resumed_from
    return {"out": str(out), "samples": spec.samples, "status_counts": counts, "seconds": seconds,
            "samples_per_s": ran / seconds if seconds > 0 else float("nan"), "resumed_from": resumed_from}


def _check_arguments(out: Path, workers: int | None, chunk_size: int | None) -> None:
    """GenerateError for an output that cannot be a file or a count below one."""
    if out.parent.exists() and not out.parent.is_dir():
        raise _user_error(f"--out {out}: {out.parent} is a file, not a folder")
    if out.is_dir():
        raise _user_error(f"--out {out} is a folder; give a file name, e.g. {out / 'train.parquet'}")
    if workers is not None and workers < 1:
        raise _user_error(f"--workers {workers}: must be >= 1")
    if chunk_size is not None and chunk_size < 1:
        raise _user_error(f"--chunk-size {chunk_size}: must be >= 1")


def _manifest(spec: Spec, spec_path, out: Path, folder: Path, resume: bool, chunk_size: int | None) -> dict | None:
    """The manifest of the run to make or complete (a new run is started here), or None when ``resume``
    finds ``out`` finished already. GenerateError for a run that cannot go on as asked."""
    manifest = read_manifest(folder)
    if manifest is not None and not resume:
        raise _user_error(f"{folder} holds an unfinished run: add --resume to complete it, or delete the folder")
    if manifest is not None and manifest["spec_sha256"] != spec.sha256:
        raise _user_error(f"--resume: {spec_path} is not the spec {folder} was started with "
                          f"(SHA-256 {manifest['spec_sha256'][:12]}...); use that spec or delete the folder")
    if manifest is None and resume and out.is_file():
        if read_metadata(out).get("spec_sha256") != spec.sha256:
            raise _user_error(f"--resume: {out} exists and was made from another spec")
        return None
    if manifest is None:
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _user_error(f"--out {out}: cannot create {out.parent}: {exc.strerror or exc}") from None
        manifest = _start(folder, spec, chunk_size or default_chunk_size(spec.samples))
    for leftover in folder.glob("*.tmp"):  # a write that an interruption cut short
        leftover.unlink()
    return manifest


def _progress(spec: Spec, resumed_from: int, bar: bool, lines: bool):
    """A tqdm bar on a terminal, plain progress lines elsewhere (a log, a pipe, CI), or nothing."""
    if lines:
        return ProgressLines(spec.samples, f"clamp generate {spec.name}", "samples", initial=resumed_from)
    return tqdm(total=spec.samples, initial=resumed_from, unit="sample", disable=not bar, smoothing=0.05,
                desc=spec.name, dynamic_ncols=True)


def _save_chunks(stream, spec: Spec, folder: Path, resumed_from: int, progress: bool | None,
                 on_chunk: Callable[[int, int], None] | None) -> float:
    """Write each chunk of ``stream`` as a part file as it comes, with a progress bar; returns the seconds."""
    schema = schema_for(spec)
    show = progress is not False
    t0 = time.perf_counter()
    with _progress(spec, resumed_from, show and sys.stderr.isatty(), show and not sys.stderr.isatty()) as bar:
        try:
            for i0, i1, rows in stream:
                write_part(folder, i0, i1, rows, schema)
                bar.update(i1 - i0)
                if on_chunk is not None:
                    on_chunk(i0, i1)
        finally:
            stream.close()
    return time.perf_counter() - t0
