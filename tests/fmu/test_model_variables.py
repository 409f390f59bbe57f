"""The template's variables (``classifier.fmu.model_variables``, read without a build or fmpy) are the built
FMU's, as fmpy reads them from the FMU file."""
import subprocess
import sys

from fmpy import read_model_description

from classifier.fmu.model_variables import recordable_names, settable_names, template_variables


def test_the_template_declares_what_the_built_fmu_declares(fmu2):
    md = read_model_description(fmu2)
    built = {v.name: v for v in md.modelVariables}
    read = template_variables()
    assert set(read) == set(built)
    for name, v in built.items():
        assert read[name]["causality"] == v.causality, name
        assert read[name]["unit"] == (v.unit or ""), name
        if v.start is not None and v.type == "Real":
            assert float(read[name]["start"]) == float(v.start), name
    assert settable_names() == [v.name for v in md.modelVariables if v.causality in ("parameter", "input")]
    assert recordable_names() == [v.name for v in md.modelVariables
                                  if v.causality in ("output", "calculatedParameter")]


def test_reading_the_template_imports_no_fmpy():
    code = ("import sys; from classifier.fmu.model_variables import settable_names; settable_names(); "
            "print('fmpy' in sys.modules, 'numpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]
