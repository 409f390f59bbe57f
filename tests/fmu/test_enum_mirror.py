"""The Python mirror of the FMU's enumerations (classifier/fmu_enums.py) against the C header that defines them
and the model descriptions that publish them: a value renumbered or added on one side fails here."""
import re
import xml.etree.ElementTree as ET

import pytest

from classifier.fmu_enums import SELECTORS, Excitation, Spring
from classifier.resources import fmu_sources

C_ENUMS = {"SpringKind": (Spring, "SPRING_"), "ExcitationKind": (Excitation, "EXCITATION_")}


def _c_enums(text: str) -> dict[str, dict[str, int]]:
    out = {}
    for body, name in re.findall(r"typedef\s+enum\s*\{([^}]*)\}\s*(\w+)\s*;", text):
        items = re.findall(r"(\w+)\s*=\s*(\d+)", re.sub(r"/\*.*?\*/", "", body, flags=re.S))
        out[name] = {k: int(v) for k, v in items}
    return out


def test_the_mirror_equals_config_h():
    c = _c_enums((fmu_sources() / "ClampPipe" / "config.h").read_text())
    for c_name, (py_enum, prefix) in C_ENUMS.items():
        assert {k.removeprefix(prefix): v for k, v in c[c_name].items()} == {m.name: m.value for m in py_enum}


@pytest.mark.parametrize("version", [2, 3])
def test_the_model_descriptions_publish_the_same_values(version):
    """Whatever type a selector has in the model description (Enumeration, Integer, Int64), its range is the
    mirror's, its description names every value, and any declared enumeration type has the mirror's items."""
    text = (fmu_sources() / "ClampPipe" / f"modelDescription_fmi{version}.xml.in").read_text()
    root = ET.fromstring(re.sub(r"@\w+@", "x", text))
    for name, py_enum in SELECTORS.items():
        var = next(el for el in root.iter() if el.get("name") == name and el.get("valueReference"))
        typed = var if version == 3 else next(iter(var))
        values = sorted(m.value for m in py_enum)
        if typed.get("min") is not None:
            assert (int(typed.get("min")), int(typed.get("max"))) == (values[0], values[-1]), name
        for v in values:
            assert re.search(rf"\b{v}\b", var.get("description")), (name, v, var.get("description"))
        declared = typed.get("declaredType")
        if declared:
            kind = next(el for el in root.iter() if el.get("name") == declared)
            items = {int(i.get("value")) for i in kind.iter("Item")}
            assert items == set(values), (name, declared, items)
