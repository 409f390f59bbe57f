"""The FMU's state functions given handles and bytes they did not make: Error and a message, never a crash
(issue 26). Each FMU runs in a subprocess (tests/hostile/fmu_state_probe.py), so a crash fails the test."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ERROR = 3
REFUSED = ("set_address_of_a_handle_variable", "set_random_pointer", "set_state_of_another_instance",
           "set_state_of_the_other_fmi_version", "set_state_of_another_fmu", "set_freed_state",
           "deserialize_what_a_foreign_handle_serialized", "deserialize_random_bytes", "deserialize_truncated",
           "deserialize_empty", "deserialize_another_fmus_state",
           "deserialize_nan_field_crc_recomputed", "deserialize_into_a_foreign_handle", "serialize_foreign_handle",
           "free_foreign_pointer")


@pytest.fixture(scope="module", autouse=True)
def built():
    from classifier.fmu import fmu_path
    for model in ("ClampPipe", "EngineCasing"):
        for version in (2, 3):
            fmu_path(version, model)            # built once here, not inside the probes' timeouts


@pytest.mark.parametrize("model", ["ClampPipe", "EngineCasing"])
@pytest.mark.parametrize("version", [2, 3])
def test_foreign_handles_and_bytes_are_refused_without_a_crash(model, version):
    run = subprocess.run([sys.executable, "-m", "tests.hostile.fmu_state_probe", model, str(version)], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, f"the probe died (status {run.returncode}): {run.stderr[-3000:]}"
    got = json.loads(run.stdout.strip().splitlines()[-1])
    wrong = {k: got[k] for k in REFUSED if got[k] != ERROR}
    assert not wrong, f"not refused with Error: {wrong}"
    # the other FMI version's serialized bytes are this model's state (same token, same layout, every field
    # checked): read as a correct answer; its handles, a pointer into another binary, are refused above
    assert got["deserialize_other_fmi_version"] == 0
    assert got["holder_untouched"], "deserialize wrote into memory the FMU did not allocate"
    assert got["own_state_still_restores"] == 0 and got["still_steps"] and got["own_bytes_round_trip"], got
