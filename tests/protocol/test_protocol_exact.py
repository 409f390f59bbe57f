"""classifier.protocol read exactly: the checks of a Protocol with their boundaries, the constructors' defaults,
the canonical JSON, the old meta keys (flat and the rig readers' dict) field by field, what a curve's data
show, the combination of a set of curves, and every refusal and caveat line word for word, tolerance
boundaries stated as numbers (the module's docstring: rate +-10 %, level +-1 %, 0.15 Hz of band, dwell 20 %
shorter and step 20 % coarser tolerated). No FMU, no model."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.protocol import Protocol, ProtocolError, caveats, protocol_of, refusals, shown_by

F = np.linspace(110.0, 150.0, 81)
SWEEP = Protocol("sweep", 111.0, 149.0, "up", 1.0, None, (1.0, 2.0), 9.8)
STEPPED = Protocol("stepped", 111.0, 149.0, "up", None, 0.5, (1.0,), 9.8, step=0.5)


def sweep_at(rate=1.0, direction="up", f_low=111.0, f_high=149.0, levels=(1.0,), g_n=9.8, **kw):
    return Protocol("sweep", f_low, f_high, direction, rate, None, levels, g_n, **kw)


def curve(protocol=None, level=1.0, source="c.csv", f=F, meta=None):
    return TransmissibilityCurve(f, np.ones(f.size), level, "up", source, meta or {}, protocol)


# -- the checks of a Protocol ---------------------------------------------------------------------------

@pytest.mark.parametrize("lo, hi", [(120.0, 120.0), (0.0, 150.0), (-1.0, 150.0)])
def test_a_band_needs_0_below_low_below_high(lo, hi):
    with pytest.raises(ProtocolError, match=rf"^Protocol band {lo!r}-{hi!r} Hz: need 0 < f_low < f_high$"):
        Protocol(None, lo, hi, "up", None, None, (1.0,), None)


def test_a_band_below_1_hz_is_a_band():
    p = Protocol(None, 0.5, 2.0, "up", None, None, (1.0,), None)
    assert (p.f_low, p.f_high) == (0.5, 2.0)


def test_a_zero_rate_and_a_zero_level_are_refused():
    with pytest.raises(ProtocolError, match=r"^Protocol.rate_hz_per_s 0.0 Hz/s must be > 0 \(or None\)$"):
        sweep_at(rate=0.0)
    with pytest.raises(ProtocolError, match=r"^Protocol.levels_g \(1.0, 0.0\): every level must be > 0 g$"):
        sweep_at(levels=(1.0, 0.0))


def test_a_swept_band_of_one_frequency_is_refused():
    with pytest.raises(ProtocolError, match=r"^Protocol.swept \(130.0, 130.0\) Hz: need low < high$"):
        sweep_at(swept=(130.0, 130.0))


def test_levels_and_swept_become_tuples_of_floats():
    p = Protocol("sweep", 111, 149, "up", 1.0, None, [1, 2], 9.8, swept=[110, 150])
    assert p.levels_g == (1.0, 2.0) and isinstance(p.levels_g, tuple)
    assert all(type(v) is float for v in p.levels_g)
    assert p.swept == (110.0, 150.0) and isinstance(p.swept, tuple)
    assert all(type(v) is float for v in p.swept)


def test_start_stop_of_both_names_the_direction():
    with pytest.raises(ProtocolError, match=r"^direction must be 'up' or 'down', not 'both'$"):
        sweep_at(direction="both").start_stop()


# -- stepped sine points ------------------------------------------------------------------------------------

def test_stepped_points_end_on_the_band_once():
    p = Protocol.stepped(110.0, 111.0, step=0.5)
    np.testing.assert_array_equal(p.stepped_frequencies(), [110.0, 110.5, 111.0])
    np.testing.assert_array_equal(p.stepped_frequencies("down"), [111.0, 110.5, 110.0])


def test_stepped_points_add_the_high_end_when_the_step_misses_it():
    p = Protocol.stepped(110.0, 111.2, step=0.5)
    np.testing.assert_allclose(p.stepped_frequencies(), [110.0, 110.5, 111.0, 111.2], rtol=0, atol=1e-12)
    np.testing.assert_allclose(p.stepped_frequencies("down"), [111.2, 111.0, 110.5, 110.0], rtol=0, atol=1e-12)


def test_stepped_points_an_end_within_1e_9_hz_is_reached():
    """The last step lands 1e-9 Hz short of the band's end: that is the end, not a point before it."""
    p = Protocol.stepped(110.0, 111.000000001, step=0.5)
    np.testing.assert_array_equal(p.stepped_frequencies(), [110.0, 110.5, 111.0])


# -- describe, as_dict, JSON, from_dict -------------------------------------------------------------------

def test_describe_unknown_kind_and_rate():
    p = Protocol(None, 110.0, 150.0, "down", None, None, (1.5,), None)
    assert p.describe() == "kind unknown down 110-150 Hz rate unknown, 1.5 g"
    assert sweep_at(rate=None).describe() == "sweep up 111-149 Hz rate unknown, 1 g"


def test_describe_a_stepped_sine_without_step_or_dwell():
    p = Protocol("stepped", 110.0, 150.0, "up", None, None, (1.0,), 9.8)
    assert p.describe() == "stepped sine up 110-150 Hz ? Hz steps, ? s dwell, 1 g"


def test_canonical_json_of_the_paper_sweep():
    assert Protocol.sweep().to_json() == (
        '{"direction": "up", "dwell": null, "f_high": 150.0, "f_low": 110.0, "g_n": 9.8, "kind": "sweep", '
        '"levels_g": [], "log_rate_per_s": null, "rate_fit_rms_hz": null, "rate_hz_per_s": 1.0, '
        '"rate_source": "given", "resolution": 0.05, "step": null, "sweep_law": null, "swept": null, '
        '"tolerance": 1e-07}')


def test_as_dict_without_swept_and_back():
    d = SWEEP.as_dict()
    assert d["swept"] is None and d["levels_g"] == [1.0, 2.0]
    assert Protocol.from_dict(d) == SWEEP


def test_from_dict_names_the_unknown_field_and_the_fields():
    d = dict(SWEEP.as_dict(), bogus=1)
    with pytest.raises(ProtocolError) as e:
        Protocol.from_dict(d)
    assert str(e.value) == (
        "a protocol has no field 'bogus' (fields: direction, dwell, f_high, f_low, g_n, kind, levels_g, "
        "log_rate_per_s, rate_fit_rms_hz, rate_hz_per_s, rate_source, resolution, step, sweep_law, swept, "
        "tolerance)")


def test_from_dict_of_the_old_rate_key():
    d = SWEEP.as_dict()
    d["rate"] = d.pop("rate_hz_per_s")
    assert Protocol.from_dict(d) == SWEEP


# -- the run constructors' defaults ----------------------------------------------------------------------

def test_sweep_defaults_and_g_n():
    p = Protocol.sweep()
    assert (p.kind, p.f_low, p.f_high, p.direction, p.rate_hz_per_s, p.g_n) == ("sweep", 110.0, 150.0, "up", 1.0, 9.8)
    assert (p.resolution, p.tolerance, p.rate_source, p.levels_g) == (0.05, 1e-7, "given", ())
    assert Protocol.sweep(g_n=9.80665).g_n == 9.80665


def test_stepped_defaults_and_g_n():
    p = Protocol.stepped()
    assert (p.kind, p.f_low, p.f_high, p.direction, p.step, p.dwell) == ("stepped", 110.0, 150.0, "up", 0.1, 0.5)
    assert (p.rate_hz_per_s, p.g_n, p.tolerance, p.levels_g) == (None, 9.8, 3e-6, ())
    assert Protocol.stepped(g_n=9.80665).g_n == 9.80665


# -- old meta keys --------------------------------------------------------------------------------------

def test_from_meta_flat_keys_field_by_field():
    p = Protocol.from_meta({"rate_hz_per_s": 1.2, "f_start_hz": 150.0, "f_stop_hz": 110.0, "g_n": 9.81},
                           F, "down", 2.0)
    assert p == Protocol("sweep", 110.0, 150.0, "down", 1.2, None, (2.0,), 9.81, swept=(110.0, 150.0),
                         rate_source="given")


def test_from_meta_a_single_frequency_sweep_has_no_swept_band():
    p = Protocol.from_meta({"rate_hz_per_s": 1.0, "f_start_hz": 130.0, "f_stop_hz": 130.0}, F, "up", 1.0)
    assert p.swept is None


@pytest.mark.parametrize("meta, source", [
    ({"rate_hz_per_s": 1.2}, "given"),
    ({"rate_hz_per_s": 1.2, "rate_source": "measured by the rig reader"}, "measured by the rig reader"),
    ({"sweep_rate_hz_s": 1.2}, "measured by the rig reader"),
    ({"sweep_rate_hz_s": -1.2, "format": "rig"}, "measured by the rig reader"),
    ({"sweep_rate_hz_s": 1.2, "format": "curve_table"}, "stated in the curve table"),
])
def test_where_a_flat_rate_came_from(meta, source):
    p = Protocol.from_meta(meta, F, "up", 1.0)
    assert (p.kind, p.rate_hz_per_s, p.rate_source) == ("sweep", 1.2, source)


@pytest.mark.parametrize("rate", [0.0, math.inf, "fast", None])
def test_a_rate_that_is_no_rate_is_unknown(rate):
    p = Protocol.from_meta({"rate_hz_per_s": rate}, F, "up", 1.0)
    assert (p.kind, p.rate_hz_per_s, p.rate_source) == (None, None, None)


def test_from_meta_skips_missing_frequencies():
    p = Protocol.from_meta({}, [110.0, None, 150.0], "up", 1.0)
    assert (p.f_low, p.f_high) == (110.0, 150.0)


def test_from_meta_rig_dict_field_by_field():
    rig = {"kind": "sweep", "f_low_hz": 111.0, "f_high_hz": 149.0, "rate_hz_s": 1.3, "level_g_measured": 1.02,
           "level_g": 1.0, "g_n": 9.81, "f_start_hz": 110.0, "f_stop_hz": 150.0, "sweep_law": "log",
           "rate_fit_rms_hz": 0.12, "log_rate_per_s": 0.016}
    p = Protocol.from_meta({"protocol": rig}, F, "up", 1.0)
    assert p == Protocol("sweep", 111.0, 149.0, "up", 1.3, None, (1.02,), 9.81, swept=(110.0, 150.0),
                         sweep_law="log", rate_fit_rms_hz=0.12, log_rate_per_s=0.016,
                         rate_source="measured by the rig reader")
    table = Protocol.from_meta({"protocol": rig, "format": "curve_table"}, F, "up", 1.0)
    assert table.rate_source == "stated in the curve table"


def test_from_meta_rig_dict_band_from_the_curve_and_nothing_stated():
    f = np.linspace(112.0, 148.0, 37)
    p = Protocol.from_meta({"protocol": {"kind": "stepped", "dwell_s": 0.3, "step_hz": 1.0, "level_g": 1.5}},
                           f, "down", 1.0)
    assert p == Protocol("stepped", 112.0, 148.0, "down", None, 0.3, (1.5,), None, step=1.0)
    assert p.rate_source is None and p.g_n is None


# -- what a curve's data show -----------------------------------------------------------------------------

def test_protocol_of_an_object_without_a_protocol():
    c = SimpleNamespace(frequency=np.array([112.0, 130.0, 148.0]), direction="down", level_g=1.5)
    assert protocol_of(c) == Protocol(None, 112.0, 148.0, "down", None, None, (1.5,), None)
    c.protocol = None
    assert protocol_of(c) == Protocol(None, 112.0, 148.0, "down", None, None, (1.5,), None)


@pytest.mark.parametrize("f, band", [([110.0, 150.0], (110.0, 150.0)), ([-5.0, 110.0, 150.0], (110.0, 150.0)),
                                     ([0.0, 110.0, 150.0], (110.0, 150.0)), ([0.5, 110.0], (0.5, 110.0)),
                                     ([110.0, None, math.nan, 150.0], (110.0, 150.0))])
def test_shown_by_the_band_of_the_positive_finite_frequencies(f, band):
    assert shown_by(f, "up", 2.0) == Protocol(None, band[0], band[1], "up", None, None, (2.0,), None)


@pytest.mark.parametrize("f, level", [([], 1.0), ([math.nan, math.nan], 1.0), ([120.0], 1.0),
                                      ([120.0, 120.0, 120.0], 1.0), (F, 0.0), (F, -1.0), (F, math.nan),
                                      (F, math.inf)])
def test_shown_by_nothing(f, level):
    assert shown_by(f, "up", level) is None


# -- a set of curves -------------------------------------------------------------------------------------

def test_curves_touching_at_one_frequency_share_no_band():
    a = curve(source="a.csv", f=np.linspace(110.0, 130.0, 21))
    b = curve(source="b.csv", f=np.linspace(130.0, 150.0, 21))
    with pytest.raises(ProtocolError) as e:
        Protocol.from_curves([a, b])
    assert str(e.value) == "the curves share no frequency band (a.csv 110.00-130.00 Hz, b.csv 130.00-150.00 Hz)"


def test_the_median_rate_of_five_curves():
    cs = [curve(sweep_at(rate=r, levels=(1.0,))) for r in (1.4, 1.0, 1.3, 1.1, 1.2)]
    assert Protocol.from_curves(cs).rate_hz_per_s == 1.2


def test_stepped_curves_have_no_rate_even_when_stated():
    cs = [curve(Protocol("stepped", 111.0, 149.0, "up", 1.0, 0.5, (1.0,), 9.8, step=0.5)) for _ in range(2)]
    p = Protocol.from_curves(cs)
    assert (p.kind, p.rate_hz_per_s, p.dwell, p.step) == ("stepped", None, 0.5, 0.5)


def test_mixed_kinds_have_no_dwell_or_step():
    cs = [curve(STEPPED), curve(sweep_at())]
    p = Protocol.from_curves(cs)
    assert (p.kind, p.dwell, p.step) == (None, None, None)


def test_levels_grouped_by_nominal_level_to_3_decimals():
    cs = [curve(level=1.0), curve(level=1.4)]
    assert Protocol.from_curves(cs).levels_g == (1.0, 1.4)
    cs = [curve(level=1.0), curve(level=1.0004)]
    assert Protocol.from_curves(cs).levels_g == (1.0,)


def test_a_run_protocol_curve_counts_at_its_nominal_level():
    p = Protocol.from_curves([curve(Protocol.sweep(), level=1.5)])
    assert p.levels_g == (1.5,)


# -- refusals ------------------------------------------------------------------------------------------------

def test_rate_against_a_2_hz_per_s_model():
    trained = sweep_at(rate=2.0)
    assert refusals(trained, sweep_at(rate=2.1), "x") == []
    assert refusals(trained, sweep_at(rate=2.3), "x") == [
        "x: swept at 2.3 Hz/s; the model was trained at 2 Hz/s (tolerance +-10 %)"]


def test_band_edges_0_15_hz_short_are_tolerated():
    assert refusals(SWEEP, sweep_at(f_low=111.15, f_high=148.85, levels=(1.0,)), "x") == []
    assert refusals(SWEEP, sweep_at(f_low=111.16, f_high=149.0), "x") == [
        "x: covers 111.16-149.00 Hz; the model's curves cover 111-149 Hz and its features are read on that band"]


def test_dwell_0_4_s_tolerated_for_0_5_s():
    trained = Protocol("stepped", 111.0, 149.0, "up", None, 0.5, (1.0,), 9.8, step=0.5)
    ok = Protocol("stepped", 111.0, 149.0, "up", None, 0.4, (1.0,), 9.8, step=0.6)
    assert refusals(trained, ok, "x") == []
    bad = Protocol("stepped", 111.0, 149.0, "up", None, 0.39, (1.0,), 9.8, step=0.61)
    assert refusals(trained, bad, "x") == [
        "x: dwells 0.39 s per frequency; the model was trained with 0.5 s (at least 0.4 s tolerated)",
        "x: steps of 0.61 Hz; the model was trained with 0.5 Hz (at most 0.6 Hz tolerated)"]


def test_a_sweep_against_a_stepped_model_is_refused_for_its_kind_alone():
    m = Protocol("sweep", 111.0, 149.0, "up", 1.0, 0.1, (1.0,), 9.8, step=2.0)
    assert refusals(STEPPED, m, "x") == ["x: a sine sweep; the model was trained on a stepped sine"]


@pytest.mark.parametrize("law, log_rate, extra", [("log", 0.016, ", 0.016 1/s in ln f"), ("log", None, ""),
                                                  ("irregular", 0.02, "")])
def test_a_sweep_that_is_not_linear(law, log_rate, extra):
    m = sweep_at(sweep_law=law, rate_fit_rms_hz=0.5, log_rate_per_s=log_rate)
    assert refusals(SWEEP, m, "x") == [
        f"x: a {law} sweep (a straight line through frequency against time leaves 0.5 Hz RMS{extra}); the model "
        "was trained on linear sweeps"]


def test_the_nominal_level_when_the_protocol_states_none():
    m = sweep_at(levels=())
    assert refusals(SWEEP, m, "x", 1.0) == []
    assert refusals(SWEEP, m, "x", 1.5) == [
        "x: base level 1.5 g (14.7 m/s^2); the model was trained at 1 g and 2 g (9.8, 19.6 m/s^2, tolerance "
        "+-1 %)"]


def test_level_in_the_curves_g_when_the_model_has_none():
    no_g = sweep_at(rate=None, levels=(2.0,), g_n=None)
    assert refusals(no_g, sweep_at(levels=(2.0,), g_n=9.0), "x") == []
    assert refusals(no_g, sweep_at(levels=(2.05,), g_n=None), "x") == [
        "x: base level 2.05 g (20.1 m/s^2); the model was trained at 2 g (19.6 m/s^2, tolerance +-1 %)"]


# -- caveats -------------------------------------------------------------------------------------------------

def test_caveats_of_a_sweep_without_rate_and_of_an_unknown_kind():
    assert caveats(SWEEP, sweep_at(rate=None), "x") == [
        "x: sweep rate unknown (a curve table has no time); the answer assumes the model's 1 Hz/s"]
    unknown = Protocol(None, 111.0, 149.0, "up", None, None, (1.0,), None)
    assert caveats(STEPPED, unknown, "x") == [
        "x: excitation unknown (a curve table); the answer assumes a stepped sine like the model's"]
    assert caveats(Protocol(None, 111.0, 149.0, "up", None, None, (1.0,), 9.8), unknown, "x") == []


def test_the_rate_assumed_for_a_curve_that_states_none_is_1_hz_per_s():
    """The paper's protocol, 110-150 Hz at 1 Hz/s (``RATE_DEFAULT``), as the FMU sweeper takes it."""
    from classifier.identify.fmu_sweep import sweep_rate

    assert sweep_rate(curve()) == (1.0, "assumed (the paper's protocol)")


def test_a_measured_both_is_held_direction_by_direction():
    """Curves swept both ways (e.g. Protocol.from_curves of an up and a down curve) against a model of both ways
    pass; against an up-only model the down-sweep alone is refused."""
    both = Protocol.sweep(111.0, 149.0, direction="both")
    up = Protocol.sweep(111.0, 149.0, direction="up")
    assert refusals(both, both, "c", 1.0) == []
    assert refusals(up, both, "c", 1.0) == ["c: a down-sweep; the model was trained on up-sweeps only"]
    assert refusals(both, up, "c", 1.0) == []
