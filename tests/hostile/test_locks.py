"""One writer per output (classifier/locks.py): a second writer refused in one line naming the first, a
killed writer's lock taken over, no row lost or repeated (issue 26)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from classifier.generate.storage import parts_dir
from classifier.locks import LockHeld, lock_path, writer_lock

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "datasets" / "specs" / "small.toml"


def _holder_process(target: Path) -> subprocess.Popen:
    """A process that takes the lock of ``target`` and sleeps; returns once it holds it."""
    code = ("import sys, time; from classifier.locks import writer_lock\n"
            f"with writer_lock({str(target)!r}):\n    print('held', flush=True); time.sleep(600)")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_second_writer_refused_naming_the_first_then_takes_over_after_a_kill(tmp_path):
    target = tmp_path / "out.parquet"
    proc = _holder_process(target)
    try:
        with pytest.raises(LockHeld) as err:
            with writer_lock(target):
                pass
        msg = str(err.value)
        assert f"pid {proc.pid}" in msg and "\n" not in msg and str(target) in msg, msg
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert lock_path(target).exists()                   # the killed holder left its file: a stale lock
    with writer_lock(target) as lock:
        assert lock.taken_over["pid"] == proc.pid       # taken over, and it says whose it was
    assert not lock_path(target).exists()


def test_lock_released_on_exception_and_reentrant_use_refused(tmp_path):
    target = tmp_path / "x"
    with pytest.raises(RuntimeError):
        with writer_lock(target):
            raise RuntimeError("boom")
    with writer_lock(target):
        with pytest.raises(LockHeld):                  # the same process opening it again is a second writer
            with writer_lock(target):
                pass


def test_generate_resume_while_another_run_writes_is_refused(tmp_path):
    """The issue's case: ``clamp generate --resume`` on an output another run is writing (today: internal
    error FileNotFoundError on a .tmp part, exit 3). Refused with exit 2 and one line naming the writer; the
    writer finishes with every sample once."""
    out = tmp_path / "g.parquet"
    spec = tmp_path / "s60.toml"                        # long enough (~10 s) for a second run to meet it
    spec.write_text(SMALL.read_text().replace("samples = 12", "samples = 60"))
    first = subprocess.Popen([sys.executable, "-m", "classifier.cli", "generate", "--spec", str(spec), "--out",
                              str(out), "--workers", "1", "--chunk-size", "1"], cwd=ROOT,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 120
        while len(list(parts_dir(out).glob("part-*.parquet"))) < 2 and time.time() < deadline:
            assert first.poll() is None, first.stderr.read()
            time.sleep(0.02)
        second = subprocess.run([sys.executable, "-m", "classifier.cli", "generate", "--spec", str(spec), "--out",
                                 str(out), "--workers", "1", "--resume"], cwd=ROOT, capture_output=True, text=True,
                                timeout=120)
        assert first.poll() is None, "the first run ended before the second started: the test proves nothing"
    finally:
        first.wait(timeout=300)
    lines = [ln for ln in second.stderr.splitlines() if ln.strip()]
    assert second.returncode == 2, second.stderr
    assert len(lines) == 1 and f"pid {first.pid}" in lines[0], second.stderr
    assert first.returncode == 0, first.stderr.read()
    samples = pq.read_table(out, columns=["sample"]).column("sample").to_pylist()
    assert sorted(samples) == list(range(60))         # every sample once: nothing lost, nothing repeated
    assert not lock_path(out).exists() and not parts_dir(out).exists()


def test_lock_file_names_this_process(tmp_path):
    import json
    with writer_lock(tmp_path / "y") as lock:
        info = json.loads(lock.path.read_text())
        assert info["pid"] == os.getpid() and info["host"]
