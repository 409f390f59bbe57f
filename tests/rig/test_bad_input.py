"""Every bad input is a one-line RigDataError naming the file; nothing is written."""
import os

import numpy as np
import pytest

from classifier.rig import (Recording, RigDataError, load_curves, read_recording, write_csv, write_mat, write_tdms,
                            write_uff58)
from classifier.rig.units import G_N


def _sweep(n=20000, fs=10000.0):
    t = np.arange(n) / fs
    th = 2 * np.pi * (130 * t + 2.0 * t ** 2)
    return t, np.sin(th), 5 * np.sin(th - 0.3)


def _csv(path, header, rows):
    with open(path, "w") as fh:
        fh.write(header + "\n")
        for row in rows:
            fh.write(",".join(f"{v:.7g}" if isinstance(v, float) else str(v) for v in row) + "\n")
    return path


def _cases(tmp):
    t, b, r = _sweep()
    cases = {}
    cases["missing"] = (tmp / "missing.csv", "no such file")
    (tmp / "empty.csv").write_bytes(b"")
    cases["empty"] = (tmp / "empty.csv", "empty file")
    (tmp / "comments.csv").write_text("# only\n# comments\n\n")
    cases["only comments"] = (tmp / "comments.csv", "no header")
    (tmp / "header_only.csv").write_text("time_s,base_g,response_g\n")
    cases["header only"] = (tmp / "header_only.csv", "no data rows")
    cases["wrong columns"] = (_csv(tmp / "cols.csv", "time_s,x_g,y_g", zip(t, b, r)), "no channel for the base")
    cases["two bases"] = (_csv(tmp / "two.csv", "time_s,base_left_g,base_right_g,response_g", zip(t, b, b, r)),
                          "more than one channel for the base")
    cases["no time"] = (_csv(tmp / "notime.csv", "base_g,response_g", zip(b, r)), "no time column")
    cases["no unit"] = (_csv(tmp / "nounit.csv", "time_s,base,response", zip(t, b, r)), "no unit for the base")
    cases["volts"] = (_csv(tmp / "volts.csv", "time_s,base [V],response [V]", zip(t, b, r)),
                      "not an acceleration unit")
    rows = [list(x) for x in zip(t, b, r)]
    rows[500][2] = "abc"
    cases["text in data"] = (_csv(tmp / "text.csv", "time_s,base_g,response_g", rows), "non-numeric")
    tt = t.copy()
    tt[700] = tt[690]
    cases["time backwards"] = (_csv(tmp / "back.csv", "time_s,base_g,response_g", zip(tt, b, r)),
                               "not strictly increasing")
    rng = np.random.default_rng(1)
    (tmp / "garbage.csv").write_bytes(rng.integers(0, 256, 5000, dtype=np.uint8).tobytes())
    cases["binary garbage .csv"] = (tmp / "garbage.csv", "unknown format: binary")
    (tmp / "garbage.xyz").write_bytes(b"\x01\x02" + rng.integers(0, 256, 5000, dtype=np.uint8).tobytes())
    cases["unknown format"] = (tmp / "garbage.xyz", "unknown format")
    (tmp / "broken.tdms").write_bytes(b"TDSm" + rng.integers(0, 256, 3000, dtype=np.uint8).tobytes())
    cases["broken tdms"] = (tmp / "broken.tdms", "TDMS file")
    (tmp / "broken.mat").write_bytes(b"MATLAB 5.0 MAT-file" + b" " * 97 + rng.integers(0, 256, 3000, dtype=np.uint8).tobytes())
    cases["broken mat"] = (tmp / "broken.mat", "not a readable MAT")
    (tmp / "csv.tdms").write_text("time_s,base_g,response_g\n0,0,0\n")
    cases["extension lies"] = (tmp / "csv.tdms", "extension says tdms but the content is csv")
    bn = b.copy()
    bn[5000:5200] = np.nan
    cases["NaN run"] = (_csv(tmp / "nanrun.csv", "time_s,base_g,response_g", zip(t, bn, r)), "run of 200 missing")
    rn = r.copy()
    rn[::50] = np.nan
    cases["many NaN"] = (_csv(tmp / "manynan.csv", "time_s,base_g,response_g", zip(t, b, rn)), "% of the samples")
    cases["clipped"] = (_csv(tmp / "clip.csv", "time_s,base_g,response_g", zip(t, b, np.clip(r, -4, 4))), "clipped")
    cases["constant"] = (_csv(tmp / "flat.csv", "time_s,base_g,response_g", zip(t, b, 0 * r + 1.0)), "constant")
    noise = np.random.default_rng(3).standard_normal(t.size)
    cases["base is noise"] = (_csv(tmp / "noise.csv", "time_s,base_g,response_g", zip(t, noise, r)),
                              "no clean sine drive")
    cases["too short to read"] = (_csv(tmp / "tiny.csv", "time_s,base_g,response_g", list(zip(t, b, r))[:20]),
                                  "too short")
    cases["too short for a sweep"] = (_csv(tmp / "short.csv", "time_s,base_g,response_g", list(zip(t, b, r))[:900]),
                                      "too short for one sweep")
    cases["curve table missing column"] = (_csv(tmp / "curve_bad.csv", "frequency_hz,transmissibility,level_g,direction",
                                                [(130.0, 2.0, 1.0, "sideways")] * 4), "direction must be")
    cases["curve too few rows"] = (_csv(tmp / "curve_short.csv", "frequency_hz,transmissibility,level_g",
                                        [(130.0, 2.0, 1.0), (131.0, 3.0, 1.0)]), "a curve needs 3")
    import pyuff
    frf = pyuff.prepare_58(func_type=4, id1="frf", rsp_node=1, rsp_dir=1, ref_node=1, ref_dir=1,
                           data=np.ones(16, complex), x=np.arange(16.0), abscissa_spacing=1, abscissa_min=0.0,
                           abscissa_inc=1.0, orddenom_spec_data_type=0, z_axis_spec_data_type=0)
    pyuff.UFF(str(tmp / "frf.uff")).write_sets([frf], mode="add")
    cases["uff without time response"] = (tmp / "frf.uff", "no dataset 58 of function type 1")
    rec = Recording(G_N * b, G_N * r, 10000.0)
    write_tdms(rec, tmp / "ok.tdms")
    cases["tdms wrong channel"] = ((tmp / "ok.tdms", {"base_channel": "Ch9"}), "no channel named 'Ch9'")
    write_mat(rec, tmp / "ok.mat")
    cases["mat wrong units"] = ((tmp / "ok.mat", {"units": "V"}), "not an acceleration unit")
    write_uff58(rec, tmp / "ok.uff")
    cases["uff same channel"] = ((tmp / "ok.uff", {"base_channel": "base", "response_channel": "base"}),
                                 "same channel")
    return cases


def test_each_bad_input(tmp_path):
    cases = _cases(tmp_path)
    before = sorted(os.listdir(tmp_path))
    for label, (target, message) in cases.items():
        path, kw = target if isinstance(target, tuple) else (target, {})
        with pytest.raises(RigDataError) as err:
            load_curves(path, **kw)
        text = str(err.value)
        assert text.startswith(os.path.basename(path) + ": "), (label, text)
        assert message in text, (label, text)
        assert "\n" not in text, label
        assert isinstance(err.value, ValueError)
    assert sorted(os.listdir(tmp_path)) == before                       # nothing written


def test_curve_table_is_not_a_recording(tmp_path):
    p = _csv(tmp_path / "curves.csv", "frequency_hz,transmissibility,level_g", [(130.0, 2.0, 1.0)] * 3)
    with pytest.raises(RigDataError, match="curves.csv: is a processed curve table"):
        read_recording(p)


def test_unknown_override_is_a_type_error(tmp_path):
    t, b, r = _sweep()
    p = _csv(tmp_path / "ok.csv", "time_s,base_g,response_g", zip(t, b, r))
    with pytest.raises(TypeError, match="unknown override"):
        read_recording(p, base="x")


def test_dispatcher_sniffs_content_not_extension(tmp_path):
    t, b, r = _sweep(4000, 5000.0)
    rec = Recording(G_N * b, G_N * r, 5000.0)
    from classifier.rig import detect_format
    writers = {"tdms": write_tdms, "uff58": write_uff58, "mat": write_mat,
               "mat73": lambda x, p: write_mat(x, p, version="7.3"), "csv": write_csv}
    for fmt, write in writers.items():
        for name in (f"rec_{fmt}", f"rec_{fmt}.dat"):
            p = tmp_path / name
            write(rec, p)
            assert detect_format(p) == fmt, (fmt, name)
            back = read_recording(p)
            np.testing.assert_allclose(back.base, rec.base, rtol=1e-5, atol=1e-5)
    write_uff58(rec, tmp_path / "rec.58b", binary=True)
    assert detect_format(tmp_path / "rec.58b") == "uff58"


def test_coarse_quantisation_is_not_clipping():
    """A small signal in 16-bit counts at 50 kHz has flat tops of its own; clipping is still found."""
    from classifier.rig.validate import check_signals

    fs = 50000.0
    t = np.arange(int(1 * fs)) / fs
    s = np.sin(2 * np.pi * (110 * t + t * t))
    counts = np.round(655 * s)                       # 1 g on a +-50 g range, 16 bit
    check_signals("quantised.tdms", counts, counts, fs)
    with pytest.raises(RigDataError, match="quantised.tdms: .* is clipped"):
        check_signals("quantised.tdms", counts, np.clip(counts, -640, 640), fs)
