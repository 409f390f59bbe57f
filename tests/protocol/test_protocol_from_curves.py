"""Protocol.from_curves and protocol_of on curves whose protocol is stated, here in the meta keys that curves
carried before curve.protocol (old ones still read): the shared band, the median rate, dwell and step, the
measured levels, the drive's band, and what is mixed or unknown."""
import math

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.protocol import Protocol, protocol_of

F = np.linspace(110.0, 150.0, 41)


def curve(level, source="c.csv", **p):
    base = {"kind": "sweep", "direction": "up", "f_low_hz": 110.0, "f_high_hz": 150.0, "rate_hz_s": 1.0,
            "f_start_hz": 110.0, "f_stop_hz": 150.0, "level_g_measured": None, "g_n": 9.8, "dwell_s": None,
            "step_hz": None}
    return TransmissibilityCurve(F, np.ones(F.size), level, p.get("direction", "up"), source,
                                 {"protocol": {**base, **p}})


def test_shared_band_median_rate_measured_levels_and_drive_band():
    cs = [curve(1.0, f_low_hz=110.5, f_high_hz=149.5, rate_hz_s=1.0, level_g_measured=1.013, f_start_hz=109.0),
          curve(2.0, f_low_hz=111.0, f_high_hz=150.0, rate_hz_s=1.04, level_g_measured=2.02, f_stop_hz=151.0),
          curve(1.0, f_low_hz=110.0, f_high_hz=149.0, rate_hz_s=0.98, level_g_measured=1.011)]
    p = Protocol.from_curves(cs)
    assert (p.kind, p.direction, p.f_low, p.f_high, p.rate_hz_per_s, p.dwell, p.step) == ("sweep", "up", 111.0, 149.0, 1.0,
                                                                                  None, None)
    assert p.levels_g == (1.01, 2.02) and p.g_n == 9.8 and p.swept == (109.0, 151.0)


def test_mixed_and_unknown():
    a = curve(1.0, rate_hz_s=1.0, g_n=9.8)
    b = curve(2.0, direction="down", rate_hz_s=None, g_n=9.81, f_start_hz=None)
    p = Protocol.from_curves([a, b])
    assert p.direction == "both" and p.rate_hz_per_s is None and p.g_n is None and p.swept is None
    assert Protocol.from_curves([a, curve(2.0, kind="stepped", dwell_s=0.5, step_hz=1.0)]).kind is None
    assert Protocol.from_curves([a]).levels_g == (1.0,)          # no measured level: the nominal one


def test_stepped_median_of_an_even_number():
    cs = [curve(1.0, kind="stepped", rate_hz_s=None, dwell_s=0.3, step_hz=1.0),
          curve(2.0, kind="stepped", rate_hz_s=None, dwell_s=0.5, step_hz=0.5)]
    p = Protocol.from_curves(cs)
    assert p.kind == "stepped" and p.rate_hz_per_s is None
    assert p.dwell == pytest.approx(0.4) and p.step == pytest.approx(0.75)
    three = Protocol.from_curves(cs + [curve(1.0, kind="stepped", rate_hz_s=None, dwell_s=0.9, step_hz=2.0)])
    assert three.dwell == pytest.approx(0.5) and three.step == pytest.approx(1.0)


def test_no_curves_and_no_shared_band():
    with pytest.raises(ValueError, match="^Protocol.from_curves needs at least one curve$"):
        Protocol.from_curves([])
    a = curve(1.0, "a.csv", f_low_hz=110.0, f_high_hz=120.0)
    b = curve(2.0, None, f_low_hz=130.0, f_high_hz=150.0)
    with pytest.raises(ValueError) as exc:
        Protocol.from_curves([a, b])
    assert str(exc.value) == "the curves share no frequency band (a.csv 110.00-120.00 Hz, ? 130.00-150.00 Hz)"


@pytest.mark.parametrize("meta, kind, rate", [({"rate_hz_per_s": 2.0}, "sweep", 2.0), ({"sweep_rate_hz_s": "0.5"},
                                               "sweep", 0.5), ({"rate_hz_per_s": -1.0}, "sweep", 1.0),
                                              ({"rate_hz_per_s": float("nan")}, None, None), ({}, None, None)])
def test_protocol_of_a_curve_with_old_meta_keys(meta, kind, rate):
    """The rate's old spellings, read as one (its sign is the direction's: |rate|), with the g_n beside it; the
    keys leave ``meta`` for ``curve.protocol``."""
    c = TransmissibilityCurve(F, np.ones(F.size), 2, "down", "t.csv", {**meta, "g_n": 9.8, "file": "t.csv"})
    p = protocol_of(c)
    assert (p.kind, p.rate_hz_per_s, p.direction, p.f_low, p.f_high) == (kind, rate, "down", 110.0, 150.0)
    assert p.levels_g == (2.0,) and type(p.levels_g[0]) is float and p.g_n == 9.8 and c.g_n == 9.8
    assert c.meta == {"file": "t.csv"}


def test_protocol_of_a_stepped_curve_with_old_meta_keys():
    c = TransmissibilityCurve(F, np.ones(F.size), 1.0, "up", "s.csv", {"dwell_s": "0.5", "step_hz": 1})
    p = protocol_of(c)
    assert p.kind == "stepped" and p.dwell == 0.5 and p.step == 1.0
    no_step = protocol_of(TransmissibilityCurve(F, np.ones(F.size), 1.0, "up", "s.csv", {"dwell_s": 0.5}))
    assert math.isnan(no_step.step)
    bare = TransmissibilityCurve(F, np.ones(F.size), 1.0, "up", "s.csv", None)
    assert bare.protocol == protocol_of(bare) and bare.protocol.kind is None and bare.protocol.levels_g == (1.0,)
    assert TransmissibilityCurve(F[:1], np.ones(1), 1.0, "up").protocol is None        # one point: no band
