"""Issue 22 D: property tests over random inputs of the shipped models: every set is a contiguous range, every
baseline answer satisfies its identities, every out-of-domain answer names no class."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from classifier.model.baseline_file import load_baseline_model
from classifier.predict_baseline import answer_from_inputs
from classifier.resources import SHIPPED_BASELINE, SHIPPED_MODEL
from classifier.severity import SEVERITIES

ORDER = {c: i for i, c in enumerate(SEVERITIES)}


@pytest.fixture(scope="module")
def baseline():
    return load_baseline_model(SHIPPED_BASELINE)


@pytest.fixture(scope="module")
def single():
    from classifier.model.persistence import load_predictor

    return load_predictor(SHIPPED_MODEL)


def _contiguous(names):
    idx = [ORDER[c] for c in names]
    return idx == list(range(idx[0], idx[0] + len(idx))) if idx else True


zs = st.lists(st.floats(-6.0, 6.0), min_size=60, max_size=60)
installs = st.one_of(st.none(), st.floats(0.5, 12.0))


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(zs, installs, st.floats(0.0, 1.0))
def test_every_baseline_answer_satisfies_its_identities(baseline, z, t0, spread):
    g = baseline.guard_
    x = g.center_ + spread * g.scale_ * np.asarray(z[:len(g.center_)])
    r = answer_from_inputs(baseline, x[None, :], t0)
    assert _contiguous(r["severity_set"])
    p = r["probabilities"]
    assert r["p_loosened"] == pytest.approx(p["severe"] + p["loose"], abs=2e-4)
    lo, hi = r["torque_now_interval_nm"]
    assert lo - 1e-3 <= r["torque_now_nm"] <= hi + 1e-3
    l_lo, l_hi = r["preload_loss_interval_nm"]
    assert 0.0 <= l_lo <= r["preload_loss_nm"] + 1e-3 <= l_hi + 2e-3
    if t0 is not None:
        assert r["torque_now_nm"] + r["preload_loss_nm"] == pytest.approx(t0, abs=2e-4)
        assert [l_lo, l_hi] == pytest.approx([t0 - hi, t0 - lo], abs=2e-4) and hi <= t0 + 1e-4
    else:
        assert "assumed" in r["assumption"]
    if not r["in_training_domain"]:
        assert r["severity_set"] == [] and r["severity"] is None and r["out_of_domain_reasons"]
        assert not any("pair_" in s or "a_feat_" in s for s in r["out_of_domain_reasons"])
    else:
        med = int(np.searchsorted([3.0, 7.5], r["torque_now_nm"], side="right"))
        assert SEVERITIES[med] in r["severity_set"]
        if "tight" not in r["severity_set"]:
            assert r["p_loosened"] >= 0.5 - 1e-3
        if r["severity_set"] == ["tight"]:
            assert r["p_loosened"] <= 0.5 + 1e-3


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(zs, st.floats(0.0, 1.0), st.integers(0, 10))
def test_every_single_session_answer_is_a_range_and_out_of_domain_names_no_class(single, z, spread, which):
    from classifier.predict import named_classes

    s = single.set_models[which % len(single.set_models)]
    g = s.guard
    center, scale = np.asarray(g.center, float), np.asarray(g.scale, float)
    x = center + spread * scale * np.asarray(z[:len(center)])
    p = single.predict(dict(zip(s.features, x)))
    names, severity, best = named_classes(p)
    assert _contiguous(list(p.severity_set))
    if p.ood:
        assert names == () and severity is None and best == ""
    else:
        assert _contiguous(list(names)) and (severity is None or names == (severity,))
