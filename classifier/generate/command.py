"""``clamp generate --spec SPEC --out FILE [--workers N] [--scheduler ADDRESS] [--resume] [--chunk-size N]``

Makes a dataset (Parquet) from a spec: every sample run through the ClampPipe FMU on the spec's rig
protocol. Local processes by default (one per core), or a Dask cluster with ``--scheduler``. Finished
chunks are saved as they come (``FILE.parts/``); after an interruption (Ctrl-C, kill) ``--resume``
completes the run with no sample lost or repeated. The FMU is copied into ``FILE.parts/`` when the run
starts, so a resumed run uses the very same FMU.

Example
-------
    clamp generate --spec datasets/specs/small.toml --out out/small.parquet --workers 2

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


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def default_chunk_size(samples: int) -> int:
    """Samples per part file: about 64 chunks, 1..50 samples each."""
    return max(1, min(50, -(-samples // 64)))


def _user_error(message: str):
    from ..cli import UserError

    return UserError(message)


def _start(folder: Path, spec, chunk_size: int) -> dict:
    """A new run: copy the FMU in, write the manifest."""
    from .. import __version__
    from ..fmu import FmuBuildError, fmu_identity, fmu_path

    try:
        source = fmu_path(2)
    except FmuBuildError as exc:
        raise _user_error(str(exc).splitlines()[0]) from None
    folder.mkdir(parents=True, exist_ok=True)
    fmu_copy = folder / "ClampPipe-fmi2.fmu"
    shutil.copyfile(source, fmu_copy)
    ident = fmu_identity(fmu_copy)
    from .storage import write_manifest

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
    :func:`default_chunk_size`; a resumed run keeps its own). progress : tqdm bar (default: only on a
    terminal). on_chunk : called with (i0, i1) after each chunk is saved.

    Returns a summary: out, samples, status_counts, seconds, samples_per_s, resumed_from.
    Raises classifier.cli.UserError for a bad spec or bad arguments.
    """
    from .execute import run_dask, run_local
    from .sampling import check_against_law
    from .spec import SpecError, load_spec
    from .storage import done_chunks, merge, parts_dir, read_manifest, read_metadata, schema_for, write_part

    try:
        spec = load_spec(spec_path)
        check_against_law(spec)
    except SpecError as exc:
        raise _user_error(str(exc)) from None
    out = Path(out)
    if not out.parent.is_dir():
        raise _user_error(f"--out {out}: folder {out.parent} does not exist")
    if workers is not None and workers < 1:
        raise _user_error(f"--workers {workers}: must be >= 1")
    if chunk_size is not None and chunk_size < 1:
        raise _user_error(f"--chunk-size {chunk_size}: must be >= 1")
    folder = parts_dir(out)
    manifest = read_manifest(folder)
    if manifest is not None and not resume:
        raise _user_error(f"{folder} holds an unfinished run: add --resume to complete it, or delete the folder")
    if manifest is not None and manifest["spec_sha256"] != spec.sha256:
        raise _user_error(f"--resume: {spec_path} is not the spec {folder} was started with "
                          f"(SHA-256 {manifest['spec_sha256'][:12]}...); use that spec or delete the folder")
    if manifest is None and resume and out.is_file():
        meta = read_metadata(out)
        if meta.get("spec_sha256") != spec.sha256:
            raise _user_error(f"--resume: {out} exists and was made from another spec")
        counts = json.loads(meta.get("status_counts", "{}"))
        return {"out": str(out), "samples": spec.samples, "status_counts": counts, "seconds": 0.0,
                "samples_per_s": float("nan"), "resumed_from": spec.samples}
    if manifest is None:
        manifest = _start(folder, spec, chunk_size or default_chunk_size(spec.samples))
    for leftover in folder.glob("*.tmp"):  # a write that an interruption cut short
        leftover.unlink()

    size = manifest["chunk_size"]
    chunks = [(i, min(i + size, spec.samples)) for i in range(0, spec.samples, size)]
    done = done_chunks(folder)
    todo = [c for c in chunks if c not in done]
    resumed_from = sum(i1 - i0 for i0, i1 in done)
    schema = schema_for(spec)
    fmu_file = str(folder / manifest["fmu_file"])
    if scheduler is not None:
        stream = run_dask(spec.text, spec.path, fmu_file, todo, scheduler)
    else:
        stream = run_local(spec.text, spec.path, fmu_file, todo, workers or default_workers())

    from tqdm import tqdm

    show = sys.stderr.isatty() if progress is None else progress
    t0 = time.perf_counter()
    with tqdm(total=spec.samples, initial=resumed_from, unit="sample", disable=not show, smoothing=0.05,
              desc=spec.name, dynamic_ncols=True) as bar:
        try:
            for i0, i1, rows in stream:
                write_part(folder, i0, i1, rows, schema)
                bar.update(i1 - i0)
                if on_chunk is not None:
                    on_chunk(i0, i1)
        finally:
            stream.close()
    seconds = time.perf_counter() - t0
    counts = merge(folder, out, spec, manifest)
    ran = spec.samples - resumed_from
    return {"out": str(out), "samples": spec.samples, "status_counts": counts, "seconds": seconds,
            "samples_per_s": ran / seconds if seconds > 0 else float("nan"), "resumed_from": resumed_from}


def cmd_generate(args) -> int:
    """The ``generate`` subcommand; exit status 0, 130 when interrupted (the run can be resumed)."""
    if args.scheduler and args.workers is not None:
        raise _user_error("--workers and --scheduler exclude each other (the cluster has its own workers)")
    try:
        s = generate(args.spec, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                     chunk_size=args.chunk_size)
    except KeyboardInterrupt:
        print(f"clamp generate: interrupted; finished chunks are kept in {args.out}.parts; "
              f"run the same command with --resume to complete it", file=sys.stderr)
        return 130
    counts = ", ".join(f"{k} {v}" for k, v in sorted(s["status_counts"].items()))
    if s["resumed_from"] == s["samples"] and s["seconds"] == 0.0:
        print(f"{s['out']} is already complete ({counts})")
    else:
        print(f"wrote {s['samples']} samples ({counts}) to {s['out']} in {s['seconds']:.1f} s "
              f"({s['samples_per_s']:.1f} samples/s{'; resumed at ' + str(s['resumed_from']) if s['resumed_from'] else ''})")
    return 0


def add_generate_parser(subparsers):
    """Register ``generate`` on an argparse subparsers object; returns its parser."""
    g = subparsers.add_parser("generate", help="make a dataset: clamps sampled from a spec, run through the FMU",
                              description="Make a Parquet dataset from a spec (datasets/specs/README.md).")
    g.add_argument("--spec", required=True, help="spec file (TOML), e.g. datasets/specs/default.toml")
    g.add_argument("--out", required=True, help="Parquet file to write")
    g.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on the Dask cluster at ADDRESS (e.g. tcp://host:8786) instead of locally")
    g.add_argument("--resume", action="store_true", help="complete an interrupted run of the same spec")
    g.add_argument("--chunk-size", type=int, default=None, help="samples per saved chunk (default: ~1/64 of the run, <= 50)")
    g.set_defaults(func=cmd_generate)
    return g
