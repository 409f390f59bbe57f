"""EngineCasing FMU state: save, run, restore, rerun; serialize and resume in a fresh process; damaged states."""

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from classifier.cosim.casing import casing_acceleration
from classifier.fmu import FmuCallError

from ..state_damage import damaged
from .casing_instance import RUN_UP, Casing, rel_error

def test_save_run_restore_rerun_is_identical(casing):
    version, path = casing
    with Casing(version, path) as c:
        c.start(RUN_UP)
        c.steps(0.0, 300, 1e-3)
        state = c.get_state()
        first = c.steps(0.3, 200, 1e-3)
        c.set_state(state, 0.3)
        again = c.steps(0.3, 200, 1e-3)
        c.free_state(state)
    assert np.array_equal(first, again)
    ref = casing_acceleration(0.3 + 1e-3 * np.arange(1, 201), **RUN_UP)
    assert rel_error(first[:, 0], ref["a_casing"]) <= 1e-10


RESUME = textwrap.dedent("""
    import sys, numpy as np
    sys.path.insert(0, {tests!r})
    from casing_instance import Casing
    version, blob, path, out = int(sys.argv[1]), open(sys.argv[2], 'rb').read(), sys.argv[3], sys.argv[4]
    with Casing(version, path) as c:
        c.start()                       # default parameters: the state must bring RUN_UP's
        c.set_state(c.deserialize_state(blob), 0.3)
        np.save(out, c.steps(0.3, 200, 1e-3))
""")


def test_serialized_state_resumes_in_a_new_process(casing, tmp_path):
    version, path = casing
    with Casing(version, path) as c:
        c.start(RUN_UP)
        c.steps(0.0, 300, 1e-3)
        blob = c.serialize_state(c.get_state())
        expected = c.steps(0.3, 200, 1e-3)
    (tmp_path / "state.bin").write_bytes(blob)
    script = tmp_path / "resume.py"
    script.write_text(RESUME.format(tests=str(Path(__file__).parent)))
    subprocess.run([sys.executable, str(script), str(version), str(tmp_path / "state.bin"), path,
                    str(tmp_path / "out.npy")], check=True, timeout=120)
    assert np.array_equal(np.load(tmp_path / "out.npy"), expected)


@pytest.mark.parametrize("damage, words", [("truncate", "bytes given"), ("flip", "checksum"),
                                           ("version", "format version"), ("magic", "not a serialized")])
def test_damaged_serialized_state_is_rejected(casing, damage, words):
    version, path = casing
    with Casing(version, path) as c:
        c.start()
        blob = damaged(c.serialize_state(c.get_state()), damage, 60)
        with pytest.raises(FmuCallError):
            c.deserialize_state(blob)
        assert words in c.text()
