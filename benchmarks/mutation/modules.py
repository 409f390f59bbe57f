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
                               "tests/features/test_feature_pieces.py", "tests/features/test_feature_refusals.py"],
    "classifier/model/predictive.py": ["tests/model/test_conformal_ranks.py", "tests/model/test_predictive_exact.py",
                                       *(f"tests/model/test_model.py::{t}" for t in (
                                           "test_torque_distribution_closed_forms",
                                           "test_sets_never_contradict_the_interval",
                                           "test_conformal_levels_cover_fresh_assemblies",
                                           "test_torque_model_on_a_constant_bin_and_unseen_bins",
                                           "test_predict_picks_the_reduced_set_and_flags_ood")),
                                       "classifier/model/predictive.py"],
    "classifier/model/torque_model.py": ["tests/model/test_torque_model_exact.py",
                                         "tests/model/test_persistence_numpy.py::test_numpy_estimator_agrees_with_scikit_learn",
                                         "tests/model/test_persistence_numpy.py::test_binary_logistic_and_constant_bins",
                                         "tests/model/test_model.py::test_torque_model_on_a_constant_bin_and_unseen_bins",
                                         "classifier/model/torque_model.py"],
    "classifier/model/baseline.py": ["tests/model/test_conformal_ranks.py", "tests/baseline/test_model_exact.py"],
    "classifier/protocol.py": ["tests/protocol/test_protocol.py", "tests/protocol/test_protocol_from_curves.py",
                               "tests/protocol/test_domain.py", "tests/protocol/test_domain_tolerances.py",
                               "tests/protocol/test_domain_messages.py", "tests/protocol/test_protocol_exact.py"],
    "classifier/model/protocol_domain.py": ["tests/protocol/test_domain.py", "tests/protocol/test_domain_messages.py",
                                            "tests/protocol/test_domain_tolerances.py",
                                            "tests/protocol/test_domain_exact.py"],
    "classifier/rig/sweep_law.py": ["tests/rig/test_sweep_rate_robust.py", "tests/rig/test_sweep_law_exact.py",
                                    "classifier/rig/sweep_law.py"],
    "classifier/rig/units.py": ["tests/rig/test_units_table.py", "tests/rig/test_bad_input.py",
                                "classifier/rig/units.py"],
    "classifier/model/persistence.py": ["tests/model/test_persistence.py", "tests/model/test_persistence_refusals.py"],
    "classifier/model/file_validation.py": ["tests/model/test_file_validation.py",
                                            "tests/hostile/test_model_validation.py",
                                            "classifier/model/file_validation.py"],
}

#: the FMU tests run against each C mutant (tests/fmu: closed forms, steady states, the sweep's hold, a pipe at
#: rest on a clearance kink, the step-size control against scipy's DOP853)
C_TESTS: list[str] = ["tests/fmu/test_sweep_hold.py", "tests/fmu/test_steady_state.py",
                      "tests/fmu/test_bad_input.py", "tests/fmu/test_derivatives.py", "tests/fmu/test_accuracy.py",
                      "tests/fmu/test_kink_at_rest.py", "tests/fmu/test_step_control.py"]

#: mutant name -> why it is equivalent (re-check after the module changes: mutmut numbers its mutants per
#: function, so an edit can renumber them)
EQUIVALENT: dict[str, str] = {
    "classifier.severity.x_severity_of__mutmut_2":
        "np.asarray(SEVERITIES, dtype=None): the same names as numpy str_ instead of Python str objects",
    "classifier.severity.x_severity_of__mutmut_4":
        "np.asarray(SEVERITIES) without dtype: as _2",
    "classifier.model.torque_model.x_distribution_families__mutmut_11":
        "LogisticRegression without C=1.0: 1.0 is scikit-learn's default",
    "classifier.model.torque_model.xǁTorqueBinClassifierǁfit__mutmut_12":
        ".astype(None): numpy reads dtype None as float64, the same as float",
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

EQUIVALENT["C16 integrator.c (comparison): a zero gap's kinks"] = (
    "with gap 0 the clearance spring is k x on both sides of its one kink at x = 0: the kink's events change "
    "modes whose forces are equal, so the motion is the same (only more events)")

_P = "classifier.model.predictive."
_NUMERIC = ("dtype=float dropped: the same for the documented (numeric) inputs, numpy's arithmetic downstream "
            "turns ints and bools into floats")
EQUIVALENT.update({
    **{_P + k: _NUMERIC for k in (
        "x_torque_bin__mutmut_3",
        "x_torque_bin__mutmut_5",
        "xǁTorqueDistributionǁ__init____mutmut_4",
        "xǁTorqueDistributionǁ__init____mutmut_6",
        "xǁTorqueDistributionǁcdf__mutmut_7",
        "xǁTorqueDistributionǁcdf__mutmut_9",
        "xǁTorqueDistributionǁquantile__mutmut_13",
        "xǁTorqueDistributionǁquantile__mutmut_15",
        "xǁTorqueDistributionǁinterval__mutmut_9",
        "xǁTorqueDistributionǁinterval__mutmut_11",
        "xǁTorqueDistributionǁclass_sets__mutmut_4",
        "xǁTorqueDistributionǁclass_sets__mutmut_6",
        "xǁTorqueDistributionǁcrps_log__mutmut_7",
        "xǁPredictiveCalibrationǁfit__mutmut_3",
        "xǁPredictiveCalibrationǁfit__mutmut_5",
        "xǁPredictiveCalibrationǁsets__mutmut_3",
        "xǁPredictiveCalibrationǁsets__mutmut_5",
    )},
    _P + "xǁTorqueDistributionǁ__init____mutmut_41": "_cum[:, -1] = 2: no reader looks past the 14th edge's value "
        "(cdf stops at bin 13, quantile's search finds the same bin, class_scores clips 1 - 2 F at 0)",
    _P + "xǁTorqueDistributionǁcdf__mutmut_17": "the torque is clipped into the range first: the bin index is >= 0",
    _P + "xǁTorqueDistributionǁcdf__mutmut_28": "side='left' at an edge: the bin below with fraction 1, the same CDF",
    _P + "xǁTorqueDistributionǁquantile__mutmut_3": "u below 0 unclipped: the fraction's clip at 0 gives the same edge",
    _P + "xǁTorqueDistributionǁquantile__mutmut_4": "u above 1 unclipped: the fraction's clip at 1 gives 12 N m",
    _P + "xǁTorqueDistributionǁquantile__mutmut_17": "clip at 2 instead of 1: as _4",
    _P + "xǁTorqueDistributionǁquantile__mutmut_26": "upper clip of the bin dropped: the search returns at most 14",
    _P + "xǁTorqueDistributionǁquantile__mutmut_41": "upper clip 16 instead of 13: as _26",
    _P + "xǁTorqueDistributionǁquantile__mutmut_36": "side='left' removed: it is searchsorted's default",
    _P + "xǁTorqueDistributionǁquantile__mutmut_44": "the empty-bin loop stops at the first bin with mass, which "
        "lies at or after j (the rows sum to 1): a wider bound is never reached",
    _P + "xǁTorqueDistributionǁquantile__mutmut_45": "as _44",
    **{_P + f"xǁTorqueDistributionǁquantile__mutmut_{i}": "after the empty-bin loop p[j] > 0: the p <= 0 branch "
       "of the fraction is dead" for i in (53, 55, 56)},
    **{_P + f"xǁTorqueDistributionǁquantile__mutmut_{i}": "the fraction lies in [0, 1] for u in [0, 1] (up to "
       "rounding): its clip only guards" for i in (65, 66, 71)},
    _P + "xǁTorqueDistributionǁinterval__mutmut_4": "level above 1 unclipped: quantile clips its u into [0, 1]",
    _P + "xǁTorqueDistributionǁinterval__mutmut_13": "as _4",
    "classifier.rig.units.x_normalise_unit__mutmut_43": '"µ" to "U" and then lower-cased: "u" either way',
    _P + "xǁTorqueDistributionǁclass_sets__mutmut_1": "< instead of <= beside the 1e-12 tolerance: differs only for "
        "a score exactly 1e-12 above the level",
})

#: functions that run only while the module is imported (they build a module constant): mutmut switches its
#: mutants on after the import, so no test can reach them ("no tests"). Their result is tested directly
#: instead (the test named), and their mutants are reported apart, outside the score.
IMPORT_TIME: dict[str, str] = {
    "classifier.model.predictive.x__edges": "builds TORQUE_EDGES_NM; tests/model/test_predictive_exact.py::"
                                            "test_edges_as_stated states the 15 edges",
    "classifier.features.x__per_level": "builds FEATURES (names, units, descriptions); every "
                                   "feature test reads features by these names, units and descriptions are not tested",
}

_S = "classifier.model.persistence."
EQUIVALENT.update({
    _S + "x__read_numpy_part__mutmut_11": 'the arrays\' part name dropped: check_numpy_part\'s default is the same '
        '"predict.npz"',
    _S + "x__untrusted_names__mutmut_12": 'getattr(exc, "args", None): every exception has args, the default is '
        "never used",
    _S + "x__untrusted_names__mutmut_15": "getattr(exc, \"args\") without default: as _12",
    **{_S + f"x_save_model__mutmut_{i}": "the temporary file's name: any name beside the target behaves the same "
       "(renamed into place, or removed on failure)" for i in (63, 64)},
    **{_S + f"x_save_model__mutmut_{i}": "the manifest's layout in the file (indentation, key order): the same "
       "JSON to every reader" for i in (78, 79, 81, 82, 83, 84)},
})

_V = "classifier.model.file_validation."
EQUIVALENT.update({
    **{_V + f"x_check_set_models__mutmut_{i}": 'entry.get("estimator") misread as None: the input-width check then '
       "runs on sets with a numpy path too, where it repeats what their arrays' shapes checked (a pipeline's "
       "n_features_in_ is its scaler's, whose mean has the set's length)" for i in (39, 40, 41)},
    _V + "x_check_set_models__mutmut_54": 'getattr(s.distribution, "estimator_") without default: a distribution '
        "without estimator_ failed export_set already (not a fitted feature set)",
})

_B = "classifier.model.baseline."
EQUIVALENT.update({
    **{_B + f"x_conformal_quantile__mutmut_{i}": "dtype=float dropped: numeric scores sort the same and the result "
       "is float()" for i in (4, 6)},
    _B + "x_conformal_quantile__mutmut_19": 'float("INF") is inf, as float("inf")',
    _B + "x__change_classifier__mutmut_6": "max_iter=100 dropped: 100 is scikit-learn's default",
    _B + "x__change_classifier__mutmut_7": "learning_rate=0.1 dropped: 0.1 is scikit-learn's default",
    _B + "x__quantile_regressor__mutmut_10": "max_iter=100 dropped: 100 is scikit-learn's default",
    **{_B + f"xǁBaselineModelǁfit__mutmut_{i}": "the thread limit of the fit: the same results with more threads"
       for i in (1, 2, 7)},
    _B + "xǁBaselineModelǁfit__mutmut_13": "the default log returns 0 instead of None: its value is never used",
    **{_B + f"xǁBaselineModelǁ_fit__mutmut_{i}": "to_numpy(None) instead of float: the paired file's columns are "
       "numeric, the arithmetic after it is the same" for i in (31, 35, 40, 96)},
    _B + "xǁBaselineModelǁ_fit__mutmut_60": "GroupKFold.split ignores y: the same folds without it",
    **{_B + f"xǁBaselineModelǁanswer_matrix__mutmut_{i}": "dtype=float dropped: numeric inputs give the same "
       "predictions" for i in (3, 5)},
})

_PR = "classifier.protocol."
EQUIVALENT.update({
    _PR + "xǁProtocolǁstepped_frequencies__mutmut_7": "floor(x - 1e-9) for floor(x + 1e-9): where they differ "
        "(x within 1e-9 below an integer) the last point is the band's end either way (placed, or appended), "
        "the same count, apart by at most 1e-9 step Hz",
    **{_PR + f"xǁProtocolǁfrom_dict__mutmut_{i}": "swept left a list: __post_init__ makes it a tuple of floats "
       "(checked: test_levels_and_swept_become_tuples_of_floats)" for i in (34, 35, 36)},
    _PR + "x_protocol_of__mutmut_9": "from_meta(None, ...): from_meta begins with meta = meta or {}",
    **{_PR + f"x__kind_word__mutmut_{i}": 'the word for a kind that is neither "sweep" nor "stepped": unreachable, '
       "Protocol admits only those two and None, and every caller passes a kind that is not None"
       for i in (2, 4, 13, 14)},
    **{_PR + f"x__level_refusal__mutmut_{i}": "np.asarray(levels_g) without dtype=float: __post_init__ makes "
       "levels_g a tuple of floats, float64 either way" for i in (20, 22)},
    _PR + "x__level_refusal__mutmut_29": "rel < LEVEL_TOL for <=: rel = |r - 1| with r within [0.5, 2] is a "
        "multiple of 2**-53 (exact subtraction) and 0.01 is not, so rel never equals LEVEL_TOL",
    _PR + "x__level_refusal__mutmut_37": "101 * LEVEL_TOL for 100 * in the message: 1.01 prints as 1 at :.0f",
    _PR + "x__pace_refusals__mutmut_22": ">= RATE_TOL for >: |r - 1| with r within [0.5, 2] is a multiple of "
        "2**-53 and 0.1 is not, so it never equals RATE_TOL",
    _PR + "x__pace_refusals__mutmut_25": "101 * RATE_TOL for 100 * in the message: 10.1 prints as 10 at :.0f",
})
EQUIVALENT.update({
    **{_PR + f"x_refusals__mutmut_{i}": "the join of the directions outside the model's: a model sweeps up, down or "
       "both, so at most one direction of a measured protocol lies outside it and the join has nothing to join"
       for i in (31, 32)},
    **{_PR + f"x_refusals__mutmut_{i}": "the join of the model's directions in the direction refusal: a refusal "
       "needs a direction outside the model's, so the model sweeps one way and the join has one word"
       for i in (34, 35)},
})
