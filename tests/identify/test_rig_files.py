"""identify_files on rig recordings (classifier.rig readers and sweep processor), HB1 numbers."""
import numpy as np
import pytest

from classifier.identify import identify_files, law_model
from classifier.identify.fmu_sweep import sweep_rate

rig = pytest.importorskip("classifier.rig")


def test_recordings_identified(tmp_path):
    p = law_model(1.0)
    paths = []
    for level in (1.0, 2.0):
        rec = rig.synthesize_recording(p.fmu_parameters(), level, "up", sample_rate=4000.0, f_low=120.0,
                                       f_high=150.0, rate=1.0, noise=0.01, seed=int(level))
        paths.append(tmp_path / f"sweep_{level:g}g.csv")
        rig.write_csv(rec, paths[-1])
    ident, curves = identify_files(paths, method="hb1")
    assert [c.level_g for c in curves] == [1.0, 2.0]
    assert all(sweep_rate(c) == (pytest.approx(1.0, rel=0.03), "measured by the rig reader") for c in curves)
    e = ident.estimates
    assert ident.method == "hb1"
    assert abs(e["f_n"].value - p.f_n) < 0.2
    assert e["zeta"].value == pytest.approx(p.zeta, rel=0.1)  # HB1 alone: sweep lag not corrected
    assert e["b"].value < 0 and not ident.linear
    assert ident.fmu_rms_relative < 0.03
    assert np.isfinite(ident.rms_relative)


def test_unknown_file_is_a_value_error(tmp_path):
    bad = tmp_path / "x.bin"
    bad.write_bytes(b"\x00\x01 not a recording")
    with pytest.raises(ValueError, match="x.bin"):
        identify_files([bad, bad])
