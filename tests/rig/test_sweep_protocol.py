"""How a recording was swept, measured (curve.protocol): rate, direction, range, kind, level, g_n.

References: the synthesiser's own inputs (FMU sweep rate and band), the closed-form phase of analytic chirps
(linear and exponential) and stepped sines, and the sample files' README table and stated metadata.
"""
from pathlib import Path

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.rig import Recording, load_curves, read_curve_table, sweep_to_curve, write_curve_table
from classifier.rig.sdof import chirp_recording, sdof_response, stepped_recording
from classifier.rig.units import G_N

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "rig_samples"

# the README's table: file -> (level g, direction, swept band Hz, unit g_n of the file)
README = {
    "sweep_1g_up.csv": (1.0, "up", (133.0, 137.0)),
    "sweep_2g_up.tdms": (2.0, "up", (131.0, 135.0)),
    "sweep_2g_up.uff": (2.0, "up", (131.0, 135.0)),
    "sweep_1g_down.mat": (1.0, "down", (137.0, 133.0)),
    "sweep_1g_up_v73.mat": (1.0, "up", (133.0, 137.0)),
}


@pytest.mark.parametrize("name", sorted(README))
def test_sample_recordings(name):
    """Every sample recording: a linear 2 Hz/s sweep (the README) over its stated band, level and direction."""
    level, direction, (f0, f1) = README[name]
    [c] = load_curves(SAMPLES / name)
    p = c.protocol
    assert p.kind == "sweep" and p.sweep_law == "linear"
    assert p.direction == direction == c.direction
    assert p.rate_hz_per_s == pytest.approx(2.0, rel=0.02)
    assert p.start_stop()[0] == pytest.approx(f0, abs=0.05) and p.start_stop()[1] == pytest.approx(f1, abs=0.05)
    # the covered range: inside the swept band, about 0.25 Hz in from each end (README), equal to the curve's
    assert min(f0, f1) < p.f_low < min(f0, f1) + 0.5 and max(f0, f1) - 0.5 < p.f_high < max(f0, f1)
    assert p.f_low == c.frequency.min() and p.f_high == c.frequency.max()
    assert c.level_g == level and p.levels_g[0] == pytest.approx(level, rel=0.01)
    assert p.g_n == pytest.approx(G_N)                 # the files state no g_n: the standard one
    assert p.dwell is None and p.step is None
    assert "sweep_rate_hz_s" not in c.meta and p.rate_source == "measured by the rig reader"


def test_sample_csv_states_its_rate():
    """The CSV sample carries '# sweep_rate_hz_s: 2.0' in its header: the estimate agrees with it."""
    from classifier.rig import read_recording

    rec = read_recording(SAMPLES / "sweep_1g_up.csv")
    [c] = load_curves(SAMPLES / "sweep_1g_up.csv")
    assert c.protocol.rate_hz_per_s == pytest.approx(float(rec.meta["sweep_rate_hz_s"]), rel=0.002)


def test_sample_curve_table_has_no_rate():
    """The processed table: range, direction and level per curve; kind and rate unknown (no time)."""
    curves = load_curves(SAMPLES / "curves.csv")
    assert [(c.level_g, c.direction) for c in curves] == [(1.0, "up"), (2.0, "up"), (1.0, "down")]
    for c in curves:
        p = c.protocol
        assert p.kind is None and p.rate_hz_per_s is None
        assert p.direction == c.direction and p.levels_g[0] == c.level_g
        assert (p.f_low, p.f_high) == (c.frequency.min(), c.frequency.max())


@pytest.mark.parametrize("direction", ["up", "down"])
@pytest.mark.parametrize("rate", [0.5, 1.0, 2.0, 4.0])
def test_fmu_sweep_rate_and_band(fmu_recording, rate, direction):
    """FMU recordings (calibrated law, 5 N m) at 0.5-4 Hz/s, up and down: rate within 2 % (it is far better),
    the swept band and direction as synthesised, the level as driven."""
    rec = fmu_recording(1.0, direction, 5000.0, 130.0, 138.0, rate=rate, noise=0.002, dc_offset=0.01)
    c = sweep_to_curve(rec)
    p = c.protocol
    assert p.kind == "sweep" and p.sweep_law == "linear" and p.direction == direction
    assert p.rate_hz_per_s == pytest.approx(rate, rel=0.02)
    start, stop = (130.0, 138.0) if direction == "up" else (138.0, 130.0)
    assert p.start_stop()[0] == pytest.approx(start, abs=0.02) and p.start_stop()[1] == pytest.approx(stop, abs=0.02)
    # the processing drops two windows (2 x 8 periods at 130 Hz = 0.123 s) and up to one hop more at each end
    edge = rate * np.array([2 * 8 / 130.0, 3 * 8 / 130.0])
    assert 130.0 + edge[0] < p.f_low < 130.0 + edge[1] and 138.0 - edge[1] < p.f_high < 138.0 - edge[0]
    assert p.levels_g[0] == pytest.approx(1.0, rel=0.005) and c.level_g == 1.0


def test_fmu_sweep_level_and_g_n(fmu_recording):
    """A 1.5 g sweep, read with the paper's g (9.8): the level in g is the base amplitude over that g_n."""
    rec = fmu_recording(1.5, "up", 5000.0, 131.0, 137.0, rate=2.0)
    c = sweep_to_curve(Recording(rec.base, rec.response, rec.sample_rate, g_n=9.8))
    p = c.protocol
    assert p.g_n == 9.8
    assert p.levels_g[0] == pytest.approx(1.5 * G_N / 9.8, rel=0.003) and c.level_g == 1.5


@pytest.mark.parametrize("dwell, step", [(0.5, 0.5), (1.0, 0.25)])
def test_stepped_sine(dwell, step):
    """A stepped sine: kind stepped, no rate, the dwell (s) and step (Hz) as made, both directions."""
    f = np.arange(130.0, 137.01, step)
    for freqs, direction in ((f, "up"), (f[::-1], "down")):
        c = sweep_to_curve(stepped_recording(135.0, 0.02, freqs, dwell=dwell, sample_rate=5000.0))
        p = c.protocol
        assert p.kind == "stepped" and p.rate_hz_per_s is None and p.direction == direction
        assert p.dwell == pytest.approx(dwell, rel=0.02) and p.step == pytest.approx(step, rel=0.02)
        assert p.start_stop()[0] == pytest.approx(freqs[0], abs=0.01)
        assert p.f_low == pytest.approx(130.0, abs=0.01) and p.f_high == pytest.approx(137.0, abs=0.01)


def test_log_sweep_is_told_from_a_linear_one():
    """An exponential sweep 110 -> 150 Hz over 20 s: a straight line leaves ~0.4 Hz RMS, ln f a line: 'log',
    with d ln f / dt = ln(150/110) / 20 s."""
    fs, T = 5000.0, 20.0
    k = np.log(150 / 110) / T
    t = np.arange(int(T * fs)) / fs
    phase = 2 * np.pi * 110 * (np.exp(k * t) - 1) / k
    base = G_N * np.sin(phase)
    c = sweep_to_curve(Recording(base, sdof_response(base, fs, 135.0, 0.02), fs))
    p = c.protocol
    assert p.kind == "sweep" and p.sweep_law == "log"
    assert p.log_rate_per_s == pytest.approx(k, rel=0.02)
    assert p.rate_fit_rms_hz > 0.2
    lin = sweep_to_curve(chirp_recording(135.0, 0.02, 1.0, 110.0, 150.0, 2.0, 5000.0)).protocol
    assert lin.sweep_law == "linear" and lin.rate_fit_rms_hz < 0.01


def test_curve_table_rate_column_round_trip(tmp_path):
    """write_curve_table keeps a known rate (column sweep_rate_hz_s) and g_n (comment); reading gives them."""
    rec = chirp_recording(135.0, 0.02, 1.0, 128.0, 142.0, 2.0, 5000.0)
    c = sweep_to_curve(rec)
    path = tmp_path / "t.csv"
    write_curve_table([c], path)
    [back] = read_curve_table(path)
    p = back.protocol
    assert p.rate_hz_per_s == pytest.approx(c.protocol.rate_hz_per_s, rel=1e-6)
    assert p.kind == "sweep" and p.g_n == pytest.approx(G_N)
    # a comment line states the rate for every curve of a table without the column
    f = np.linspace(130, 140, 21)
    write_curve_table([TransmissibilityCurve(f, 1 + f / 100, 2.0, "down")], path)
    text = path.read_text().replace("# transmissibility", "# sweep_rate_hz_s: 0.5\n# transmissibility")
    path.write_text(text)
    [t2] = read_curve_table(path)
    assert t2.protocol.rate_hz_per_s == 0.5 and t2.protocol.direction == "down"


def test_curve_table_bad_rate(tmp_path):
    from classifier.rig import RigDataError

    path = tmp_path / "bad.csv"
    path.write_text("frequency_hz,transmissibility,level_g,sweep_rate_hz_s\n130,1,1,1\n131,2,1,-1\n132,1,1,1\n")
    with pytest.raises(RigDataError, match=r"bad.csv: .*sweep_rate_hz_s"):
        read_curve_table(path)


@pytest.mark.parametrize("direction", ["up", "down"])
def test_fmu_stepped_sine(rig_fmu, direction):
    """A stepped sine run through the FMU (calibrated law, 5 N m): kind stepped, no rate, the dwell as run
    (whole periods, mean of the inner dwells) and the step within 2 %; every point's transmissibility within
    2 % of the FMU's own per-period output at the end of its dwell."""
    from classifier.rig.synthesize import synthesize_stepped_recording

    f = np.arange(130.0, 138.01, 0.5)
    f = f if direction == "up" else f[::-1]
    rec = synthesize_stepped_recording({"spring": 3, "torque": 5.0}, 1.0, f, dwell=0.3, sample_rate=5000.0,
                                       noise=0.002, fmu=rig_fmu)
    c = sweep_to_curve(rec)
    p = c.protocol
    assert p.kind == "stepped" and p.rate_hz_per_s is None and p.direction == direction
    assert p.dwell == pytest.approx(rec.meta["dwells_s"][1:-1].mean(), rel=0.02)
    assert p.step == pytest.approx(0.5, rel=0.02)
    np.testing.assert_allclose(c.frequency, f, atol=0.02)
    ends = np.cumsum(np.round(rec.meta["dwells_s"] * rec.sample_rate).astype(int)) - 1
    np.testing.assert_allclose(c.transmissibility, rec.meta["fmu_transmissibility"][ends], rtol=0.02)
