"""Issue 22 item 7: session drift of damping, softening and friction in the pairs' repeatability model, and a
change detector that is robust to it."""
import dataclasses

import numpy as np
import pandas as pd
import pytest

from classifier.generate.pairs import draw_pair, drift_factors
from classifier.generate.spec import load_spec, parse_spec
from classifier.model.baseline import FREQUENCY_INPUTS, BaselineModel
from classifier.model.baseline_data import view_columns

from ..generate.conftest import REPO

SMALL = REPO / "datasets" / "specs" / "pairs_small.toml"


def _with_drift(d=0.0, c=0.0, f=0.0):
    text = SMALL.read_text().replace(
        "stiffness_sigma = 0.003", f"stiffness_sigma = 0.003\ndamping_sigma = {d}\ncubic_sigma = {c}\nfriction_sigma = {f}")
    return parse_spec(text)


def test_drift_multiplies_c_b_and_f_c_per_session_and_leaves_every_other_draw_alone():
    plain, drifted = load_spec(SMALL), _with_drift(0.05, 0.1, 0.2)
    for i in range(6):
        la, (a0, ga0, ka0), (b0, gb0, kb0), _ = draw_pair(plain, i)
        lb, (a1, ga1, ka1), (b1, gb1, kb1), _ = draw_pair(drifted, i)
        assert la == lb and (ga0, ka0, gb0, kb0) == (ga1, ka1, gb1, kb1)
        fac = drift_factors(drifted, i)
        for s0, s1, row in ((a0, a1, fac[0]), (b0, b1, fac[1])):
            assert s1.c == pytest.approx(s0.c * row[0]) and s1.b == pytest.approx(s0.b * row[1])
            assert s1.F_c == pytest.approx(s0.F_c * row[2])
            assert np.sign(s1.b) == np.sign(s0.b)                         # softening stays softening
            assert dataclasses.replace(s1, c=s0.c, b=s0.b, F_c=s0.F_c) == s0     # nothing else moves
    assert np.all(drift_factors(plain, 3) == 1.0)
    # the drift's log factors have the stated sigmas (sessions independent)
    z = np.log(np.array([drift_factors(drifted, i) for i in range(4000)]))
    assert z.std(axis=(0, 1)) == pytest.approx([0.05, 0.1, 0.2], rel=0.05)
    assert abs(np.corrcoef(z[:, 0, 0], z[:, 1, 0])[0, 1]) < 0.05


def _frame(n, rng, drift):
    """Synthetic pairs: the loss moves the resonance (the frequency inputs) and, in training, the damping
    change; ``drift`` adds session drift to the damping change of every pair (unchanged ones too)."""
    cols = view_columns("measured")
    X = rng.normal(0, 1, (n, len(cols)))
    unchanged = rng.random(n) < 0.4
    loss = np.where(unchanged, 0.0, rng.uniform(0.2, 8, n))
    f = [cols.index(c) for c in FREQUENCY_INPUTS if c.startswith("pair_")]
    X[:, f] = -0.01 * loss[:, None] + rng.normal(0, 0.004, (n, len(f)))
    damp = [i for i, c in enumerate(cols) if c.startswith("pair_log_zeta")]
    X[:, damp] = 0.05 * loss[:, None] + rng.normal(0, 0.02, (n, len(damp))) + drift * rng.normal(0, 1, (n, 1))
    frame = pd.DataFrame(X, columns=cols)
    frame["status"], frame["unchanged"], frame["preload_loss"] = "ok", unchanged.astype(int), loss
    frame["torque_install"], frame["loss_fraction"] = 10.0, loss / 10.0
    frame["torque_now"] = 10.0 - loss
    frame["sample"] = np.arange(n)
    return frame


def test_the_frequency_detector_keeps_its_false_alarm_rate_under_damping_drift():
    rng = np.random.default_rng(5)
    train, test = _frame(500, rng, 0.0), _frame(1000, rng, 0.15)
    fa = {}
    for d in ("loss", "frequency"):
        m = BaselineModel(families=["logistic"], detector=d, n_splits=3).fit(train)
        out = m.answer(test)
        u = test["unchanged"].to_numpy(bool)
        fa[d] = float(out["change"][u].mean())
        detect = float(out["change"][~u].mean())
        assert detect > 0.5
    assert fa["frequency"] < 0.05 < fa["loss"]
