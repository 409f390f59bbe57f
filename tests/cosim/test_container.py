"""The container FMU (fmucontainer) holding both FMUs, simulated by fmpy as one FMU."""
import json

import numpy as np
import pytest

from classifier.cosim.container import build_container, simulate_container
from classifier.cosim.master import CoSimMaster, convergence_order, relative_error
from classifier.cosim.studies import CONTAINER_STEP, CONVERGENCE_CASING

from .conftest import T_END, TORQUE


@pytest.mark.parametrize("fmi", [2, 3])
def test_container_converges_to_the_reference(tmp_path, fmus, reference, fmi):
    errors = []
    steps = (4e-5, 2e-5, CONTAINER_STEP)
    for h in steps:
        fmu = build_container(tmp_path / f"h{h:g}", fmus["clamp", fmi], fmus["casing", fmi], torque=TORQUE,
                              step=h, fmi_version=fmi, casing_start=CONVERGENCE_CASING)
        res = simulate_container(fmu, T_END, output_interval=4e-4)
        assert res["time"][-1] == pytest.approx(T_END)
        ref = reference(res["time"])
        errors.append(relative_error(res["x"], ref["x"]))
        np.testing.assert_allclose(res["a_casing"], ref["a_base"], rtol=0, atol=1e-9)
    assert 0.9 < convergence_order(steps, errors) < 1.1     # the container holds each link's last value
    assert errors[-1] < 0.01                                 # its documented default step: within 1 %
    description = json.loads((tmp_path / f"h{CONTAINER_STEP:g}" / "ClampOnCasing.json").read_text())
    assert description["link"] == [[fmus["casing", fmi].name, "a_casing", fmus["clamp", fmi].name, "a_base_in"]]
    assert description["step_size"] == CONTAINER_STEP


def test_container_is_the_zero_order_hold_master(tmp_path, fmus):
    """Same FMUs, same step: the container and the fmpy master with a zoh hold agree to rounding."""
    fmu = build_container(tmp_path, fmus["clamp", 2], fmus["casing", 3], torque=1.0, step=1e-4,
                          casing_start=CONVERGENCE_CASING)
    res = simulate_container(fmu, 0.3, output_interval=1e-4)
    r = CoSimMaster(fmus["clamp", 2], fmus["casing", 3], torque=1.0,
                    casing_start=CONVERGENCE_CASING).run_fixed(0.3, 1e-4, hold="zoh")
    for name in ("x", "a_abs", "F_support"):
        assert relative_error(res[name], r.values[name]) < 1e-12, name      # measured 5e-14


def test_container_messages_are_collected_not_printed(tmp_path, fmus, capfd):
    fmu = build_container(tmp_path, fmus["clamp", 3], fmus["casing", 3], step=1e-4, fmi_version=3)
    messages = []
    simulate_container(fmu, 0.01, 1e-3, messages=messages)
    assert messages and "container" in " ".join(m for _, _, m in messages).lower()
    assert "Solver" not in capfd.readouterr().out
