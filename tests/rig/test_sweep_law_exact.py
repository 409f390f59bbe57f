"""measure_sweep and table_protocol on inputs whose protocol is known exactly: every field of the answer."""
import numpy as np
import pytest

from classifier.protocol import Protocol
from classifier.rig.sweep_law import measure_sweep, table_protocol


def stepped(freqs, dwell=0.5, per=5):
    """Window centres and frequencies of a stepped sine: ``per`` windows in each dwell (s)."""
    t, f, groups = [], [], []
    for i, fr in enumerate(freqs):
        ts = i * dwell + (np.arange(per) + 0.5) * dwell / per
        groups.append(np.arange(len(t), len(t) + per))
        t += list(ts)
        f += [fr] * per
    return np.array(t), np.array(f), groups


def test_stepped_sine_every_key():
    t, f, groups = stepped([120.0, 121.0, 122.0, 123.0, 124.0])
    m = measure_sweep(t, f, t_start=0.0, t_stop=2.5, dwell_groups=groups)
    assert m == Protocol("stepped", 120.0, 124.0, "up", None, m.dwell, (), None, step=1.0, swept=(120.0, 124.0))
    assert m.dwell == pytest.approx(0.5) and m.start_stop() == (120.0, 124.0)


def test_stepped_down_with_uneven_steps_and_a_cut_first_dwell():
    """Down in steps of 2, 2, 1 Hz (median 2); the first dwell cut short: the dwell comes from the changes."""
    t, f, groups = stepped([130.0, 128.0, 126.0, 125.0], dwell=0.4)
    keep = t > 0.25                                   # the record starts late: the first dwell's first windows lost
    index = np.cumsum(keep) - 1
    groups = [index[g[keep[g]]] for g in groups]
    m = measure_sweep(t[keep], f[keep], t_start=0.25, t_stop=1.6, dwell_groups=groups)
    assert (m.kind, m.direction, m.start_stop()[0], m.start_stop()[1]) == ("stepped", "down", 130.0, 125.0)
    assert m.step == 2.0 and m.dwell == pytest.approx(0.4, abs=1e-12)
    assert measure_sweep(t[keep], f[keep], t_start=0.25, t_stop=1.6, dwell_groups=groups,
                         direction="up").direction == "up"


def test_stepped_with_one_change_dwell_from_the_centres():
    t, f, groups = stepped([120.0, 122.0], dwell=0.6)
    m = measure_sweep(t, f, t_start=0.0, t_stop=1.2, dwell_groups=groups)
    assert m.dwell == pytest.approx(0.6) and m.step == 2.0


def test_linear_sweep_every_key():
    t = np.linspace(0.5, 19.5, 300)
    m = measure_sweep(t, 110.0 + 2.0 * t, t_start=0.0, t_stop=20.0)
    assert m.kind == "sweep" and m.direction == "up" and m.sweep_law == "linear"
    assert m.rate_hz_per_s == pytest.approx(2.0) and m.rate_fit_rms_hz == pytest.approx(0.0, abs=1e-9)
    assert (m.f_low, m.f_high) == pytest.approx((111.0, 149.0))
    assert (m.start_stop()[0], m.start_stop()[1]) == pytest.approx((110.0, 150.0))
    assert m.log_rate_per_s is None and m.dwell is None and m.step is None
    assert m.levels_g == () and m.g_n is None and m.rate_source == "measured by the rig reader"


def test_log_sweep_is_named_with_its_rate():
    """f = 110 exp(k t), k = ln(150 / 110) / 20 1/s: a straight line leaves ~0.4 Hz RMS, ln f fits exactly."""
    k = np.log(150.0 / 110.0) / 20.0
    t = np.linspace(0.5, 19.5, 300)
    m = measure_sweep(t, 110.0 * np.exp(k * t), t_start=0.0, t_stop=20.0)
    assert m.sweep_law == "log" and m.log_rate_per_s == pytest.approx(k, rel=1e-9)
    assert m.rate_fit_rms_hz > 0.1


def test_irregular_sweep():
    """A frequency that rises then stalls (no line, no exponential) is irregular, with no log rate."""
    t = np.linspace(0.5, 19.5, 300)
    f = 110.0 + 40.0 * np.sin(np.pi * t / 40.0) ** 2
    m = measure_sweep(t, f, t_start=0.0, t_stop=20.0)
    assert m.sweep_law == "irregular" and m.log_rate_per_s is None


def test_table_protocol_every_key():
    f = np.array([112.0, np.nan, 130.0, 148.5])
    p = table_protocol(f, "down", 2.0, 9.8, rate_hz_per_s=-1.5)
    assert p == Protocol("sweep", 112.0, 148.5, "down", 1.5, None, (2.0,), 9.8,
                         rate_source="stated in the curve table")
    assert table_protocol(f, "up", 1, None).rate_hz_per_s is None and table_protocol(f, "up", 1, None).kind is None
    assert table_protocol(f, "up", 1, None, rate_hz_per_s=float("nan")).rate_hz_per_s is None
    assert type(table_protocol(f, "up", 1, None).levels_g[0]) is float
