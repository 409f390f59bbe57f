"""Per-sample draws: seeded by index only, the law's parameters and scatter, the labels."""
import math

import numpy as np
import pytest

from classifier.generate.sampling import (draw_assembly, nominal_nut_factor, sample_rng, severity_of,
                                          torque_for_clearance)
from classifier.generate.spec import load_spec
from classifier.physics import clamp_law

from .conftest import SMALL, variant

NO_SCATTER = "[scatter]\nnut_factor = 0.0\nk = 0.0\nc = 0.0\nb = 0.0\nF_c = 0.0\nm = 0.0\nclearance = 0.0\n"


def test_seed_of_a_sample_is_the_spawned_child():
    ref = np.random.SeedSequence(7).spawn(40)[33]
    assert sample_rng(7, 33).random() == np.random.default_rng(ref).random()


def test_draws_depend_on_the_index_only():
    spec = load_spec(SMALL)
    forward = [draw_assembly(spec, i)[0] for i in range(12)]
    backward = [draw_assembly(spec, i)[0] for i in reversed(range(12))][::-1]
    assert forward == backward
    assert len({a.torque for a in forward}) == 12


def test_severity_boundaries():
    assert [severity_of(t) for t in (0.5, 2.999, 3.0, 7.499, 7.5, 12.0)] == \
        ["severe", "severe", "loose", "loose", "tight", "tight"]


def test_without_scatter_the_assembly_is_the_law(tmp_path):
    spec = load_spec(variant(tmp_path, "ns.toml", {"[excitation]": NO_SCATTER + "[excitation]"}))
    for i in range(5):
        a, _ = draw_assembly(spec, i)
        p = clamp_law.clamp_parameters(a.torque)
        for name in ("m", "k", "c", "b", "F_c", "v_eps", "clearance", "preload"):
            assert getattr(a, name) == pytest.approx(float(getattr(p, name)), rel=1e-12), name
        assert a.fmu_parameters() == {"spring": 1, "m": a.m, "k": a.k, "c": a.c, "b": a.b, "F_c": a.F_c,
                                      "v_eps": a.v_eps}


def test_scatter_follows_the_law_sigmas(tmp_path):
    """Over many draws at one torque, log(k / k_law(K)) has the law's sigma, and the nut factor is
    lognormal about the law's nominal K with SIGMA_NUT_FACTOR."""
    text = SMALL.read_text().replace('distribution = "log-uniform"\nmin = 0.5\nmax = 12.0',
                                     'distribution = "choice"\nvalues = [2.0]')
    spec = load_spec(variant(tmp_path, "one.toml", text=text))
    draws = [draw_assembly(spec, i)[0] for i in range(3000)]
    K = np.array([a.nut_factor for a in draws])
    assert np.std(np.log(K / nominal_nut_factor())) == pytest.approx(clamp_law.SIGMA_NUT_FACTOR, rel=0.06)
    k_law = np.array([float(clamp_law.clamp_parameters(2.0, nut_factor=a.nut_factor).k) for a in draws])
    sig = float(clamp_law.scatter_parameters(2.0).k)
    assert np.std(np.log([a.k for a in draws] / k_law)) == pytest.approx(sig, rel=0.06)
    assert abs(np.mean(np.log([a.k for a in draws] / k_law))) < 4 * sig / math.sqrt(3000)


def test_log_uniform_torque_fills_its_range():
    spec = load_spec(SMALL)
    t = np.array([spec.torque.sample(sample_rng(1, i)) for i in range(4000)])
    assert t.min() >= 0.5 and t.max() <= 12.0
    # log-uniform: the fraction below the geometric mean is one half
    assert np.mean(t < math.sqrt(0.5 * 12.0)) == pytest.approx(0.5, abs=0.03)


def test_clearance_sweep_inverts_the_law():
    for s in (2e-5, 7.6e-5, 1.5e-4):
        tau = torque_for_clearance(s)
        assert float(clamp_law.clamp_parameters(tau).clearance) == pytest.approx(s, rel=1e-9)
