"""Protocol: from a spec, a model file and a set of curves; JSON-able."""
import doctest
import json
from pathlib import Path

import numpy as np
import pytest

import classifier.protocol as protocol_module
from classifier.curves import TransmissibilityCurve
from classifier.generate.spec import SpecError
from classifier.protocol import Protocol, load_protocol
from classifier.rig import load_curves

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "datasets" / "specs"


def test_docstring_examples(monkeypatch):
    monkeypatch.chdir(ROOT)
    assert doctest.testmod(protocol_module).failed == 0


def test_from_default_spec_is_the_papers_protocol():
    p = Protocol.from_spec(SPECS / "default.toml")
    assert (p.kind, p.direction, p.rate, p.levels_g, p.g_n) == ("sweep", "up", 1.0, (1.0, 2.0), 9.8)
    assert (p.f_low, p.f_high, p.swept) == (111.0, 149.0, (110.0, 150.0))   # the grid; the swept band
    assert p.dwell is None and p.step is None and p.directions == ("up",)
    d = json.loads(json.dumps(p.as_dict()))
    assert Protocol(**{**d, "levels_g": tuple(d["levels_g"]), "swept": tuple(d["swept"])}) == p


def test_from_stepped_spec_text():
    text = (SPECS / "default.toml").read_text()
    text = text.replace('kind = "sweep"', 'kind = "stepped"\nstep = 0.5\ndwell = 0.25').replace(
        'direction = "up"', 'direction = "both"').replace("levels_g = [1.0, 2.0]", "levels_g = [2.0, 0.5, 1.0]")
    p = Protocol.from_spec(text)
    assert (p.kind, p.rate, p.step, p.dwell, p.direction) == ("stepped", None, 0.5, 0.25, "both")
    assert p.levels_g == (0.5, 1.0, 2.0) and p.directions == ("up", "down")
    assert "stepped sine both 111-149 Hz 0.5 Hz steps, 0.25 s dwell" in p.describe()


def test_bad_spec_is_a_spec_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((SPECS / "default.toml").read_text().replace("rate = 1.0", "rate = -1.0"))
    with pytest.raises(SpecError, match="bad.toml: protocol.rate"):
        Protocol.from_spec(bad)


def test_from_the_shipped_model():
    from classifier.default_model import default_model_path

    assert load_protocol(default_model_path(build=False)) == Protocol.from_spec(SPECS / "default.toml")


def test_from_model_without_spec(tmp_path, monkeypatch):
    monkeypatch.setattr(protocol_module, "read_manifest", lambda path: {"info": {"data": {"sources": []}}})
    with pytest.raises(ValueError, match="records no training spec"):
        Protocol.from_model(tmp_path / "m.clamp-model")


def test_from_sample_recordings():
    """The two up-sweep samples: 2 Hz/s, levels 1 and 2 g, the band both cover, the band the drive swept."""
    curves = [c for n in ("sweep_1g_up.csv", "sweep_2g_up.tdms") for c in load_curves(ROOT / "datasets" /
                                                                                     "rig_samples" / n)]
    p = Protocol.from_curves(curves)
    assert p.kind == "sweep" and p.direction == "up" and p.rate == pytest.approx(2.0, rel=0.01)
    assert p.levels_g == (1.0, 2.0) and p.g_n == pytest.approx(9.80665)
    assert p.f_low == pytest.approx(max(c.frequency.min() for c in curves))
    assert p.f_high == pytest.approx(min(c.frequency.max() for c in curves))
    assert p.swept == pytest.approx((131.0, 137.0), abs=0.05)


def test_from_curves_directions_levels_and_unknowns():
    f = np.linspace(120, 140, 41)
    up = TransmissibilityCurve(f, np.ones_like(f), 1.0, "up")
    down = TransmissibilityCurve(f[::-1], np.ones_like(f), 1.0, "down")
    p = Protocol.from_curves([up, down])
    assert p.direction == "both" and p.kind is None and p.rate is None and p.levels_g == (1.0,)
    gen = TransmissibilityCurve(f, np.ones_like(f), 2.0, "up", meta={"rate_hz_per_s": 0.5, "g_n": 9.8})
    q = Protocol.from_curves([gen])
    assert (q.kind, q.rate, q.g_n, q.levels_g) == ("sweep", 0.5, 9.8, (2.0,))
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
