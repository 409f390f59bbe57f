"""The README cannot lie: every command it shows is checked against the command line's own parser and the
checkout (tests/readme_commands.py), and the quick ones are run, in the README's order, in a temporary
folder (``--help``, ``clamp simulate``, ``clamp examples``, ``clamp predict`` on files (``--no-physics``),
and the examples of a mistake, which must be refused with status 2). The slow ones (``generate``,
``train``, ``demo``, ``fmu build``, benchmarks) are checked, not run."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from classifier.cli.main import build_parser
from tests.readme_commands import ROOT, Command, commands, problems

README = ROOT / "README.md"
#: sub-commands quick enough to run (seconds each).
QUICK = ("simulate", "examples", "predict")


def _runnable(cmd: Command) -> bool:
    w = cmd.words
    if w[0] != "clamp" or len(w) < 2:
        return False
    if cmd.mistake:
        return True
    placeholders = any(x.isupper() and len(x) > 1 or x in ("N", "...") for x in w)
    if placeholders:
        return False
    return "--help" in w or (w[1] in QUICK and len(w) > 2 and "--baseline" not in w)


def _run(cmd: Command, cwd: Path) -> subprocess.CompletedProcess:
    argv = cmd.words[1:]
    if argv[0] == "predict" and "--help" not in argv:
        argv.append("--no-physics")                # the physics torque is benchmarked, not run here
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "classifier.cli", *argv], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)


def test_every_command_flag_and_path_the_readme_names_exists():
    assert problems(README.read_text(), build_parser()) == []


def test_the_readme_quick_commands_run(tmp_path):
    for name in ("datasets", "docs"):             # the README's relative paths, from a folder of its own
        (tmp_path / name).symlink_to(ROOT / name)
    ran = []
    for cmd in commands(README.read_text()):
        if not _runnable(cmd):
            continue
        r = _run(cmd, tmp_path)
        want = 2 if cmd.mistake else 0
        assert r.returncode == want, f"README line {cmd.line}: `{cmd.text}` -> {r.returncode}: {r.stderr[-800:]}"
        ran.append(cmd.words[1])
    assert {"simulate", "predict"} <= set(ran), ran


STALE = """
### Installing anywhere (a wheel)

    python3 -m venv ~/clamp && ~/clamp/bin/pip install dist/clamp_classifier-*.whl
    ~/clamp/bin/clamp predict sweep_1g.csv sweep_2g.tdms

Run `clamp train --data x.parquet --no-such-flag`, `clamp simulat` (no such command), then
`python benchmarks/bench_startup.py --fast`; the samples are in `classifier/no_such_folder/`.
"""


def test_stale_claims_are_caught():
    found = problems(STALE, build_parser())
    text = "\n".join(found)
    assert "sweep_1g.csv: no such file" in text and "sweep_2g.tdms: no such file" in text
    assert "has no option --no-such-flag" in text
    assert "x.parquet: no such file" in text
    assert "has no sub-command 'simulat'" in text         # not shown as a mistake (no "->" after it)
    assert "bench_startup.py has no option --fast" in text
    assert "classifier/no_such_folder/" in text
    assert len(found) == 7, found


def test_a_shown_mistake_is_not_a_stale_claim():
    text = "A misspelled command is answered with the nearest names (`clamp simulat` -> did you mean simulate?)."
    [cmd] = commands(text)
    assert cmd.mistake and problems(text, build_parser()) == []


def test_outputs_of_earlier_commands_count_as_existing():
    text = ("    clamp examples --out samples\n    clamp predict samples/protocol_1g_up.tdms\n\n"
            "and then `clamp predict other/x.tdms`\n")
    found = problems(text, build_parser())
    assert len(found) == 1 and "other/x.tdms" in found[0], found


def test_optional_parts_have_their_flags_checked():
    good = "    clamp fmu build --out DIR [--casing] [--verbose]\n"
    assert problems(good, build_parser()) == []
    found = problems(good.replace("[--casing]", "[--casings]"), build_parser())
    assert len(found) == 1 and "has no option --casings" in found[0], found


def test_the_demo_summary_shows_the_command_that_gives_its_baseline_answers(tmp_path, monkeypatch):
    """The command the demo's summary (and console) shows for each baseline answer makes the same call the
    demo made: the same baseline and today's files, the same baseline model (the demo's own, not the
    shipped one the bare ``--baseline`` form uses)."""
    from classifier import predict_baseline
    from classifier.demo import recordings, summary
    from classifier.cli.main import main

    model = tmp_path / "demo.clamp-baseline"
    files = {k: [tmp_path / f"{k}_{g}g.csv" for g in (1, 2)] for k in ("installation", "unchanged", "loss")}
    for f in [model, *sum(files.values(), [])]:
        f.write_text("x")
    results = [{"session": k, "true_torque_now_nm": 10.0, "true_preload_loss_nm": 0.0,
                "preload_loss_interval_nm": [0.0, 1.0], "change_exceeds_repeatability": False,
                "preload_loss_nm": 0.5, "severity_set": ["tight"],
                "command": recordings.baseline_command(model, files["installation"], files[k])}
               for k in ("unchanged", "loss")]
    text = "\n".join(summary.baseline_summary(results, {}))
    assert problems(text, build_parser()) == []
    shown = [c for c in commands(text) if "--baseline-model" in c.words]
    assert len(shown) == 2
    calls = []
    monkeypatch.setattr(predict_baseline, "predict_with_baseline",
                        lambda b, c, m, **kw: calls.append((list(map(str, b)), list(map(str, c)), str(m))) or {})
    monkeypatch.setattr("classifier.cli.predict.baseline_text", lambda r: "")
    for cmd, k in zip(shown, ("unchanged", "loss")):
        assert main(cmd.words[1:]) == 0
        assert calls[-1] == (list(map(str, files["installation"])), list(map(str, files[k])), str(model))


def test_a_span_over_a_line_break_and_name_equals_file_are_read():
    text = ("Made by `clamp train --data datasets/generated/d.parquet --extra-test\nalt=nowhere/x.parquet` "
            "and `clamp train --data\ndatasets/generated/d.parquet --no-such`.\n")
    found = problems(text, build_parser())
    assert len(found) == 2, found
    assert found[0].startswith("line 1:") and "nowhere/x.parquet: no such file" in found[0]
    assert found[1].startswith("line 2:") and "has no option --no-such" in found[1]
