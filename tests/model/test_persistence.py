"""Model files: round trip, provenance, and refusal of tampered, newer, foreign or untrusted files."""
import hashlib
import json
import zipfile

import numpy as np
import pytest
import skops.io as sio

from classifier.model import ModelFileError, load_dataset, load_model, read_manifest, save_model
from classifier.model.persistence import FORMAT_VERSION, MANIFEST, PAYLOAD


def _rewrite(src, dst, manifest=None, payload=None, fix_checksum=False):
    with zipfile.ZipFile(src) as z:
        m = json.loads(z.read(MANIFEST))
        p = z.read(PAYLOAD)
    if payload is not None:
        p = payload(p) if callable(payload) else payload
    if manifest is not None:
        manifest(m)
    if fix_checksum:
        m["payload_sha256"] = hashlib.sha256(p).hexdigest()
    with zipfile.ZipFile(dst, "w") as z:
        z.writestr(MANIFEST, json.dumps(m))
        z.writestr(PAYLOAD, p)
    return dst


@pytest.fixture(scope="module")
def saved(synthetic_model, tmp_path_factory):
    return save_model(synthetic_model, tmp_path_factory.mktemp("m") / "m.clamp-model")


def test_round_trip_gives_identical_predictions(synthetic_model, synthetic_paths, saved):
    loaded = load_model(saved)
    frame = load_dataset(synthetic_paths[1]).frame
    a, b = synthetic_model.predict_frame(frame), loaded.predict_frame(frame)
    cols = ["p_severe", "p_loose", "p_tight", "torque_nm", "torque_low_nm", "torque_high_nm"]
    assert np.allclose(a[cols].to_numpy(float), b[cols].to_numpy(float))
    assert (a["ood"] == b["ood"]).all() and loaded.feature_sets == synthetic_model.feature_sets


def test_manifest_carries_features_units_provenance_metrics(synthetic_model, saved):
    m = read_manifest(saved)
    assert m["format_version"] == FORMAT_VERSION
    feats = m["feature_sets"][0]["features"]
    assert {"name": "f_res_lo_hz", "unit": "Hz"}.items() <= next(f for f in feats if f["name"] == "f_res_lo_hz").items()
    assert m["info"]["data"]["spec_sha256"] == synthetic_model.info["data"]["spec_sha256"]
    assert m["info"]["versions"]["skops"] and "two_level_hysteresis" in m["info"]["metrics"]
    assert m["payload_sha256"] == hashlib.sha256(zipfile.ZipFile(saved).read(PAYLOAD)).hexdigest()


def test_tampered_payload_is_refused(saved, tmp_path):
    def flip(p):
        b = bytearray(p)
        b[len(b) // 2] ^= 0xFF
        return bytes(b)

    bad = _rewrite(saved, tmp_path / "t.clamp-model", payload=flip)
    with pytest.raises(ModelFileError, match="checksum mismatch"):
        load_model(bad)


def test_newer_format_is_refused(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "n.clamp-model", manifest=lambda m: m.update(format_version=FORMAT_VERSION + 1))
    with pytest.raises(ModelFileError, match="newer than this package reads"):
        load_model(bad)


def test_model_for_other_features_is_refused(saved, tmp_path):
    def rename(m):
        m["feature_sets"][0]["features"][0]["name"] = "f_res_lo_rad_s"

    with pytest.raises(ModelFileError, match="made for other features"):
        load_model(_rewrite(saved, tmp_path / "f.clamp-model", manifest=rename))

    def unit(m):
        m["feature_sets"][0]["features"][1]["unit"] = "kHz"

    with pytest.raises(ModelFileError, match="made for other features"):
        load_model(_rewrite(saved, tmp_path / "u.clamp-model", manifest=unit))


class Intruder:
    """A type no model file may contain."""


def test_untrusted_type_is_refused_even_with_a_matching_checksum(saved, tmp_path):
    def inject(p):
        obj = sio.loads(p, trusted=sio.get_untrusted_types(data=p))
        obj["set_models"][0]["guard"] = Intruder()
        return sio.dumps(obj)

    bad = _rewrite(saved, tmp_path / "i.clamp-model", payload=inject, fix_checksum=True)
    with pytest.raises(ModelFileError, match="untrusted type.*Intruder"):
        load_model(bad)


def test_not_a_model_file(tmp_path):
    (tmp_path / "x.clamp-model").write_bytes(b"PK\x03\x04 nonsense")
    with pytest.raises(ModelFileError, match="not a clamp model file"):
        load_model(tmp_path / "x.clamp-model")
    with pytest.raises(ModelFileError, match="no such model file"):
        load_model(tmp_path / "absent.clamp-model")
