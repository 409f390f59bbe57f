"""Run chunks of samples: in this process, on a local process pool, or on a Dask cluster.

Each worker loads the FMU once (a per-thread :class:`ClampPipe` cached by the FMU's SHA-256) and parses
the spec once; a chunk is a range of sample indices and comes back as a list of rows. The FMU travels
by itself: local workers get its path, Dask workers its bytes (scattered once), written to a
temporary file on the worker.

Every executor is an iterator of ``(i0, i1, rows)`` in completion order, over the chunks asked for.

Example
-------
>>> for i0, i1, rows in run_local(spec.text, spec.path, fmu_file, [(0, 4), (4, 8)], workers=2):
...     print(i0, i1, len(rows))                                      # doctest: +SKIP
"""
from __future__ import annotations

import hashlib
import os
import signal
import tempfile
import threading
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing import get_context
from typing import Iterable, Iterator

from ..fmu import ClampPipe
from ..resources import file_sha256
from .pairs import simulate_pair
from .simulate import simulate_sample
from .spec import parse_spec

_local = threading.local()


def _worker_state(spec_text: str, spec_path: str, fmu_file: str, fmu_sha: str):
    cache = getattr(_local, "cache", None)
    if cache is None:
        cache = _local.cache = {}
    key = (hashlib.sha256(spec_text.encode()).hexdigest(), fmu_sha)
    if key not in cache:
        for old in cache.values():
            old[1].close()
        cache.clear()
        cache[key] = (parse_spec(spec_text, spec_path), ClampPipe(fmi_version=2, path=fmu_file))
    return cache[key]


def run_chunk(spec_text: str, spec_path: str, fmu_file: str, fmu_sha: str, i0: int, i1: int) -> list[dict]:
    """Rows of samples i0..i1-1 (pairs of sessions for a spec with ``[pairs]``)."""
    spec, fmu = _worker_state(spec_text, spec_path, fmu_file, fmu_sha)
    row_of = simulate_pair if spec.pairs is not None else simulate_sample
    return [row_of(spec, i, fmu) for i in range(i0, i1)]


def _ignore_sigint():
    # Ctrl-C is the parent's business: it stops the pool; workers must not die mid-chunk with a traceback
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_local(spec_text: str, spec_path: str, fmu_file: str, chunks: Iterable[tuple[int, int]],
              workers: int = 1) -> Iterator[tuple[int, int, list[dict]]]:
    """Run ``chunks`` here (workers == 1) or on ``workers`` spawned processes."""
    chunks = list(chunks)
    sha = file_sha256(fmu_file)
    if workers <= 1:
        for i0, i1 in chunks:
            yield i0, i1, run_chunk(spec_text, spec_path, fmu_file, sha, i0, i1)
        return
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"), initializer=_ignore_sigint)
    clean = False
    try:
        pending = {pool.submit(run_chunk, spec_text, spec_path, fmu_file, sha, i0, i1): (i0, i1)
                   for i0, i1 in chunks}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                i0, i1 = pending.pop(fut)
                yield i0, i1, fut.result()
        clean = True
    finally:
        if clean:
            pool.shutdown(wait=True)
        else:  # interrupted or failed: stop now, the finished chunks are on disk already
            procs = list((pool._processes or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:
                p.terminate()
            for p in procs:
                p.join(5)


def _dask_chunk(spec_text: str, spec_path: str, fmu_bytes: bytes, fmu_sha: str, i0: int, i1: int) -> list[dict]:
    """A chunk on a Dask worker: the FMU bytes are written once per worker process to a temp file."""
    path = os.path.join(tempfile.gettempdir(), f"clamp-fmu-{fmu_sha[:16]}-{os.getpid()}.fmu")
    if not os.path.isfile(path):
        tmp = f"{path}.{threading.get_ident()}.tmp"
        with open(tmp, "wb") as f:
            f.write(fmu_bytes)
        os.replace(tmp, path)
    return run_chunk(spec_text, spec_path, path, fmu_sha, i0, i1)


def run_dask(spec_text: str, spec_path: str, fmu_file: str, chunks: Iterable[tuple[int, int]],
             address) -> Iterator[tuple[int, int, list[dict]]]:
    """Run ``chunks`` on the Dask cluster at ``address`` (a scheduler address or a Cluster object)."""
    from distributed import Client, as_completed  # the optional "cluster" extra: only for a Dask run

    with open(fmu_file, "rb") as f:
        blob = f.read()
    sha = hashlib.sha256(blob).hexdigest()
    with Client(address, set_as_default=False) as client:
        fmu_future = client.scatter(blob, broadcast=True, hash=False)
        futures = {}
        for i0, i1 in chunks:
            fut = client.submit(_dask_chunk, spec_text, spec_path, fmu_future, sha, i0, i1, pure=False)
            futures[fut] = (i0, i1)
        try:
            for fut in as_completed(futures, loop=client.loop):
                i0, i1 = futures[fut]
                yield i0, i1, fut.result()
        finally:
            client.cancel(list(futures))
