"""The fmpy co-simulation master: convergence to the monolithic reference, FMI 2 and 3, variable steps."""
import numpy as np
import pytest

from classifier.cosim.master import CoSimMaster, CoSimSetupError, convergence_order, relative_error
from classifier.cosim.studies import CONVERGENCE_CASING, DEFAULT_STEP

from .conftest import T_END, TORQUE

STEPS = (4e-4, 2e-4, 1e-4)


def master(fmus, clamp_v, casing_v, **kw):
    return CoSimMaster(fmus["clamp", clamp_v], fmus["casing", casing_v], torque=TORQUE,
                       casing_start=CONVERGENCE_CASING, **kw)


@pytest.mark.parametrize("fmi", [2, 3])
def test_convergence_orders_and_default_step_accuracy(fmus, reference, fmi):
    m = master(fmus, fmi, fmi)
    errors = {"zoh": [], "average": []}
    for hold in errors:
        for h in STEPS:
            r = m.run_fixed(T_END, h, hold=hold)
            assert r.status == "ok" and r.steps == round(T_END / h)
            ref = reference(r.time)
            errors[hold].append(relative_error(r.values["x"], ref["x"]))
            if hold == "average" and h == DEFAULT_STEP:
                # the documented default: within 1 % of the reference on every output (0.14 % measured)
                for name in ("x", "v", "a_abs", "F_support"):
                    assert relative_error(r.values[name], ref[name]) < 0.002, name
                np.testing.assert_allclose(r.a_base, ref["a_base"], rtol=0, atol=1e-9)
    assert 0.9 < convergence_order(STEPS, errors["zoh"]) < 1.1          # held at the step's start
    assert 1.85 < convergence_order(STEPS, errors["average"]) < 2.15    # trapezoidal mean over the step
    assert errors["average"][-1] < errors["zoh"][-1] / 10


def test_fmi_versions_mix_and_agree(fmus):
    runs = [master(fmus, a, b).run_fixed(0.2, 2e-4) for a, b in ((2, 2), (3, 3), (3, 2), (2, 3))]
    for r in runs[1:]:
        for name in ("x", "a_abs"):
            np.testing.assert_allclose(r.values[name], runs[0].values[name], rtol=0,
                                       atol=1e-12 * np.max(np.abs(runs[0].values[name])))


def test_variable_steps_follow_the_points_with_the_accuracy_of_their_sizes(fmus, reference):
    # 5e-5 s while the 1x order is within 4 Hz of the resonance (~135 Hz), 2e-4 s elsewhere
    points = [0.0]
    while points[-1] < T_END - 1e-12:
        f_1x = 125.0 + 20.0 * points[-1]
        points.append(min(T_END, points[-1] + (5e-5 if abs(f_1x - 135.0) < 4.0 else 2e-4)))
    points = np.array(points)
    m = master(fmus, 3, 3)
    r = m.run_points(points)
    assert r.status == "ok" and np.array_equal(r.time, points)
    err_var = relative_error(r.values["x"], reference(points)["x"])
    err = {h: relative_error(u.values["x"], reference(u.time)["x"])
           for h, u in ((h, m.run_fixed(T_END, h)) for h in (5e-5, 2e-4))}
    assert err[5e-5] < err_var < err[2e-4] and err_var < 0.01
    assert r.steps < 0.6 * T_END / 5e-5


def test_fixed_step_ends_exactly_on_t_end(fmus):
    r = master(fmus, 2, 2).run_fixed(0.3, 1e-4)
    assert r.time[-1] == 0.3 and r.steps == 3000


def test_a_bad_start_value_names_the_fmu_and_the_value_and_leaves_nothing(fmus, tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    for fmi in (2, 3):
        with pytest.raises(CoSimSetupError, match=r"casing: .*amp_1x = -1 is outside"):
            CoSimMaster(fmus["clamp", fmi], fmus["casing", fmi], casing_start={"amp_1x": -1.0}).run_fixed(0.01, 1e-4)
        with pytest.raises(CoSimSetupError, match=r"clamp: .*torque = -3 is outside"):
            CoSimMaster(fmus["clamp", fmi], fmus["casing", fmi], torque=-3).run_fixed(0.01, 1e-4)
        with pytest.raises(CoSimSetupError, match="no variable named 'amp_1xx'"):
            CoSimMaster(fmus["clamp", fmi], fmus["casing", fmi], casing_start={"amp_1xx": 1.0}).run_fixed(0.01, 1e-4)
    assert list(tmp_path.iterdir()) == []          # every extracted FMU was removed again


def test_an_escaping_clamp_stops_the_master_with_the_fmu_message(fmus):
    # a strongly softening cubic clamp driven hard near resonance leaves its potential well
    m = master(fmus, 2, 2, clamp_start={"spring": 1, "b": -5e10, "c": 2.0})
    m.casing_start = {**CONVERGENCE_CASING, "amp_1x": 200.0}
    r = m.run_fixed(T_END, 1e-4)
    assert r.status == "error" and r.message.startswith("clamp: ") and "escape" in r.message
    assert r.time[-1] < T_END and np.all(np.isfinite(r.values["x"]))


@pytest.mark.parametrize("kwargs, match", [
    (dict(t_end=1.0, step=0.0), "step"),
    (dict(t_end=1.0, step=3e-4), "whole number"),
    (dict(t_end=1.0, step=1e-4, hold="linear"), "hold"),
])
def test_bad_arguments(fmus, kwargs, match):
    with pytest.raises(ValueError, match=match):
        master(fmus, 2, 2).run_fixed(**kwargs)


def test_points_must_increase(fmus):
    with pytest.raises(ValueError, match="increasing"):
        master(fmus, 2, 2).run_points([0.0, 0.2, 0.1])


def test_a_setup_error_is_a_user_error():
    """A bad start value or variable name is the user's input: a ClampError (status 2), not a bug (status 3)."""
    from classifier.cosim.master import CoSimSetupError
    from classifier.errors import ClampError

    assert issubclass(CoSimSetupError, ClampError)
