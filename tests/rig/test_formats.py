"""Readers and writers of every format: round trips, units from the file, overrides, other layouts."""
from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy.io import savemat

from classifier.rig import (G_N, detect_format, fmu_reference_peak, load_curves, read_recording,
                            sweep_to_curve, write_csv, write_curve_table, write_mat, write_tdms, write_uff58)
from classifier.rig.errors import RigDataError

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "rig_samples"

WRITERS = {
    "csv_g": ("sweep.csv", lambda r, p: write_csv(r, p, units="g"), "csv"),
    "csv_si_rate": ("sweep.csv", lambda r, p: write_csv(r, p, units="m/s^2", time_column=False), "csv"),
    "tdms": ("sweep.tdms", lambda r, p: write_tdms(r, p), "tdms"),
    "uff_ascii": ("sweep.uff", lambda r, p: write_uff58(r, p), "uff58"),
    "uff_binary": ("sweep.uff", lambda r, p: write_uff58(r, p, binary=True, units="m/s^2"), "uff58"),
    "mat5": ("sweep.mat", lambda r, p: write_mat(r, p), "mat"),
    "mat73": ("sweep.mat", lambda r, p: write_mat(r, p, version="7.3"), "mat73"),
}


@pytest.fixture(scope="module")
def sweep_rec(fmu_recording):
    return fmu_recording(1.0, "up", 10000.0, noise=0.003, dc_offset=(0.02, 0.1), dropped=6, seed=4)


@pytest.mark.parametrize("kind", list(WRITERS))
def test_round_trip_and_peak(tmp_path, sweep_rec, kind):
    name, write, fmt = WRITERS[kind]
    path = tmp_path / name
    write(sweep_rec, path)
    assert detect_format(path) == fmt
    back = read_recording(path)
    assert back.format == fmt and back.source == str(path)
    assert back.sample_rate == pytest.approx(sweep_rec.sample_rate, rel=1e-6)
    nan = np.isnan(sweep_rec.base)
    assert np.array_equal(np.isnan(back.base), nan)
    np.testing.assert_allclose(back.base[~nan], sweep_rec.base[~nan], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(back.response[~nan], sweep_rec.response[~nan], rtol=1e-6, atol=1e-6)
    [curve] = load_curves(path)
    f_ref, t_ref = fmu_reference_peak(sweep_rec)
    f, T = curve.peak()
    assert abs(f - f_ref) < 0.2 and abs(T / t_ref - 1) < 0.02
    assert curve.level_g == 1.0 and curve.direction == "up" and curve.source == name


def _tone(n=6000, fs=5000.0):
    t = np.arange(n) / fs
    th = 2 * np.pi * (130 * t + 2.0 * t ** 2)
    return t, np.sin(th), 4 * np.sin(th - 0.5)


def test_csv_units_in_names_and_meta_lines(tmp_path):
    t, b, r = _tone()
    p = tmp_path / "mixed.csv"
    with open(p, "w") as fh:
        fh.write("# g_n: 9.8\n# operator: A. N. Other\n")
        fh.write("Time [ms];Control (g);Accel pipe [m/s^2]\n")
        for i in range(t.size):
            fh.write(f"{t[i] * 1e3:.4f};{b[i]:.7f};{r[i] * 9.8:.7f}\n".replace(".", ","))
    rec = read_recording(p)
    assert rec.units == {"base": "g", "response": "m/s^2"} and rec.g_n == 9.8
    assert rec.channels == {"base": "Control (g)", "response": "Accel pipe [m/s^2]"}
    assert rec.sample_rate == pytest.approx(5000.0) and rec.meta["operator"] == "A. N. Other"
    np.testing.assert_allclose(rec.base, 9.8 * b, atol=1e-5)              # g with the file's own g_n
    c = sweep_to_curve(rec)
    np.testing.assert_allclose(c.transmissibility, 4.0, rtol=1e-4)


def test_csv_units_line_sample_rate_and_overrides(tmp_path):
    t, b, r = _tone()
    p = tmp_path / "plain.csv"
    with open(p, "w") as fh:
        fh.write("# sample_rate_hz: 5000\n# units: base=g, response=g\nch1 ch2 ch3\n")
        for i in range(t.size):
            fh.write(f"{b[i]:.7f} {r[i]:.7f} {0.5 * r[i]:.7f}\n")
    rec = read_recording(p, base_channel="ch1", response_channel=2, units="g")
    assert rec.sample_rate == 5000.0 and rec.units == {"base": "g", "response": "g"}
    assert rec.channels == {"base": "ch1", "response": "ch3"}
    np.testing.assert_allclose(rec.response, 0.5 * G_N * r, atol=1e-5)
    p2 = tmp_path / "named.csv"
    with open(p2, "w") as fh:
        fh.write("# sample_rate_hz: 5000\n# units: base=g, response=g\nbase,response\n")
        for i in range(t.size):
            fh.write(f"{b[i]:.7f},{r[i]:.7f}\n")
    # an override that contradicts the file's own unit is refused with both named (issue 22 item 12)
    with pytest.raises(RigDataError, match="states its unit as 'g', but 'm/s\\^2' was given"):
        read_recording(p2, units={"response": "m/s^2"})
    p3 = tmp_path / "unstated.csv"
    with open(p3, "w") as fh:
        fh.write("# sample_rate_hz: 5000\nbase,response\n")
        for i in range(t.size):
            fh.write(f"{b[i]:.7f},{r[i]:.7f}\n")
    rec3 = read_recording(p3, units={"base": "g", "response": "m/s^2"})    # the file states none: the flag says
    assert rec3.units == {"base": "g", "response": "m/s^2"}
    np.testing.assert_allclose(rec3.response, r, atol=1e-6)


def test_csv_time_gaps_and_jitter(tmp_path):
    t, b, r = _tone()
    keep = np.ones(t.size, bool)
    keep[[1000, 1001, 3000]] = False
    p = tmp_path / "gaps.csv"
    with open(p, "w") as fh:
        fh.write("time_s,base_g,response_g\n")
        for i in np.flatnonzero(keep):
            fh.write(f"{t[i]:.6f},{b[i]:.7f},{r[i]:.7f}\n")
    rec = read_recording(p)
    assert rec.n == t.size and np.isnan(rec.base).sum() == 3 and rec.meta["gap_samples"] == 3
    rng = np.random.default_rng(0)
    tj = t + rng.uniform(-0.2, 0.2, t.size) / 5000.0
    p2 = tmp_path / "jitter.csv"
    with open(p2, "w") as fh:
        fh.write("t,base_g,response_g\n")
        for i in range(t.size):
            fh.write(f"{tj[i]:.8f},{b[i]:.7f},{r[i]:.7f}\n")
    rec2 = read_recording(p2)
    assert rec2.meta.get("resampled") is True and rec2.sample_rate == pytest.approx(5000.0, rel=1e-3)


def test_tdms_other_layouts(tmp_path):
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    t, b, r = _tone()
    p = tmp_path / "daq.tdms"
    with TdmsWriter(p) as w:
        w.write_segment([RootObject({"g_n": 9.81}), GroupObject("Measured Data"),
                         ChannelObject("Measured Data", "Time", t, properties={"unit_string": "s"}),
                         ChannelObject("Measured Data", "Shaker Ctrl", b, properties={"unit_string": "g"}),
                         ChannelObject("Measured Data", "Accel 2", r * 1000, properties={"NI_UnitDescription": "mm/s^2"})])
    rec = read_recording(p, response_channel="Accel 2")
    assert rec.channels == {"base": "Measured Data/Shaker Ctrl", "response": "Measured Data/Accel 2"}
    assert rec.units == {"base": "g", "response": "mm/s^2"} and rec.g_n == 9.81
    assert rec.sample_rate == pytest.approx(5000.0)
    np.testing.assert_allclose(rec.base, 9.81 * b)
    np.testing.assert_allclose(rec.response, r, rtol=1e-12)


def test_mat_matrix_layout_and_struct(tmp_path):
    t, b, r = _tone()
    p = tmp_path / "daq.mat"
    savemat(p, {"data": np.column_stack([r, b]), "channel_names": np.array(["resp", "drive"], dtype=object),
                "channel_units": np.array(["g", "g"], dtype=object), "fs": 5000.0})
    rec = read_recording(p)
    assert rec.channels == {"base": "drive", "response": "resp"} and rec.units["base"] == "g"
    np.testing.assert_allclose(rec.response, G_N * r)
    p2 = tmp_path / "struct.mat"
    savemat(p2, {"run": {"base": b, "response": r, "time": t, "units": "m/s^2"}})
    rec2 = read_recording(p2)
    assert rec2.sample_rate == pytest.approx(5000.0) and rec2.units == {"base": "m/s^2", "response": "m/s^2"}


def test_mat73_is_matlab_hdf5(tmp_path, sweep_rec):
    p = tmp_path / "v73.mat"
    write_mat(sweep_rec, p, version="7.3")
    assert p.read_bytes()[:19] == b"MATLAB 7.3 MAT-file"
    with h5py.File(p, "r") as f:
        assert {"base", "response", "fs", "g_n", "units"} <= set(f.keys())
        assert f["base"].shape == (1, sweep_rec.n) and f["base"].attrs["MATLAB_class"] == b"double"
        assert f["units"]["base"].attrs["MATLAB_class"] == b"char"


def test_uff_uneven_abscissa(tmp_path):
    import pyuff

    t, b, r = _tone()
    keep = np.ones(t.size, bool)
    keep[[10, 2000]] = False
    p = tmp_path / "uneven.unv"
    sets = [pyuff.prepare_58(func_type=1, id1=name, rsp_node=n, rsp_dir=1, ref_node=1, ref_dir=1, data=y[keep],
                             x=t[keep], abscissa_spacing=0, abscissa_spec_data_type=17, ordinate_spec_data_type=12,
                             ordinate_axis_units_lab="g", orddenom_spec_data_type=0, z_axis_spec_data_type=0)
            for n, name, y in ((1, "table", b), (2, "pipe", r))]
    pyuff.UFF(str(p)).write_sets(sets, mode="add")
    rec = read_recording(p)
    assert rec.channels == {"base": "table", "response": "pipe"} and np.isnan(rec.base).sum() == 2


def test_curve_table_round_trip(tmp_path, sweep_rec):
    c = sweep_to_curve(sweep_rec)
    p = tmp_path / "curves.csv"
    write_curve_table([c, sweep_to_curve(sweep_rec, level_g=2.0, direction="down")], p)
    assert detect_format(p) == "curves"
    back = load_curves(p)
    assert [(x.level_g, x.direction) for x in back] == [(1.0, "up"), (2.0, "down")]
    np.testing.assert_allclose(back[0].transmissibility, c.transmissibility, rtol=1e-7)
    single = tmp_path / "one_level.csv"
    single.write_text("frequency_hz,transmissibility,level_g\n130,2,1\n135,20,1\n140,3,1\n")
    [one] = load_curves(single)
    assert one.direction == "up" and one.peak()[1] >= 20


@pytest.mark.parametrize("name", ["sweep_1g_up.csv", "sweep_2g_up.tdms", "sweep_2g_up.uff", "sweep_1g_down.mat",
                                  "sweep_1g_up_v73.mat", "curves.csv"])
def test_shipped_samples(name):
    path = SAMPLES / name
    assert path.stat().st_size < 400_000
    curves = load_curves(path)
    for c in curves:
        f, T = c.peak()
        assert 132.0 < f < 136.5 and 24.0 < T < 28.5 and c.level_g in (1.0, 2.0)
    if name != "curves.csv":
        assert curves[0].level_g == (2.0 if "2g" in name else 1.0)
        assert curves[0].direction == ("down" if "down" in name else "up")


@pytest.mark.parametrize("kind,sample_rate", [("csv_g", 2000.0), ("uff_ascii", 25600.0), ("tdms", 50000.0),
                                              ("mat73", 25600.0)])
def test_other_sample_rates_through_files(tmp_path, fmu_recording, kind, sample_rate):
    f_low, f_high = (131.0, 139.0) if sample_rate <= 10000 else (133.0, 137.5)
    rec = fmu_recording(1.0, "up", sample_rate, f_low, f_high, noise=0.003, dc_offset=(0.02, -0.05), seed=1)
    name, write, _ = WRITERS[kind]
    write(rec, tmp_path / name)
    [curve] = load_curves(tmp_path / name)
    assert curve.meta["sample_rate_hz"] == pytest.approx(sample_rate, rel=1e-5)
    f_ref, t_ref = fmu_reference_peak(rec)
    f, T = curve.peak()
    assert abs(f - f_ref) < 0.2 and abs(T / t_ref - 1) < 0.02
