"""Paired rows with a known structure for the baseline model's tests: installation log-uniform 7.5-12 N m, a
share unchanged, else a uniform loss fraction; two inputs, the log torque ratio seen with noise (the change)
and the installation's log torque seen with more noise (the baseline's own state)."""
import numpy as np
import pandas as pd


def synthetic_pairs(n, seed, unchanged_share=0.3, loss=(0.02, 0.93)):
    """``n`` pairs drawn from ``default_rng(seed)``; ``loss`` is the range of the lost fraction when some was."""
    rng = np.random.default_rng(seed)
    ti = np.exp(rng.uniform(np.log(7.5), np.log(12.0), n))
    unchanged = rng.random(n) < unchanged_share
    lost = np.where(unchanged, 0.0, rng.uniform(loss[0], loss[1], n))
    tn = ti * (1 - lost)
    return pd.DataFrame({
        "sample": np.arange(n), "status": "ok", "torque_install": ti, "torque_now": tn, "preload_loss": ti - tn,
        "loss_fraction": lost, "unchanged": unchanged.astype(int),
        "x_change": np.log(tn / ti) + rng.normal(0, 0.03, n), "x_install": np.log(ti) + rng.normal(0, 0.05, n)})
