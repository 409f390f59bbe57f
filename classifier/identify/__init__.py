"""Identification of the clamp model from transmissibility curves, and the calibrated FMU.

    m x'' + c v + k x + b x^3 + F_c tanh(v / v_eps) = -m a_b,    T = |a_abs fundamental| / (level_g g_n)

From curves at two or more base levels: f_n, zeta, b (alpha = b/m), F_c with standard errors and goodness of
fit (:func:`identify`: HB1 fit, refined on FMU sweeps), the best-fitting torque of the calibrated clamp law
(:func:`fit_torque`), and a ClampPipe FMU whose defaults are the identified clamp (:func:`export_fmu`; the
build is :mod:`classifier.fmu.defaults_build`'s).

Modules: :mod:`.identification` (the fit: HB1 least squares refined on FMU sweeps), :mod:`.fmu_sweep` (the
data's sweeps through the FMU), :mod:`.torque`, :mod:`.export` (calibrated FMU),
:mod:`.plot`; curve tables and recordings are read by :mod:`classifier.rig`; ``clamp identify`` is :mod:`classifier.cli.identify`.

Example
-------
>>> from classifier.identify import identify, fit_torque, export_fmu        # doctest: +SKIP
>>> ident = identify(curves, mass=0.162)                                    # doctest: +SKIP
>>> export_fmu(ident, "calibrated.fmu", fmi_version=3)                      # doctest: +SKIP
"""
from __future__ import annotations

import os
from typing import Sequence

from ..physics.hb1_friction import hb1_sweep
from ..rig import RigDataError, load_curves
from .export import export_fmu, read_identification
from .identification import Estimate, Identification, identify
from .torque import TorqueFit, fit_torque, law_model, severity

__all__ = ["Estimate", "Identification", "TorqueFit", "export_fmu", "fit_torque", "hb1_sweep", "identify",
           "identify_files", "law_model", "load_curve_files", "read_identification", "severity"]


def load_curve_files(paths: Sequence[str | os.PathLike]) -> list:
    """Curves of the files (curve tables or rig recordings) through ``classifier.rig.load_curves``; a curve
    keeps the sweep rate its file states or its recording shows (``curve.protocol.rate_hz_per_s``, read by
    :func:`classifier.identify.fmu_sweep.sweep_rate`). Raises :class:`classifier.rig.RigDataError` naming the
    file.
    """
    curves = []
    for path in paths:
        path = os.fspath(path)
        if not os.path.isfile(path):
            raise RigDataError(path, "no such file")
        curves.extend(load_curves(path))
    return curves


def identify_files(paths: Sequence[str | os.PathLike], **kwargs) -> tuple[Identification, list]:
    """:func:`identify` on the curves of files (curve tables or rig recordings); returns (result, curves).

    Curves that cannot be identified (one level only, too few points, a level that is not a positive number
    of g) raise :class:`classifier.errors.UnusableDataError` naming the value; an unreadable file raises
    :class:`classifier.rig.RigDataError`.

    >>> ident, curves = identify_files(["sweep_1g.csv", "sweep_2g.csv"], mass=0.162)   # doctest: +SKIP
    """
    curves = load_curve_files(paths)
    return identify(curves, **kwargs), curves
