"""Fuzzing of every rig reader and of the model and baseline loaders, seeded from the real files (issue 26).

Two outcomes only (:mod:`tests.hostile.fuzzing`): a correct answer, or a ClampError with one line; within
bounded memory (the process's peak resident size grows by less than 1 GiB over all cases: a reader that
believed a claimed 10^12 samples would not) and bounded time (a case that hangs past its alarm fails).
Mutation cases are drawn by hypothesis (derandomised: the same cases on every run); property cases build
files with hostile content through the project's own writers (NaN, huge values, zero or negative sample
rates, duplicated channels, wrong types). The crashes found are kept in ``corpus/`` and replayed.
"""
from __future__ import annotations

import resource
import signal
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.hostile import fuzzing as fz

BASE = settings(deadline=None, derandomize=True, database=None, print_blob=True,
                suppress_health_check=list(HealthCheck))


def cases(n: int) -> settings:
    """The suite's settings with ``n`` examples."""
    return settings(BASE, max_examples=n)
#: a case running longer than this (s) is a hang (a reader looping on a lying length), not a slow file
HANG_S = 60


@contextmanager
def hang_guard(seconds: int = HANG_S):
    def on_alarm(signum, frame):
        raise TimeoutError(f"case still running after {seconds} s")
    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def rss_budget():
    """Peak RSS growth over the module's cases (MiB), checked at the end."""
    start = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    yield
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - start) / 1024
    assert grown < 1024, f"peak RSS grew by {grown:.0f} MiB over the fuzz cases"


def _assert_case(blob: bytes, seed: Path, what: str, workdir: Path) -> None:
    with hang_guard():
        outcome, detail = fz.run_bytes(blob, "case" + seed.suffix, fz.kind_of(seed), workdir)
    assert outcome in ("ok", "refused"), f"{what}\n{detail}"


@cases(400)
@given(seed=st.sampled_from(fz.RIG_SEEDS), rng=st.randoms(use_true_random=False))
def test_mutated_rig_files(tmp_path_factory, rss_budget, seed, rng):
    blob, what = fz.make_case(rng, seed)
    _assert_case(blob, seed, what, tmp_path_factory.mktemp("rig", numbered=True))


@cases(200)
@given(rng=st.randoms(use_true_random=False))
def test_mutated_model_files(tmp_path_factory, rss_budget, rng):
    blob, what = fz.make_case(rng, fz.MODEL_SEED)
    _assert_case(blob, fz.MODEL_SEED, what, tmp_path_factory.mktemp("model", numbered=True))


@cases(15)
@given(rng=st.randoms(use_true_random=False))
def test_mutated_baseline_files(tmp_path_factory, rss_budget, rng):
    blob, what = fz.make_case(rng, fz.BASELINE_SEED)
    _assert_case(blob, fz.BASELINE_SEED, what, tmp_path_factory.mktemp("baseline", numbered=True))


@pytest.mark.parametrize("path", sorted(p for p in fz.CORPUS.iterdir() if p.suffix != ".txt" and p.name != "README.md"),
                         ids=lambda p: p.name)
def test_corpus_of_past_crashes(path):
    """Each file once crashed a reader (see corpus/README.md); now it is refused with one line."""
    with hang_guard():
        outcome, detail = fz.run_case(path, fz.kind_of(path))
    assert outcome == "refused", detail


# -- property cases: hostile content written through the project's writers --------------------------------
HOSTILE = st.sampled_from([np.nan, np.inf, -np.inf, 1e308, -1e308, 0.0, 5e-324, 1e30])


def _recording(n=4000, rate=5000.0):
    from classifier.rig.recording import Recording
    t = np.arange(n) / rate
    return Recording(9.80665 * np.sin(2 * np.pi * 135 * t), 2 * np.cos(2 * np.pi * 135 * t), rate)


@cases(60)
@given(fmt=st.sampled_from(["csv", "tdms", "mat5", "mat73", "uff"]), where=st.integers(0, 3999),
       value=HOSTILE, count=st.sampled_from([1, 5, 4000]))
def test_hostile_values_in_every_format(tmp_path_factory, rss_budget, fmt, where, value, count):
    """NaN, infinite, huge or denormal samples: a correct answer or one line."""
    from classifier.rig import csv_io, mat_io, tdms_io, uff_io
    rec = _recording()
    base = rec.base.copy()
    base[where:where + count] = value
    rec.base = base
    d = tmp_path_factory.mktemp("values", numbered=True)
    path = d / {"csv": "r.csv", "tdms": "r.tdms", "mat5": "r.mat", "mat73": "r.mat", "uff": "r.uff"}[fmt]
    try:
        {"csv": csv_io.write_csv, "tdms": tdms_io.write_tdms, "uff": uff_io.write_uff58,
         "mat5": mat_io.write_mat, "mat73": lambda r, p: mat_io.write_mat(r, p, version="7.3")}[fmt](rec, path)
    except (ValueError, OverflowError):
        return                                          # the writer refuses: nothing to read
    with hang_guard():
        outcome, detail = fz.run_case(path, "rig")
    assert outcome in ("ok", "refused"), detail


@cases(21)
@given(rate=st.sampled_from([0.0, -5000.0, np.nan, np.inf, 1e-300, 1e300, 1.0]),
       fmt=st.sampled_from(["csv", "tdms", "mat"]))
def test_zero_negative_and_absurd_sample_rates(tmp_path, rate, fmt):
    """A stated sample rate of 0, negative, NaN, infinite or absurd: refused with one line (or read)."""
    from classifier.rig import csv_io, mat_io, tdms_io
    rec = _recording()
    path = tmp_path / f"r.{fmt}"
    if fmt == "csv":
        csv_io.write_csv(rec, path)
        text = path.read_text().splitlines()
        body = [ln for ln in text if not ln.startswith("#")]
        cols = body[0].split(",")
        keep = [i for i, c in enumerate(cols) if not c.startswith("time")]
        rows = [",".join(ln.split(",")[i] for i in keep) for ln in body]
        path.write_text(f"# sample_rate_hz: {rate}\n# units: base=m/s^2, response=m/s^2\n" + "\n".join(rows) + "\n")
    elif fmt == "tdms":
        from nptdms import ChannelObject, RootObject, TdmsWriter
        with TdmsWriter(path) as w:
            w.write_segment([RootObject({"sample_rate_hz": float(rate)}),
                             ChannelObject("rig", "base", rec.base, properties={"unit_string": "m/s^2"}),
                             ChannelObject("rig", "response", rec.response, properties={"unit_string": "m/s^2"})])
    else:
        from scipy.io import savemat
        savemat(path, {"base": rec.base, "response": rec.response, "fs": float(rate), "units": "m/s^2"})
    with hang_guard():
        outcome, detail = fz.run_case(path, "rig")
    assert outcome in ("ok", "refused"), detail
    if not (np.isfinite(rate) and rate > 0):
        assert outcome == "refused", f"sample rate {rate} accepted"


@cases(40)
@given(names=st.lists(st.sampled_from(["base", "response", "base_g", "time_s", "response_g", "x"]),
                      min_size=1, max_size=5),
       kinds=st.sampled_from(["float", "int", "text"]))
def test_duplicated_channels_and_wrong_types_csv(tmp_path_factory, names, kinds):
    """Duplicated or ambiguous channel names and non-numeric columns: a correct answer or one line."""
    d = tmp_path_factory.mktemp("dup", numbered=True)
    path = d / "r.csv"
    rec = _recording(n=3000)
    cols = []
    for i, _ in enumerate(names):
        v = rec.base if i % 2 == 0 else rec.response
        cols.append([f"{x:.6g}" if kinds == "float" else (str(int(x)) if kinds == "int" else "abc") for x in v])
    lines = ["# sample_rate_hz: 5000", "# units: g", ",".join(names)]
    lines += [",".join(c[j] for c in cols) for j in range(len(cols[0]))]
    path.write_text("\n".join(lines) + "\n")
    with hang_guard():
        outcome, detail = fz.run_case(path, "rig")
    assert outcome in ("ok", "refused"), detail


def test_duplicated_channels_tdms(tmp_path):
    """Two groups with the same channel names: the reader must choose or refuse, not crash."""
    from nptdms import ChannelObject, TdmsWriter
    rec = _recording()
    path = tmp_path / "dup.tdms"
    props = {"unit_string": "g", "wf_increment": 1 / 5000}
    with TdmsWriter(path) as w:
        w.write_segment([ChannelObject(g, n, getattr(rec, n), properties=props)
                         for g in ("a", "b") for n in ("base", "response")])
    outcome, detail = fz.run_case(path, "rig")
    assert outcome in ("ok", "refused"), detail
