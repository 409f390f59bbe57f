"""Paired sessions: the same assembly twice, the loss and the rig's repeatability as the spec says, the
pair features against closed forms, and the same determinism and resume as single sessions."""
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy import stats

from classifier.generate.command import generate
from classifier.generate.pairs import PAIR_FEATURE_NAMES, draw_pair, frac, pair_features
from classifier.generate.sampling import draw_assembly
from classifier.generate.spec import SCATTERED, SpecError, load_spec, parse_spec
from classifier.generate.storage import parts_dir, read_metadata
from classifier.curves import TransmissibilityCurve
from classifier.features import compute_features
from classifier.physics import clamp_law

from .conftest import REPO, assert_same_rows, table

PAIRS_SMALL = REPO / "datasets" / "specs" / "pairs_small.toml"


def _spec(tmp_path, name="p.toml", replace=None, text=None):
    text = PAIRS_SMALL.read_text() if text is None else text
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    p = tmp_path / name
    p.write_text(text)
    return load_spec(p), p


def test_shipped_pair_specs_parse_and_differ_in_seed_only():
    a, b = load_spec(REPO / "datasets/specs/pairs.toml"), load_spec(REPO / "datasets/specs/pairs_heldout.toml")
    assert a.pairs == b.pairs and a.seed != b.seed and a.curve_keys() == b.curve_keys()
    assert a.pairs.unchanged_share == 0.3 and a.pairs.gain_sigma == 0.01 and a.pairs.stiffness_sigma == 0.003
    assert (a.torque.low, a.torque.high, a.pairs.loss.low, a.pairs.loss.high) == (7.5, 12.0, 0.02, 0.93)


def test_session_a_is_the_single_session_assembly_and_b_shares_its_scatter(tmp_path):
    """Without temperature, session a is exactly the single-session sample of that seed and index; b has the
    same nut factor and the same standard normals: ln(X_b / X_law(tau_now, K)) / sigma_X(tau_now) equals
    the same ratio of a at tau_install (the law's sigmas recomputed here from clamp_law)."""
    spec, _ = _spec(tmp_path, replace={"stiffness_sigma = 0.003": "stiffness_sigma = 0.0"})
    changed = 0
    for i in range(40):
        labels, (a, _, ka), (b, _, kb), _ = draw_pair(spec, i)
        single, _ = draw_assembly(spec, i)
        assert a == single and ka == kb == 1.0
        assert b.nut_factor == a.nut_factor and b.torque == pytest.approx(labels["torque_now"], rel=1e-15)
        if labels["unchanged"]:
            assert b == a
            continue
        changed += 1
        z_std = np.random.default_rng(np.random.SeedSequence(spec.seed, spawn_key=(i,)))
        z_std.random()
        z = dict(zip(SCATTERED, z_std.standard_normal(len(SCATTERED))))
        for s, tau in ((a, labels["torque_install"]), (b, labels["torque_now"])):
            law = clamp_law.clamp_parameters(tau, nut_factor=a.nut_factor)
            sig = clamp_law.scatter_parameters(tau)
            for name in ("k", "c", "b", "F_c", "m"):
                z_hat = math.log(getattr(s, name) / float(getattr(law, name))) / float(getattr(sig, name))
                assert z_hat == pytest.approx(z[name], rel=1e-9, abs=1e-9), (i, name)
        # the remaining preload is the installation's times (1 - loss): the same nut factor
        assert b.preload / a.preload == pytest.approx(1 - labels["loss_fraction"], rel=1e-12)
    assert changed > 15


def test_loss_and_repeatability_follow_the_spec(tmp_path):
    spec, _ = _spec(tmp_path)
    n = 4000
    draws = [draw_pair(spec, i) for i in range(n)]
    lab = [d[0] for d in draws]
    unchanged = np.array([l["unchanged"] for l in lab], bool)
    # share of unchanged clamps: binomial, 0.3
    assert abs(unchanged.mean() - 0.3) < 4 * math.sqrt(0.3 * 0.7 / n)
    loss = np.array([l["loss_fraction"] for l in lab])
    assert np.all(loss[unchanged] == 0.0)
    assert stats.kstest(loss[~unchanged], stats.uniform(0.02, 0.91).cdf).pvalue > 1e-3
    ti = np.array([l["torque_install"] for l in lab])
    tn = np.array([l["torque_now"] for l in lab])
    np.testing.assert_allclose(tn, ti * (1 - loss), rtol=1e-15)
    np.testing.assert_allclose([l["preload_loss"] for l in lab], ti - tn, rtol=1e-12, atol=1e-12)
    assert np.array_equal([l["loosened"] for l in lab], tn < 7.5)
    assert stats.kstest(np.log(ti), stats.uniform(np.log(7.5), np.log(12 / 7.5)).cdf).pvalue > 1e-3
    # each session's gain and temperature factor: lognormal with the stated sigmas, independent sessions
    ga = np.log([d[1][1] for d in draws]); gb = np.log([d[2][1] for d in draws])
    ka = np.log([d[1][2] for d in draws]); kb = np.log([d[2][2] for d in draws])
    for x, sigma in ((ga, 0.01), (gb, 0.01), (ka, 0.003), (kb, 0.003)):
        assert np.std(x) == pytest.approx(sigma, rel=0.05)
        assert abs(np.mean(x)) < 4 * sigma / math.sqrt(n)
    assert abs(np.corrcoef(ga, gb)[0, 1]) < 4 / math.sqrt(n)
    # the temperature factor multiplies the stiffness and nothing else
    for labels, (a, _, k_a), (b, _, k_b), _ in draws[:20]:
        if labels["unchanged"]:
            assert b.k / a.k == pytest.approx(k_b / k_a, rel=1e-12) and b.c == a.c and b.b == a.b


def test_frac_and_pair_features_against_closed_forms():
    f = np.linspace(120, 150, 301)

    def sdof(fn, z=0.02, gain=1.0):
        r = f / fn
        return gain * np.sqrt(1 + (2 * z * r) ** 2) / np.sqrt((1 - r ** 2) ** 2 + (2 * z * r) ** 2)

    a = TransmissibilityCurve(f, sdof(135.0), 1.0)
    assert frac(a, TransmissibilityCurve(f, sdof(135.0, gain=1.03), 1.0)) == pytest.approx(1.0, abs=1e-12)
    x, y = sdof(135.0), sdof(133.0)
    assert frac(a, TransmissibilityCurve(f[::-1], y[::-1], 1.0, "down")) == pytest.approx(
        np.dot(x, y) ** 2 / (np.dot(x, x) * np.dot(y, y)), rel=1e-12)
    fa = {"f_res_lo_hz": 135.0, "T_peak_lo": 25.0, "zeta_peak_lo": 0.02, "friction_est": 3.0}
    fb = {"f_res_lo_hz": 131.0, "T_peak_lo": 30.0, "zeta_peak_lo": 0.025, "friction_est": 5.0}
    p = pair_features(fa, fb)
    assert set(p) == set(PAIR_FEATURE_NAMES)
    assert p["pair_rel_f_res_lo_hz"] == pytest.approx(131 / 135 - 1)
    assert p["pair_log_T_peak_lo"] == pytest.approx(math.log(1.2))
    assert p["pair_log_zeta_peak_lo"] == pytest.approx(math.log(1.25))
    assert p["pair_diff_friction_est"] == pytest.approx(2.0)
    assert math.isnan(p["pair_rel_f_res_hi_hz"]) and math.isnan(p["pair_log10_frac_gap_lo"])


def test_an_unchanged_clamp_without_noise_differs_by_the_gains_only(tmp_path):
    """Same assembly, no temperature, no noise: session b's stored curves are session a's times
    gain_b / gain_a point by point, the FRAC is 1 and the peak ratio is the gain ratio."""
    spec, path = _spec(tmp_path, replace={"stiffness_sigma = 0.003": "stiffness_sigma = 0.0",
                                          "transmissibility_rel = 0.005": "transmissibility_rel = 0.0",
                                          "unchanged_share = 0.3": "unchanged_share = 1.0",
                                          "samples = 8": "samples = 3"})
    out = tmp_path / "u.parquet"
    generate(path, out, workers=1, progress=False)
    df = table(out)
    assert set(df["status"]) == {"ok"} and set(df["unchanged"]) == {1}
    checked = 0
    for _, r in df.iterrows():
        ratio = r["b_gain"] / r["a_gain"]
        assert ratio != 1.0
        for key in ("up_1g", "up_2g"):
            np.testing.assert_allclose(np.asarray(r[f"b_T_{key}"]), np.asarray(r[f"a_T_{key}"]) * ratio, rtol=1e-12)
        if not np.isfinite(r["a_feat_f_res_lo_hz"]):   # resonance on the small band's edge: no peak features
            continue
        checked += 1
        assert r["pair_log_T_peak_lo"] == pytest.approx(math.log(ratio), abs=1e-9)
        assert r["pair_rel_f_res_lo_hz"] == pytest.approx(0.0, abs=1e-12)
        assert r["pair_log10_frac_gap_lo"] < -9
        assert r["clean_pair_log_T_peak_lo"] == pytest.approx(0.0, abs=1e-12)
    assert checked >= 2


@pytest.fixture(scope="module")
def pairs_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("pairs") / "ref.parquet"
    generate(PAIRS_SMALL, out, workers=1, progress=False)
    return out


def test_rows_labels_and_metadata(pairs_reference):
    spec = load_spec(PAIRS_SMALL)
    df = table(pairs_reference)
    assert list(df["sample"]) == list(range(8)) and set(df["status"]) == {"ok"}
    for _, r in df.iterrows():
        labels, (a, ga, _), (b, gb, _), _ = draw_pair(spec, int(r["sample"]))
        assert r["torque_now"] == labels["torque_now"] and r["a_k"] == a.k and r["b_k"] == b.k
        assert r["a_gain"] == ga and r["b_gain"] == gb
        assert r["severity_now"] == labels["severity_now"]
        # features: compute_features of the stored curves of each session; pair features from those
        curves, feats = {}, {}
        for sess in ("a", "b"):
            curves[sess] = [TransmissibilityCurve(spec.grid, np.asarray(r[f"{sess}_T_up_{lv:g}g"]), lv, "up",
                                                  meta={"g_n": 9.8}) for lv in (1.0, 2.0)]
            feats[sess] = compute_features(curves[sess])
            for name, v in feats[sess].items():
                assert r[f"{sess}_feat_{name}"] == pytest.approx(v, nan_ok=True), (sess, name)
        for name, v in pair_features(feats["a"], feats["b"], curves["a"], curves["b"]).items():
            assert r[name] == pytest.approx(v, nan_ok=True), name
    assert df["pair_rel_f_res_lo_hz"].notna().sum() >= 5
    meta = read_metadata(pairs_reference)
    assert meta["spec"] == PAIRS_SMALL.read_text() and meta["samples"] == "8"
    assert pq.read_schema(pairs_reference).field("preload_loss").metadata[b"unit"] == b"N m"


def test_same_pairs_whatever_the_workers_and_chunks(tmp_path, pairs_reference):
    generate(PAIRS_SMALL, tmp_path / "w.parquet", workers=2, chunk_size=3, progress=False)
    assert_same_rows(table(pairs_reference), table(tmp_path / "w.parquet"))


def test_resume_pairs(tmp_path, pairs_reference):
    out = tmp_path / "r.parquet"
    seen = []

    def stop(i0, i1):
        seen.append(i0)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(PAIRS_SMALL, out, workers=1, chunk_size=2, progress=False, on_chunk=stop)
    assert len(list(parts_dir(out).glob("part-*.parquet"))) == 2 and not out.exists()
    s = generate(PAIRS_SMALL, out, workers=2, resume=True, progress=False)
    assert s["resumed_from"] == 4
    assert_same_rows(table(pairs_reference), table(out))


@pytest.mark.parametrize("old,new,match", [
    ("unchanged_share = 0.3", "unchanged_share = 1.5", "pairs.unchanged_share: 1.5 must be <= 1.0"),
    ("max = 0.93", "max = 1.0", "pairs.loss.max: 1.0: a loss fraction must stay below 1"),
    ("max = 0.93", "max = 0.95", "below the law's range"),
    ("gain_sigma = 0.01", "gain = 0.01", "pairs.gain: unknown field"),
    ("[torque]", "[clearance]\ndistribution = \"uniform\"\nmin = 1e-5\nmax = 2e-5\n\n[unused]", "dataset.by"),
])
def test_pair_spec_errors_name_the_field(tmp_path, old, new, match):
    text = PAIRS_SMALL.read_text().replace(old, new)
    if "[clearance]" in new:
        text = text.replace('seed = 7\n', 'seed = 7\nby = "clearance"\n')
    assert text != PAIRS_SMALL.read_text()
    with pytest.raises(SpecError, match=match.replace("(", r"\(").replace(")", r"\)")):
        parse_spec(text, "x.toml")


@pytest.mark.parametrize("name,gain,stiffness", [("gain0.005", 0.005, 0.003), ("gain0.02", 0.02, 0.003),
                                                 ("temp0.001", 0.01, 0.001), ("temp0.01", 0.01, 0.01)])
def test_repeatability_specs_change_one_assumption(name, gain, stiffness):
    ref = load_spec(REPO / "datasets/specs/pairs.toml")
    s = load_spec(REPO / f"datasets/specs/pairs_repeat_{name}.toml")
    assert (s.pairs.gain_sigma, s.pairs.stiffness_sigma) == (gain, stiffness)
    assert s.pairs.loss == ref.pairs.loss and s.pairs.unchanged_share == ref.pairs.unchanged_share
    assert s.torque == ref.torque and s.curve_keys() == ref.curve_keys() and s.seed != ref.seed
    assert np.array_equal(s.grid, ref.grid) and s.noise_rel == ref.noise_rel
