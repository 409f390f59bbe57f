"""Size limits (classifier/limits.py): zip bombs in model and baseline files, oversized and lying rig files
and specs, refused in bounded memory (issue 26)."""
from __future__ import annotations

import io
import json
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from classifier import limits
from classifier.generate.spec import SpecError, load_spec
from classifier.rig.dispatch import read_recording
from classifier.rig.errors import RigDataError
from tests.hostile import model_files as mf

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "datasets" / "rig_samples"
BOMB_MIB = 400                      # inflated size of the bomb member: over MODEL_MEMBER_BYTES (256 MiB)


def _write_bomb(path, member: str, claimed: int | None = None, base=mf.SHIPPED_MODEL) -> Path:
    """The shipped file with ``member`` replaced by BOMB_MIB MiB of zeros (deflated to ~0.4 MB), streamed so
    this test never holds it; ``claimed`` rewrites the member's size in both headers (a lying directory)."""
    parts = mf.members(base)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in parts.items():
            if name != member:
                z.writestr(name, data)
        with z.open(member, "w", force_zip64=False) as fh:
            block = b"\0" * limits.MiB
            for _ in range(BOMB_MIB):
                fh.write(block)
    if claimed is not None:
        raw = bytearray(Path(path).read_bytes())
        with zipfile.ZipFile(path) as z:
            info = z.getinfo(member)
        struct.pack_into("<I", raw, info.header_offset + 22, claimed)        # local header: uncompressed size
        pos = 0
        while True:                                                              # central directory entry
            pos = raw.find(b"PK\x01\x02", pos)
            n = struct.unpack_from("<H", raw, pos + 28)[0]
            if raw[pos + 46:pos + 46 + n].decode() == member:
                struct.pack_into("<I", raw, pos + 24, claimed)
                break
            pos += 4
        Path(path).write_bytes(raw)
    return Path(path)


def _probe(kind: str, path: Path) -> dict:
    run = subprocess.run([sys.executable, "-m", "tests.hostile.bomb_probe", kind, str(path)], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def bombs(tmp_path_factory):
    d = tmp_path_factory.mktemp("bombs")
    return {"honest": _write_bomb(d / "honest.clamp-model", "predict.npz"),
            "lying": _write_bomb(d / "lying.clamp-model", "predict.npz", claimed=100_000),
            "baseline": _write_bomb(d / "b.clamp-baseline", "payload.skops", base=mf.SHIPPED_BASELINE)}


def test_zip_bomb_refused_from_the_directory_in_bounded_memory(bombs):
    """A member whose directory entry says 400 MiB: refused before inflating (today: read in full, RSS +800 MiB)."""
    got = _probe("model", bombs["honest"])
    assert got["outcome"].startswith("ClampError") and "predict.npz" in got["outcome"], got
    assert "limit" in got["outcome"]
    assert got["grown_mib"] < 64, got


def test_zip_bomb_with_a_lying_directory_refused_in_bounded_memory(bombs):
    """The directory claims 100 kB, the member inflates to 400 MiB: inflation stops at the claim or the limit."""
    got = _probe("model", bombs["lying"])
    assert got["outcome"].startswith("ClampError") and "\n" not in got["outcome"], got
    assert got["grown_mib"] < 64, got


def test_baseline_zip_bomb_refused_in_bounded_memory(bombs):
    got = _probe("baseline", bombs["baseline"])
    assert got["outcome"].startswith("ClampError") and "payload.skops" in got["outcome"], got
    assert got["grown_mib"] < 64, got


def test_read_bounded_stops_at_the_limit_whatever_the_stream_claims():
    class Endless(io.RawIOBase):
        served = 0

        def readable(self):
            return True

        def readinto(self, b):
            b[:] = b"\0" * len(b)
            Endless.served += len(b)
            return len(b)

    with pytest.raises(limits.LimitError, match="limit of 4 MiB"):
        limits.read_bounded(io.BufferedReader(Endless()), 4 * limits.MiB, "member x")
    assert Endless.served <= 4 * limits.MiB + 2 * limits.CHUNK_BYTES


def test_npz_member_bomb_inside_predict_npz(tmp_path):
    """predict.npz itself a zip whose array member inflates past MODEL_ARRAY_BYTES: refused naming it."""
    parts = mf.members()
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        with z.open("s0.low.npy", "w") as fh:
            fh.write(np.lib.format.magic(1, 0))
            hdr = {"descr": "<f8", "fortran_order": False, "shape": (BOMB_MIB * limits.MiB // 8,)}
            np.lib.format.write_array_header_1_0(fh, hdr)
            for _ in range(BOMB_MIB):
                fh.write(b"\0" * limits.MiB)
    parts["predict.npz"] = buf.getvalue()
    path = mf.write(tmp_path / "m.clamp-model", parts)
    got = _probe("model", path)
    assert "s0.low.npy" in got["outcome"] and "limit" in got["outcome"], got
    assert got["grown_mib"] < 64, got


def _sparse(path: Path, head: bytes, size: int) -> Path:
    with open(path, "wb") as fh:
        fh.write(head)
        fh.truncate(size)
    return path


@pytest.mark.parametrize("name, head, size", [
    ("big.tdms", b"TDSm", limits.RECORDING_FILE_BYTES + 1),
    ("big.mat", b"MATLAB 5.0 MAT-file", limits.RECORDING_FILE_BYTES + 1),
    ("big.csv", b"time_s,base_g,response_g\n" + b"0.0,0.0,0.0\n" * 800, limits.RECORDING_TEXT_BYTES + 1),
    ("big.uff", b"    -1\n    58\n", limits.RECORDING_TEXT_BYTES + 1),
])
def test_oversized_recordings_refused_before_reading(tmp_path, name, head, size):
    path = _sparse(tmp_path / name, head, size)             # sparse: no disk, no memory
    with pytest.raises(RigDataError, match="over the limit"):
        read_recording(path)


def test_oversized_spec_refused(tmp_path):
    path = _sparse(tmp_path / "s.toml", b"[dataset]\n", limits.SPEC_BYTES + 1)
    with pytest.raises(SpecError, match="over the limit"):
        load_spec(path)


def test_spec_not_utf8_is_a_spec_error(tmp_path):
    path = tmp_path / "s.toml"
    path.write_bytes(b"[dataset]\nname = \"\xff\xfe\"\n")
    with pytest.raises(SpecError, match="not a text"):
        load_spec(path)


def _tdms_claiming(path: Path, samples: int) -> Path:
    """The 2 g sample with its channels' raw-data index claiming ``samples`` values."""
    raw = bytearray((SAMPLES / "sweep_2g_up.tdms").read_bytes())
    old = struct.pack("<Q", 10001)
    pos = 0
    while (pos := raw.find(b"\x01\x00\x00\x00" + old, pos)) >= 0:      # array dimension 1, number of values
        raw[pos + 4:pos + 12] = struct.pack("<Q", samples)
        pos += 12
    path.write_bytes(bytes(raw))
    return path


@pytest.mark.parametrize("samples", [10**12, 10**7])
def test_tdms_whose_segments_lie_is_refused(tmp_path, samples):
    path = _tdms_claiming(tmp_path / "lie.tdms", samples)
    with pytest.raises(RigDataError, match="segments disagree"):
        read_recording(path)


def _mat_claiming(path: Path, rows: int, cols: int) -> Path:
    from scipy.io import savemat
    savemat(path, {"base": np.zeros((100, 1)), "response": np.zeros((100, 1)), "fs": 1000.0})
    raw = bytearray(path.read_bytes())
    dims = struct.pack("<iiii", 5, 8, 100, 1)                    # miINT32, 8 bytes: the dimensions
    pos = raw.find(dims)
    struct.pack_into("<ii", raw, pos + 8, rows, cols)
    path.write_bytes(bytes(raw))
    return path


def test_mat_header_claiming_1e12_values_refused(tmp_path):
    path = _mat_claiming(tmp_path / "lie.mat", 1_000_000, 1_000_000)
    with pytest.raises(RigDataError, match="over the limit"):
        read_recording(path)


def test_limits_are_stated_with_reasons():
    doc = limits.__doc__
    for name in ("MODEL_FILE_BYTES", "MODEL_MEMBER_BYTES", "MODEL_META_BYTES", "MODEL_ARRAY_BYTES",
                 "RECORDING_FILE_BYTES", "RECORDING_TEXT_BYTES", "RECORDING_SAMPLES", "RECORDING_VALUES",
                 "CURVE_TABLE_BYTES", "SPEC_BYTES"):
        assert f"``{name}``" in doc and isinstance(getattr(limits, name), int)
