"""The rig law (classifier/physics/rig_law.py) round trip: a law fitted by a campaign, written into a generator
spec, drawn from by the generator's own sampling, and fitted again by the campaign: the same law and scatter."""
import numpy as np
import pytest

from classifier.campaign.law_fit import fit_law
from classifier.campaign.scatter import fit_scatter
from classifier.generate.sampling import assembly_from_draws
from classifier.generate.spec import SCATTERED, SpecError, parse_spec
from classifier.physics import clamp_law
from classifier.physics.rig_law import KNOTS, RigLaw
from classifier.resources import data_file

from .worlds import draw_rows


def _spec_text(law: RigLaw) -> str:
    d = law.as_dict()
    lines = ["", "[rig_law]", f'name = "{d["name"]}"', f"knots_nm = {d['knots_nm']}"]
    lines += [f"{p} = {d[p]}" for p in ("f_n", "zeta", "alpha", "F_c")]
    lines += ["[rig_law.scatter]"] + [f"{p} = {v}" for p, v in d["scatter"].items()]
    text = data_file("specs/default.toml").read_text().replace('by = "torque"', 'by = "torque"\nlaw = "rig"')
    return text + "\n".join(lines) + "\n"


def test_no_departure_is_the_shipped_law_at_any_nut_factor():
    law = RigLaw.shipped()
    for tau, K in ((1.0, 0.2), (5.0, 0.15), (10.0, 0.25)):
        a, b = law.clamp_parameters(tau, nut_factor=K), clamp_law.clamp_parameters(tau, nut_factor=K)
        for f in ("k", "c", "b", "F_c", "m", "preload", "unseated"):
            assert np.isclose(float(getattr(a, f)), float(getattr(b, f)), rtol=1e-10), f


def test_a_spec_carries_the_rig_law_and_the_generator_draws_from_it():
    law = RigLaw({"f_n": np.full(8, 0.01), "zeta": np.zeros(8), "alpha": np.linspace(-1, 1, 8), "F_c": np.zeros(8)},
                 {"f_n": 0.3, "zeta": 0.3, "alpha": 0.3, "F_c": 0.3}, "test rig")
    spec = parse_spec(_spec_text(law), "<rig>")
    assert spec.law == "rig" and spec.law_module().as_dict() == law.as_dict()
    a = assembly_from_draws(spec, 0, 5.0, {n: 0.0 for n in SCATTERED})
    f_n = np.sqrt(a.k / a.m) / (2 * np.pi)
    shipped = clamp_law.clamp_parameters(5.0)
    assert np.isclose(f_n, np.sqrt(shipped.k / shipped.m) / (2 * np.pi) * np.exp(0.01), rtol=1e-9)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("[rig_law", "[rig_lav"), "rig_law: missing table"),
    (lambda t: t.replace('law = "rig"', 'law = "calibrated"'), 'needs dataset.law = "rig"'),
    (lambda t: t.replace("knots_nm = [0.5,", "knots_nm = [0.4,"), "rig_law.knots_nm must be"),
    (lambda t: t.replace("f_n = 1.0", "f_n = -1"), "rig_law.scatter.f_n must be a number in 0-10"),
])
def test_a_bad_rig_law_table_is_one_spec_error(edit, message):
    with pytest.raises(SpecError, match=message):
        parse_spec(edit(_spec_text(RigLaw.shipped())), "<rig>")


def test_fit_draw_and_fit_again_gives_the_same_law_and_scatter():
    """A law with departures and a third of the default scatter; 6 torques x 6 clamps drawn from it by the
    generator's sampling; the campaign's fit finds both again within its intervals."""
    dep = {"f_n": 0.004 * np.sin(np.arange(8)), "zeta": np.linspace(0.2, -0.1, 8),
           "alpha": np.linspace(-1.0, 1.5, 8), "F_c": np.linspace(0.08, 0.0, 8)}
    law = RigLaw(dep, {p: 0.3 for p in dep}, "truth")
    spec = parse_spec(_spec_text(law), "<rig>")
    rows = draw_rows([1.0, 2.0, 3.0, 5.0, 7.5, 10.0], 6, seed=11, spec=spec)
    scatter = fit_scatter(rows)
    for p in dep:
        lo, hi = scatter[p].interval
        assert lo < 0.3 * 1.25 and hi > 0.3 * 0.8, (p, scatter[p])
    fit = fit_law(rows, scatter)
    z = []
    for p in dep:
        for t in (1.0, 2.0, 3.0, 5.0, 7.5, 10.0):
            z.append((float(fit.mean_scale(p, t)) - float(law.mean_scale(p, t))) / float(fit.sd_scale(p, t)))
    assert np.mean(np.abs(z) < 2.0) >= 0.85, np.round(z, 2)
    again = fit.rig_law(scatter)
    assert again.K_NUT == law.K_NUT and set(again.scales) == set(dep) and len(again.departures["f_n"]) == len(KNOTS)


def test_a_departure_below_no_friction_gives_the_least_friction_and_the_posterior_accepts_the_law():
    from classifier.physics.rig_law import F_C_MIN
    from classifier.physics.torque_posterior import TorquePosterior

    law = RigLaw({"f_n": np.zeros(8), "zeta": np.zeros(8), "alpha": np.zeros(8), "F_c": np.full(8, -1.0)},
                 {p: 0.3 for p in ("f_n", "zeta", "alpha", "F_c")}, "no friction")
    assert float(law.clamp_parameters(10.0).F_c) == F_C_MIN
    TorquePosterior(law=law, torque_range=(0.5, 12.0), prior="log-uniform")     # builds its grid


def test_arrays_of_torque_and_nut_factor_broadcast_like_the_shipped_law():
    law = RigLaw.shipped()
    tau, nut = np.array([[1.0], [5.0], [10.0]]), np.array([[0.15, 0.2, 0.25]])
    a, b = law.clamp_parameters(tau, nut_factor=nut), clamp_law.clamp_parameters(tau, nut_factor=nut)
    for f in ("k", "c", "b", "F_c", "m"):
        assert np.shape(getattr(a, f)) == (3, 3) and np.allclose(getattr(a, f), getattr(b, f), rtol=1e-10), f


def test_the_world_of_a_fit_is_its_predictive_spread():
    """A new clamp's spread given an estimate from df degrees of freedom is the Student t's (scipy's variance),
    and the world of a fitted campaign sits near the rig's scatter: not below the estimate, not far above it."""
    from scipy import stats

    from classifier.campaign.scatter import predictive_sd

    assert predictive_sd(1.0, (0.5, 2.0), 18) ** 2 == pytest.approx(stats.t(18).var(), rel=1e-12)
    assert predictive_sd(1.0, (0.5, 2.0), 2) == 2.0                 # infinite t variance: the interval's end
    dep = {p: np.zeros(8) for p in ("f_n", "zeta", "alpha", "F_c")}
    law = RigLaw(dep, {p: 0.3 for p in dep}, "truth")
    rows = draw_rows([1.0, 2.0, 3.0, 5.0, 7.5, 10.0], 6, seed=12, spec=parse_spec(_spec_text(law), "<rig>"))
    scatter = fit_scatter(rows)
    scales = fit_law(rows, scatter).world_scales(scatter)
    for p in dep:
        assert scatter[p].scale <= scales[p] <= 0.3 * 1.8, (p, scatter[p].scale, scales[p])
    empty = fit_law([], {}).world_scales({})         # nothing measured: the default world and the prior's width
    assert all(v > 1.0 for v in empty.values()), empty


def test_a_rigs_single_session_scatter_is_its_assembly_scatter_and_one_sessions_drift():
    """The study's yardstick for the scatter fit (classifier/campaign/study.py:effective_scatter): the default world
    is 1 by definition of the multiple; a rig at a third of it, a third; one session's 20 % friction drift adds to
    F_c in quadrature and leaves f_n alone."""
    from classifier.campaign.study import effective_scatter

    def world(scale):
        return parse_spec(_spec_text(RigLaw({p: np.zeros(8) for p in ("f_n", "zeta", "alpha", "F_c")},
                                            {p: scale for p in ("f_n", "zeta", "alpha", "F_c")}, "x")), "<x>")

    one = effective_scatter(world(1.0), {}, draws=1500)
    third = effective_scatter(world(1 / 3), {}, draws=1500)
    for p in one:
        assert one[p] == pytest.approx(1.0, abs=0.06), (p, one)
        assert third[p] == pytest.approx(1 / 3, abs=0.03), (p, third)
    drift = effective_scatter(world(1 / 3), {"friction_sigma": 0.2}, draws=1500)
    assert drift["F_c"] > third["F_c"] + 0.05 and drift["f_n"] == pytest.approx(third["f_n"], abs=0.02)
