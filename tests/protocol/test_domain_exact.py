"""classifier.model.protocol_domain read exactly, without a trained model: the training protocol read from a
manifest (stand-in manifests: none, some, mixed specs, sources that are not tables), a spec file or a model
file by suffix, the nominal level of a curve whose protocol states none, the note of curves that share no
band, and a cropped curve keeping its protocol."""
from pathlib import Path

import numpy as np
import pytest

from classifier.curves import TransmissibilityCurve
from classifier.model import protocol_domain
from classifier.model.protocol_domain import (UnknownTraining, assess_protocol, check_protocol, crop_to_band,
                                              load_protocol, trained_protocol)
from classifier.protocol import Protocol

ROOT = Path(__file__).resolve().parents[2]
SPEC = (ROOT / "datasets" / "specs" / "default.toml").read_text()
SPEC_2 = SPEC.replace("rate = 1.0 ", "rate = 2.0 ")
#: what datasets/specs/default.toml asks for, the FMU's run settings left out
DEFAULT = Protocol("sweep", 111.0, 149.0, "up", 1.0, None, (1.0, 2.0), 9.8, swept=(110.0, 150.0))
F = np.linspace(110.0, 150.0, 81)


@pytest.fixture
def manifests(monkeypatch):
    """``manifests[path] = manifest``: what read_manifest gives for that path (any other path: an error)."""
    table = {}

    def fake(path):
        return table[str(path)]

    monkeypatch.setattr(protocol_domain, "read_manifest", fake)
    return table


def sources(*specs):
    return {"info": {"data": {"sources": [s if not isinstance(s, str) else {"metadata": {"spec": s}}
                                          for s in specs]}}}


@pytest.mark.parametrize("manifest", [{}, {"info": {}}, {"info": {"data": {}}}, {"info": {"data": {"sources": []}}},
                                      sources({"metadata": None}, {"metadata": {"spec": ""}})])
def test_no_training_spec(manifests, manifest):
    manifests["m.clamp-model"] = manifest
    with pytest.raises(UnknownTraining) as e:
        trained_protocol("m.clamp-model")
    assert str(e.value) == "m.clamp-model: the model file records no training spec: its protocol is unknown"


def test_one_spec_in_several_sources_and_sources_that_are_no_table(manifests):
    manifests["m.clamp-model"] = sources("old-source.npz", SPEC, SPEC)
    manifests["m.clamp-model"]["info"]["data"]["sources"][0] = "old-source.npz"
    assert trained_protocol("m.clamp-model") == DEFAULT


@pytest.mark.parametrize("specs", [(SPEC, SPEC_2), (SPEC, SPEC_2, SPEC_2), (SPEC_2, SPEC, SPEC)])
def test_sources_of_different_protocols(manifests, specs):
    manifests["m.clamp-model"] = sources(*specs)
    with pytest.raises(UnknownTraining) as e:
        trained_protocol("m.clamp-model")
    assert str(e.value) == ("m.clamp-model: the model was trained on data of different protocols: sweep up 111-149 "
                            "Hz at 1 Hz/s, 1 g and 2 g; sweep up 111-149 Hz at 2 Hz/s, 1 g and 2 g")


def test_load_protocol_of_a_spec_file_and_of_a_model_file(manifests, tmp_path):
    spec = tmp_path / "two.toml"
    spec.write_text(SPEC_2)
    p = load_protocol(spec)
    assert p == Protocol("sweep", 111.0, 149.0, "up", 2.0, None, (1.0, 2.0), 9.8, swept=(110.0, 150.0))
    assert (p.resolution, p.tolerance) == (None, None)
    model = tmp_path / "m.clamp-model"
    manifests[str(model)] = sources(SPEC)
    assert load_protocol(str(model)) == DEFAULT


def test_the_nominal_level_of_a_curve_whose_protocol_states_none():
    c = TransmissibilityCurve(F, np.ones(F.size), 1.5, "up", "r.csv", {}, Protocol.sweep(111.0, 149.0, g_n=9.8))
    assert check_protocol([c], DEFAULT) == [
        "r.csv (1.5 g, up): base level 1.5 g (14.7 m/s^2); the model was trained at 1 g and 2 g (9.8, 19.6 m/s^2, "
        "tolerance +-1 %)"]


def test_the_note_of_curves_that_share_no_band():
    a = TransmissibilityCurve(np.linspace(110.0, 120.0, 11), np.ones(11), 1.0, "up", "a.csv")
    b = TransmissibilityCurve(np.linspace(130.0, 150.0, 21), np.ones(21), 1.0, "up", "b.csv")
    check = assess_protocol([a, b], DEFAULT)
    assert check.measured is None
    assert check.notes == ["the curves share no frequency band (a.csv 110.00-120.00 Hz, b.csv 130.00-150.00 Hz)"]


def test_a_cropped_curve_keeps_its_protocol():
    p = Protocol("sweep", 110.0, 150.0, "up", 1.0, None, (1.0,), 9.8, swept=(109.5, 150.5), rate_source="given")
    c = TransmissibilityCurve(F, np.ones(F.size), 1.0, "up", "w.csv", {"file": "w.csv"}, p)
    [out] = crop_to_band([c], DEFAULT)
    assert out.protocol == p
    assert (out.frequency[0], out.frequency[-1]) == (111.0, 149.0)
    assert out.meta == {"file": "w.csv", "cropped_to_hz": [110.85, 149.15]}
