"""A user's mistake is exit status 2 with a line naming the value; a bug is exit status 3, also when the bug
is a ValueError raised where a user's mistake could be (``clamp identify``, ``clamp train``: issue 24 item 6)."""
import numpy as np
import pytest

from classifier.cli import main
from tests.feature_data import synthetic_frame, write_parquet


def _one_level_table(path):
    f = np.linspace(110.0, 150.0, 41)
    T = 1.0 / np.abs(1 - (f / 135.0) ** 2 + 0.035j * f / 135.0)
    lines = ["frequency_hz,transmissibility,level_g,direction"] + [f"{a:.3f},{b:.6f},1.0,up" for a, b in zip(f, T)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _run(capsys, argv):
    code = main(argv)
    return code, capsys.readouterr().err.strip().splitlines()


def test_identify_of_one_level_is_the_users_error_naming_the_level(capsys, tmp_path):
    table = _one_level_table(tmp_path / "one_level.csv")
    code, err = _run(capsys, ["identify", str(table), "--no-torque"])
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith("clamp: error:") and "two or more base levels, got [1.0] g" in err[0]


def test_a_valueerror_bug_inside_identification_is_internal(capsys, monkeypatch, tmp_path):
    import classifier.identify as identify

    def bug(*args, **kwargs):
        raise ValueError("operands could not be broadcast together with shapes (3,) (4,)")  # a bug, not input

    monkeypatch.setattr(identify, "identify", bug)
    monkeypatch.setenv("CLAMP_CACHE", str(tmp_path / "cache"))
    table = _one_level_table(tmp_path / "t.csv")
    table.write_text(table.read_text() + "\n".join(  # a second level, so the curves pass the input checks
        line.replace(",1.0,up", ",2.0,up") for line in table.read_text().splitlines()[1:]) + "\n")
    code, err = _run(capsys, ["identify", str(table), "--no-torque"])
    assert code == 3 and len(err) == 1, err
    assert err[0].startswith("clamp: internal error: ValueError: operands could not be broadcast")


def test_train_on_too_few_rows_is_the_users_error_naming_the_count(capsys, tmp_path):
    data = write_parquet(synthetic_frame(12, seed=3), tmp_path / "small.parquet")
    code, err = _run(capsys, ["train", "--data", str(data), "--out", str(tmp_path / "m.clamp-model"), "--quiet"])
    assert code == 2 and len(err) == 1, err
    assert "12 usable rows: training needs at least 30" in err[0]
    assert not (tmp_path / "m.clamp-model").exists()


def test_a_valueerror_bug_inside_training_is_internal(capsys, monkeypatch, synthetic_paths, tmp_path):
    import importlib

    train = importlib.import_module("classifier.model.train")   # the module (classifier.model.train is also
                                                                 # the name of its function)

    def bug(*args, **kwargs):
        raise ValueError("could not convert string to float: 'a1-3'")      # a bug in the package's own code

    monkeypatch.setattr(train, "train", bug)
    monkeypatch.setenv("CLAMP_CACHE", str(tmp_path / "cache"))
    code, err = _run(capsys, ["train", "--data", str(synthetic_paths[0]), "--out", str(tmp_path / "m.clamp-model"),
                              "--quiet"])
    assert code == 3 and len(err) == 1, err
    assert err[0].startswith("clamp: internal error: ValueError: could not convert string to float")
    assert not (tmp_path / "m.clamp-model").exists()


@pytest.mark.parametrize("make", ["missing", "not_parquet"])
def test_a_bad_data_file_is_the_users_error_naming_it(capsys, tmp_path, make):
    data = tmp_path / "d.parquet"
    if make == "not_parquet":
        data.write_text("time_s,base\n0,1\n")
    code, err = _run(capsys, ["train", "--data", str(data), "--out", str(tmp_path / "m.clamp-model"), "--quiet"])
    assert code == 2 and len(err) == 1 and "d.parquet" in err[0], err
