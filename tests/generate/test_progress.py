"""Progress of long work as plain lines (issue 25): counts, time so far and left, throttled, and visible
when stderr is a pipe (a log, CI, nohup), where tqdm's bar shows nothing."""
import io
import os
import subprocess
import sys
from pathlib import Path

from classifier.generate.progress import ProgressLines, duration

ROOT = Path(__file__).resolve().parents[2]


def _lines(total, steps, times, **kw):
    out = io.StringIO()
    clock = iter(times).__next__
    p = ProgressLines(total, "w", "samples", stream=out, clock=clock, **kw)
    for n in steps:
        p.update(n)
    p.close()
    return out.getvalue().splitlines()


def test_every_five_percent_with_the_time_left():
    lines = _lines(100, [1] * 100, [0.0] + [float(i) for i in range(1, 101)] + [100.0])
    assert len(lines) == 20                                   # 5, 10, ..., 95 %, then done
    assert lines[0] == "w: 5/100 samples (5 %), 5 s, about 1 min 35 s left"   # 95 left at 1 per s
    assert lines[-1] == "w: 100/100 samples (100 %), 1 min 40 s, done"


def test_a_slow_run_prints_every_30_s_even_below_five_percent():
    lines = _lines(1000, [1, 1, 1], [0.0, 31.0, 40.0, 70.0, 70.0])
    assert lines[0].startswith("w: 1/1,000 samples (0 %), 31 s, about 8 h 36 min left")   # 999 x 31 s
    assert lines[1].startswith("w: 3/1,000 samples (0 %), 1 min 10 s")
    assert len(lines) == 2                                  # close(): nothing new to say


def test_a_resumed_run_rates_only_its_own_work():
    lines = _lines(100, [50], [0.0, 10.0, 10.0], initial=40)
    assert lines == ["w: 90/100 samples (90 %), 10 s, about 2 s left"]     # 10 left at 50 per 10 s


def test_durations_in_words():
    assert [duration(s) for s in (0.4, 59.6, 61, 599, 600, 7260)] == ["0 s", "1 min 00 s", "1 min 01 s",
                                                                      "9 min 59 s", "10 min", "2 h 01 min"]


def test_clamp_generate_prints_progress_lines_into_a_pipe(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-m", "classifier.cli", "generate", "--spec", "small", "--out",
                        str(tmp_path / "s.parquet"), "--workers", "1", "--chunk-size", "3"],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    lines = [x for x in r.stderr.splitlines() if x.startswith("clamp generate small: ")]
    assert [x.split(": ")[1].split(" ")[0] for x in lines] == ["3/12", "6/12", "9/12", "12/12"], r.stderr
    assert all("left" in x for x in lines[:-1]) and lines[-1].endswith("done")
    assert "\r" not in r.stderr                               # no bar drawn into the pipe
