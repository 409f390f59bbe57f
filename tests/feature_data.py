"""Data for the tests of features, models and prediction: a tiny FMU-generated dataset (Parquet, generator
contract) and a synthetic feature frame; the fixtures are registered in tests/conftest.py."""
import hashlib
import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from classifier.features import FEATURE_NAMES, FEATURES, compute_features
from classifier.model.dataset import severity_of

#: a faster protocol than the rig's (4 Hz/s, 0.1 Hz points): enough for the plumbing, ~0.05 s per sweep
FAST = dict(f_low=115.0, f_high=150.0, rate_hz_per_s=4.0, resolution=0.1)


def clamp_of_torque(torque, rng):
    """FMU parameters of one scattered assembly (the calibrated clamp law + its scatter)."""
    from classifier.physics import clamp_law as law

    s = law.scatter_parameters(torque)
    nut = law.K_NUT * np.exp(float(s.nut_factor) * rng.standard_normal())
    p = law.clamp_parameters(torque, nut_factor=nut)
    clamp = {"spring": 1, "v_eps": float(p.v_eps)}
    for name in ("m", "k", "c", "b", "F_c"):
        clamp[name] = float(p[name] * np.exp(float(s[name]) * rng.standard_normal()))
    return clamp


def write_parquet(frame, path, spec=None):
    spec = spec or {"test": True}
    text = json.dumps(spec, sort_keys=True)
    table = pa.Table.from_pandas(frame, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta.update({b"spec": text.encode(), b"spec_sha256": hashlib.sha256(text.encode()).hexdigest().encode(),
                 b"seed": b"7", b"package_version": b"0.1.0"})
    pq.write_table(table.replace_schema_metadata(meta), path)
    return path


@pytest.fixture(scope="session")
def fmu_curves():
    """Curves of 24 scattered assemblies (torques cycling over the three classes), 1 g and 2 g, up and down."""
    from classifier.fmu import ClampPipe
    from classifier.fmu.rig_protocol import run_sweep
    from classifier.protocol import Protocol

    rng = np.random.default_rng(7)
    proto = Protocol.sweep(**FAST)
    torques = np.tile([1.0, 2.0, 4.0, 6.0, 9.0, 11.0], 4) * np.exp(0.05 * rng.standard_normal(24))
    out = []
    with ClampPipe() as fmu:
        for tau in torques:
            clamp = clamp_of_torque(float(tau), rng)
            curves = []
            for level in (1.0, 2.0):
                for d in ("up", "down"):
                    c, status, msg = run_sweep(fmu, clamp, level, d, proto)
                    assert c is not None, msg
                    curves.append(c)
            out.append((float(tau), curves))
    return out


@pytest.fixture(scope="session")
def fmu_dataset(fmu_curves, tmp_path_factory):
    """The FMU assemblies as a generator-contract Parquet file (plus one row with status 'escape')."""
    rows = []
    for i, (tau, curves) in enumerate(fmu_curves):
        x = compute_features(curves)
        x.update(torque_nm=tau, severity=str(severity_of([tau])[0]), group=f"g{i}", sample_id=f"s{i}",
                 status="ok")
        rows.append(x)
    bad = {n: np.nan for n in FEATURE_NAMES}
    bad.update(torque_nm=0.6, severity="severe", group="gx", sample_id="sx", status="escape")
    rows.append(bad)
    path = tmp_path_factory.mktemp("data") / "tiny.parquet"
    return write_parquet(pd.DataFrame(rows), path)


def synthetic_frame(n, seed=0, noise=0.05):
    """Rows following the contract whose features are known functions of torque plus noise (no FMU).

    Every non-context feature is a_i + b_i * log(torque) + noise; the levels are 1 g and 2 g. The classes
    are separable up to the noise, so a working pipeline must score well on it.
    """
    rng = np.random.default_rng(seed)
    torque = np.repeat(rng.uniform(0.5, 12.0, (n + 1) // 2), 2)[:n]  # two rows (measurements) per assembly
    coef = np.random.default_rng(123).normal(size=(len(FEATURES), 2))
    data = {}
    for (a, b), f in zip(coef, FEATURES):
        if f.context:
            data[f.name] = np.full(n, 1.0 if f.name == "level_lo_g" else 2.0)
        else:
            data[f.name] = a + b * np.log(torque) + noise * rng.standard_normal(n)
    frame = pd.DataFrame(data)
    frame["torque_nm"] = torque
    frame["severity"] = severity_of(torque)
    frame["group"] = [f"a{seed}-{i // 2}" for i in range(n)]
    frame["sample_id"] = [f"r{seed}-{i}" for i in range(n)]
    frame["status"] = "ok"
    return frame


@pytest.fixture(scope="session")
def synthetic_paths(tmp_path_factory):
    d = tmp_path_factory.mktemp("synthetic")
    return (write_parquet(synthetic_frame(240, seed=1), d / "train.parquet"),
            write_parquet(synthetic_frame(200, seed=2), d / "test.parquet"))


@pytest.fixture(scope="session")
def synthetic_model(synthetic_paths):
    """A model trained on the synthetic training file: two feature sets, two families each."""
    from classifier.model import train

    return train([synthetic_paths[0]], feature_sets=["two_level_hysteresis", "one_level_peak"],
                 families=["logistic", "knn"], n_splits=4)
