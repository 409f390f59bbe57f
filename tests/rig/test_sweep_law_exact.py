"""measure_sweep and table_protocol on inputs whose protocol is known exactly: every key of the answer."""
import numpy as np
import pytest

from classifier.rig.sweep_law import measure_sweep, table_protocol

KEYS = ["kind", "direction", "f_low_hz", "f_high_hz", "rate_hz_s", "rate_fit_rms_hz", "sweep_law", "log_rate_per_s",
        "f_start_hz", "f_stop_hz", "dwell_s", "step_hz"]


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
    assert list(m) == KEYS
    assert m == {"kind": "stepped", "direction": "up", "f_low_hz": 120.0, "f_high_hz": 124.0, "rate_hz_s": None,
                 "rate_fit_rms_hz": None, "sweep_law": None, "log_rate_per_s": None, "f_start_hz": 120.0,
                 "f_stop_hz": 124.0, "dwell_s": pytest.approx(0.5), "step_hz": 1.0}


def test_stepped_down_with_uneven_steps_and_a_cut_first_dwell():
    """Down in steps of 2, 2, 1 Hz (median 2); the first dwell cut short: the dwell comes from the changes."""
    t, f, groups = stepped([130.0, 128.0, 126.0, 125.0], dwell=0.4)
    keep = t > 0.25                                   # the record starts late: the first dwell's first windows lost
    index = np.cumsum(keep) - 1
    groups = [index[g[keep[g]]] for g in groups]
    m = measure_sweep(t[keep], f[keep], t_start=0.25, t_stop=1.6, dwell_groups=groups)
    assert (m["kind"], m["direction"], m["f_start_hz"], m["f_stop_hz"]) == ("stepped", "down", 130.0, 125.0)
    assert m["step_hz"] == 2.0 and m["dwell_s"] == pytest.approx(0.4, abs=1e-12)
    assert measure_sweep(t[keep], f[keep], t_start=0.25, t_stop=1.6, dwell_groups=groups,
                         direction="up")["direction"] == "up"


def test_stepped_with_one_change_dwell_from_the_centres():
    t, f, groups = stepped([120.0, 122.0], dwell=0.6)
    m = measure_sweep(t, f, t_start=0.0, t_stop=1.2, dwell_groups=groups)
    assert m["dwell_s"] == pytest.approx(0.6) and m["step_hz"] == 2.0


def test_linear_sweep_every_key():
    t = np.linspace(0.5, 19.5, 300)
    m = measure_sweep(t, 110.0 + 2.0 * t, t_start=0.0, t_stop=20.0)
    assert list(m) == KEYS
    assert m["kind"] == "sweep" and m["direction"] == "up" and m["sweep_law"] == "linear"
    assert m["rate_hz_s"] == pytest.approx(2.0) and m["rate_fit_rms_hz"] == pytest.approx(0.0, abs=1e-9)
    assert (m["f_low_hz"], m["f_high_hz"]) == pytest.approx((111.0, 149.0))
    assert (m["f_start_hz"], m["f_stop_hz"]) == pytest.approx((110.0, 150.0))
    assert m["log_rate_per_s"] is None and m["dwell_s"] is None and m["step_hz"] is None


def test_log_sweep_is_named_with_its_rate():
    """f = 110 exp(k t), k = ln(150 / 110) / 20 1/s: a straight line leaves ~0.4 Hz RMS, ln f fits exactly."""
    k = np.log(150.0 / 110.0) / 20.0
    t = np.linspace(0.5, 19.5, 300)
    m = measure_sweep(t, 110.0 * np.exp(k * t), t_start=0.0, t_stop=20.0)
    assert m["sweep_law"] == "log" and m["log_rate_per_s"] == pytest.approx(k, rel=1e-9)
    assert m["rate_fit_rms_hz"] > 0.1


def test_irregular_sweep():
    """A frequency that rises then stalls (no line, no exponential) is irregular, with no log rate."""
    t = np.linspace(0.5, 19.5, 300)
    f = 110.0 + 40.0 * np.sin(np.pi * t / 40.0) ** 2
    m = measure_sweep(t, f, t_start=0.0, t_stop=20.0)
    assert m["sweep_law"] == "irregular" and m["log_rate_per_s"] is None


def test_table_protocol_every_key():
    f = np.array([112.0, np.nan, 130.0, 148.5])
    p = table_protocol(f, "down", 2.0, 9.8, rate_hz_s=-1.5)
    assert p == {"kind": None, "direction": "down", "f_low_hz": 112.0, "f_high_hz": 148.5, "rate_hz_s": 1.5,
                 "rate_fit_rms_hz": None, "sweep_law": None, "log_rate_per_s": None, "f_start_hz": None,
                 "f_stop_hz": None, "dwell_s": None, "step_hz": None, "level_g": 2.0, "level_g_measured": None,
                 "g_n": 9.8}
    assert table_protocol(f, "up", 1, None)["rate_hz_s"] is None
    assert table_protocol(f, "up", 1, None, rate_hz_s=float("nan"))["rate_hz_s"] is None
    assert type(table_protocol(f, "up", 1, None)["level_g"]) is float
