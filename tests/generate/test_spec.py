"""Spec validation: the shipped specs parse; every mistake is one line naming the file and the field."""
import argparse

import numpy as np
import pytest

from classifier.generate.spec import SpecError, load_spec, parse_spec

from .conftest import DEFAULT, SMALL, variant


def test_default_spec_is_the_training_set():
    s = load_spec(DEFAULT)
    assert s.samples == 10_000
    assert s.excitation.levels_g == (1.0, 2.0)
    assert s.protocol.kind == "sweep" and s.protocol.rate_hz_per_s == 1.0 and s.protocol.directions == ("up",)
    assert s.protocol.swept == (110.0, 150.0) and (s.protocol.f_low, s.protocol.f_high) == (111.0, 149.0)
    assert (s.torque.distribution, s.torque.low, s.torque.high) == ("log-uniform", 0.5, 12.0)
    assert s.curve_keys() == ["up_1g", "up_2g"]
    np.testing.assert_allclose(s.grid, np.arange(111.0, 149.05, 0.1), atol=1e-9)


def test_small_spec_is_small():
    s = load_spec(SMALL)
    assert 8 <= s.samples <= 16


@pytest.mark.parametrize("old,new,field", [
    ("samples = 12", "samples = 0", "dataset.samples"),
    ("samples = 12", "samples = 1.5", "dataset.samples"),
    ("seed = 7", "", "dataset.seed"),
    ('distribution = "log-uniform"', 'distribution = "normal"', "torque.distribution"),
    ("max = 12.0", "max = 0.4", "torque.max"),
    ("min = 0.5", "min = -1.0", "torque.min"),
    ("levels_g = [1.0, 2.0]", "levels_g = []", "excitation.levels_g"),
    ("levels_g = [1.0, 2.0]", "levels_g = [1.0, 1.0]", "excitation.levels_g"),
    ("levels_g = [1.0, 2.0]", 'levels_g = [1.0, "2 g"]', "excitation.levels_g"),
    ('direction = "up"', 'direction = "sideways"', "protocol.direction"),
    ('kind = "sweep"', 'kind = "random"', "protocol.kind"),
    ("rate = 2.0", "rate = 0.0", "protocol.rate"),
    ("f_high = 145.0", "f_high = 120.0", "protocol.f_high"),
    ("f_min = 126.0", "f_min = 100.0", "grid.f_min"),
    ("step = 0.2", "step = 0.01", "grid.step"),
    ("transmissibility_rel = 0.005", "transmissibility_rel = -0.1", "noise.transmissibility_rel"),
    ("[noise]", "[noise]\ncolour = 'pink'", "noise.colour"),
    ("[grid]", "[scatter]\nk = 'wide'\n[grid]", "scatter.k"),
    ("[grid]", "[scatter]\nb = 5.0\n[grid]", "scatter.b"),
])
def test_errors_name_file_and_field(tmp_path, old, new, field):
    p = variant(tmp_path, "bad.toml", {old: new})
    with pytest.raises(SpecError) as err:
        load_spec(p)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(f"{p}: {field}:"), msg


def test_missing_table_and_bad_toml(tmp_path):
    with pytest.raises(SpecError, match=r"bad\.toml: not valid TOML"):
        parse_spec("[dataset\nsamples = 3", "bad.toml")
    with pytest.raises(SpecError, match=r"x\.toml: torque: missing table"):
        parse_spec('[dataset]\nsamples = 3\nseed = 1\n[excitation]\n[protocol]\n'
                   '[grid]\nf_min = 111.0\nf_max = 149.0\nstep = 0.1\n', "x.toml")
    with pytest.raises(SpecError, match="cannot read"):
        load_spec(tmp_path / "nope.toml")


def test_clearance_sweep_beyond_the_law_is_refused(tmp_path):
    from classifier.generate.sampling import check_against_law

    text = SMALL.read_text().replace('[torque]\ndistribution = "log-uniform"\nmin = 0.5\nmax = 12.0',
                                     '[clearance]\ndistribution = "uniform"\nmin = 1e-5\nmax = 5e-3')
    text = text.replace("seed = 7", 'seed = 7\nby = "clearance"')
    spec = load_spec(variant(tmp_path, "gap.toml", text=text))
    with pytest.raises(SpecError, match=r"gap\.toml: clearance: clearance 0\.005 m"):
        check_against_law(spec)


def test_command_reports_a_user_error_in_one_line(tmp_path):
    from classifier.errors import ClampError as UserError
    from classifier.cli.generate import add_generate_parser

    parser = argparse.ArgumentParser()
    add_generate_parser(parser.add_subparsers())
    bad = variant(tmp_path, "bad.toml", {"samples = 12": "samples = -3"})
    args = parser.parse_args(["generate", "--spec", str(bad), "--out", str(tmp_path / "x.parquet")])
    with pytest.raises(UserError, match=r"bad\.toml: dataset\.samples: -3 must be >= 1"):
        args.func(args)
    (tmp_path / "afile").write_text("")     # --out's folder is created if missing, but not over a file
    args = parser.parse_args(["generate", "--spec", str(SMALL), "--out", str(tmp_path / "afile" / "x.parquet")])
    with pytest.raises(UserError, match="is a file, not a folder"):
        args.func(args)
    args = parser.parse_args(["generate", "--spec", str(SMALL), "--out", str(tmp_path / "x.parquet"),
                              "--workers", "0"])
    with pytest.raises(UserError, match="--workers 0"):
        args.func(args)
