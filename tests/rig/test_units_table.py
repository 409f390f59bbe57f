"""Every spelling of an acceleration unit the rig readers accept, with its factor to m/s^2 written out
(length units: 1 in = 0.0254 m, 1 ft = 0.3048 m exactly), the g units with the file's g_n, and the
strings that are not accelerations."""
import re

import pytest

from classifier.rig.units import G_N, is_acceleration_unit, normalise_unit, to_si_factor

SPELLINGS = [
    ("m/s^2", 1.0), ("m/s2", 1.0), ("M/S**2", 1.0), ("m s-2", 1.0), ("m s^-2", 1.0), ("m·s^-2", 1.0), ("ms^-2", 1.0),
    ("m/s²", 1.0), ("m_s2", 1.0), ("m_s^2", 1.0), ("m/sec2", 1.0), ("m/sec^2", 1.0), ("m/s/s", 1.0), ("m_s_s", 1.0),
    ("mps2", 1.0), ("ms2", 1.0), ("[m/s^2]", 1.0), ("(m/s^2)", 1.0), (" m/s^2 ", 1.0),
    ("mm/s^2", 1e-3), ("mms2", 1e-3), ("mm/s²", 1e-3), ("cm/s^2", 1e-2), ("cms2", 1e-2), ("um/s^2", 1e-6),
    ("µm/s²", 1e-6), ("in/s^2", 0.0254), ("ft/s^2", 0.3048), ("IN/S2", 0.0254),
]


@pytest.mark.parametrize("unit, factor", SPELLINGS)
def test_length_units(unit, factor):
    assert to_si_factor(unit) == pytest.approx(factor, rel=1e-15)
    assert is_acceleration_unit(unit)


@pytest.mark.parametrize("unit", ["g", "G", "gn", "g_n", "gs", "g0", "grav", "[g]", " (G) "])
def test_g_units(unit):
    assert normalise_unit(unit) == "g"
    assert to_si_factor(unit) == 9.80665
    assert to_si_factor(unit, g_n=9.8) == 9.8
    assert G_N == 9.80665


@pytest.mark.parametrize("unit", ["V", "m/s", "mm", "", "ms", "m/s^3", "km/s^2", "gal", "mV/g", "m2/s", "s^-2", "Xg",
                                  "ins2", "fts2"])
def test_not_accelerations(unit):
    assert not is_acceleration_unit(unit)
    with pytest.raises(ValueError, match=re.escape(f"unit {unit!r} is not an acceleration unit")):
        to_si_factor(unit)


def test_unknown_spellings_come_back_canonical():
    assert normalise_unit(" Volt ") == "volt"
    assert normalise_unit("mm²") == "mm2"
    assert normalise_unit("µV") == "uv"
    assert not is_acceleration_unit(None)
