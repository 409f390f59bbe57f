"""Issue 22 items 11-12 (and issue 25's file given twice): the command line's errors in its own words."""
from pathlib import Path

import pytest

from classifier.cli import main

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "rig_samples"


def one_line(capsys, *argv):
    code = main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    return err[0]


def test_a_readme_given_as_a_recording_is_not_a_recording(capsys):
    line = one_line(capsys, "predict", str(SAMPLES / "README.md"), "--no-physics")
    assert "README.md: not a recording or curve table" in line and "Expected" not in line and "fields" not in line


def test_a_flag_that_contradicts_the_files_unit_is_refused_with_both_named(capsys):
    line = one_line(capsys, "predict", str(SAMPLES / "sweep_1g_up.csv"), str(SAMPLES / "sweep_2g_up.tdms"),
                    "--units", "m/s2", "--no-physics")
    assert "sweep_1g_up.csv" in line and "'g'" in line and "'m/s2'" in line and "--build-model" not in line


def test_a_missing_unit_asks_for_the_command_line_flag(tmp_path, capsys):
    rows = [ln for ln in (SAMPLES / "sweep_1g_up.csv").read_text().splitlines() if not ln.startswith("#")]
    rows[0] = "time_s,base,response"
    f = tmp_path / "nounits.csv"
    f.write_text("# sample_rate_hz: 5000\n" + "\n".join(rows[:4000]) + "\n")
    line = one_line(capsys, "predict", str(f), "--no-physics")
    assert "--units g" in line and "units='g' or" not in line


def test_a_misspelled_file_gets_the_nearest_name(capsys):
    line = one_line(capsys, "predict", str(SAMPLES / "sweep_1g_up.csv"), str(SAMPLES / "sweep_2g_up.tdm"))
    assert "no such file; did you mean" in line and "sweep_2g_up.tdms?" in line


def test_forgetting_the_double_dash_in_baseline_mode_is_explained(capsys):
    a, b = str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")
    with pytest.raises(SystemExit) as exc:
        main(["predict", "--baseline", a, b, a, b])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "put -- between the baseline files and today's" in err


def test_levels_are_words_not_tuples(capsys):
    a, b = str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")
    line = one_line(capsys, "predict", "--baseline", a, b, "--", a)
    assert "(1.0,)" not in line and "level 1 g" in line and "levels 1 and 2 g" in line


def test_the_same_file_twice_is_refused(capsys):
    a = SAMPLES / "protocol_1g_up.tdms"
    line = one_line(capsys, "predict", str(a), str(a.parent / "." / a.name), "--no-physics")
    assert "given twice" in line
    line = one_line(capsys, "predict", "--baseline", str(a), str(a), "--", str(a), str(SAMPLES / "protocol_2g_up.tdms"))
    assert "given twice in the baseline session" in line


def test_identify_says_why_its_fit_stopped_in_words():
    from classifier.identify.identification import fit_hb1, refine_fmu
    from classifier.rig.dispatch import load_curves

    curves = [c for p in ("protocol_1g_up.tdms", "protocol_2g_up.tdms") for c in load_curves(SAMPLES / p)]
    stage = refine_fmu(curves, fit_hb1(curves), max_iterations=1)
    assert "termination condition" not in stage.message and "`" not in stage.message
    assert "steps" in stage.message and "standard errors still to go" in stage.message
