"""Building a ClampPipe FMU with given compiled-in defaults (classifier.fmu.defaults_build): what CMake is
given, what is refused, and that the package has one CMake runner."""
import ast
import re
from pathlib import Path

import pytest

from classifier.errors import ClampError, InvalidArgumentError
from classifier.fmu import defaults_build
from classifier.fmu.defaults_build import (CONFIG_DEFAULTS, build_with_defaults, build_with_start_values,
                                           overridable_defaults)
from classifier.fmu_enums import Excitation, Spring
from classifier.resources import fmu_sources

ROOT = Path(__file__).resolve().parents[2] / "classifier"


@pytest.fixture
def cmake_calls(monkeypatch):
    """Replace the CMake run: record its definitions and leave an empty FMU file where the build would."""
    calls = []

    def fake(build_dir, fmu_out, definitions=None, quiet=True, what="FMU build"):
        calls.append(dict(definitions or {}))
        Path(fmu_out).mkdir(parents=True, exist_ok=True)
        for v in (2, 3):
            (Path(fmu_out) / f"ClampPipe-fmi{v}.fmu").write_bytes(b"")

    monkeypatch.setattr(defaults_build, "run_cmake", fake)
    return calls


def test_every_default_the_package_sets_is_one_guarded_define_of_config_h():
    config = (fmu_sources() / "ClampPipe" / "config.h").read_text()
    for suffix in CONFIG_DEFAULTS.values():
        assert len(re.findall(rf"#ifndef DEFAULT_{suffix}\b", config)) == 1, suffix
        assert overridable_defaults()[suffix] == 1


def test_start_values_by_variable_name_are_the_cmake_list_by_config_name(cmake_calls, tmp_path):
    path = build_with_start_values({"k": 1.2e5, "F_c": 0.25, "spring": Spring.CUBIC,
                                    "excitation": Excitation.BASE_SWEEP}, 3, tmp_path)
    assert path == (tmp_path / "out" / "ClampPipe-fmi3.fmu").resolve()
    assert cmake_calls == [{"CLAMP_DEFAULTS": "K=120000.0;F_C=0.25;SPRING=SPRING_CUBIC;"
                                              "EXCITATION=EXCITATION_BASE_SWEEP"}]
    # the same build as the config.h names give it
    build_with_defaults({"K": 1.2e5, "F_C": 0.25, "SPRING": "SPRING_CUBIC",
                         "EXCITATION": "EXCITATION_BASE_SWEEP"}, 3, tmp_path)
    assert cmake_calls[0] == cmake_calls[1]


@pytest.mark.parametrize("call, words", [
    (lambda d: build_with_start_values({"stiffness": 1.0}, 2, d), "stiffness not among"),
    (lambda d: build_with_defaults({"NO_SUCH": 1.0}, 2, d), "0 overridable definitions of DEFAULT_NO_SUCH"),
    (lambda d: build_with_defaults({"SPRING": "1; system(x)"}, 2, d), "not a number or an enumeration name"),
    (lambda d: build_with_defaults({"K": 1.0}, 4, d), "fmi_version must be 2 or 3, not 4"),
])
def test_a_bad_default_is_the_users_error_naming_it(cmake_calls, tmp_path, call, words):
    with pytest.raises(InvalidArgumentError, match=re.escape(words)) as exc:
        call(tmp_path)
    assert isinstance(exc.value, ClampError) and isinstance(exc.value, ValueError)
    assert cmake_calls == []                         # refused before any build


def _calls(path: Path, name: str) -> bool:
    return any(isinstance(n, ast.Call) and getattr(n.func, "id", getattr(n.func, "attr", None)) == name
               for n in ast.walk(ast.parse(path.read_text())))


def test_one_cmake_runner_in_the_package():
    """Only classifier/fmu/build.py runs CMake (its run_cmake): every FMU build goes through it."""
    users = sorted(p.relative_to(ROOT).as_posix() for p in ROOT.rglob("*.py") if _calls(p, "cmake_executable"))
    assert users == ["fmu/build.py"]
    assert _calls(ROOT / "fmu" / "defaults_build.py", "run_cmake")
