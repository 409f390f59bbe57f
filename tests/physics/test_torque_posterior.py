"""The torque posterior against independent references: a closed form (truncated normal), rejection sampling
from the generator's own draw, and calibration over simulated assemblies."""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy import integrate, stats

from classifier.generate.sampling import draw_assembly
from classifier.generate.spec import load_spec
from classifier.physics.clamp_law import clamp_parameters
from classifier.physics.torque_posterior import TorquePosterior, observation, observation_from_modal

SPEC = load_spec("datasets/specs/default.toml")
LO, HI = 0.5, 12.0


def _power_law(sig_F=0.3, sig_m=0.05, sig_K=0.2):
    """A law whose only torque-dependent quantity is F_c = F0 (P0 / P): log(F_c/m) is linear in log tau and
    in log K, with constant sigmas, so the posterior of log tau is a truncated normal."""
    F0, P0, D, K0 = 0.1, 5000.0, 5e-3, 0.2

    def clamp_parameters(torque, nut_factor=K0):
        tau = np.asarray(torque, dtype=float)
        P = tau / (np.asarray(nut_factor) * D)
        one = np.ones_like(P)
        return SimpleNamespace(m=0.2 * one, k=1e5 * one, c=5.0 * one, b=-1e10 * one, F_c=F0 * P0 / P, preload=P)

    def scatter_parameters(torque):
        one = np.ones_like(np.asarray(torque, dtype=float))
        return SimpleNamespace(k=0.0 * one, c=0.0 * one, b=0.0 * one, F_c=sig_F * one, m=sig_m * one,
                               nut_factor=sig_K * one)

    law = SimpleNamespace(clamp_parameters=clamp_parameters, scatter_parameters=scatter_parameters, K_NUT=K0,
                          __name__="power_law")
    c0 = math.log(F0 * P0 * D * K0 / 0.2)  # log(F_c/m) = c0 - log tau + log(K/K0)
    return law, c0


@pytest.mark.parametrize("y_shift, disc", [(-2.0, 0.0), (-0.4, 0.0), (1.0, 0.0), (-0.4, 0.25)])
def test_closed_form_truncated_normal(y_shift, disc):
    sig_F, sig_m, sig_K = 0.3, 0.05, 0.2
    law, c0 = _power_law(sig_F, sig_m, sig_K)
    tp = TorquePosterior(law=law, law_discrepancy={"F_c": disc})
    y = np.array([np.nan, np.nan, np.nan, c0 + y_shift])
    r = tp.posterior(y)
    s = math.sqrt(sig_F**2 + sig_m**2 + sig_K**2 + disc**2)
    a, b = (math.log(LO) - (c0 - y[3])) / s, (math.log(HI) - (c0 - y[3])) / s
    ref = stats.truncnorm(a, b, loc=c0 - y[3], scale=s)
    cdf = [ref.cdf(math.log(t)) for t in (3.0, 7.5)]
    want = np.array([cdf[0], cdf[1] - cdf[0], 1 - cdf[1]])
    np.testing.assert_allclose(r.class_probabilities()[0], want, atol=3e-3)
    np.testing.assert_allclose(np.log(r.median()[0]), ref.ppf(0.5), atol=0.01)
    np.testing.assert_allclose(np.log(r.interval(0.9)[0]), ref.ppf([0.05, 0.95]), atol=0.01)


def test_closed_form_preload_label():
    """Label = remaining preload as torque at K0: log tau_eff = log tau - sigma_K z has the prior
    (Phi((v - u_lo)/sK) - Phi((v - u_hi)/sK)) / L and likelihood N(y; c0 - v, sF^2 + sm^2)."""
    sig_F, sig_m, sig_K = 0.3, 0.05, 0.2
    law, c0 = _power_law(sig_F, sig_m, sig_K)
    tp = TorquePosterior(law=law, label="preload")
    y = c0 - math.log(4.0)
    r = tp.posterior(np.array([np.nan, np.nan, np.nan, y]))
    s = math.hypot(sig_F, sig_m)
    ul, uh = math.log(LO), math.log(HI)

    def dens(v):
        return (stats.norm.cdf((v - ul) / sig_K) - stats.norm.cdf((v - uh) / sig_K)) * stats.norm.pdf(y, c0 - v, s)

    lo_v, hi_v = ul - 4 * sig_K, uh + 4 * sig_K
    Z = integrate.quad(dens, lo_v, hi_v, limit=200)[0]
    for t in (1.0, 3.0, 5.0, 7.5, 11.0):
        want = integrate.quad(dens, lo_v, math.log(t), limit=200)[0] / Z
        assert r.cdf(t)[0] == pytest.approx(want, abs=3e-3)


def _draws(n, start=0):
    return [draw_assembly(SPEC, i)[0] for i in range(start, start + n)]


def _y(assemblies):
    return observation(*(np.array([getattr(a, f) for a in assemblies]) for f in ("m", "k", "c", "b", "F_c")))


@pytest.fixture(scope="module")
def generator_sample():
    """30,000 assemblies of the default spec, by the generator itself."""
    a = _draws(30000)
    return _y(a), np.array([x.torque for x in a]), np.array([x.torque * 0.2 / x.nut_factor for x in a])


@pytest.mark.parametrize("tau, mask", [(1.5, (1, 1, 1, 1)), (6.0, (1, 1, 1, 1)), (9.0, (1, 1, 1, 0))])
def test_rejection_sampling_from_the_generator(generator_sample, tau, mask):
    """Observation with Gaussian measurement error R (log space): weighting the generator's draws by the
    measurement likelihood is exact rejection sampling of the posterior."""
    Y, T, _ = generator_sample
    mask = np.array(mask, bool)
    p = clamp_parameters(tau)
    y0 = observation(p.m, p.k, p.c, p.b, p.F_c)[0]
    y0[~mask] = np.nan
    R = np.diag([0.03, 0.1, 0.1, 0.1]) ** 2
    d = (Y - y0)[:, mask]
    w = np.exp(-0.5 * np.einsum("oa,ab,ob->o", d, np.linalg.inv(R[np.ix_(mask, mask)]), d))
    ess = w.sum() ** 2 / (w**2).sum()
    assert ess > 400
    cls = np.searchsorted([3.0, 7.5], T, side="right")
    mc = np.array([w[cls == c].sum() for c in range(3)]) / w.sum()
    got = TorquePosterior().posterior(y0, cov=R).class_probabilities()[0]
    se = np.sqrt(mc * (1 - mc) / ess)
    assert np.all(np.abs(got - mc) < 4 * se + 0.005), (got, mc, se, ess)


@pytest.mark.parametrize("label", ["torque", "preload"])
def test_calibration_of_the_90_percent_interval(generator_sample, label):
    Y, T, T_eff = generator_sample
    n = 5000
    truth = (T if label == "torque" else T_eff)[:n]
    r = TorquePosterior(label=label).posterior(Y[:n], misfit=False)
    iv = r.interval(0.9)
    cover = np.mean((iv[:, 0] <= truth) & (truth <= iv[:, 1]))
    assert 0.88 <= cover <= 0.92
    if label == "torque":
        assert iv.min() >= LO and iv.max() <= HI
    # class probabilities calibrated too: mean probability of the true class ~ observed frequency
    P = r.class_probabilities()
    cls = np.searchsorted([3.0, 7.5], truth, side="right")
    for c in range(3):
        assert abs(P[:, c].mean() - np.mean(cls == c)) < 0.02


def test_misfit_pvalue_uniform_under_the_model_and_small_off_the_law(generator_sample):
    Y, _, _ = generator_sample
    tp = TorquePosterior()
    r = tp.posterior(Y[-1000:])
    pv = tp.misfit_pvalue(r.misfit, n_sim=2000, seed=3)
    assert 0.03 <= np.mean(pv < 0.05) <= 0.075
    assert 0.4 <= np.median(pv) <= 0.6
    p = clamp_parameters(2.0)
    off = tp.from_parameters(p.m, p.k, p.c, p.b, 5.0 * p.F_c)   # friction 5x the law's (log 5 = 4 sigma)
    assert tp.misfit_pvalue(off.misfit)[0] < 0.01
    # under the model the statistic is a minimum over (tau, K) of a 5-dof chi2 (4 observed + nut factor):
    # its mean lies between that of chi2_3 (two dimensions fitted) and chi2_5 (none)
    assert 3.0 - 0.3 < np.mean(r.misfit) < 5.0
    on = tp.from_parameters(p.m, p.k, p.c, p.b, p.F_c)
    assert tp.misfit_pvalue(on.misfit)[0] > 0.3


def test_observation_from_modal_matches_parameters():
    p = clamp_parameters(4.0)
    f_n = math.sqrt(p.k / p.m) / (2 * math.pi)
    zeta = p.c / (2 * math.sqrt(p.k * p.m))
    theta = (f_n, zeta, p.b / p.m, p.F_c)
    cov = np.diag([0.01, 1e-5, 1e8, 1e-3]) ** 2
    y, R, mask, notes = observation_from_modal(theta, cov, float(p.m))
    np.testing.assert_allclose(y, observation(p.m, p.k, p.c, p.b, p.F_c)[0], rtol=1e-12)
    assert mask.all() and not notes
    assert R[0, 0] == pytest.approx((2 * 0.01 / f_n) ** 2)
    assert R[3, 3] == pytest.approx((1e-3 / float(p.F_c)) ** 2)
    # friction not identified: left out, with a note
    y, R, mask, notes = observation_from_modal((f_n, zeta, p.b / p.m, 0.0), cov, float(p.m))
    assert mask.tolist() == [True, True, True, False] and "F_c/m" in notes[0]


def test_bad_input_names_the_problem():
    with pytest.raises(ValueError, match="label"):
        TorquePosterior(label="clearance")
    with pytest.raises(ValueError, match="torque_range"):
        TorquePosterior(torque_range=(3.0, 1.0))
    with pytest.raises(ValueError, match="no finite component"):
        TorquePosterior().posterior(np.full(4, np.nan))
