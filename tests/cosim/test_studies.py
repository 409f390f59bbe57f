"""The run-up chain (casing FMU -> clamp FMU -> order tracking) against the linear closed form,
and the study functions on short runs."""
import numpy as np
import pytest

from classifier.cosim import figures
from classifier.cosim.master import CoSimMaster
from classifier.cosim.orders import order_transmissibility
from classifier.cosim.studies import CONVERGENCE_CASING, convergence_study, run_up_study

# Table 2 / Eq. 30: the linear clamp of the paper (ClampPipe's defaults with spring = 1)
M, K, C = 0.162, 1.129e5, 9.996


def test_order_tracked_transmissibility_of_a_linear_clamp_is_the_closed_form(fmus):
    casing = {"f_shaft_start": 118.0, "f_shaft_stop": 150.0, "run_up_rate": 3.0, "run_up_start": 0.0,
              "noise_rms": 0.5, "amp_2x": 4.9}
    m = CoSimMaster(fmus["clamp", 3], fmus["casing", 3], clamp_start={"spring": 1}, casing_start=casing)
    r = m.run_fixed(10.5, 1e-4)
    tc, T, lag = order_transmissibility(r.time, r.values["a_abs"], r.a_base, r.theta_shaft, order=1,
                                        window=0.25)
    f = np.interp(tc, r.time, r.f_shaft)
    w = 2 * np.pi * f
    closed = np.abs(K + 1j * C * w) / np.abs(K - M * w * w + 1j * C * w)
    keep = (tc > 0.5) & (tc < 10.0)                  # away from the start transient and the end
    # 3 Hz/s is slow for this clamp (half-power band 9.8 Hz, decay time 0.03 s): quasi-steady to
    # 1.5 % at the peak (the sweep's lag; 2.1 % at 4 Hz/s), far less in the wings
    np.testing.assert_allclose(T[keep], closed[keep], rtol=0.025)
    wings = keep & (np.abs(f - 132.86) > 10)
    np.testing.assert_allclose(T[wings], closed[wings], rtol=0.005)
    f_peak = f[keep][np.argmax(T[keep])]
    assert f_peak == pytest.approx(np.sqrt(K / M) / (2 * np.pi), abs=0.5)


def test_run_up_study_and_its_pictures(tmp_path, fmus):
    casing = {**CONVERGENCE_CASING, "run_up_start": 0.1}
    study = run_up_study(fmus["clamp", 2], fmus["casing", 2], torques=(10.0, 1.0), t_end=0.6, casing=casing,
                         window=0.05)
    assert set(study) == {10.0, 1.0}
    for e in study.values():
        assert e["error"]["x"] < 0.01 and e["wall_reference"] > 0 and e["wall_cosim"] > 0
        f1, T1, _ = e["orders"][1]
        assert 120 < f1.min() and f1.max() < 140 and T1.max() > 10
    for draw in (figures.run_up_response, figures.run_up_transmissibility):
        assert draw(study, tmp_path / f"{draw.__name__}.png").stat().st_size > 10_000


def test_convergence_study_reports_the_orders(tmp_path, fmus):
    s = convergence_study(fmus["clamp", 3], fmus["casing", 2], t_end=0.4, steps=(4e-4, 2e-4, 1e-4),
                          container_dir=str(tmp_path), container_steps=(2e-5, 1e-5))
    assert 0.85 < s["order"]["zoh"] < 1.15 and 1.8 < s["order"]["average"] < 2.2
    assert 0.85 < s["container"]["order"] < 1.15
    assert figures.convergence(s, tmp_path / "c.png").stat().st_size > 10_000
