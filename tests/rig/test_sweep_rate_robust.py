"""The sweep rate of a recording from its tracked drive frequency, where a clean linear sweep cannot tell a
robust line fit from span / duration: tracked-frequency outliers (the tracker's glitches), a dropout (a gap
of windows, the ones beside it off), and a record that ends in a hold at f_stop (the rig, like the FMU,
holds the last frequency). The true rates are the stated 1 Hz/s and 2 Hz/s; within 1 %."""
import numpy as np
import pytest

from classifier.rig.sweep_law import measure_sweep

DT = 0.035          # s between window centres (8 periods at 110 Hz, half overlap)


def tracked(f0, rate, sweep_s, hold_s=0.0, outliers=0, dropout=None, seed=0):
    """Window centres (s) and tracked frequencies (Hz) of a linear sweep from f0 at ``rate`` (Hz/s, signed)
    lasting ``sweep_s``, then ``hold_s`` at its end frequency; 5 mHz tracking noise; ``outliers`` windows
    off by 3-20 Hz; ``dropout`` (t0, t1): no windows in it and the two on each side 2-6 Hz off."""
    rng = np.random.default_rng(seed)
    total = sweep_s + hold_s
    t = np.arange(0.2, total - 0.2, DT)
    f = f0 + rate * np.minimum(t, sweep_s) + rng.normal(0, 0.005, t.size)
    if outliers:
        i = rng.choice(np.flatnonzero(t < sweep_s - 1), outliers, replace=False)
        f[i] += rng.choice([-1, 1], outliers) * rng.uniform(3, 20, outliers)
    if dropout is not None:
        gap = (t > dropout[0]) & (t < dropout[1])
        edge = np.flatnonzero(gap)
        near = np.r_[edge[0] - 2:edge[0], edge[-1] + 1:edge[-1] + 3]
        f[near] += rng.uniform(2, 6, near.size)
        t, f = t[~gap], f[~gap]
    return t, f, total


CASES = {
    "hold 3 s": dict(hold_s=3.0),
    "outliers": dict(outliers=12),
    "dropout": dict(dropout=(15.0, 19.0)),
    "all three": dict(hold_s=3.0, outliers=12, dropout=(15.0, 19.0)),
}


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("seed", [0, 1])
def test_up_sweep_rate_within_one_percent(case, seed):
    t, f, total = tracked(110.0, 1.0, 40.0, seed=seed, **CASES[case])
    m = measure_sweep(t, f, t_start=0.0, t_stop=total)
    assert m.rate_hz_per_s == pytest.approx(1.0, rel=0.01)
    assert m.direction == "up" and m.sweep_law == "linear"
    assert m.start_stop()[0] == pytest.approx(110.0, abs=0.1)      # the line at the record's first sample


@pytest.mark.parametrize("case", CASES)
def test_down_sweep_rate_within_one_percent(case):
    t, f, total = tracked(150.0, -2.0, 20.0, seed=3, **{**CASES[case], "dropout": (8.0, 10.0)}
                          if "dropout" in CASES[case] else CASES[case])
    m = measure_sweep(t, f, t_start=0.0, t_stop=total)
    assert m.rate_hz_per_s == pytest.approx(2.0, rel=0.01)
    assert m.direction == "down" and m.sweep_law == "linear"
    assert m.start_stop()[0] == pytest.approx(150.0, abs=0.1)


@pytest.mark.parametrize("f0, rate, sweep_s, hold_s", [(110.0, 1.0, 40.0, 0.0), (110.0, 1.0, 40.0, 5.0),
                                                    (150.0, -2.0, 20.0, 3.0)])
def test_outliers_and_hold_do_not_enter_the_residual(f0, rate, sweep_s, hold_s):
    """The RMS residual is that of the kept windows: the tracking noise (5 mHz), not the glitches nor the
    hold (a hold half shed leaves 0.05-0.1 Hz)."""
    t, f, total = tracked(f0, rate, sweep_s, hold_s=hold_s, outliers=12)
    m = measure_sweep(t, f, t_start=0.0, t_stop=total)
    assert m.rate_fit_rms_hz == pytest.approx(0.005, rel=0.2)
