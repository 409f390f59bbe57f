"""The shipped binaries load on glibc 2.17 and later (manylinux2014): no symbol they import may
need a newer GLIBC_x.y version, and the sources stay in every FMU."""
import re
import shutil
import subprocess
import zipfile

import pytest

from classifier.fmu import fmu_path

OLDEST = (2, 17)


def required_glibc(binary: bytes, tmp_path) -> set[tuple[int, ...]]:
    """GLIBC versions the dynamic symbols of an ELF binary require (objdump -T, else readelf -V)."""
    path = tmp_path / "binary.so"
    path.write_bytes(binary)
    tool = shutil.which("objdump") or shutil.which("readelf")
    if tool is None:
        pytest.fail("binutils (objdump or readelf) is needed to check the binaries' symbol versions")
    args = [tool, "-T", str(path)] if tool.endswith("objdump") else [tool, "-V", "-W", str(path)]
    text = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    return {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", text)}


@pytest.mark.parametrize("model", ["ClampPipe", "EngineCasing"])
@pytest.mark.parametrize("version", [2, 3])
def test_binaries_need_no_glibc_newer_than_2_17(model, version, tmp_path):
    with zipfile.ZipFile(fmu_path(version, model=model)) as z:
        names = z.namelist()
        binaries = [n for n in names if n.startswith("binaries/") and n.endswith(".so")]
        assert binaries, names
        for name in binaries:
            versions = required_glibc(z.read(name), tmp_path)
            assert versions, f"{name}: no GLIBC symbol versions found"
            too_new = sorted(v for v in versions if v > OLDEST)
            assert not too_new, f"{name} needs GLIBC {', '.join('.'.join(map(str, v)) for v in too_new)}"
        assert "sources/glibc_compat.h" in names and "sources/model.c" in names
