"""The protocol study (issue 17): every candidate is a valid generator spec of the protocol it claims, its rig
minutes are the hand-computed ones, each kind and direction runs through the generator, and a tiny study
runs end to end, reuses its cached data and writes the report."""
import math

import numpy as np
import pandas as pd
import pytest

from classifier.generate.spec import parse_spec
from classifier.studies.protocol_study import run_study
from classifier.studies.protocol_study_data import Sizes, ensure_data
from classifier.studies.protocol_study_report import write_markdown
from classifier.studies.protocol_study_specs import (CANDIDATES, SETTLING_S, curve_seconds, rig_minutes, spec_text,
                                                   with_changes)


@pytest.mark.parametrize("name", list(CANDIDATES))
def test_candidate_specs_say_the_protocol(name):
    c = CANDIDATES[name]
    for paired in (False, True):
        spec = parse_spec(spec_text(c, 10, 3, paired), f"{name}.toml")
        p = spec.protocol
        assert (p.kind, p.direction, p.levels_g, p.swept) == (c.kind, c.direction, c.levels_g, (c.f_low, c.f_high))
        assert p.rate_hz_per_s == (c.rate if c.kind == "sweep" else None)
        assert (spec.pairs is not None) == paired and spec.samples == 10 and spec.seed == 3
        assert spec.grid[0] == c.f_low + 1 and spec.grid[-1] == pytest.approx(c.f_high - 1)


def test_rig_minutes_by_hand():
    # the paper's: two 40 s sweeps (110-150 Hz at 1 Hz/s) and the settling of each
    assert rig_minutes(CANDIDATES["paper"]) == pytest.approx(2 * (40 + SETTLING_S) / 60)
    # up and down at four levels, 2 Hz/s: eight 20 s sweeps
    assert rig_minutes(CANDIDATES["up_down_four_levels_rate_2"]) == pytest.approx(8 * (20 + SETTLING_S) / 60)
    # stepped: 161 points 110, 110.25, ..., 150 Hz, each dwell of 1 s rounded up to whole periods of 1/f
    s = CANDIDATES["stepped"]
    f = 110 + 0.25 * np.arange(161)
    dwell = sum(math.ceil(1.0 * fi - 1e-9) / fi for fi in f)
    assert curve_seconds(s) == pytest.approx(dwell)
    assert 161 <= dwell < 162
    assert rig_minutes(s) == pytest.approx(2 * (dwell + SETTLING_S) / 60)


def _tiny(c, **kw):
    """A candidate swept fast (4 Hz/s) on a band that still holds every resonance: seconds per sample."""
    return with_changes(c, name=c.name + "_tiny", f_low=116.0, f_high=150.0, **{"rate": 4.0, **kw})


@pytest.mark.parametrize("name, changes", [("up_down_four_levels_rate_2", {}), ("stepped", {"step": 1.0, "dwell": 0.2})])
def test_each_kind_and_direction_runs_through_the_generator(tmp_path, name, changes):
    c = _tiny(CANDIDATES[name], **changes)
    paths = ensure_data(c, Sizes(2, 1, 1, 1), tmp_path, workers=1)
    df = pd.read_parquet(paths["train"])
    assert list(df["status"]) == ["ok", "ok"]
    keys = [f"{d}_{lv:g}g" for lv in c.levels_g for d in c.directions]
    for k in keys:
        assert np.isfinite(np.asarray(df[f"T_{k}"].iloc[0], float)).all()
    pairs = pd.read_parquet(paths["pairs_train"])
    assert pairs["status"].iloc[0] == "ok" and all(f"b_T_{k}" in pairs for k in keys)
    if c.direction == "both":
        assert np.isfinite(df["feat_hyst_area_hi"]).all()


def test_a_tiny_study_end_to_end(tmp_path):
    a = _tiny(CANDIDATES["rate_2"])
    b = _tiny(CANDIDATES["stepped"], step=1.0, dwell=0.2)
    sizes = Sizes(80, 30, 80, 30)                       # knn needs > 50 rows per training fold
    study = run_study([a, b], sizes, tmp_path, workers=1, n_boot=50)
    assert list(study["candidates"]) == [a.name, b.name] and study["settings"]["reference"] == a.name
    for name, c in study["candidates"].items():
        assert c["rig_minutes"] == pytest.approx(rig_minutes(a if name == a.name else b))
        for key in ("balanced_accuracy", "loosened_balanced_accuracy"):
            v = c["single"][key]
            lo, hi = c["single_ci"][key]
            assert 0 <= lo <= v["model"] <= hi <= 1 and 0 <= v["parameters"] <= 1
        m = c["pairs"]["measured"]
        assert m["n"] == 30 and 0 <= m["false_alarm_rate"] <= 1 and m["loss_mae_nm"] > 0
        lo, hi = c["pairs_ci"]["loss_mae_nm"]
        assert lo <= m["loss_mae_nm"] <= hi
    d = study["differences"][b.name]["pairs"]["loss_mae_nm"]
    mb, ma = (study["candidates"][n]["pairs"]["measured"]["loss_mae_nm"] for n in (b.name, a.name))
    assert d["diff"] == pytest.approx(mb - ma) and d["n"] == 30
    assert study["recommendation"]["name"] in (a.name, b.name)
    text = write_markdown(study, tmp_path / "study.md")
    assert (tmp_path / "study.md").read_text() == text
    assert a.name in text and b.name in text and "Recommended" in text
    # cached: the second call reuses every file (nothing rewritten)
    stamps = {p: p.stat().st_mtime_ns for p in tmp_path.glob("*/*.parquet")}
    assert len(stamps) == 8
    again = run_study([a, b], sizes, tmp_path, workers=1, n_boot=50)   # data and figures from the cache
    assert {p: p.stat().st_mtime_ns for p in tmp_path.glob("*/*.parquet")} == stamps
    assert again["candidates"] == study["candidates"] and again["differences"] == study["differences"]
    assert again["recommendation"] == study["recommendation"]

