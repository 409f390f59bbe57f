"""The legacy best-fitting torque of the nominal law (curves made with the law itself at 1, 5, 10 N m), and the
physics torque with the law's real uncertainty on curves of assemblies drawn with scatter."""
import json

import numpy as np
import pytest

from classifier.fmu import ClampPipe
from classifier.fmu.rig_protocol import run_sweep
from classifier.protocol import Protocol
from classifier.identify import fit_torque, law_model, severity
from classifier.units import G_STANDARD as G_N
from classifier.identify.torque import physics_torque
from tests.identify.conftest import make_curves


@pytest.mark.parametrize("tau", [1.0, 5.0, 10.0])
def test_torque_class_or_interval(tau):
    fit = fit_torque(make_curves({"spring": 3, "torque": tau}, seed=int(tau * 10)), n_grid=12)
    lo, hi = fit.interval
    assert fit.severity == severity(tau) or lo <= tau <= hi
    assert lo <= fit.torque <= hi
    assert fit.rms_relative < 0.0065  # the noise, 0.5 %


def test_severity_matches_the_dataset_definition():
    from classifier.model.dataset import severity_of

    taus = [0.5, 2.99, 3.0, 7.49, 7.5, 12.0]
    assert [severity(t) for t in taus] == [str(s) for s in severity_of(taus)]


# ---------------------------------------------------------------------------------------------------------
# the physics torque: identified parameters -> posterior under the scatter model
# ---------------------------------------------------------------------------------------------------------
N_ASSEMBLIES = 24


def _fmu_curves(params: dict, seed: int):
    """The generator's protocol: up-sweeps 110-150 Hz at 1 Hz/s, 1 g and 2 g, 0.5 % noise."""
    rng = np.random.default_rng(seed)
    out = []
    with ClampPipe(2) as fmu:
        for level in (1.0, 2.0):
            c, status, msg = run_sweep(fmu, params, level, "up", Protocol.sweep(110.0, 150.0, 1.0, 0.05, G_N, 3e-6))
            assert status == "ok", msg
            keep = (c.frequency >= 111.0) & (c.frequency <= 149.0)
            c.frequency, c.transmissibility = c.frequency[keep], c.transmissibility[keep]
            c.transmissibility = c.transmissibility * (1 + 0.005 * rng.standard_normal(c.frequency.size))
            out.append(c)
    return out


@pytest.fixture(scope="module")
def drawn_results():
    """Physics torques of assemblies drawn WITH the default spec's scatter (the generator's draw)."""
    from classifier.generate.sampling import draw_assembly
    from classifier.generate.spec import load_spec
    from classifier.physics.torque_posterior import TorquePosterior

    spec = load_spec("datasets/specs/default.toml")
    tp = TorquePosterior()
    out = []
    for i in range(N_ASSEMBLIES):
        a, _ = draw_assembly(spec, 5000 + i)
        out.append((a, physics_torque(_fmu_curves(a.fmu_parameters(), i), posterior=tp, law_curves=False)))
    return out


def test_physics_torque_intervals_cover_drawn_assemblies(drawn_results):
    inside = [r.interval[0] <= a.torque <= r.interval[1] for a, r in drawn_results]
    # 90 % intervals: 24 x 0.9 = 21.6 expected; P(<= 18 | 0.9) = 0.04
    assert sum(inside) >= 19, [(round(a.torque, 2), tuple(round(v, 2) for v in r.interval)) for a, r in drawn_results]
    for a, r in drawn_results:
        assert 0.5 <= r.interval[0] <= r.torque <= r.interval[1] <= 12.0
        assert r.severity in r.classes_in_interval
        assert sum(r.probabilities.values()) == pytest.approx(1.0)
        # the identification recovers the drawn per-unit-mass stiffness to far better than its scatter
        assert r.parameters["f_n"]["value"] == pytest.approx(np.sqrt(a.k / a.m) / (2 * np.pi), abs=0.05)


def test_misfit_not_raised_on_law_following_clamps(drawn_results):
    flagged = [a.index for a, r in drawn_results if r.law_misfit["flag"]]
    assert len(flagged) <= 2, flagged   # alpha = 0.01: 0.24 expected
    assert np.median([r.law_misfit["p_value"] for _, r in drawn_results]) > 0.2


def test_misfit_raised_on_a_clamp_far_off_the_law():
    m = law_model(2.0)
    off = {"spring": 1, "m": m.m, "k": m.k, "c": m.c, "b": m.b, "F_c": 5.0 * m.F_c, "v_eps": m.v_eps}
    r = physics_torque(_fmu_curves(off, 99), law_curves=False)
    assert r.law_misfit["flag"] and r.law_misfit["p_value"] < 0.01, r.law_misfit
    hard = {"spring": 1, "m": m.m, "k": m.k, "c": m.c, "b": -m.b, "F_c": m.F_c, "v_eps": m.v_eps}
    r = physics_torque(_fmu_curves(hard, 98), law_curves=False)
    assert r.law_misfit["flag"] and "hardening" in r.law_misfit["reasons"][0]
    d = r.as_dict()
    json.dumps(d)
    assert d["interval_nm"][0] >= 0.5 and d["law_misfit"]["flag"] is True


def test_one_sweep_rate_for_every_path():
    """A rig file's measured rate is used whether the curves come through clamp identify's loader or the rig
    readers directly (clamp predict): the shipped 2 Hz/s samples."""
    from classifier.identify import load_curve_files
    from classifier.identify.fmu_sweep import sweep_setup
    from classifier.identify.identification import check_curves
    from classifier.rig.dispatch import load_curves

    files = ["datasets/rig_samples/sweep_1g_up.csv", "datasets/rig_samples/sweep_2g_up.tdms"]
    direct = [c for f in files for c in load_curves(f)]
    via_identify = load_curve_files(files)
    for a, b in zip(direct, via_identify):
        assert sweep_setup(a) == sweep_setup(b)
        assert sweep_setup(a).rate_hz_per_s == pytest.approx(2.0, abs=0.01)
    assert all(c.protocol.rate_source == "measured by the rig reader" for c in check_curves(direct))
