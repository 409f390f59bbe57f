"""The protocol check's messages and results read exactly: the name a curve goes by, the level check's g
when the model or the curve does not state one, the warnings of a curve table, the check as a dict, and the
crop to the model's band (inclusive edges, metadata kept)."""
import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.model.protocol_domain import assess_protocol, check_protocol, crop_to_band, protocol_warnings
from classifier.protocol import Protocol

SWEEP = Protocol("sweep", 111.0, 149.0, "up", 1.0, None, (1.0, 2.0), 9.8)
F = np.linspace(110.0, 150.0, 81)


def table(level=1.0, source="t.csv", meta=None, f=F):
    """A curve as a curve table gives it: no protocol, no time."""
    return TransmissibilityCurve(f, np.ones(f.size), level, "up", source, meta or {})


@pytest.mark.parametrize("source, meta, name", [("a.csv", {"file": "b.csv"}, "a.csv"),
                                                (None, {"file": "b.csv"}, "b.csv"), (None, {}, "curve"),
                                                (None, None, "curve")])
def test_the_name_a_curve_goes_by(source, meta, name):
    c = TransmissibilityCurve(F, np.ones(F.size), 1.0, "up", source, meta)
    [w1, w2] = protocol_warnings([c], SWEEP)
    assert w1 == (f"{name} (1 g, up): sweep rate unknown (a curve table has no time); the answer assumes the "
                  "model's 1 Hz/s")
    assert w2 == (f"{name} (1 g, up): excitation unknown (a curve table); the answer assumes a sine sweep like the "
                  "model's")


def test_no_warning_when_the_model_kind_is_unknown_too():
    unknown = Protocol(None, 111.0, 149.0, "up", None, None, (1.0, 2.0), 9.8)
    assert protocol_warnings([table()], unknown) == []


def test_an_unknown_kind_of_excitation_is_refused_where_the_curve_is_made():
    """An old ``meta["protocol"]`` naming a kind that is neither sweep nor stepped sine: the curve cannot be
    made (the one protocol type has two kinds and "unknown"), with the field and the value named."""
    from classifier.protocol import ProtocolError

    with pytest.raises(ProtocolError, match=r"^Protocol.kind must be one of \('sweep', 'stepped'\) or None, "
                                            r"not 'chirp-ish'$"):
        table(meta={"protocol": {"kind": "chirp-ish", "f_low_hz": 110.0, "f_high_hz": 150.0, "level_g": 1.0}})


def test_level_in_the_curves_g_when_the_model_has_none():
    """A model without g_n compares in the curve's g (9.0 here: 2 g = 18 m/s^2), else in the standard g."""
    no_g = Protocol("sweep", 111.0, 149.0, "up", None, None, (2.0,), None)
    c = table(2.0, meta={"g_n": 9.0})
    assert check_protocol([c], no_g) == []
    [r] = check_protocol([table(2.05)], no_g)
    assert r == ("t.csv (2.05 g, up): base level 2.05 g (20.1 m/s^2); the model was trained at 2 g (19.6 m/s^2, "
                 "tolerance +-1 %)")


def test_level_read_from_the_protocol_then_the_curve():
    c = table(1.0, meta={"protocol": {"kind": None, "f_low_hz": 110.0, "f_high_hz": 150.0, "level_g": 1.5,
                                      "g_n": 9.8}})
    [r] = check_protocol([c], SWEEP)
    assert r == ("t.csv (1 g, up): base level 1.5 g (14.7 m/s^2); the model was trained at 1 g and 2 g "
                 "(9.8, 19.6 m/s^2, tolerance +-1 %)")


def test_the_check_as_a_dict():
    check = assess_protocol([table()], SWEEP)
    d = check.as_dict()
    assert list(d) == ["ok", "reasons", "warnings", "trained", "measured", "notes"]
    assert d["ok"] is True and d["reasons"] == [] and len(d["warnings"]) == 2 and d["notes"] == []
    assert d["trained"] == SWEEP.as_dict() and d["measured"]["f_low"] == 110.0


def test_curves_sharing_no_band_have_no_measured_protocol_and_say_why():
    a, b = table(f=np.linspace(110, 120, 11)), table(2.0, f=np.linspace(130, 150, 21))
    check = assess_protocol([a, b], SWEEP)
    assert check.measured is None and check.as_dict()["measured"] is None
    assert len(check.notes) == 1 and check.notes[0]
    assert not check.ok


def test_crop_to_band_keeps_the_edges_and_the_metadata():
    f = np.array([110.0, 110.85, 111.0, 130.0, 149.0, 149.15, 150.0])
    outside = table(f=np.array([100.0, 149.0, 160.0]), source="o.csv")
    inside = table(f=np.linspace(112.0, 148.0, 5), source="i.csv")
    c = TransmissibilityCurve(f, np.arange(7.0), 2.0, "up", "c.csv", {"file": "c.csv"})
    out = crop_to_band([inside, c, outside], SWEEP)
    assert [o.source for o in out] == ["i.csv", "c.csv", "o.csv"]
    assert out[1].frequency.tolist() == [110.85, 111.0, 130.0, 149.0, 149.15]   # 111 - 0.15 .. 149 + 0.15 inclusive
    assert out[1].transmissibility.tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert out[1].level_g == 2.0 and out[1].meta == {"file": "c.csv", "cropped_to_hz": [110.85, 149.15]}
    assert out[0] is inside and out[2].frequency.tolist() == [149.0]
    bare = TransmissibilityCurve(f, np.arange(7.0), 1.0, "up", None, None)
    assert crop_to_band([bare], SWEEP)[0].meta == {"cropped_to_hz": [110.85, 149.15]}
