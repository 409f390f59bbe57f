"""Remote execution with Ecos's proxyfmu: the EngineCasing + ClampPipe system with each FMU in its
own process (Unix-domain sockets), and through a ``proxyfmu boot`` server over TCP on 127.0.0.1 (the
client uploads the FMU to the server, which starts one process per instance). The same numbers as
the FMUs loaded into the engine's own process: the FMUs, steps and coupling are the same, only the
transport differs, so the results must be equal to the bit.

The boot server listens on every interface (0.0.0.0, checked with ss) and its instances on ports
7000-9999; the test connects to 127.0.0.1 only and stops the server at the end.
"""
import json
import os
import select
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from classifier.fmu import fmu_path

from .engines import proxyfmu_executable

H, STEPS = 1e-4, 500
WORKER = Path(__file__).resolve().parent / "ecos_worker.py"


def run_system(uri_of, cwd, timeout: float = 60.0) -> np.ndarray:
    """The coupled system in Ecos (a subprocess, bounded by ``timeout`` s), each FMU loaded from
    ``uri_of(path)``; x after every step."""
    job = dict(casing=uri_of(fmu_path(2, model="EngineCasing")), clamp=uri_of(fmu_path(3)), step=H, steps=STEPS)
    proc = subprocess.run([sys.executable, str(WORKER)], input=json.dumps(job), capture_output=True, text=True,
                          timeout=timeout, cwd=cwd)    # proxyfmu writes logs/<instance>.txt there
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["ok"] and out["t"] == pytest.approx(H * STEPS)
    return np.array(out["x"])


@pytest.fixture(scope="module")
def in_process(ecospy, tmp_path_factory):
    return run_system(os.fspath, tmp_path_factory.mktemp("direct"))


def free_loopback_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_serving(proc: subprocess.Popen, timeout: float = 10.0) -> str:
    """Read the boot server's log until it says it serves (a probe connection would not do: the
    server ends its accept loop on a connection that sends no request)."""
    end, text = time.monotonic() + timeout, ""
    while time.monotonic() < end and "Boot application serving" not in text:
        ready, _, _ = select.select([proc.stdout], [], [], 0.1)
        if ready:
            line = proc.stdout.readline()
            if not line:
                raise RuntimeError(f"proxyfmu boot exited ({proc.poll()}): {text}")
            text += line
    if "Boot application serving" not in text:
        raise TimeoutError(f"proxyfmu boot did not start within {timeout} s: {text}")
    return text


def test_each_fmu_in_its_own_process(ecospy, tmp_path, in_process):
    proxyfmu_executable()
    x = run_system(lambda p: f"proxyfmu://localhost?file={p}", tmp_path)
    assert np.array_equal(x, in_process) and np.max(np.abs(x)) > 1e-6


def test_each_fmu_over_tcp_on_loopback(ecospy, tmp_path, in_process):
    exe = proxyfmu_executable()
    port = free_loopback_port()
    server = subprocess.Popen([str(exe), "boot", "--port", str(port)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=tmp_path)
    try:
        log = wait_until_serving(server)
        x = run_system(lambda p: f"proxyfmu://127.0.0.1:{port}?file={p}", tmp_path)
    finally:
        try:
            rest, _ = server.communicate("\n", timeout=20)     # "Press any key to quit"
        except subprocess.TimeoutExpired:
            server.kill()
            rest, _ = server.communicate()
    log += rest
    assert np.array_equal(x, in_process)
    assert "Booting: EngineCasing-fmi2::casing" in log and "Booting: ClampPipe-fmi3::clamp" in log
