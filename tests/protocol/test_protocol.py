"""Protocol: from a spec, a model file and a set of curves; JSON-able and read back; refused when impossible."""
import doctest
import json
from pathlib import Path

import numpy as np
import pytest

import classifier.generate.spec as spec_module
import classifier.model.protocol_domain as domain_module
import classifier.protocol as protocol_module
from classifier.curves import TransmissibilityCurve
from classifier.generate.spec import SpecError, spec_protocol
from classifier.model.protocol_domain import load_protocol, trained_protocol
from classifier.protocol import Protocol, ProtocolError
from classifier.rig import load_curves

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "datasets" / "specs"


def test_docstring_examples(monkeypatch):
    monkeypatch.chdir(ROOT)
    assert doctest.testmod(protocol_module).failed == 0
    assert doctest.run_docstring_examples(spec_module.spec_protocol, {"spec_protocol": spec_protocol}) is None


def test_from_default_spec_is_the_papers_protocol():
    p = spec_protocol(SPECS / "default.toml")
    assert (p.kind, p.direction, p.rate_hz_per_s, p.levels_g, p.g_n) == ("sweep", "up", 1.0, (1.0, 2.0), 9.8)
    assert (p.f_low, p.f_high, p.swept) == (111.0, 149.0, (110.0, 150.0))   # the grid; the swept band
    assert p.dwell is None and p.step is None and p.directions == ("up",)
    assert (p.resolution, p.tolerance) == (0.05, 3e-6)                      # what the FMU runs it with
    assert p.without_run_settings() == load_protocol(SPECS / "default.toml")
    d = json.loads(json.dumps(p.as_dict()))
    assert Protocol.from_dict(d) == p and Protocol.from_dict(d).to_json() == p.to_json()


def test_from_stepped_spec_text():
    text = (SPECS / "default.toml").read_text()
    text = text.replace('kind = "sweep"', 'kind = "stepped"\nstep = 0.5\ndwell = 0.25').replace(
        'direction = "up"', 'direction = "both"').replace("levels_g = [1.0, 2.0]", "levels_g = [2.0, 0.5, 1.0]")
    p = spec_protocol(text)
    assert (p.kind, p.rate_hz_per_s, p.step, p.dwell, p.direction) == ("stepped", None, 0.5, 0.25, "both")
    assert p.levels_g == (0.5, 1.0, 2.0) and p.directions == ("up", "down")
    assert "stepped sine both 111-149 Hz 0.5 Hz steps, 0.25 s dwell" in p.describe()


def test_bad_spec_is_a_spec_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((SPECS / "default.toml").read_text().replace("rate = 1.0", "rate = -1.0"))
    with pytest.raises(SpecError, match="bad.toml: protocol.rate"):
        spec_protocol(bad)


def test_from_the_shipped_model():
    from classifier.default_model import default_model_path

    assert load_protocol(default_model_path(build=False)) == load_protocol(SPECS / "default.toml")
    assert trained_protocol(default_model_path(build=False)).describe() == "sweep up 111-149 Hz at 1 Hz/s, 1 g and 2 g"


def test_from_model_without_spec(tmp_path, monkeypatch):
    monkeypatch.setattr(domain_module, "read_manifest", lambda path: {"info": {"data": {"sources": []}}})
    with pytest.raises(ValueError, match="records no training spec"):
        trained_protocol(tmp_path / "m.clamp-model")


def test_from_sample_recordings():
    """The two up-sweep samples: 2 Hz/s, levels 1 and 2 g, the band both cover, the band the drive swept."""
    curves = [c for n in ("sweep_1g_up.csv", "sweep_2g_up.tdms") for c in load_curves(ROOT / "datasets" /
                                                                                     "rig_samples" / n)]
    p = Protocol.from_curves(curves)
    assert p.kind == "sweep" and p.direction == "up" and p.rate_hz_per_s == pytest.approx(2.0, rel=0.01)
    assert p.levels_g == (1.0, 2.0) and p.g_n == pytest.approx(9.80665)
    assert p.f_low == pytest.approx(max(c.frequency.min() for c in curves))
    assert p.f_high == pytest.approx(min(c.frequency.max() for c in curves))
    assert p.swept == pytest.approx((131.0, 137.0), abs=0.05)


def test_from_curves_directions_levels_and_unknowns():
    f = np.linspace(120, 140, 41)
    up = TransmissibilityCurve(f, np.ones_like(f), 1.0, "up")
    down = TransmissibilityCurve(f[::-1], np.ones_like(f), 1.0, "down")
    p = Protocol.from_curves([up, down])
    assert p.direction == "both" and p.kind is None and p.rate_hz_per_s is None and p.levels_g == (1.0,)
    gen = TransmissibilityCurve(f, np.ones_like(f), 2.0, "up", meta={"rate_hz_per_s": 0.5, "g_n": 9.8})
    q = Protocol.from_curves([gen])
    assert (q.kind, q.rate_hz_per_s, q.g_n, q.levels_g) == ("sweep", 0.5, 9.8, (2.0,))
    with pytest.raises(ValueError, match="share no frequency band"):
        Protocol.from_curves([up, TransmissibilityCurve(f + 30, np.ones_like(f), 2.0, "up")])
    with pytest.raises(ValueError, match="at least one curve"):
        Protocol.from_curves([])


def test_validation():
    with pytest.raises(ValueError, match="direction"):
        Protocol("sweep", 110, 150, "sideways", 1.0, None, (1.0,), 9.8)
    with pytest.raises(ValueError, match="rate"):
        Protocol("sweep", 110, 150, "up", -1.0, None, (1.0,), 9.8)
    with pytest.raises(ValueError, match="band"):
        Protocol("sweep", 150, 110, "up", 1.0, None, (1.0,), 9.8)
    with pytest.raises(ProtocolError, match=r"^Protocol.kind must be one of \('sweep', 'stepped'\) or None, not 'chirp'$"):
        Protocol("chirp", 110, 150, "up", 1.0, None, (1.0,), 9.8)
    with pytest.raises(ProtocolError, match=r"^Protocol.levels_g \(1.0, -2.0\): every level must be > 0 g$"):
        Protocol("sweep", 110, 150, "up", 1.0, None, (1.0, -2.0), 9.8)
    with pytest.raises(ProtocolError, match=r"^Protocol.swept \(150.0, 110.0\) Hz: need low < high$"):
        Protocol("sweep", 111, 149, "up", 1.0, None, (1.0,), 9.8, swept=(150.0, 110.0))
    with pytest.raises(ProtocolError, match=r"^Protocol.sweep_law must be one of .* not 'cubic'$"):
        Protocol("sweep", 111, 149, "up", 1.0, None, (1.0,), 9.8, sweep_law="cubic")


def test_round_trip_of_every_field():
    """Every field set, through JSON and back; a dict written before the rate was rate_hz_per_s ("rate", as
    on-demand model files recorded it) reads the same; an unknown key is named."""
    p = Protocol("stepped", 111.5, 148.5, "down", None, 0.4, (0.5, 2.0), 9.81, step=0.25, swept=(110.0, 150.0),
                 resolution=0.02, tolerance=1e-8, sweep_law=None, rate_fit_rms_hz=None, log_rate_per_s=None,
                 rate_source=None)
    q = Protocol("sweep", 111.0, 149.0, "up", 1.5, None, (1.0,), 9.8, swept=(109.0, 151.0), sweep_law="log",
                 rate_fit_rms_hz=0.4, log_rate_per_s=0.01, rate_source="measured by the rig reader")
    for x in (p, q):
        assert Protocol.from_dict(json.loads(x.to_json())) == x
    old = {**q.as_dict()}
    old["rate"] = old.pop("rate_hz_per_s")
    assert Protocol.from_dict(old) == q
    with pytest.raises(ProtocolError, match=r"^a protocol has no field 'sweep_rate_hz_s' \(fields: "):
        Protocol.from_dict({**q.as_dict(), "sweep_rate_hz_s": 1.0})


def test_run_protocols_and_the_drive():
    """Protocol.sweep / Protocol.stepped: what the FMU runs (the paper's defaults); the drive's ends by direction;
    the stepped sine's points, the far end included."""
    s = Protocol.sweep()
    assert (s.kind, s.drive_band, s.rate_hz_per_s, s.resolution, s.g_n, s.tolerance, s.levels_g) == \
        ("sweep", (110.0, 150.0), 1.0, 0.05, 9.8, 1e-7, ())
    assert s.start_stop("up") == (110.0, 150.0) and s.start_stop("down") == (150.0, 110.0)
    st = Protocol.stepped(120.0, 121.0, step=0.3, dwell=0.2)
    assert st.stepped_frequencies("up") == pytest.approx([120.0, 120.3, 120.6, 120.9, 121.0])
    assert st.stepped_frequencies("down")[0] == 121.0 and st.rate_hz_per_s is None and st.tolerance == 3e-6
    spec = spec_protocol(SPECS / "default.toml")
    assert spec.drive_band == (110.0, 150.0) and (spec.f_low, spec.f_high) == (111.0, 149.0)


def test_curves_carry_their_protocol_typed(tmp_path):
    """A curve read from a recording or a curve table carries its protocol in ``curve.protocol``, none of the
    old meta keys; written as a table and read back, its rate and g_n stay."""
    from classifier.rig import write_curve_table
    from classifier.curves import OLD_PROTOCOL_KEYS

    [c] = load_curves(ROOT / "datasets" / "rig_samples" / "sweep_2g_up.tdms")
    assert isinstance(c.protocol, Protocol) and not set(OLD_PROTOCOL_KEYS) & set(c.meta)
    assert c.protocol.rate_source == "measured by the rig reader" and c.protocol.levels_g[0] == pytest.approx(2.0, rel=0.01)
    [back] = load_curves(write_curve_table([c], tmp_path / "t.csv"))
    assert back.protocol.rate_hz_per_s == pytest.approx(c.protocol.rate_hz_per_s, rel=1e-7)
    assert back.protocol.rate_source == "stated in the curve table" and back.g_n == pytest.approx(c.g_n)
    assert not set(OLD_PROTOCOL_KEYS) & set(back.meta)
