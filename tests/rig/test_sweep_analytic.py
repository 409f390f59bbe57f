"""Sweep processing against references that do not use the FMU: closed forms and a linear SDOF filter."""
import numpy as np
import pytest

from classifier.rig import Recording, RigDataError, sweep_to_curve
from classifier.rig.sdof import chirp_recording, linear_transmissibility, stepped_recording
from classifier.rig.sweep import nominal_level
from classifier.rig.units import G_N


def test_pure_tones_exact():
    """Known amplitudes, phase, DC and a sweep: the fit returns them to rounding."""
    fs = 10000.0
    t = np.arange(int(3 * fs)) / fs
    th = 2 * np.pi * (120 * t + 0.5 * 4.0 * t ** 2)                      # 120 -> 132 Hz at 4 Hz/s
    gain = 2.0 + 0.5 * t                                                  # transmissibility rising in time
    base = 1.5 * G_N * np.sin(th) + 0.7
    resp = gain * 1.5 * G_N * np.sin(th - 0.4) - 3.0
    c = sweep_to_curve(Recording(base, resp, fs))
    tc = c.meta["time_s"]
    np.testing.assert_allclose(c.frequency, 120 + 4.0 * tc, atol=1e-3)
    np.testing.assert_allclose(c.transmissibility, 2.0 + 0.5 * tc, rtol=2e-4)
    np.testing.assert_allclose(c.meta["windows"]["lag"], -0.4, atol=1e-3)
    assert c.protocol.levels_g[0] == pytest.approx(1.5, rel=1e-4) and c.level_g == 1.5
    assert c.protocol.rate_hz_per_s == pytest.approx(4.0, rel=1e-3)


@pytest.mark.parametrize("rate", [0.5, 1.0])
def test_chirp_through_linear_sdof(rate):
    """A slow sweep through a linear SDOF: the curve follows the closed-form T(r); peak within tolerance."""
    f_n, zeta = 135.0, 0.02
    rec = chirp_recording(f_n, zeta, 1.0, 126.0, 144.0, rate, 10000.0)
    c = sweep_to_curve(rec)
    ref = linear_transmissibility(c.frequency, f_n, zeta)
    far = np.abs(c.frequency - f_n) > 3                                    # off resonance the sweep lag is small
    np.testing.assert_allclose(c.transmissibility[far & (c.frequency > 128)], ref[far & (c.frequency > 128)], rtol=0.01)
    f, T = c.peak()
    r_peak = np.sqrt(np.sqrt(1 + 8 * zeta ** 2) - 1) / (2 * zeta)         # peak of T(r)
    assert abs(f - f_n * r_peak) < 0.2
    assert T == pytest.approx(linear_transmissibility(f_n * r_peak, f_n, zeta), rel=0.02)


def test_stepped_sine_against_closed_form():
    f = np.arange(130.0, 140.01, 0.5)
    rec = stepped_recording(135.0, 0.02, f, dwell=0.5, sample_rate=8000.0)
    c = sweep_to_curve(rec)
    assert c.meta["mode"] == "stepped" and c.frequency.size == f.size
    np.testing.assert_allclose(c.frequency, f, atol=0.01)
    np.testing.assert_allclose(c.transmissibility, linear_transmissibility(f, 135.0, 0.02), rtol=0.003)
    down = sweep_to_curve(stepped_recording(135.0, 0.02, f[::-1], dwell=0.5, sample_rate=8000.0))
    assert down.direction == "down" and down.meta["mode"] == "stepped"
    np.testing.assert_allclose(down.frequency, f[::-1], atol=0.01)


def test_time_gaps_and_nans_are_left_out():
    rec = chirp_recording(135.0, 0.02, 1.0, 130.0, 140.0, 2.0, 10000.0)
    ref = sweep_to_curve(rec)
    rng = np.random.default_rng(0)
    b, r = rec.base.copy(), rec.response.copy()
    idx = rng.choice(np.arange(100, rec.n - 100), 200, replace=False)
    b[idx] = np.nan
    r[idx[:100]] = np.nan
    gappy = sweep_to_curve(Recording(b, r, rec.sample_rate))
    np.testing.assert_allclose(gappy.transmissibility, ref.transmissibility, rtol=1e-3)
    f0, t0 = ref.peak()
    f1, t1 = gappy.peak()
    assert abs(f1 - f0) < 0.02 and abs(t1 / t0 - 1) < 1e-3


def test_level_direction_and_overrides():
    rec = chirp_recording(135.0, 0.02, 0.97, 140.0, 132.0, 4.0, 5000.0)
    c = sweep_to_curve(rec)
    assert c.direction == "down" and c.level_g == 1.0
    assert c.protocol.levels_g[0] == pytest.approx(0.97, rel=1e-3)
    c2 = sweep_to_curve(rec, level_g=1.25, direction="up", source="x")
    assert c2.level_g == 1.25 and c2.direction == "up" and c2.meta["direction_found"] == "down" and c2.source == "x"
    assert [nominal_level(x) for x in (0.96, 1.04, 1.96, 0.333)] == [1.0, 1.0, 2.0, 0.33]


def test_not_one_sweep():
    fs = 5000.0
    t = np.arange(int(2 * fs)) / fs
    tone = np.sin(2 * np.pi * 135 * t)
    with pytest.raises(RigDataError, match="no sweep"):
        sweep_to_curve(Recording(tone, 2 * tone, fs, source="/data/dwell.csv"))
    f = np.r_[np.arange(130, 140, 0.5), np.arange(140, 130, -0.5)]
    with pytest.raises(RigDataError, match="both up .* and down"):
        sweep_to_curve(stepped_recording(135.0, 0.02, f, dwell=0.3, sample_rate=5000.0))
    short = chirp_recording(135.0, 0.02, 1.0, 130.0, 130.2, 2.0, 5000.0)       # 0.1 s
    with pytest.raises(RigDataError, match="too short for one sweep"):
        sweep_to_curve(short)


from hypothesis import given, settings, strategies as st


@settings(max_examples=20, deadline=None)
@given(fs=st.sampled_from([2000.0, 4096.0, 10000.0, 25600.0]), ratio=st.floats(0.1, 50.0),
       lag=st.floats(-3.0, 3.0), dc=st.floats(-5.0, 5.0), level=st.floats(0.3, 3.0),
       f0=st.floats(40.0, 180.0), rate=st.floats(-8.0, 8.0).filter(lambda r: abs(r) > 1.0))
def test_known_ratio_any_setting(fs, ratio, lag, dc, level, f0, rate):
    """Any sample rate, band, rate, direction, offset: a constant ratio comes back to 1e-4."""
    duration = 1.5                                            # the band is f0 ... f0 + |rate| duration
    f_start = f0 if rate > 0 else f0 - rate * duration
    t = np.arange(int(duration * fs)) / fs
    th = 2 * np.pi * (f_start * t + 0.5 * rate * t ** 2)
    base = level * G_N * np.sin(th) + dc
    c = sweep_to_curve(Recording(base, ratio * level * G_N * np.sin(th + lag) - dc, fs))
    np.testing.assert_allclose(c.transmissibility, ratio, rtol=1e-4)
    assert c.direction == ("up" if rate > 0 else "down")
    assert c.protocol.levels_g[0] == pytest.approx(level, rel=1e-4)
    np.testing.assert_allclose(c.frequency, f_start + rate * c.meta["time_s"], atol=2e-3 * abs(rate) + 1e-3)
