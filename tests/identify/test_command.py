"""``clamp identify`` end to end on curve-table CSVs, and user mistakes as UserError."""
import argparse
import json

import numpy as np
import pytest

from classifier.errors import ClampError as UserError
from classifier.rig import read_curve_table, write_curve_table
from classifier.cli.identify import add_identify_parser


def run(argv):
    p = argparse.ArgumentParser(prog="clamp")
    add_identify_parser(p.add_subparsers(dest="command", required=True))
    args = p.parse_args(["identify"] + argv)
    return args.func(args)


@pytest.fixture(scope="module")
def tables(linear_curves, tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    return [str(write_curve_table([c], d / f"lin_{c.level_g:g}g.csv")) for c in linear_curves]


def test_round_trip_of_curve_table(linear_curves, tables):
    [c] = read_curve_table(tables[0])
    assert c.level_g == linear_curves[0].level_g and c.direction == "up"
    assert np.allclose(c.frequency, linear_curves[0].frequency, rtol=1e-8, atol=0)   # 8 significant digits
    assert np.allclose(c.transmissibility, linear_curves[0].transmissibility, rtol=1e-7, atol=0)
    assert c.protocol.rate_hz_per_s == linear_curves[0].protocol.rate_hz_per_s


def test_identify_json_fmu_and_plot(tables, tmp_path, capsys):
    out, png = tmp_path / "c.fmu", tmp_path / "fit.png"
    argv = ["--json", "--no-torque", "--method", "hb1", "--out", str(out), "--fmi", "3", "--plot", str(png)]
    assert run(tables + argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["method"] == "hb1" and d["stages"]["fmu"] is None
    assert abs(d["parameters"]["f_n"]["value"] - 135.583) < 0.2
    assert d["fmu_rms_relative"] < 0.03  # the FMU confirmation of the HB1 numbers
    assert out.is_file() and png.stat().st_size > 10_000
    assert d["files"] == tables


@pytest.mark.parametrize("argv, match", [
    (["missing.csv", "other.csv"], "missing.csv"),
    (["--mass", "-1"], "--mass"),
])
def test_user_errors(tables, argv, match):
    if argv[0] == "--mass":
        argv = tables + argv
    with pytest.raises(UserError, match=match):
        run(argv)


def test_one_level_and_bad_table(tables, tmp_path):
    with pytest.raises(UserError, match="two or more"):
        run(tables[:1] + ["--no-torque"])
    bad = tmp_path / "bad.csv"
    bad.write_text("frequency_hz,transmissibility,level_g\n130,abc,1\n")
    with pytest.raises(UserError, match="bad.csv"):
        run([str(bad), tables[0]])
    bad.write_text("frequency_hz,transmissibility\n130,1\n")
    with pytest.raises(UserError, match="bad.csv"):
        run([str(bad), tables[0]])
