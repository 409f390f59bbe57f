"""The ClampPipe FMU's selectors by name: one Python mirror of the enumerations of
``fmu_src/ClampPipe/config.h`` (``SpringKind``, ``ExcitationKind``), checked against that header and the model
descriptions by ``tests/fmu/test_enum_mirror.py``.

Use the names wherever the package sets the FMU, never the bare numbers; an FMU variable takes the member as it
is (an ``IntEnum`` is an ``int``).

Example
-------
>>> Spring.CLAMP_LAW, int(Excitation.BASE_SWEEP)
(<Spring.CLAMP_LAW: 3>, 4)
>>> {"spring": Spring.CLAMP_LAW, "torque": 5.0}["spring"] == 3
True
"""
from __future__ import annotations

from enum import IntEnum


class Spring(IntEnum):
    """The FMU variable ``spring``: the support law (config.h ``SpringKind``)."""

    CUBIC = 1          #: k x + b x^3 (paper Eq. 5), with optional friction F_c
    CLEARANCE = 2      #: piecewise linear with the dead zone ``gap`` (Eq. 4)
    CLAMP_LAW = 3      #: the calibrated clamp law, set by ``torque``


class Excitation(IntEnum):
    """The FMU variable ``excitation`` (config.h ``ExcitationKind``)."""

    FORCE_INPUT = 1    #: external force input ``F_in`` (N)
    BASE_INPUT = 2     #: base acceleration input ``a_base_in`` (m/s2)
    HARMONIC_FORCE = 3  #: internal ``F0 cos(2 pi f_exc t)``
    BASE_SWEEP = 4     #: internal base sine sweep ``amp_g g_n``, ``f_start`` -> ``f_stop`` at ``sweep_rate``


#: FMU variable name -> its enumeration
SELECTORS = {"spring": Spring, "excitation": Excitation}
