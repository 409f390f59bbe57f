"""FMU state: save, run, restore, rerun; serialize and resume in a fresh process."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from classifier.fmu import ClampPipe

from .state_damage import KINDS, damaged

SWEEP = dict(spring=1, k=1.129e5, c=9.996, b=-1e10, excitation=4, amp_g=2.0, f_start=120.0, f_stop=140.0)
OUT = ["x", "v", "a_abs", "transmissibility"]


def start(fmu, params):
    """Initialize the ClampPipe's instance at 0 s with ``params``; returns its fmpy object."""
    fmu.session.initialize(params, start_time=0.0)
    return fmu.slave


def steps(fmu, t0, n, h):
    out = []
    for i in range(n):
        fmu.slave.doStep(t0 + i * h, h)
        out.append(fmu.get(OUT))
    return np.array(out)


def test_save_run_restore_rerun_is_identical(any_fmu):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        s = start(fmu, SWEEP)
        steps(fmu, 0.0, 500, 1e-3)
        state = s.getFMUState() if version == 3 else s.getFMUstate()
        first = steps(fmu, 0.5, 300, 1e-3)
        (s.setFMUState if version == 3 else s.setFMUstate)(state)
        again = steps(fmu, 0.5, 300, 1e-3)
        (s.freeFMUState if version == 3 else s.freeFMUstate)(state)
    assert np.array_equal(first, again)
    assert np.max(np.abs(first[:, 0])) > 1e-5   # the pipe really moves


RESUME = textwrap.dedent("""
    import sys, numpy as np
    from classifier.fmu import ClampPipe
    sys.path.insert(0, {root!r})
    from tests.fmu.test_state import start, steps, SWEEP
    version = int(sys.argv[1]); blob = open(sys.argv[2], 'rb').read()
    with ClampPipe(version, sys.argv[3]) as fmu:
        s = start(fmu, SWEEP)
        if version == 2:
            st = s.deSerializeFMUstate(blob); s.setFMUstate(st)
        else:
            st = s.deserializeFMUState(blob); s.setFMUState(st)
        np.save(sys.argv[4], steps(fmu, 0.5, 300, 1e-3))
""")


def test_serialized_state_resumes_in_a_new_process(any_fmu, tmp_path):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        s = start(fmu, SWEEP)
        steps(fmu, 0.0, 500, 1e-3)
        state = s.getFMUstate() if version == 2 else s.getFMUState()
        blob = bytes(s.serializeFMUstate(state) if version == 2 else s.serializeFMUState(state))
        expected = steps(fmu, 0.5, 300, 1e-3)
    (tmp_path / "state.bin").write_bytes(blob)
    script = tmp_path / "resume.py"
    script.write_text(RESUME.format(root=str(__import__("pathlib").Path(__file__).parents[2])))
    subprocess.run([sys.executable, str(script), str(version), str(tmp_path / "state.bin"), path,
                    str(tmp_path / "out.npy")], check=True, timeout=120)
    assert np.array_equal(np.load(tmp_path / "out.npy"), expected)


@pytest.mark.parametrize("damage", KINDS)
def test_damaged_serialized_state_is_rejected(any_fmu, damage):
    version, path = any_fmu
    with ClampPipe(version, path) as fmu:
        s = start(fmu, SWEEP)
        state = s.getFMUstate() if version == 2 else s.getFMUState()
        blob = damaged(s.serializeFMUstate(state) if version == 2 else s.serializeFMUState(state), damage, 100)
        with pytest.raises(FMICallException):
            if version == 2:
                s.deSerializeFMUstate(blob)
            else:
                s.deserializeFMUState(blob)
    text = " ".join(m for _, _, m in fmu.messages)
    assert {"truncate": "bytes given", "flip": "checksum", "version": "format version",
            "magic": "not a serialized"}[damage] in text
