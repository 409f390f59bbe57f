import re
import subprocess
import sys

import pytest

from classifier.paper.report import write_report


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs")
    path = write_report(out)
    return out, path.read_text(encoding="utf-8")


def test_report_files(report):
    out, text = report
    pngs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert {"eq31_cubic_fit.png", "frequency_response_eq34.png", "backbone.png"} <= set(pngs)
    for name in pngs:
        assert (out / "figures" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"figures/{name}" in text


def test_report_reproduces_table2_to_printed_digits(report):
    _, text = report
    # with the implied mass the F0 row must show the paper's 6.378 reproduced within 0.05 %
    row = next(line for line in text.splitlines() if line.startswith("| F0 (N)"))
    diffs = [float(x) for x in re.findall(r"([+-]\d+\.\d+) %", row)]
    assert abs(diffs[1]) < 0.05 and abs(diffs[0]) > 0.1


def test_report_states_fit_ranges_and_inconsistencies(report):
    _, text = report
    # BRIEF: k1 = 7.947e4 at X ~ 3.56e-4 m, b = 1.736e11 at X ~ 3.76e-4 m, well edge x* ~ 3.9e-4 m
    X_k1 = float(re.search(r"(\d\.\d+e-04) \(k1 matched\)", text).group(1))
    X_b = float(re.search(r"(\d\.\d+e-04) \(b matched\)", text).group(1))
    x_star = float(re.search(r"x\* = sqrt\(k1/3b\) = (\d\.\d+e-04)", text).group(1))
    assert X_k1 == pytest.approx(3.56e-4, rel=3e-3) and X_b == pytest.approx(3.76e-4, rel=3e-3)
    assert x_star == pytest.approx(3.9e-4, rel=0.01)
    assert "escapes at t =" in text and "WeakNonlinearityWarning" in text


def test_command_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "classifier.paper.report", "--help"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "--out" in r.stdout
