"""The co-simulation examples run and report agreement with the reference (short runs)."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("script, args", [
    ("cosim_fmpy_master.py", ["--t-end", "0.3"]),
    ("cosim_container.py", ["--t-end", "0.3", "--fmi", "3"]),
    ("cosim_reference.py", ["--t-end", "0.3"]),
    ("rollback_master.py", ["--t-end", "0.3", "--fmi", "2"]),
])
def test_example_runs(tmp_path, script, args):
    extra = ["--out", str(tmp_path)] if script == "cosim_container.py" else []
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *args, *extra], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    if script == "cosim_reference.py":
        assert "right-hand sides" in p.stdout and "max |x|" in p.stdout
        return
    # every number on a line that reports an error: within the documented 1 %
    errors = [float(e) for line in p.stdout.splitlines() if "error" in line
              for e in re.findall(r"[0-9.]+e[-+][0-9]+", line.split("error", 1)[1])]
    assert errors and max(errors) < 0.01, p.stdout
