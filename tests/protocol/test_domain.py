"""check_protocol: one reason per kind of mismatch, naming the file and both values; none for a match."""
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.model.protocol_domain import (BAND_TOL_HZ, LEVEL_TOL, RATE_TOL, assess_protocol, check_protocol,
                                              crop_to_band, load_protocol, protocol_warnings, trained_protocol)
from classifier.protocol import Protocol
from classifier.rig import load_curves

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = load_protocol(ROOT / "datasets" / "specs" / "default.toml")   # 111-149 Hz, up, 1 Hz/s, 1 g & 2 g


def test_matching_recording_has_no_reason(sdof_curve):
    curves = [sdof_curve(1.0), sdof_curve(2.0)]
    assert check_protocol(curves, DEFAULT) == []
    assert protocol_warnings(curves, DEFAULT) == []
    check = assess_protocol(curves, DEFAULT)
    assert check.ok and check.measured.rate_hz_per_s == pytest.approx(1.0, rel=0.01)
    json.dumps(check.as_dict())


def test_matching_fmu_recording_has_no_reason():
    """The FMU's own sweep on the default protocol (110-150 Hz, 1 Hz/s, the paper's g), read as a rig file."""
    from classifier.rig import synthesize_recording, sweep_to_curve

    rec = synthesize_recording({"spring": 3, "torque": 5.0, "g_n": 9.8}, 2.0, "up", sample_rate=4000.0,
                               f_low=110.0, f_high=150.0, rate=1.0, noise=0.002)
    assert check_protocol([sweep_to_curve(rec, source="fmu.csv")], DEFAULT) == []


@pytest.mark.parametrize("rate", [2.0, 0.5, 1.0 + 1.3 * RATE_TOL, 1.0 - 1.3 * RATE_TOL])
def test_rate_outside_tolerance(sdof_curve, rate):
    c = sdof_curve(1.0, rate=rate, name="fast.tdms")
    [reason] = check_protocol([c], DEFAULT)
    assert reason.startswith("fast.tdms (1 g, up): swept at ")
    assert f"{rate:.3g} Hz/s" in reason and "trained at 1 Hz/s" in reason and f"+-{100 * RATE_TOL:.0f} %" in reason


@pytest.mark.parametrize("rate", [1.0 + 0.7 * RATE_TOL, 1.0 - 0.7 * RATE_TOL])
def test_rate_inside_tolerance(sdof_curve, rate):
    assert check_protocol([sdof_curve(1.0, rate=rate)], DEFAULT) == []


def test_down_sweep(sdof_curve):
    [reason] = check_protocol([sdof_curve(1.0, "down", name="down.mat")], DEFAULT)
    assert reason == "down.mat (1 g, down): a down-sweep; the model was trained on up-sweeps only"
    both = Protocol(**{**DEFAULT.__dict__, "direction": "both"})
    assert check_protocol([sdof_curve(1.0, "down")], both) == []


def test_band_not_covering_the_grid(sdof_curve):
    c = sdof_curve(1.0, f_low=120.0, f_high=145.0, name="narrow.uff")
    [reason] = check_protocol([c], DEFAULT)
    lo, hi = c.frequency.min(), c.frequency.max()
    assert reason == (f"narrow.uff (1 g, up): covers {lo:.2f}-{hi:.2f} Hz; the model's curves cover 111-149 Hz "
                      "and its features are read on that band")
    # a sweep a little wider than the grid on both sides is fine, and one short by less than the tolerance
    assert check_protocol([sdof_curve(1.0, f_low=105.0, f_high=155.0)], DEFAULT) == []
    short = TransmissibilityCurve(np.linspace(111 + 0.5 * BAND_TOL_HZ, 149, 50), np.ones(50), 1.0, "up", "t.csv",
                                  protocol=replace(c.protocol, f_low=111 + 0.5 * BAND_TOL_HZ, f_high=149.0))
    assert check_protocol([short], DEFAULT) == []


@pytest.mark.parametrize("level, refused", [(1.5, True), (2.0 * (1 + 2 * LEVEL_TOL), True),
                                            (2.0 * (1 + 0.5 * LEVEL_TOL), False), (4.0, True)])
def test_level(sdof_curve, level, refused):
    reasons = check_protocol([sdof_curve(level, name="lv.csv")], DEFAULT)
    assert bool(reasons) == refused
    if refused:
        [r] = reasons
        assert r.startswith("lv.csv (") and "the model was trained at 1 g and 2 g" in r
        assert f"{level:.3g} g" in r and "m/s^2" in r


def test_level_compared_in_si(sdof_curve):
    """1 g read with g_n = 9.80665 against a model of 1 g = 9.8 m/s^2: 0.07 % apart, inside; the same
    nominal 1 g with a g_n of 9.0 m/s^2 is 8 % less base acceleration: refused."""
    assert check_protocol([sdof_curve(1.0)], DEFAULT) == []
    [r] = check_protocol([sdof_curve(1.0, g_n=9.0, name="g9.csv")], DEFAULT)
    assert "g9.csv" in r and "9 m/s^2" in r


def test_stepped_against_sweep(stepped_curve):
    [reason] = check_protocol([stepped_curve], DEFAULT)
    assert reason == "stepped.tdms (1 g, up): a stepped sine; the model was trained on a sine sweep"
    stepped = Protocol("stepped", 111.0, 149.0, "up", None, 0.3, (1.0, 2.0), 9.8, step=1.0)
    assert check_protocol([stepped_curve], stepped) == []
    longer = Protocol("stepped", 111.0, 149.0, "up", None, 1.0, (1.0, 2.0), 9.8, step=0.5)
    reasons = check_protocol([stepped_curve], longer)
    assert any(r.startswith("stepped.tdms (1 g, up): dwells 0.3 s") and "trained with 1 s" in r for r in reasons)
    assert any("steps of 1 Hz" in r and "trained with 0.5 Hz" in r for r in reasons)


def test_sweep_against_stepped_model(sdof_curve):
    stepped = Protocol("stepped", 111.0, 149.0, "up", None, 0.5, (1.0, 2.0), 9.8, step=0.1)
    [reason] = check_protocol([sdof_curve(1.0, name="s.csv")], stepped)
    assert reason == "s.csv (1 g, up): a sine sweep; the model was trained on a stepped sine"


def test_log_sweep(log_curve):
    [reason] = check_protocol([log_curve], DEFAULT)
    assert reason.startswith("log.mat (1 g, up): a log sweep") and "linear sweeps" in reason


def test_curve_table_rate_unknown_is_a_warning(tmp_path, sdof_curve):
    """A curve table has no time: no refusal for the rate, but a warning that the trained rate is assumed."""
    c = sdof_curve(1.0)
    path = tmp_path / "table.csv"
    path.write_text("frequency_hz,transmissibility,level_g\n"
                    + "".join(f"{f:.4f},{t:.5f},1\n" for f, t in zip(c.frequency, c.transmissibility)))
    curves = load_curves(path)
    assert check_protocol(curves, DEFAULT) == []
    warnings = protocol_warnings(curves, DEFAULT)
    assert "table.csv (1 g, up): sweep rate unknown (a curve table has no time); the answer assumes the " \
           "model's 1 Hz/s" in warnings
    assert assess_protocol(curves, DEFAULT).ok


def test_sample_files_against_the_shipped_model():
    """The shipped samples (2 Hz/s, 4 Hz wide) against the shipped model (1 Hz/s, 111-149 Hz): refused for
    rate and band; the down-sweep also for its direction."""
    from classifier.default_model import default_model_path

    trained = trained_protocol(default_model_path(build=False))
    assert trained == DEFAULT
    reasons = check_protocol(load_curves(ROOT / "datasets" / "rig_samples" / "sweep_1g_down.mat"), trained)
    assert len(reasons) == 3
    assert "swept at 2 Hz/s" in reasons[1] and "down-sweep" in reasons[0] and "covers 133" in reasons[2]


def test_several_mismatches_one_line_each(sdof_curve):
    c = sdof_curve(1.5, "down", 120.0, 140.0, 2.0, name="all.csv")
    reasons = check_protocol([c], DEFAULT)
    assert len(reasons) == 4 and all(r.startswith("all.csv (1.5 g, down): ") and "\n" not in r for r in reasons)


def test_crop_to_band(sdof_curve):
    wide = sdof_curve(1.0, f_low=100.0, f_high=160.0)
    [cut] = crop_to_band([wide], DEFAULT)
    assert cut.frequency.min() >= 111 - BAND_TOL_HZ and cut.frequency.max() <= 149 + BAND_TOL_HZ
    assert cut.frequency.min() < 111 and cut.meta["cropped_to_hz"] == [111 - BAND_TOL_HZ, 149 + BAND_TOL_HZ]
    inside = TransmissibilityCurve(np.linspace(112, 148, 50), np.ones(50), 1.0)
    assert crop_to_band([inside], DEFAULT)[0] is inside
