"""``clamp simulate`` (its help, its CSV) and ``clamp fmu build`` (what it leaves in --out)."""
import csv
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from classifier.cli import main
from classifier.fmu import ClampPipe


def test_simulate_help_lists_every_settable_variable_and_output_of_the_built_fmu(capsys, fmu2):
    import pytest

    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = capsys.readouterr().out
    settable, recordable = text.split("settable with --set")[1].split("recordable with --outputs")
    md = read_model_description(fmu2)          # the built FMU, read by fmpy: not the template the help reads
    for v in md.modelVariables:
        if v.causality in ("parameter", "input"):
            row = next((line for line in settable.splitlines() if line.startswith(f"  {v.name} ")), None)
            assert row is not None, v.name
            assert (v.unit or "-") in row.split()[1], (v.name, row)
        elif v.causality in ("output", "calculatedParameter"):
            assert any(line.startswith(f"  {v.name} ") for line in recordable.splitlines()), v.name


def test_simulate_csv_has_ten_significant_digits_of_the_fmus_values(capsys, tmp_path):
    out = tmp_path / "run.csv"
    params = {"excitation": 3, "f_exc": 136.0}
    assert main(["simulate", "--set", "excitation=3", "--set", "f_exc=136", "--stop-time", "0.02", "--step", "1e-3",
                 "--outputs", "x", "a_abs", "--out", str(out)]) == 0
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["time_s", "x", "a_abs"]
    table = np.array(rows[1:], float)
    with ClampPipe(2) as fmu:
        ref = fmu.run(params, stop_time=0.02, output_interval=1e-3, outputs=["x", "a_abs"])
    np.testing.assert_allclose(table[:, 1], ref.values["x"], rtol=1e-9, atol=1e-300)
    np.testing.assert_allclose(table[:, 2], ref.values["a_abs"], rtol=1e-9, atol=1e-300)
    for field in (f for r in rows[1:] for f in r):
        mantissa = field.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
        assert len(mantissa) <= 10, field


def test_fmu_build_leaves_only_the_two_clamppipe_fmus(capsys, tmp_path):
    out = tmp_path / "new" / "fmus"
    assert main(["fmu", "build", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["ClampPipe-fmi2.fmu", "ClampPipe-fmi3.fmu"]
    for v in (2, 3):
        md = read_model_description(str(out / f"ClampPipe-fmi{v}.fmu"))
        assert md.modelName == "ClampPipe" and md.fmiVersion.startswith(str(v))


def test_fmu_build_casing_asks_for_the_engine_casing_too(capsys, monkeypatch, tmp_path):
    import classifier.fmu.build as build

    asked = {}

    def fake(out, quiet=True, models=build.MODELS):
        asked["models"] = models
        return {v: Path(out) / f"ClampPipe-fmi{v}.fmu" for v in (2, 3)}

    monkeypatch.setattr(build, "build_fmus", fake)
    assert main(["fmu", "build", "--out", str(tmp_path), "--casing"]) == 0
    assert set(asked["models"]) == {"ClampPipe", "EngineCasing"}
    assert "EngineCasing-fmi3.fmu" in capsys.readouterr().out
