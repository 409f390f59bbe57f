"""Exit statuses of ``clamp`` (classifier.cli.errors): user errors in one line, internal failures logged."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

from classifier.cli import main
from classifier.errors import ClampError

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "datasets" / "rig_samples"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_an_internal_failure_is_one_line_and_a_log_with_the_traceback(capsys, monkeypatch, tmp_path):
    import classifier.cli.paper as paper

    def broken(args):
        return {}["no such key"]          # a bug, not a user's mistake

    monkeypatch.setattr(paper, "run", broken)
    monkeypatch.setenv("CLAMP_CACHE", str(tmp_path / "cache"))
    code, out, err = run(capsys, "paper", "--out", str(tmp_path))
    lines = err.strip().splitlines()
    assert code == 3 and len(lines) == 1, err
    assert lines[0].startswith("clamp: internal error: KeyError") and "Traceback" not in err
    log = Path(lines[0].split("full log: ")[1].split(";")[0])
    assert log.parent == tmp_path / "cache" / "logs"
    text = log.read_text()
    assert "Traceback (most recent call last)" in text and "broken" in text and "command: clamp paper" in text


def test_a_library_error_about_the_input_is_exit_2_in_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.clamp-model"
    bad.write_bytes(b"this is not a zip archive")
    code, out, err = run(capsys, "predict", str(SAMPLES / "curves.csv"), "--model", str(bad), "--no-physics")
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("clamp: error:") and "bad.clamp-model" in lines[0] and "not a clamp model file" in lines[0]


def test_a_long_message_keeps_its_first_line_and_logs_the_rest(capsys, monkeypatch, tmp_path):
    import classifier.fmu.build as build

    def fails(*a, **k):
        raise build.FmuBuildError("FMU build failed: cmake --build ...\nmodel.c:12: error: expected ';'")

    monkeypatch.setattr(build, "build_fmus", fails)
    monkeypatch.setenv("CLAMP_CACHE", str(tmp_path / "cache"))
    code, out, err = run(capsys, "fmu", "build", "--out", str(tmp_path / "fmus"))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and lines[0].startswith("clamp: error: FMU build failed"), err
    log = Path(lines[0].split("(details: ")[1].rstrip(")"))
    assert "expected ';'" in log.read_text()


def test_the_library_errors_share_one_base_class():
    from classifier.fmu.build import FmuBuildError
    from classifier.generate.run import GenerateError
    from classifier.generate.spec import SpecError
    from classifier.model.persistence import ModelFileError
    from classifier.rig.errors import RigDataError

    for cls in (FmuBuildError, GenerateError, SpecError, ModelFileError, RigDataError):
        assert issubclass(cls, ClampError), cls
    assert issubclass(SpecError, ValueError) and issubclass(RigDataError, ValueError)   # as before


def test_generate_raises_its_own_error_not_a_cli_one(tmp_path):
    from classifier.cli.errors import UserError
    from classifier.generate.run import GenerateError, generate

    with pytest.raises(GenerateError, match="--workers 0") as exc:
        generate(ROOT / "datasets" / "specs" / "small.toml", tmp_path / "x.parquet", workers=0)
    assert not isinstance(exc.value, UserError)


def test_nothing_in_the_library_imports_the_command_line():
    offenders = []
    for path in (ROOT / "classifier").rglob("*.py"):
        rel = path.relative_to(ROOT / "classifier")
        if rel.parts[0] in ("cli", "_bundled"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = "." * node.level + (node.module or "")
                names = [a.name for a in node.names]
                if "classifier.cli" in mod or mod.lstrip(".").startswith("cli") or (mod.strip(".") == "" and "cli" in names):
                    offenders.append(f"{rel}: from {mod} import {', '.join(names)}")
            elif isinstance(node, ast.Import):
                offenders += [f"{rel}: import {a.name}" for a in node.names if a.name.startswith("classifier.cli")]
    assert offenders == []


def test_the_parser_imports_no_heavy_module():
    code = ("import sys; from classifier.cli import build_parser; build_parser().format_help(); "
            "heavy = [m for m in ('numpy', 'scipy', 'sklearn', 'pandas', 'pyarrow', 'fmpy', 'matplotlib', 'skops') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("argv, words", [
    (["simulat"], "did you mean simulate?"),
    (["simulate", "--fmi", "4"], "invalid choice"),
])
def test_argparse_mistakes_exit_2_with_a_suggestion(capsys, argv, words):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and words in err and "Traceback" not in err


def test_an_unknown_flag_shows_the_subcommands_usage_and_the_nearest_flag(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["predict", "a.csv", "--modle", "m.clamp-model"])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert err.startswith("usage: clamp predict") and "unrecognized arguments: --modle" in err
    assert "did you mean --model" in err


def test_a_misspelled_variable_gets_the_nearest_names(capsys):
    code, out, err = run(capsys, "simulate", "--set", "torqe=1", "--outputs", "transmisibility")
    assert code == 2 and "unknown variable(s): torqe, transmisibility" in err
    assert "did you mean torque?" in err and "did you mean transmissibility?" in err


def test_a_misspelled_family_gets_the_nearest_name(capsys, tmp_path):
    data = tmp_path / "d.parquet"
    data.write_bytes(b"")
    code, out, err = run(capsys, "train", "--data", str(data), "--out", str(tmp_path / "m.clamp-model"),
                         "--families", "logistc")
    assert code == 2 and "unknown family logistc; did you mean logistic?" in err


def test_every_exit_status_is_documented_in_the_readme():
    from classifier.cli import errors

    readme = (ROOT / "README.md").read_text()
    section = readme.split("### Exit status", 1)[1].split("\n## ", 1)[0]
    for status in (errors.OK, errors.FLAGGED, errors.BAD_INPUT, errors.INTERNAL, errors.INTERRUPTED):
        assert f"| {status} |" in section, status


def test_a_folder_that_cannot_be_written_is_a_user_error(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    code, out, err = run(capsys, "paper", "--out", str(blocker / "docs"))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and str(blocker) in lines[0] and "Traceback" not in err, err


@pytest.mark.parametrize("module", ["classifier.errors", "classifier.resources", "classifier.cli.parser",
                                    "classifier.cli.train"])
def test_docstring_examples(module):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0
