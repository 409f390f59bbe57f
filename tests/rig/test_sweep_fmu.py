"""Sweep processing against the FMU's own per-period transmissibility output on the same run."""
import numpy as np
import pytest

from classifier.rig import fmu_reference_peak, sweep_to_curve
from classifier.rig.sdof import linear_transmissibility

DF_HZ = 0.2      # peak frequency tolerance
DT_REL = 0.02    # peak transmissibility tolerance


def check_peak(rec, curve):
    f_ref, t_ref = fmu_reference_peak(rec)
    f, T = curve.peak()
    assert abs(f - f_ref) < DF_HZ, (f, f_ref)
    assert abs(T / t_ref - 1) < DT_REL, (T, t_ref)
    return f, T, f_ref, t_ref


@pytest.mark.parametrize("sample_rate", [2000.0, 10000.0, 25600.0, 50000.0])
def test_sample_rates(fmu_recording, sample_rate):
    f_low, f_high = (131.0, 139.0) if sample_rate <= 10000 else (133.0, 137.5)
    rec = fmu_recording(1.0, "up", sample_rate, f_low, f_high, noise=0.003, dc_offset=(0.02, -0.05), seed=1)
    curve = sweep_to_curve(rec)
    f, T, f_ref, t_ref = check_peak(rec, curve)
    # much closer than the tolerance without noise on the peak samples
    assert abs(f - f_ref) < 0.1 and abs(T / t_ref - 1) < 0.005
    assert curve.direction == "up" and curve.level_g == 1.0
    assert curve.meta["sample_rate_hz"] == pytest.approx(sample_rate)
    assert np.all(np.diff(curve.frequency) > 0)          # sweep order


def test_noise_offsets_harmonics_dropped(fmu_recording):
    rec = fmu_recording(1.0, "up", 10000.0, noise=0.02, dc_offset=(0.3, 1.0), harmonics={2: 0.1, 3: 0.05},
                        dropped=40, seed=2)
    assert np.isnan(rec.base).sum() == 40
    curve = sweep_to_curve(rec)
    check_peak(rec, curve)
    assert curve.protocol.levels_g[0] == pytest.approx(1.0, abs=0.005)


def test_harmonics_do_not_bias(fmu_recording):
    clean = sweep_to_curve(fmu_recording(1.0, "up", 10000.0))
    distorted = sweep_to_curve(fmu_recording(1.0, "up", 10000.0, harmonics={2: 0.2, 3: 0.1, 5: 0.05}))
    np.testing.assert_allclose(distorted.transmissibility, clean.transmissibility, rtol=2e-3)


def test_down_sweep_and_2g(fmu_recording):
    down = fmu_recording(1.0, "down", 10000.0)
    c = sweep_to_curve(down)
    assert c.direction == "down" and np.all(np.diff(c.frequency) < 0)
    check_peak(down, c)
    two = fmu_recording(2.0, "up", 5000.0, 128.0, 137.0)
    c2 = sweep_to_curve(two)
    check_peak(two, c2)
    assert c2.level_g == 2.0
    # the calibrated clamp softens: 2 g resonates lower than 1 g, with a higher peak
    f1, t1 = sweep_to_curve(fmu_recording(1.0, "up", 10000.0)).peak()
    f2, t2 = c2.peak()
    assert f2 < f1 - 1.0 and t2 > t1


def test_linear_fmu_against_closed_form(fmu_recording):
    """Linear support (Table 2 values): the curve follows T(r) of the linear SDOF, the FMU's own output too."""
    rec = fmu_recording(1.0, "up", 5000.0, 125.0, 141.0, clamp={"spring": 1, "b": 0.0, "F_c": 0.0})
    c = sweep_to_curve(rec)
    check_peak(rec, c)
    m, k, cc = 0.162, 1.129e5, 9.996
    f_n, zeta = np.sqrt(k / m) / (2 * np.pi), cc / (2 * np.sqrt(k * m))
    ref = linear_transmissibility(c.frequency, f_n, zeta)
    inner = (c.frequency > 127) & (c.frequency < 139)      # away from the start transient
    np.testing.assert_allclose(c.transmissibility[inner], ref[inner], rtol=0.008)
