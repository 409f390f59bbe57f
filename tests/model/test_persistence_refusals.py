"""Hostile and damaged model files, each refused with its exact one-line message (the checks of
classifier/model/persistence.py in their documented order), and what a good file carries through a save and
both loaders. The numbers stated here are the documented ones (format 3 read, 2 the oldest; the limits of
classifier/limits.py: 8 MiB per JSON member, 256 MiB per other member, 16 members)."""
import copy
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest
import skops.io as sio

from classifier import limits
from classifier.features import FEATURES
from classifier.model import persistence
from classifier.model.persistence import (ModelFileError, load_model, load_predictor, member_limit, read_manifest,
                                          read_members, save_model)
from tests.hostile import model_files as mf

MiB = 2 ** 20


@pytest.fixture(scope="module")
def saved(synthetic_model, tmp_path_factory):
    return save_model(synthetic_model, tmp_path_factory.mktemp("refusals") / "m.clamp-model")


@pytest.fixture
def parts(saved):
    return mf.members(saved)


def _manifest(parts, change):
    """``parts`` with ``change(manifest)`` applied (checksums recomputed by mf.write)."""
    man = json.loads(parts["manifest.json"])
    change(man)
    return {**parts, "manifest.json": json.dumps(man).encode()}


def _payload(parts, change):
    """``parts`` with the skops payload rewritten by ``change(payload)`` (returns the new payload object)."""
    blob = parts["payload.skops"]
    obj = sio.loads(blob, trusted=sio.get_untrusted_types(data=blob))
    return {**parts, "payload.skops": sio.dumps(change(obj))}


def _refusal(load, path) -> str:
    with pytest.raises(ModelFileError) as err:
        load(path)
    msg = str(err.value)
    assert "\n" not in msg, msg
    return msg


LOADERS = [load_model, load_predictor, read_manifest]


# --- the zip itself ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("load", LOADERS)
def test_absent_file(tmp_path, load):
    p = tmp_path / "absent.clamp-model"
    assert _refusal(load, p) == f"no such model file: {p}"


def test_the_kind_of_file_is_named(tmp_path):
    p = tmp_path / "absent.clamp-baseline"
    with pytest.raises(ModelFileError, match=f"^no such baseline model file: {p}$"):
        read_members(p, (), ("manifest.json",), "baseline model")
    q = mf.write(tmp_path / "b.zip", {"x.txt": b"x"})
    with pytest.raises(ModelFileError) as err:
        read_members(q, (), ("manifest.json", "payload.skops"), "clamp baseline")
    assert str(err.value) == f"{q}: not a clamp baseline file (missing manifest.json or payload.skops)"


@pytest.mark.parametrize("keep, missing", [(("manifest.json",), "payload.skops"),
                                           (("payload.skops",), "manifest.json"),
                                           (("predict.json",), "manifest.json or payload.skops")])
def test_missing_members(tmp_path, parts, keep, missing):
    p = mf.write(tmp_path / "m.clamp-model", {k: parts[k] for k in keep}, resum=False)
    for load in LOADERS:
        assert _refusal(load, p) == f"{p}: not a clamp model file (missing {missing})"


@pytest.mark.parametrize("cut", [0.5, 0.9, 0.0])
def test_truncated_file(tmp_path, saved, cut):
    data = Path(saved).read_bytes()
    p = tmp_path / "t.clamp-model"
    p.write_bytes(data[:int(cut * len(data))])
    for load in LOADERS:
        assert _refusal(load, p) == f"{p}: not a clamp model file (BadZipFile: File is not a zip file)"


def test_damaged_member_data(tmp_path, saved):
    """The directory intact, the manifest's compressed bytes flipped: the inflater or the CRC refuses it."""
    data = bytearray(Path(saved).read_bytes())
    with zipfile.ZipFile(saved) as z:
        info = z.getinfo("manifest.json")
    start = info.header_offset + 30 + len(info.filename.encode()) + len(info.extra)
    for i in range(start + 10, start + 40):
        data[i] ^= 0x5A
    p = tmp_path / "d.clamp-model"
    p.write_bytes(bytes(data))
    msg = _refusal(read_manifest, p)
    assert msg.startswith(f"{p}: not a clamp model file (") and (
        "error" in msg.lower() or "Bad CRC-32" in msg), msg


def test_manifest_that_is_not_json_or_not_a_table(tmp_path, parts):
    p = mf.write(tmp_path / "j.clamp-model", {**parts, "manifest.json": b"{not json"}, resum=False)
    assert _refusal(read_manifest, p) == (f"{p}: not a clamp model file (JSONDecodeError: Expecting property name "
                                          "enclosed in double quotes: line 1 column 2 (char 1))")
    p = mf.write(tmp_path / "l.clamp-model", {**parts, "manifest.json": b"[1, 2]"}, resum=False)
    for load in LOADERS:
        assert _refusal(load, p) == f"{p}: not a clamp model file (the manifest is not a table)"


def test_a_long_error_is_cut_to_one_line_of_160_characters(tmp_path, parts):
    """The reader's exception text is folded onto one line and cut at 160 characters."""
    text = b"{\n" + b"\t \n" * 100 + b"x"
    p = mf.write(tmp_path / "w.clamp-model", {**parts, "manifest.json": text}, resum=False)
    msg = _refusal(read_manifest, p)
    inner = msg[len(f"{p}: not a clamp model file ("):-1]
    assert inner.startswith("JSONDecodeError: Expecting property name enclosed in double quotes: line 102 column 1")
    assert msg.endswith(")")


def test_limits_of_the_file_its_members_and_their_count(tmp_path, parts, monkeypatch):
    assert member_limit("manifest.json") == member_limit("predict.json") == 8 * MiB
    assert member_limit("payload.skops") == member_limit("predict.npz") == 256 * MiB
    p = mf.write(tmp_path / "m.clamp-model", parts, resum=False)
    size = p.stat().st_size
    monkeypatch.setattr(limits, "MODEL_FILE_BYTES", size - 1)
    assert _refusal(read_manifest, p) == (f"{p}: the file is {limits.human(size)}, over the limit of "
                                          f"{limits.human(size - 1)}")
    monkeypatch.setattr(limits, "MODEL_FILE_BYTES", size)
    assert read_manifest(p)["format_version"] == 3
    monkeypatch.setattr(limits, "MODEL_FILE_BYTES", 256 * MiB)
    q = mf.write(tmp_path / "many.clamp-model", {**parts, **{f"x{i}": b"" for i in range(13)}}, resum=False)
    assert _refusal(read_manifest, q) == f"{q}: 17 members in the zip, over the limit of 16"
    monkeypatch.setattr(limits, "MODEL_META_BYTES", 1000)
    n = len(parts["manifest.json"])
    assert _refusal(read_manifest, p) == (f"{p}: member manifest.json claims {limits.human(n)}, over the limit of "
                                          "1000 bytes")
    monkeypatch.setattr(limits, "MODEL_META_BYTES", 8 * MiB)
    monkeypatch.setattr(limits, "MODEL_MEMBER_BYTES", 1000)
    n = len(parts["payload.skops"])
    assert _refusal(load_model, p) == (f"{p}: member payload.skops claims {limits.human(n)}, over the limit of "
                                       "1000 bytes")
    assert read_manifest(p)["format_version"] == 3           # the manifest alone: the payload is not read


# --- the manifest ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("change, expected", [
    (lambda m: m.update(format="other-model"), "not a clamp model file (format 'other-model')"),
    (lambda m: m.pop("format"), "not a clamp model file (format None)"),
    (lambda m: m.pop("format_version"), "no valid format_version in the manifest"),
    (lambda m: m.update(format_version="3"), "no valid format_version in the manifest"),
    (lambda m: m.update(format_version=3.0), "no valid format_version in the manifest"),
    (lambda m: m.update(format_version=4), "model format version 4 is newer than this package reads (3); "
                                           "upgrade clamp-classifier"),
    (lambda m: m.update(format_version=1), "model format version 1 predates the torque-distribution models "
                                           "(version 2); retrain it with clamp train"),
    (lambda m: m.update(format_version=0), "model format version 0 predates the torque-distribution models "
                                           "(version 2); retrain it with clamp train"),
    (lambda m: m.update(info=["a", "list"]), "manifest.json info: not a table"),
    (lambda m: m.update(info=None), "manifest.json info: not a table"),
])
def test_manifest_refusals(tmp_path, parts, change, expected):
    p = mf.write(tmp_path / "m.clamp-model", _manifest(parts, change))
    for load in LOADERS:
        assert _refusal(load, p) == f"{p}: {expected}"


def test_versions_2_and_3_and_a_manifest_without_info_are_read(tmp_path, parts):
    for v in (2, 3):
        p = mf.write(tmp_path / f"v{v}.clamp-model", _manifest(parts, lambda m: m.update(format_version=v)))
        assert read_manifest(p)["format_version"] == v
    p = mf.write(tmp_path / "noinfo.clamp-model", _manifest(parts, lambda m: m.pop("info")))
    assert "info" not in read_manifest(p)
    assert load_model(p).info == {}


@pytest.mark.parametrize("change, expected", [
    (lambda m: m.pop("feature_sets"), "manifest.json feature_sets: missing or empty"),
    (lambda m: m.update(feature_sets=[]), "manifest.json feature_sets: missing or empty"),
    (lambda m: m["feature_sets"][0]["features"][0].update(name="f_res_lo_rad_s"),
     "made for other features: 'f_res_lo_rad_s' is not a feature of this package"),
    (lambda m: m["feature_sets"][0]["features"][0].update(unit="rad/s"), None),
])
def test_features_of_another_package(tmp_path, parts, change, expected):
    man = json.loads(parts["manifest.json"])
    first = man["feature_sets"][0]["features"][0]["name"]
    unit = next(f.unit for f in FEATURES if f.name == first)
    expected = expected or f"made for other features: {first} in 'rad/s', this package uses {unit!r}"
    p = mf.write(tmp_path / "f.clamp-model", _manifest(parts, change))
    for load in (load_model, load_predictor):
        assert _refusal(load, p) == f"{p}: {expected}"


def test_feature_unit_as_documented(saved):
    units = {f["name"]: f["unit"] for fs in read_manifest(saved)["feature_sets"] for f in fs["features"]}
    assert units["f_res_lo_hz"] == "Hz"


# --- the payload -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("drop", [False, True])
def test_payload_checksum(tmp_path, parts, drop):
    b = bytearray(parts["payload.skops"])
    b[len(b) // 3] ^= 0x01
    man = json.loads(parts["manifest.json"])
    if drop:
        del man["payload_sha256"]
    p = mf.write(tmp_path / "c.clamp-model", {**parts, "payload.skops": bytes(b),
                                              "manifest.json": json.dumps(man).encode()}, resum=False)
    assert _refusal(load_model, p) == f"{p}: payload checksum mismatch: the file was modified or damaged"


class Intruder:
    """A type no model file may contain."""


class Stowaway:
    """Another."""


def test_untrusted_type_named(tmp_path, parts):
    def inject(obj):
        obj["set_models"][0]["guard"] = Intruder()
        return obj

    p = mf.write(tmp_path / "i.clamp-model", _payload(parts, inject))
    assert _refusal(load_model, p) == (f"{p}: payload contains untrusted type(s): Untrusted types found in the "
                                       f"file: ['{__name__}.Intruder'].")


def test_untrusted_names_from_the_exception():
    class WithSet(Exception):
        unsafe_set = {"b.B", "a.A"}

    assert persistence._untrusted_names(WithSet()) == "a.A, b.B"
    assert persistence._untrusted_names(Exception(["z.Z", "y.Y"])) == "y.Y, z.Z"
    assert persistence._untrusted_names(Exception("two\n  lines")) == "two lines"


@pytest.mark.parametrize("blob, expected", [
    (b"not a skops payload", "payload could not be loaded (BadZipFile: File is not a zip file)"),
    (b"", "payload could not be loaded (BadZipFile: File is not a zip file)"),
])
def test_payload_that_is_not_skops(tmp_path, parts, blob, expected):
    p = mf.write(tmp_path / "s.clamp-model", {**parts, "payload.skops": blob})
    assert _refusal(load_model, p) == f"{p}: {expected}"


def test_payload_exception_without_text(tmp_path, parts, monkeypatch):
    def fail(*a, **k):
        raise RuntimeError()

    monkeypatch.setattr(sio, "loads", fail)
    p = mf.write(tmp_path / "s.clamp-model", parts)
    assert _refusal(load_model, p) == f"{p}: payload could not be loaded (RuntimeError: )"

    def fail2(*a, **k):
        raise RuntimeError("first line\nsecond line")

    monkeypatch.setattr(sio, "loads", fail2)
    assert _refusal(load_model, p) == f"{p}: payload could not be loaded (RuntimeError: first line)"


def _drop_set(obj):
    obj["set_models"].pop()
    return obj


def _swap_features(obj):
    f = obj["set_models"][0]["features"]
    f[0], f[1] = f[1], f[0]
    return obj


@pytest.mark.parametrize("change, expected", [
    (lambda o: {**o, "format_version": 2}, "manifest and payload disagree on the format version"),
    (_drop_set, "manifest and payload disagree on the feature sets"),
    (lambda o: {**o, "set_models": []}, "manifest and payload disagree on the feature sets"),
    (_swap_features, "manifest and payload disagree on the features of two_level_hysteresis"),
    (lambda o: {k: v for k, v in o.items() if k != "coverage"},
     "payload.skops: not a model payload (KeyError: 'coverage')"),
    (lambda o: {**o, "set_models": [{**s, "family": None} for s in o["set_models"]][:1] + o["set_models"][1:]},
     None),
    (lambda o: ["a", "list"], "payload.skops: not a model payload (list)"),
])
def test_payload_that_disagrees_with_the_manifest(tmp_path, parts, change, expected):
    p = mf.write(tmp_path / "p.clamp-model", _payload(parts, change))
    if expected is None:                                       # a field that is not checked: still loads
        assert load_model(p).set_models[0].family is None
        return
    assert _refusal(load_model, p) == f"{p}: {expected}"


def test_a_payload_set_that_is_not_a_fitted_set(tmp_path, parts):
    def broken(obj):
        obj["set_models"][0]["calibration"] = {"not": "a calibration"}
        return obj

    p = mf.write(tmp_path / "b.clamp-model", _payload(parts, broken))
    msg = _refusal(load_model, p)
    assert msg.startswith(f"{p}: payload.skops set two_level_hysteresis: not a fitted feature set ("), msg


# --- what a good file carries ------------------------------------------------------------------------------

def test_saved_manifest_as_documented(synthetic_model, tmp_path):
    """Saved here, not read from the module's fixture: mutmut credits a fixture's calls to the first test only."""
    import hashlib

    saved = save_model(synthetic_model, tmp_path / "m.clamp-model")

    with zipfile.ZipFile(saved) as z:
        assert sorted(z.namelist()) == ["manifest.json", "payload.skops", "predict.json", "predict.npz"]
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_DEFLATED}
        raw = {n: z.read(n) for n in z.namelist()}
    man = json.loads(raw["manifest.json"])
    assert man["format"] == "clamp-classifier-model" and man["format_version"] == 3
    assert man["payload_sha256"] == hashlib.sha256(raw["payload.skops"]).hexdigest()
    assert man["numpy_sha256"] == {n: hashlib.sha256(raw[n]).hexdigest() for n in ("predict.json", "predict.npz")}
    assert man["coverage"] == pytest.approx(synthetic_model.coverage)
    by_name = {f.name: f for f in FEATURES}
    assert [fs["name"] for fs in man["feature_sets"]] == ["two_level_hysteresis", "one_level_peak"]
    for fs, s in zip(man["feature_sets"], synthetic_model.set_models):
        assert [f["name"] for f in fs["features"]] == list(s.features)
        for f in fs["features"]:
            assert f == {"name": f["name"], "unit": by_name[f["name"]].unit,
                         "description": by_name[f["name"]].description} and f["description"]
        assert fs["family"] == s.family
    payload = sio.loads(raw["payload.skops"], trusted=sio.get_untrusted_types(data=raw["payload.skops"]))
    assert payload["format"] == "clamp-classifier-model" and payload["format_version"] == 3
    assert payload["coverage"] == synthetic_model.coverage and len(payload["set_models"]) == 2


def test_info_values_become_plain_json(synthetic_model, tmp_path):
    m = copy.copy(synthetic_model)
    m.info = {"a": np.float64(0.25), "n": np.int64(3), "where": Path("/x/y"), "nested": {"v": [np.float32(2.0)]}}
    man = read_manifest(save_model(m, tmp_path / "i.clamp-model"))
    assert man["info"] == {"a": 0.25, "n": 3, "where": "/x/y", "nested": {"v": [2.0]}}
    assert type(man["info"]["n"]) is int


def test_both_loaders_carry_coverage_info_and_cv_records(synthetic_model, saved):
    metrics = synthetic_model.info["metrics"]
    for load, path in ((load_model, "skops"), (load_predictor, "numpy")):
        m = load(saved)
        assert m.coverage == pytest.approx(synthetic_model.coverage)
        assert m.info["data"] == json.loads(json.dumps(synthetic_model.info["data"], default=str))
        for s in m.set_models:
            assert s.cv and s.cv == json.loads(json.dumps(metrics[s.name], default=str)), s.name
        assert getattr(m, "prediction_path", "skops") == path or load is load_model


def test_cv_record_absent_or_malformed_is_empty(tmp_path, parts):
    for info in ({}, {"metrics": []}, {"metrics": {"two_level_hysteresis": 5}}):
        p = mf.write(tmp_path / "cv.clamp-model", _manifest(parts, lambda m: m.update(info=info)))
        for load in (load_model, load_predictor):
            assert [s.cv for s in load(p).set_models] == [{}, {}]
    assert persistence._cv_of({"info": "text"}, "x") == {}


def test_save_refuses_an_untrusted_type_and_writes_nothing(synthetic_model, tmp_path):
    m = copy.copy(synthetic_model)
    m.set_models = [copy.copy(s) for s in synthetic_model.set_models]
    m.set_models[0].guard = Intruder()
    m.set_models[1].guard = Stowaway()
    out = tmp_path / "u.clamp-model"
    with pytest.raises(ModelFileError) as err:
        save_model(m, out)
    assert str(err.value) == (f"the model contains types not on TRUSTED_TYPES: {__name__}.Intruder, "
                              f"{__name__}.Stowaway")
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_the_old_file_and_no_part(synthetic_model, saved, tmp_path, monkeypatch):
    out = tmp_path / "m.clamp-model"
    out.write_bytes(b"old")
    real = zipfile.ZipFile.writestr

    def fail_on_payload(self, name, data, *a, **k):
        if name == "payload.skops":
            raise OSError("disk full")
        return real(self, name, data, *a, **k)

    monkeypatch.setattr(zipfile.ZipFile, "writestr", fail_on_payload)
    with pytest.raises(OSError, match="disk full"):
        save_model(synthetic_model, out)
    assert out.read_bytes() == b"old" and sorted(x.name for x in tmp_path.iterdir()) == ["m.clamp-model"]
    monkeypatch.setattr(zipfile.ZipFile, "writestr", real)
    assert save_model(synthetic_model, out) == out and read_manifest(out)["format_version"] == 3
    assert sorted(x.name for x in tmp_path.iterdir()) == ["m.clamp-model"]


def test_a_write_that_fails_before_the_file_exists_keeps_its_error(synthetic_model, tmp_path, monkeypatch):
    """The clean-up of a write that never created its temporary file must not hide the write's own error."""
    def refuse(*a, **k):
        raise OSError("no space for the zip")

    monkeypatch.setattr(zipfile, "ZipFile", refuse)
    with pytest.raises(OSError) as err:
        save_model(synthetic_model, tmp_path / "m.clamp-model")
    assert str(err.value) == "no space for the zip" and list(tmp_path.iterdir()) == []


# --- the numpy part ----------------------------------------------------------------------------------------

def test_numpy_members_listed_but_absent_or_damaged(tmp_path, parts):
    for name in ("predict.json", "predict.npz"):
        p = mf.write(tmp_path / "a.clamp-model", {k: v for k, v in parts.items() if k != name})
        assert _refusal(load_predictor, p) == f"{p}: the manifest lists {name} but the file lacks it"
        b = bytearray(parts[name])
        b[len(b) // 2] ^= 0x01
        p = mf.write(tmp_path / "d.clamp-model", {**parts, name: bytes(b)}, resum=False)
        assert _refusal(load_predictor, p) == f"{p}: {name} checksum mismatch: the file was modified or damaged"
        assert load_model(p).set_models                          # the skops path does not read the numpy part


@pytest.mark.parametrize("change, why", [
    (lambda m: m.pop("numpy_sha256"), "version 3"),
    (lambda m: m.update(numpy_sha256={}), "version 3"),
    (lambda m: m.update(format_version=2), "version 2"),
])
def test_no_numpy_part_falls_back_to_skops_and_says_why(tmp_path, parts, change, why):
    def both(m):
        change(m)

    def payload(o):
        return {**o, "format_version": json.loads(parts["manifest.json"])["format_version"] if why == "version 3"
                else 2}

    p = mf.write(tmp_path / "n.clamp-model", _manifest(_payload(parts, payload), both))
    m = load_predictor(p)
    assert m.prediction_path == f"skops (scikit-learn): the file (model format {why}) has no numpy part"


def test_numpy_part_of_another_layout_or_over_its_limit(tmp_path, parts, monkeypatch):
    meta = json.loads(parts["predict.json"])
    meta["layout"] = 2
    p = mf.write(tmp_path / "l.clamp-model", {**parts, "predict.json": json.dumps(meta).encode()})
    assert _refusal(load_predictor, p) == (f"{p}: the numpy part could not be read (NumpyPartError: numpy part layout "
                                           "2, this package reads 1)")
    p = mf.write(tmp_path / "z.clamp-model", {**parts, "predict.npz": b"not a zip"})
    assert _refusal(load_predictor, p) == (f"{p}: the numpy part could not be read (BadZipFile: File is not a zip "
                                           "file)")
    p = mf.write(tmp_path / "ok.clamp-model", parts)
    monkeypatch.setattr(limits, "MODEL_ARRAY_BYTES", 8)
    msg = _refusal(load_predictor, p)
    assert msg.startswith(f"{p}: member s0.") and ".npy claims " in msg and msg.endswith("over the limit of 8 bytes")


def test_numpy_part_invalid_names_the_part(tmp_path, parts):
    meta = json.loads(parts["predict.json"])
    meta["coverage"] = 1.5
    p = mf.write(tmp_path / "v.clamp-model", {**parts, "predict.json": json.dumps(meta).encode()})
    assert _refusal(load_predictor, p) == f"{p}: predict.json coverage: 1.5 is outside (0, 1)"
    arrays = mf.arrays(parts["predict.npz"])
    arrays["s0.low"] = arrays["s0.low"][:2]
    p = mf.write(tmp_path / "a.clamp-model", {**parts, "predict.npz": mf.npz_bytes(arrays)})
    n = len(json.loads(parts["predict.json"])["sets"][0]["features"])
    assert _refusal(load_predictor, p) == f"{p}: predict.npz s0.low: shape (2,), expected ({n},)"


def test_a_long_numpy_part_error_is_cut_at_160_characters(tmp_path, parts):
    import io

    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        z.writestr("n" * 300 + ".txt", b"x")
    p = mf.write(tmp_path / "n.clamp-model", {**parts, "predict.npz": buf.getvalue()})
    head = f"{p}: the numpy part could not be read (NumpyPartError: "
    full = "member '" + "n" * 300 + ".txt' is not a .npy array"
    assert _refusal(load_predictor, p) == head + full[:160] + ")"


def test_numpy_path_when_every_set_has_one(saved):
    m = load_predictor(saved)
    assert m.prediction_path == "numpy" and [s.name for s in m.set_models] == ["two_level_hysteresis",
                                                                                "one_level_peak"]


def test_the_maintenance_command_adds_the_numpy_part(tmp_path, parts, capsys):
    old = {k: v for k, v in parts.items() if k not in ("predict.json", "predict.npz")}
    p = mf.write(tmp_path / "old.clamp-model", _manifest(old, lambda m: m.pop("numpy_sha256")))
    assert load_predictor(p).prediction_path.startswith("skops")
    with pytest.raises(SystemExit):
        persistence.main(["--help"])
    assert "rewrite model files with their numpy part (load" in " ".join(capsys.readouterr().out.split())
    assert persistence.main([str(p)]) == 0
    assert capsys.readouterr().out == f"{p}: numpy part written\n"
    assert load_predictor(p).prediction_path == "numpy"
