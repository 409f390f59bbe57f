"""A single-session spec's [session] table: each sample is its assembly moved by one session's drift."""
import math

import numpy as np
import pytest

from classifier.generate.sampling import draw_assembly
from classifier.generate.simulate import session_of
from classifier.generate.spec import SpecError, load_spec

from .conftest import SMALL, variant

SESSION = "[session]\ndamping_sigma = 0.04\nfriction_sigma = 0.06\ncubic_sigma = 0.03\ngain_sigma = 0.01\n"


def test_without_the_table_the_session_is_the_assembly():
    spec = load_spec(SMALL)
    a, _ = draw_assembly(spec, 3)
    assert spec.session is None and session_of(spec, 3, a) == (a, 1.0)


def test_the_drift_is_lognormal_with_the_stated_sigmas(tmp_path):
    spec = load_spec(variant(tmp_path, "s.toml", {"[excitation]": SESSION + "[excitation]"}))
    assert spec.session == {"gain_sigma": 0.01, "stiffness_sigma": 0.0, "damping_sigma": 0.04,
                            "cubic_sigma": 0.03, "friction_sigma": 0.06}
    logs = {"c": [], "b": [], "F_c": [], "k": [], "gain": []}
    for i in range(3000):
        a, _ = draw_assembly(spec, i)
        s, gain = session_of(spec, i, a)
        for name in ("c", "b", "F_c", "k"):
            if getattr(a, name) != 0:
                logs[name].append(math.log(getattr(s, name) / getattr(a, name)))
        logs["gain"].append(math.log(gain))
        assert (s.torque, s.m, s.clearance) == (a.torque, a.m, a.clearance)
    # the sample sd of 3000 normals lies within 4 % of sigma (3.5 standard errors)
    for name, sigma in (("c", 0.04), ("b", 0.03), ("F_c", 0.06), ("gain", 0.01)):
        assert np.std(logs[name]) == pytest.approx(sigma, rel=0.045), name
    assert np.max(np.abs(logs["k"])) == 0.0
    # the session's factors do not depend on the assembly's draws: the same index, the same factors
    a0, _ = draw_assembly(spec, 7)
    assert session_of(spec, 7, a0) == session_of(spec, 7, a0)


def test_refused_beside_pairs_and_out_of_range(tmp_path):
    pairs = variant(tmp_path, "p.toml", {"min = 0.5\n": "min = 8.0\n",
                                                  "[excitation]": "[pairs]\n\n" + SESSION + "[excitation]"})
    with pytest.raises(SpecError, match="session: a paired spec"):
        load_spec(pairs)
    wide = variant(tmp_path, "w.toml", {"[excitation]": "[session]\nfriction_sigma = 0.7\n[excitation]"})
    with pytest.raises(SpecError, match="friction_sigma"):
        load_spec(wide)
