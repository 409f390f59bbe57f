"""The protocol check's documented tolerances as numbers (classifier.model.protocol_domain's docstring:
rate +-10 %, level +-1 % of the base amplitude in m/s^2, band 0.15 Hz, dwell -20 %, step +20 %), each
tested just inside and just outside, so that a widened or narrowed tolerance fails here. The values are
written out, not computed from the module's constants."""
from pathlib import Path

import pytest

from dataclasses import replace

from classifier.model.protocol_domain import check_protocol, load_protocol
from classifier.protocol import Protocol

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = load_protocol(ROOT / "datasets" / "specs" / "default.toml")   # 111-149 Hz, up, 1 Hz/s, 1 g & 2 g
STEPPED = Protocol("stepped", 111.0, 149.0, "up", None, 1.0, (1.0, 2.0), 9.8, step=0.5)


def stated(curve, name="r.csv", **protocol):
    """``curve`` with its measured protocol replaced in part (what a recording swept so would state)."""
    return replace(curve.with_protocol(**protocol), source=name)


def test_default_protocol_is_the_one_stated():
    assert (DEFAULT.kind, DEFAULT.rate_hz_per_s, DEFAULT.f_low, DEFAULT.f_high, tuple(DEFAULT.levels_g)) == \
        ("sweep", 1.0, 111.0, 149.0, (1.0, 2.0))


@pytest.mark.parametrize("rate, refused", [(1.09, False), (0.91, False), (1.12, True), (0.88, True),
                                           (1.0, False), (1.5, True)])
def test_rate_tolerance_ten_percent(sdof_curve, rate, refused):
    reasons = check_protocol([stated(sdof_curve(1.0), "fast.tdms", rate_hz_per_s=rate)], DEFAULT)
    if not refused:
        assert reasons == []
    else:
        [r] = reasons
        assert r == (f"fast.tdms (1 g, up): swept at {rate:.3g} Hz/s; the model was trained at 1 Hz/s "
                     "(tolerance +-10 %)")


@pytest.mark.parametrize("rate, refused", [(1.09, False), (1.12, True), (0.91, False), (0.88, True)])
def test_rate_tolerance_on_measured_sweeps(sdof_curve, rate, refused):
    """The same bounds on chirps really swept at those rates, their rate measured by the rig reader."""
    c = sdof_curve(1.0, rate=rate, name="chirp.csv")
    assert c.protocol.rate_hz_per_s == pytest.approx(rate, rel=1e-3)
    assert bool(check_protocol([c], DEFAULT)) == refused


@pytest.mark.parametrize("level_g, refused", [(2.018, False), (1.982, False), (2.022, True), (1.978, True),
                                              (1.009, False), (1.011, True), (1.5, True)])
def test_level_tolerance_one_percent(sdof_curve, level_g, refused):
    c = stated(sdof_curve(1.0), "lv.csv", levels_g=(level_g,), g_n=9.8)   # the model's own g: no conversion
    reasons = check_protocol([c], DEFAULT)
    assert bool(reasons) == refused
    if refused:
        assert "tolerance +-1 %" in reasons[0]


@pytest.mark.parametrize("f_low, f_high, refused", [(111.14, 149.0, False), (111.16, 149.0, True),
                                                    (111.0, 148.86, False), (111.0, 148.84, True)])
def test_band_tolerance_015_hz(sdof_curve, f_low, f_high, refused):
    c = stated(sdof_curve(1.0), "band.csv", f_low=f_low, f_high=f_high)
    reasons = check_protocol([c], DEFAULT)
    assert bool(reasons) == refused
    if refused:
        assert reasons == [f"band.csv (1 g, up): covers {f_low:.2f}-{f_high:.2f} Hz; the model's curves cover "
                           "111-149 Hz and its features are read on that band"]


@pytest.mark.parametrize("dwell, step, expected", [
    (0.81, 0.5, []), (0.79, 0.5, ["dwells 0.79 s per frequency; the model was trained with 1 s "
                                  "(at least 0.8 s tolerated)"]),
    (1.0, 0.59, []), (1.0, 0.61, ["steps of 0.61 Hz; the model was trained with 0.5 Hz (at most 0.6 Hz tolerated)"]),
    (2.0, 0.1, [])])
def test_stepped_tolerances_twenty_percent(stepped_curve, dwell, step, expected):
    c = stated(stepped_curve, "st.tdms", dwell=dwell, step=step)
    assert check_protocol([c], STEPPED) == [f"st.tdms (1 g, up): {e}" for e in expected]
