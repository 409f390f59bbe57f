"""The generator end to end on the small spec: rows, metadata, determinism across workers and
chunkings, resume after an interruption, failed samples recorded, a Dask cluster."""
import hashlib
import json
import signal
import subprocess
import sys
import time
from datetime import datetime

import numpy as np
import pyarrow.parquet as pq
import pytest

from classifier import __version__
from classifier.errors import ClampError as UserError
from classifier.fmu import fmu_identity
from classifier.generate.run import generate
from classifier.generate.sampling import draw_assembly, severity_of
from classifier.generate.spec import load_spec
from classifier.generate.storage import parts_dir, read_metadata

from .conftest import SMALL, REPO, assert_same_rows, table, variant


def test_rows_hold_labels_parameters_curves_peaks_features(small_reference):
    spec = load_spec(SMALL)
    df = table(small_reference)
    assert list(df["sample"]) == list(range(spec.samples))
    assert set(df["status"]) == {"ok"}
    for _, r in df.iterrows():
        a, _ = draw_assembly(spec, int(r["sample"]))
        assert r["torque"] == a.torque and r["k"] == a.k and r["b"] == a.b and r["clearance"] == a.clearance
        assert r["severity"] == severity_of(a.torque)
        for key in ("up_1g", "up_2g"):
            T = np.asarray(r[f"T_{key}"])
            assert T.shape == spec.grid.shape and np.isfinite(T).all()
            i = int(np.argmax(T))
            assert abs(r[f"f_res_{key}"] - spec.grid[i]) <= 0.2 + 1e-9
            assert T[i] <= r[f"T_peak_{key}"] <= T[i] * 1.01
        # softening clamp: the resonance falls from 1 g to 2 g (unless it sits on the grid's edge)
        inside = [spec.grid[0] < r[f"f_res_{key}"] < spec.grid[-1] for key in ("up_1g", "up_2g")]
        if all(inside):
            assert r["f_res_up_2g"] < r["f_res_up_1g"]
            assert abs(r["feat_f_res_lo_hz"] - r["f_res_up_1g"]) < 0.5
            assert r["feat_level_hi_g"] == 2.0


def test_metadata(small_reference):
    meta = read_metadata(small_reference)
    text = SMALL.read_text()
    assert meta["spec"] == text and meta["spec_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    assert meta["seed"] == "7" and meta["samples"] == "12" and meta["package_version"] == __version__
    assert meta["fmi_version"] == "2.0" and meta["fmu_guid"].startswith("{")
    datetime.fromisoformat(meta["created_utc"])
    assert json.loads(meta["frequency_grid_hz"]) == pytest.approx(list(load_spec(SMALL).grid))
    assert json.loads(meta["curve_keys"]) == ["up_1g", "up_2g"]
    assert json.loads(meta["status_counts"]) == {"ok": 12}
    assert pq.read_schema(small_reference).field("k").metadata[b"unit"] == b"N/m"
    assert not parts_dir(small_reference).exists()


def test_same_rows_whatever_the_workers_and_chunks(tmp_path, small_reference):
    ref = table(small_reference)
    generate(SMALL, tmp_path / "a.parquet", workers=2, chunk_size=5, progress=False)
    assert_same_rows(ref, table(tmp_path / "a.parquet"))
    generate(SMALL, tmp_path / "b.parquet", workers=1, chunk_size=1, progress=False)
    assert_same_rows(ref, table(tmp_path / "b.parquet"))


def test_resume_after_an_interruption(tmp_path, small_reference):
    out = tmp_path / "r.parquet"
    seen = []

    def stop_after_three(i0, i1):
        seen.append((i0, i1))
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(SMALL, out, workers=1, chunk_size=2, progress=False, on_chunk=stop_after_three)
    parts = sorted(parts_dir(out).glob("part-*.parquet"))
    assert len(parts) == 3 and not out.exists()
    assert sum(pq.read_table(p).num_rows for p in parts) == 6    # what is on disk is readable
    (parts_dir(out) / "part-00000006-00000008.parquet.tmp").write_bytes(b"half a file")
    with pytest.raises(UserError, match="--resume"):
        generate(SMALL, out, workers=1, progress=False)
    with pytest.raises(UserError, match="not the spec"):
        generate(variant(tmp_path, "other.toml", {"seed = 7": "seed = 8"}), out, resume=True, progress=False)
    summary = generate(SMALL, out, workers=2, resume=True, progress=False)
    assert summary["resumed_from"] == 6
    assert_same_rows(table(small_reference), table(out))
    assert read_metadata(out)["status_counts"] == '{"ok": 12}'
    again = generate(SMALL, out, resume=True, progress=False)        # already complete: nothing to do
    assert again["resumed_from"] == 12


def test_resume_after_kill(tmp_path, small_reference):
    """A real process, killed (SIGKILL) while it runs, then resumed."""
    out = tmp_path / "k.parquet"
    code = ("import sys; from classifier.generate.command import generate; "
            f"generate({str(SMALL)!r}, {str(out)!r}, workers=1, chunk_size=1, progress=False)")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=REPO)
    try:
        deadline = time.time() + 60
        while len(list(parts_dir(out).glob("part-*.parquet"))) < 3 and time.time() < deadline:
            assert proc.poll() is None, "the run ended before it could be killed"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert not out.exists()
    kept = len(list(parts_dir(out).glob("part-*.parquet")))
    assert 3 <= kept < 12
    summary = generate(SMALL, out, workers=1, resume=True, progress=False)
    assert summary["resumed_from"] == kept
    assert_same_rows(table(small_reference), table(out))


def test_failed_samples_are_recorded(tmp_path):
    """At 50 g the softening clamp leaves its potential well: every sample escapes at 50 g, the 1 g
    curve is still kept, and the run completes."""
    spec = variant(tmp_path, "esc.toml", {"levels_g = [1.0, 2.0]": "levels_g = [1.0, 50.0]",
                                          "samples = 12": "samples = 4"})
    generate(spec, tmp_path / "e.parquet", workers=1, progress=False)
    df = table(tmp_path / "e.parquet")
    assert set(df["status"]) == {"escape"} and set(df["status_up_50g"]) == {"escape"}
    assert set(df["status_up_1g"]) == {"ok"}
    assert all("up_50g" in m and "escaped" in m for m in df["message"])
    assert all(np.isnan(list(t)).all() for t in df["T_up_50g"])
    assert all(np.isfinite(list(t)).all() for t in df["T_up_1g"])
    assert df["feat_f_res_lo_hz"].isna().all()
    assert json.loads(read_metadata(tmp_path / "e.parquet")["status_counts"]) == {"escape": 4}


def test_dask_local_cluster(tmp_path, small_reference):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        generate(SMALL, tmp_path / "d.parquet", scheduler=cluster.scheduler_address, chunk_size=3, progress=False)
    assert_same_rows(table(small_reference), table(tmp_path / "d.parquet"))
    assert read_metadata(tmp_path / "d.parquet")["fmu_sha256"] == read_metadata(small_reference)["fmu_sha256"]


def test_fmu_identity_in_metadata_is_the_run_fmu(tmp_path):
    out = tmp_path / "i.parquet"
    spec = variant(tmp_path, "one.toml", {"samples = 12": "samples = 1"})

    def stop(i0, i1):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(spec, out, workers=1, progress=False, on_chunk=stop)
    ident = fmu_identity(parts_dir(out) / "ClampPipe-fmi2.fmu")
    generate(spec, out, resume=True, progress=False)
    meta = read_metadata(out)
    assert (meta["fmu_guid"], meta["fmu_sha256"]) == (ident["guid"], ident["fmu_sha256"])


def test_stepped_sine_both_directions_by_clearance(tmp_path):
    text = """
[dataset]
samples = 2
seed = 3
by = "clearance"
[clearance]
distribution = "choice"
values = [7.6e-5, 1.4e-4]
[excitation]
levels_g = [2.0]
[protocol]
kind = "stepped"
f_low = 128.0
f_high = 140.0
direction = "both"
step = 0.5
dwell = 0.25
[grid]
f_min = 128.0
f_max = 140.0
step = 0.25
"""
    spec = variant(tmp_path, "st.toml", text=text)
    generate(spec, tmp_path / "st.parquet", workers=1, progress=False)
    df = table(tmp_path / "st.parquet")
    assert set(df["status"]) == {"ok"}
    from classifier.physics.clamp_law import clamp_parameters

    for _, r in df.iterrows():
        assert float(clamp_parameters(r["torque"]).clearance) == pytest.approx(r["clearance"], rel=1e-9)
        up, down = np.asarray(r["T_up_2g"]), np.asarray(r["T_down_2g"])
        assert np.isfinite(up).all() and np.isfinite(down).all()
        # softening: the down-sweep meets the resonance no later (in frequency) than the up-sweep leaves it
        assert r["f_res_down_2g"] <= r["f_res_up_2g"] + 0.25
