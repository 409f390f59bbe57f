"""Curves made with the ClampPipe FMU at known parameters (1 Hz/s up-sweeps 120-150 Hz, 1 g and 2 g,
0.5 % multiplicative noise, resolution 0.1 Hz at 1 g and 0.05 Hz at 2 g), and their identifications,
computed once per session."""
import numpy as np
import pytest

from classifier.fmu import ClampPipe
from classifier.fmu.rig_protocol import run_sweep
from classifier.protocol import Protocol
from classifier.identify import identify, law_model
from classifier.physics.clamp import ClampParameters

G_N = 9.80665
NOISE = 0.005


def make_curves(clamp: dict, seed: int, levels=((1.0, 0.1), (2.0, 0.05)), direction="up"):
    rng = np.random.default_rng(seed)
    out = []
    with ClampPipe(2) as fmu:
        for level, resolution in levels:
            curve, status, message = run_sweep(fmu, clamp, level, direction,
                                               Protocol.sweep(120.0, 150.0, 1.0, resolution, G_N, 1e-7))
            assert status == "ok", message
            curve.transmissibility = curve.transmissibility * (1 + NOISE * rng.standard_normal(curve.frequency.size))
            curve.source = f"fmu-{level:g}g"
            out.append(curve)
    return out


@pytest.fixture(scope="session")
def nonlinear_truth() -> ClampParameters:
    """The calibrated law at 1 N m as an explicit cubic + friction clamp: b = -1.234e10 N/m^3, F_c = 0.148 N."""
    return law_model(1.0)


@pytest.fixture(scope="session")
def linear_truth(nonlinear_truth) -> ClampParameters:
    p = nonlinear_truth
    return ClampParameters(p.m, p.k, p.c, 0.0, 0.0, p.v_eps)


@pytest.fixture(scope="session")
def nonlinear_curves(nonlinear_truth):
    return make_curves(nonlinear_truth.fmu_parameters(), seed=11)


@pytest.fixture(scope="session")
def linear_curves(linear_truth):
    return make_curves(linear_truth.fmu_parameters(), seed=12)


@pytest.fixture(scope="session")
def nonlinear_ident(nonlinear_curves):
    return identify(nonlinear_curves, mass=0.162)


@pytest.fixture(scope="session")
def linear_ident(linear_curves):
    return identify(linear_curves, mass=0.162)
