"""The critical modules under mutation testing, each with its own tests (the only tests run against its
mutants), and the mutants judged equivalent (no test can tell them from the original), with the reason.

Test lists are pytest arguments relative to the checkout; ``classifier/...py`` entries run that module's
docstring examples. Keep each list to the tests of that module: the run's time grows with them.
"""

#: module (path in the checkout) -> its tests
MODULES: dict[str, list[str]] = {
    "classifier/severity.py": ["tests/test_severity.py", "tests/protocol/test_study_threshold.py",
                               "classifier/severity.py"],
    "classifier/features.py": ["tests/features/test_features.py", "tests/features/test_numerics.py",
                               "tests/features/test_feature_pieces.py"],
    "classifier/model/predictive.py": ["tests/model/test_conformal_ranks.py", "tests/model/test_predictive_exact.py",
                                       "tests/model/test_model.py",
                                       "classifier/model/predictive.py"],
    "classifier/model/torque_model.py": ["tests/model/test_model.py", "classifier/model/torque_model.py"],
    "classifier/model/baseline.py": ["tests/model/test_conformal_ranks.py", "tests/baseline/test_model.py"],
    "classifier/protocol.py": ["tests/protocol/test_protocol.py", "tests/protocol/test_domain.py",
                               "tests/protocol/test_domain_tolerances.py"],
    "classifier/model/protocol_domain.py": ["tests/protocol/test_domain.py",
                                            "tests/protocol/test_domain_tolerances.py"],
    "classifier/rig/sweep_law.py": ["tests/rig/test_sweep_rate_robust.py", "classifier/rig/sweep_law.py"],
    "classifier/rig/units.py": ["tests/rig/test_units_table.py", "tests/rig/test_bad_input.py",
                                "classifier/rig/units.py"],
    "classifier/model/persistence.py": ["tests/model/test_persistence.py"],
}

#: the FMU tests run against each C mutant (tests/fmu: closed forms, steady states, the sweep's hold)
C_TESTS: list[str] = ["tests/fmu/test_sweep_hold.py", "tests/fmu/test_steady_state.py",
                      "tests/fmu/test_bad_input.py", "tests/fmu/test_derivatives.py", "tests/fmu/test_accuracy.py"]

#: mutant name -> why it is equivalent (re-check after the module changes: mutmut numbers its mutants per
#: function, so an edit can renumber them)
EQUIVALENT: dict[str, str] = {
    "classifier.severity.x_severity_of__mutmut_17":
        "np.asarray(SEVERITIES, dtype=None): the same names as numpy str_ instead of Python str objects",
    "classifier.severity.x_severity_of__mutmut_19":
        "np.asarray(SEVERITIES) without dtype: as _17",
    **{f"classifier.features.x_zeta_from_peak__mutmut_{i}": "the damping-above-2 branch is dead code: the closed "
       "form's peak at damping 2 is 1.047 < 1.05, so every t that passes the first check exceeds it; moving hi "
       "to 3 or the branch's comparison or its NaN changes nothing" for i in (13, 16, 18, 19, 20)},
    "classifier.features.x_zeta_from_peak__mutmut_14": "t > T(lo) instead of >=: at t = T(1e-5) exactly the "
        "bisection returns 1e-5 to within 1e-12 as well",
    "classifier.features.x_zeta_from_peak__mutmut_10": 'float("NAN") is NaN, as float("nan")',
    "classifier.features.x__crossing__mutmut_19": 'float("NAN") is NaN, as float("nan")',
    "classifier.features.x__bisect__mutmut_4": "hi - lo >= xtol: one more halving below 1e-12",
    "classifier.features.x__bisect__mutmut_11": "f_mid >= 0: differs only when T(mid) equals t exactly",
    "classifier.features.x__bisect__mutmut_14": "f_lo >= 0: f_lo is never exactly 0 (t < T(lo) strictly)",
    "classifier.features.x__sorted_finite__mutmut_12": 'kind="STABLE": numpy reads the sort kind '
        "case-insensitively",
}

#: functions that run only while the module is imported (they build a module constant): mutmut switches its
#: mutants on after the import, so no test can reach them ("no tests"). Their result is tested directly
#: instead (the test named), and their mutants are reported apart, outside the score.
IMPORT_TIME: dict[str, str] = {
    "classifier.model.predictive.x__edges": "builds TORQUE_EDGES_NM; tests/model/test_predictive_exact.py::"
                                            "test_edges_as_stated states the 15 edges",
    "classifier.features.x__per_level": "builds FEATURES (names, units, descriptions); every "
                                   "feature test reads features by these names, units and descriptions are not tested",
}
