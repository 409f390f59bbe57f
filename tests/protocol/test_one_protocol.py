"""The rig protocol as one value (issue 24 item 1): a spec, an FMU run, a recording and a model file all give a
classifier.protocol.Protocol; the one comparison names the field and both values; identification completes a
curve's protocol (rate, g_n) where it states none, and leaves a stated one alone."""
from pathlib import Path

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.generate.spec import load_spec
from classifier.protocol import Protocol, caveats, refusals
from classifier.rig import load_curves

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "datasets" / "rig_samples"
TRAINED = Protocol("sweep", 111.0, 149.0, "up", 1.0, None, (1.0, 2.0), 9.8, swept=(110.0, 150.0))
NAME = "r.csv (1 g, up)"


def measured(**changes):
    """A curve's protocol that matches TRAINED, changed by ``changes``."""
    base = dict(kind="sweep", f_low=111.0, f_high=149.0, direction="up", rate_hz_per_s=1.0, dwell=None,
                levels_g=(1.0,), g_n=9.8, sweep_law="linear", rate_fit_rms_hz=0.001)
    return Protocol(**{**base, **changes})


def test_one_type_from_a_spec_a_recording_and_a_model_file():
    from classifier.default_model import default_model_path
    from classifier.model.protocol_domain import trained_protocol

    spec = load_spec("default").protocol
    [curve] = load_curves(SAMPLES / "sweep_2g_up.tdms")
    model = trained_protocol(default_model_path(build=False))
    assert all(type(p) is Protocol for p in (spec, curve.protocol, model, Protocol.sweep(), Protocol.stepped()))
    assert model == spec.without_run_settings()
    assert refusals(model, measured(), NAME) == [] and caveats(model, measured(), NAME) == []


@pytest.mark.parametrize("changes, line", [
    (dict(kind="stepped", rate_hz_per_s=None, dwell=0.5, step=0.1, sweep_law=None),
     "a stepped sine; the model was trained on a sine sweep"),
    (dict(sweep_law="log", rate_fit_rms_hz=0.41, log_rate_per_s=0.0155),
     "a log sweep (a straight line through frequency against time leaves 0.41 Hz RMS, 0.0155 1/s in ln f); the "
     "model was trained on linear sweeps"),
    (dict(direction="down"), "a down-sweep; the model was trained on up-sweeps only"),
    (dict(rate_hz_per_s=1.25), "swept at 1.25 Hz/s; the model was trained at 1 Hz/s (tolerance +-10 %)"),
    (dict(f_low=112.0), "covers 112.00-149.00 Hz; the model's curves cover 111-149 Hz and its features are read "
                        "on that band"),
    (dict(levels_g=(1.03,)), "base level 1.03 g (10.1 m/s^2); the model was trained at 1 g and 2 g (9.8, 19.6 "
                             "m/s^2, tolerance +-1 %)"),
])
def test_each_refusal_names_the_field_and_both_values(changes, line):
    assert refusals(TRAINED, measured(**changes), NAME) == [f"{NAME}: {line}"]


def test_stepped_refusals_and_the_caveats_of_a_curve_table():
    stepped = Protocol("stepped", 111.0, 149.0, "up", None, 1.0, (1.0,), 9.8, step=0.5)
    m = measured(kind="stepped", rate_hz_per_s=None, dwell=0.7, step=0.7, sweep_law=None)
    assert refusals(stepped, m, NAME) == [
        f"{NAME}: dwells 0.7 s per frequency; the model was trained with 1 s (at least 0.8 s tolerated)",
        f"{NAME}: steps of 0.7 Hz; the model was trained with 0.5 Hz (at most 0.6 Hz tolerated)"]
    table = measured(kind=None, rate_hz_per_s=None, sweep_law=None, rate_fit_rms_hz=None, g_n=None)
    assert refusals(TRAINED, table, NAME) == []
    assert caveats(TRAINED, table, NAME) == [
        f"{NAME}: sweep rate unknown (a curve table has no time); the answer assumes the model's 1 Hz/s",
        f"{NAME}: excitation unknown (a curve table); the answer assumes a sine sweep like the model's"]


def test_identification_completes_a_protocol_where_it_states_none():
    """A curve table without a rate: the given rate, else the paper's (assumed); a measured rate stays."""
    from classifier.identify.identification import check_curves

    rig = [c for n in ("sweep_1g_up.csv", "sweep_2g_up.tdms") for c in load_curves(SAMPLES / n)]
    for c in check_curves(rig, rate=5.0, g_n=9.0):
        assert c.protocol.rate_hz_per_s == pytest.approx(2.0, rel=0.01)
        assert c.protocol.rate_source == "measured by the rig reader" and c.protocol.g_n == pytest.approx(9.80665)
    f = np.linspace(120.0, 150.0, 301)
    table = [TransmissibilityCurve(f, 1.0 + 0.01 * f, lv, "up", "t.csv") for lv in (1.0, 2.0)]
    given = check_curves(table, rate=2.0, g_n=9.81)
    assert [(c.protocol.rate_hz_per_s, c.protocol.rate_source, c.protocol.g_n) for c in given] == \
        [(2.0, "given", 9.81)] * 2
    assumed = check_curves(table)
    assert [(c.protocol.rate_hz_per_s, c.protocol.rate_source, c.protocol.g_n) for c in assumed] == \
        [(1.0, "assumed (the paper's protocol)", None)] * 2
    # the first 0.5 s of the sweep at its rate is left out (1 Hz/s: 0.5 Hz; 2 Hz/s: 1 Hz), the drive's band kept
    assert assumed[0].frequency[0] == pytest.approx(120.6) and given[0].frequency[0] == pytest.approx(121.1)
    assert assumed[0].protocol.swept == (120.0, 150.0)
    # a trimmed curve passes through, but a given rate replaces one that was only assumed
    again = check_curves(assumed, rate=3.0)
    assert again[0].frequency is assumed[0].frequency and again[0].protocol.rate_hz_per_s == 3.0
