"""Library errors about the user's input are ``ClampError`` s (exit status 2 from the command line), still
``ValueError`` s where plain ValueErrors were raised before; the plain raises left are internal invariants
(issue 24 item 6)."""
import ast
import math
from pathlib import Path

import numpy as np
import pytest

from classifier.errors import ClampError, InvalidArgumentError, UnusableDataError

ROOT = Path(__file__).resolve().parents[1] / "classifier"


def _posterior(**kw):
    from classifier.physics.torque_posterior import TorquePosterior

    return TorquePosterior(**kw)


def _dataset(path):
    from classifier.model.dataset import load_dataset

    return load_dataset([path])


def _train_tiny(tmp_path):
    from classifier.model.train import train
    from tests.feature_data import synthetic_frame, write_parquet

    return train([write_parquet(synthetic_frame(10, seed=4), tmp_path / "tiny.parquet")], families=["logistic"])


def _not_parquet(tmp_path):
    (tmp_path / "x.parquet").write_text("not parquet")
    return _dataset(tmp_path / "x.parquet")


def _session_interface(tmp_path):
    from classifier.fmu import FmuSession, fmu_path

    return FmuSession(fmu_path(2), interface="Hybrid")


CASES = [   # (call, error class, words naming the value)
    (lambda t: _posterior(prior="flat"), InvalidArgumentError, "prior must be 'log-uniform' or 'uniform', not 'flat'"),
    (lambda t: _posterior(torque_range=(5.0, 1.0)), InvalidArgumentError, "torque_range must be 0 < low < high"),
    (lambda t: __import__("classifier.physics.clamp_law", fromlist=["x"]).clamp_parameters(-2.0),
     InvalidArgumentError, "got -2.0"),
    (lambda t: __import__("classifier.severity", fromlist=["x"]).severity_rank(["wobbly"]), InvalidArgumentError,
     "unknown severity 'wobbly'"),
    (lambda t: __import__("classifier.fmu", fromlist=["x"]).fmu_path(4), InvalidArgumentError,
     "fmi_version must be 2 or 3, not 4"),
    (lambda t: __import__("classifier.rig.units", fromlist=["x"]).to_si_factor("V"), InvalidArgumentError,
     "unit 'V' is not an acceleration unit"),
    (lambda t: __import__("classifier.curves", fromlist=["x"]).TransmissibilityCurve(
        np.array([1.0, 2.0]), np.array([1.0, 2.0]), 1.0, "sideways"), InvalidArgumentError, "not 'sideways'"),
    (lambda t: __import__("classifier.curves", fromlist=["x"]).peak_of(np.array([1.0, 2.0]), np.array([1.0, math.nan])),
     UnusableDataError, "at least three finite points"),
    (lambda t: __import__("classifier.physics.rig_law", fromlist=["x"]).RigLaw.from_dict({"knots_nm": [1, 2]}),
     ClampError, "rig_law.knots_nm must be"),
    (_not_parquet, ClampError, "x.parquet: not a readable Parquet file"),
    (_train_tiny, ClampError, "10 usable rows: training needs at least 30"),
    (_session_interface, InvalidArgumentError, "interface must be one of"),
]


@pytest.mark.parametrize("call, cls, words", CASES, ids=[c[2][:40] for c in CASES])
def test_an_input_error_is_a_clamp_error_and_still_a_value_error(tmp_path, call, cls, words):
    with pytest.raises(cls) as exc:
        call(tmp_path)
    assert isinstance(exc.value, ClampError) and isinstance(exc.value, ValueError)
    assert words in str(exc.value) and "\n" not in str(exc.value)


def test_the_model_errors_name_what_is_wrong():
    from classifier.model.errors import DatasetError, TrainingError

    for cls in (DatasetError, TrainingError, InvalidArgumentError, UnusableDataError):
        assert issubclass(cls, ClampError) and issubclass(cls, ValueError) and cls.__doc__


#: plain ``raise ValueError / RuntimeError`` left outside cli/, by file: internal invariants (a state the
#: package's own code should not reach: a chunk the pool returned out of order, an FMU run of the package's
#: own calibration or study that failed, an array of the wrong shape from the package's own code), and the
#: few listed below with their reasons. May only shrink.
PLAIN_RAISES = {
    "calibration/alt_law.py": 1, "cosim/container.py": 2, "cosim/reference.py": 1, "cosim/studies.py": 3,
    "demo/training.py": 1, "generate/storage.py": 3, "model/predictive.py": 1, "physics/torque_posterior.py": 1,
    "rig/synthesize.py": 1,
    # the random-effects fit's own inputs (its callers pass finite values), the paired spec's text (the shipped
    # pairs.toml has every sigma), scikit-learn's convention for X of the wrong width (check_estimator asks for
    # a ValueError), a study's own candidate names and sizes (a study's command line, not a user's input)
    "campaign/random_effects.py": 1, "campaign/rig_model.py": 1, "model/torque_model.py": 1,
    "studies/protocol_study.py": 2, "studies/protocol_study_data.py": 1,
}


def _plain_raises(path: Path) -> int:
    n = 0
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Raise) and node.exc is not None:
            f = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
            n += isinstance(f, ast.Name) and f.id in ("ValueError", "RuntimeError")
    return n


def test_no_new_plain_value_or_runtime_errors_outside_the_command_line():
    found = {p.relative_to(ROOT).as_posix(): _plain_raises(p) for p in ROOT.rglob("*.py")
             if p.relative_to(ROOT).parts[0] != "cli"}
    more = {f: n for f, n in found.items() if n > PLAIN_RAISES.get(f, 0)}
    assert not more, f"plain ValueError/RuntimeError raises (raise a ClampError subclass for the input): {more}"
