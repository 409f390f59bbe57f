"""The ``clamp`` command line: a user's mistake is one line on stderr and exit status 2."""
import csv

import pytest

from classifier.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("argv, words", [
    (["simulate", "--set", "m=-1"], "m = -1 is outside its range"),
    (["simulate", "--set", "nosuch=1"], "unknown variable(s): nosuch"),
    (["simulate", "--set", "k=abc"], "'abc' is not a number"),
    (["simulate", "--stop-time", "-1"], "must be positive"),
    (["simulate", "--out", "/nonexistent/dir/x.csv"], "--out /nonexistent/dir/x.csv"),
    (["fmu", "build", "--out", "/proc/no/such"], "--out /proc/no/such"),
    (["generate", "--spec", "/no/such.toml", "--out", "x.parquet"], "/no/such.toml"),
])
def test_user_mistakes_exit_2_with_one_line(capsys, argv, words):
    code, out, err = run(capsys, *argv)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and lines[0].startswith("clamp: error:"), err
    assert words in lines[0]


def test_simulate_writes_the_outputs(capsys, tmp_path):
    out = tmp_path / "run.csv"
    code, _, err = run(capsys, "simulate", "--set", "excitation=3", "--stop-time", "0.05", "--step", "1e-3",
                       "--outputs", "x", "a_abs", "--out", str(out))
    assert code == 0, err
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["time_s", "x", "a_abs"] and len(rows) == 52
    assert not (tmp_path / "run.csv.part").exists()


def test_escape_is_reported_not_crashed(capsys):
    code, out, err = run(capsys, "simulate", "--set", "k=7.947e4", "--set", "b=-1.736e11", "--set", "f_exc=95",
                         "--stop-time", "0.5", "--step", "1e-3")
    assert code == 1 and "escaped the potential well" in err
