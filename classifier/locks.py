"""One writer per output: a lock file held by the process that writes (and resumes) a folder.

:func:`writer_lock` takes an exclusive ``fcntl.flock`` on ``<target>.lock`` without waiting and writes the
holder into it (pid, host, start time, command) so that a second writer is refused with one line naming the
first (:class:`LockHeld`, a :class:`~classifier.errors.ClampError`: exit status 2 at the command line). The
operating system releases a flock when its process dies, however it dies (SIGKILL included), so the lock of
a killed writer is stale by construction: the next writer takes it over (and says whose it was in
``lock.taken_over``). The lock file is removed on release. ``flock`` is per open file: two threads of one
process each opening the file exclude each other as well.

The check after locking (the path still names the locked file) closes the race in which a writer releases
and unlinks the lock file between another's open and flock.

Example
-------
>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "train.parquet"
>>> with writer_lock(out) as lock:
...     try:
...         with writer_lock(out):
...             pass
...     except LockHeld as exc:
...         print(str(exc).split(":")[1].strip())
another writer holds it
"""
from __future__ import annotations

import json
import os
import socket
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from .errors import ClampError


class LockHeld(ClampError):
    """Another process writes the same output (one line naming it)."""


@dataclass
class Lock:
    """A held lock: its file and, when the previous holder died without releasing, who that was."""

    path: Path
    taken_over: dict | None = None


def lock_path(target) -> Path:
    """The lock file of an output file or folder: ``<target>.lock`` beside it."""
    target = Path(target)
    return target.with_name(target.name + ".lock")


def _holder() -> dict:
    return {"pid": os.getpid(), "host": socket.gethostname(),
            "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "command": " ".join(sys.argv)[:200]}


def _read_holder(fd: int) -> dict | None:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        data = json.loads(os.read(fd, 4096) or b"null")
        return data if isinstance(data, dict) else None
    except (OSError, ValueError):
        return None


def _describe(holder: dict | None) -> str:
    if not holder:
        return "a process that has not yet written its name"
    return (f"pid {holder.get('pid')} on {holder.get('host')} since {holder.get('started_utc')} "
            f"({str(holder.get('command', ''))[:80]})")


def _acquire(path: Path) -> tuple[int, dict | None]:
    import fcntl  # POSIX only: imported where the lock is taken

    for _ in range(20):
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(fd)
            os.close(fd)
            raise LockHeld(f"{path.with_suffix('')}: another writer holds it: {_describe(holder)}; wait for it "
                           f"to finish (a lock of a process that died is taken over; lock file {path})") from None
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd, _read_holder(fd)
        os.close(fd)                    # released and unlinked under us: lock the new file
    raise LockHeld(f"{path}: could not take the lock (it keeps changing hands)")


@contextmanager
def writer_lock(target):
    """Hold the writer lock of ``target`` (a file or folder) for the ``with`` block; LockHeld at once when
    another live process holds it. Yields a :class:`Lock`."""
    path = lock_path(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, previous = _acquire(path)
    try:
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, json.dumps(_holder()).encode())
        os.fsync(fd)
        yield Lock(path, previous)
    finally:
        try:
            path.unlink()
        except FileNotFoundError:
            pass
        os.close(fd)                    # closing releases the flock
