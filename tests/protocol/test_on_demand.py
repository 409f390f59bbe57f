"""The on-demand builder on a tiny training set (60 assemblies, 4 Hz/s over 125-145 Hz): spec, build, cache
hit, lock, and nothing left behind on a failure or Ctrl-C."""
import shutil
import threading
import time
import tomllib
from pathlib import Path

import pytest

import classifier.model.on_demand as on_demand
from classifier.generate.spec import parse_spec
from classifier.model.on_demand import (OnDemandError, cache_key, model_for_protocol, protocol_spec_text,
                                        quantised_rate)
from classifier.model.protocol_domain import check_protocol, load_protocol, trained_protocol
from classifier.protocol import Protocol

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "datasets" / "specs" / "default.toml"
FAST = Protocol("sweep", 126.03, 143.97, "up", 4.0003, None, (1.0, 2.0), 9.80665, swept=(125.0, 145.0))
TINY = {"samples": 60, "progress": False, "workers": 1, "train_kwargs": {"n_splits": 3}}


def test_spec_for_a_protocol():
    """The base spec with the recording's protocol: rate, band, grid on the covered band, levels, g_n; the
    rest (assemblies, scatter, noise, seed) as in the base."""
    text = protocol_spec_text(FAST, BASE, samples=60)
    spec = parse_spec(text)
    base = parse_spec(BASE.read_text())
    assert spec.samples == 60 and spec.seed == base.seed and spec.scatter == base.scatter
    assert spec.noise_rel == base.noise_rel and spec.torque == base.torque
    assert (spec.protocol.kind, spec.protocol.rate_hz_per_s, spec.protocol.directions) == ("sweep", 4.0, ("up",))
    assert spec.protocol.swept == (125.0, 145.0)
    assert spec.grid[0] == pytest.approx(126.1) and spec.grid[-1] == pytest.approx(143.9)   # inside 126.03-143.97
    assert spec.excitation.levels_g == (1.0, 2.0) and spec.excitation.g_n == 9.80665
    down = Protocol("stepped", 120.0, 140.0, "down", None, 0.4, (1.5,), None, step=0.2)
    s2 = parse_spec(protocol_spec_text(down, BASE, samples=10))
    assert (s2.protocol.kind, s2.protocol.dwell, s2.protocol.step, s2.protocol.directions) == \
        ("stepped", 0.4, 0.2, ("down",))
    assert s2.protocol.swept == (119.0, 141.0)      # no known sweep band: 1 Hz outside
    assert s2.excitation.g_n == base.excitation.g_n                       # unknown g_n: the base spec's
    assert tomllib.loads(text)["dataset"]["name"] == "default-protocol"


def test_spec_refuses_what_cannot_be_made():
    with pytest.raises(OnDemandError, match="too narrow"):
        protocol_spec_text(Protocol("sweep", 130.0, 130.3, "up", 1.0, None, (1.0,), 9.8), BASE)
    with pytest.raises(OnDemandError, match="levels_g"):
        protocol_spec_text(Protocol("sweep", 120.0, 140.0, "up", 1.0, None, (80.0,), 9.8), BASE)


def test_quantised_rate():
    assert [quantised_rate(r) for r in (2.0002, 1.987, 1.05, 0.4999, 3.33)] == [2.0, 2.0, 1.05, 0.5, 3.3]


def test_cache_key(monkeypatch):
    a = protocol_spec_text(FAST, BASE, 60)
    b = protocol_spec_text(Protocol(**{**FAST.__dict__, "rate_hz_per_s": 2.0}), BASE, 60)
    assert cache_key(a) == cache_key(a) != cache_key(b)
    assert cache_key(a) != cache_key(protocol_spec_text(FAST, BASE, 61))
    before = cache_key(a)
    monkeypatch.setattr(on_demand, "__version__", "999")      # another package version: another model
    assert cache_key(a) != before


def _leftovers(root: Path) -> list[str]:
    return sorted(p.name for p in (root / "protocol-models").iterdir() if not p.name.endswith(".lock"))


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """One real build: (cache folder, model path, seconds)."""
    cache = tmp_path_factory.mktemp("cache")
    t0 = time.perf_counter()
    path = model_for_protocol(FAST, BASE, cache_dir=cache, **TINY)
    return cache, path, time.perf_counter() - t0


def test_build_and_what_it_leaves(built):
    from classifier.model.persistence import load_model

    cache, path, _ = built
    assert path.parent == cache / "protocol-models" and path.suffix == ".clamp-model"
    assert _leftovers(cache) == sorted([path.name, path.stem + ".toml"])     # the model and its spec only
    model = load_model(path)
    assert model.info["protocol"]["rate_hz_per_s"] == FAST.rate_hz_per_s
    trained = trained_protocol(path)
    assert (trained.rate_hz_per_s, trained.direction, trained.levels_g) == (4.0, "up", (1.0, 2.0))
    assert (trained.f_low, trained.f_high, trained.swept) == (pytest.approx(126.1), pytest.approx(143.9),
                                                              (125.0, 145.0))


def test_recording_of_that_protocol_is_inside_its_model(built, sdof_curve):
    """The recording that asked for the model passes its check; against the default model it did not."""
    _, path, _ = built
    curves = [sdof_curve(1.0, "up", 125.0, 145.0, 4.0), sdof_curve(2.0, "up", 125.0, 145.0, 4.0)]
    assert check_protocol(curves, trained_protocol(path)) == []
    assert check_protocol(curves, load_protocol(BASE)) != []


def test_second_call_is_a_cache_hit(built, monkeypatch):
    cache, path, _ = built

    def no_build(*a, **k):
        raise AssertionError("the cached model should have been used")

    monkeypatch.setattr(on_demand, "_generate", no_build)
    mtime = path.stat().st_mtime_ns
    assert model_for_protocol(FAST, BASE, cache_dir=cache, **TINY) == path
    assert path.stat().st_mtime_ns == mtime


@pytest.mark.parametrize("failure", [RuntimeError("training failed"), KeyboardInterrupt()])
def test_nothing_left_behind_on_failure(tmp_path, monkeypatch, failure):
    """A failure after the data were written (in training), or Ctrl-C while generating: no model, no spec,
    no build folder."""
    if isinstance(failure, KeyboardInterrupt):
        def gen(spec_path, out, progress, workers):
            Path(out).write_bytes(b"half a parquet file")
            raise failure
        monkeypatch.setattr(on_demand, "_generate", gen)
    else:
        def boom(*a, **k):
            raise failure
        monkeypatch.setattr(on_demand, "train", boom)
    with pytest.raises(type(failure)):
        model_for_protocol(FAST, BASE, cache_dir=tmp_path, **TINY)
    assert _leftovers(tmp_path) == []


def test_two_processes_build_once(built, tmp_path, monkeypatch):
    """Two concurrent calls for one new protocol: one builds, the other waits on the lock and takes its file.
    (Threads hold separate open file descriptions, so flock serialises them as it does processes.)"""
    cache0, path0, _ = built
    calls = []
    data = tmp_path / "data.parquet"
    on_demand._generate(str(cache0 / "protocol-models" / (path0.stem + ".toml")), str(data), False, 1)

    def fake(spec_path, out, progress, workers):
        calls.append(spec_path)
        time.sleep(0.5)
        shutil.copyfile(data, out)

    monkeypatch.setattr(on_demand, "_generate", fake)
    other = Protocol(**{**FAST.__dict__, "rate_hz_per_s": 3.0})
    results = []
    threads = [threading.Thread(target=lambda: results.append(
        model_for_protocol(other, BASE, cache_dir=tmp_path / "c", **TINY))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(calls) == 1 and len(results) == 2 and results[0] == results[1] and results[0].is_file()


def test_band_missing_the_resonances_is_refused(tmp_path):
    """A 4 Hz band around 135 Hz misses most assemblies' half-power points and many resonances: no feature
    set reaches its 30 complete rows, and the builder says so in one line, leaving nothing behind."""
    narrow = Protocol("sweep", 133.3, 136.7, "up", 2.0, None, (1.0,), 9.8, swept=(133.0, 137.0))
    with pytest.raises(OnDemandError, match=r"^no model can be trained for sweep up 133.3-136.7 Hz at 2 Hz/s"):
        model_for_protocol(narrow, BASE, cache_dir=tmp_path, **{**TINY, "samples": 30})
    assert _leftovers(tmp_path) == []
