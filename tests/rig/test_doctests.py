"""The examples in the docstrings of classifier.rig run and give what they say."""
import doctest
import importlib
import pkgutil

import pytest

import classifier.rig as rig

MODULES = [m.name for m in pkgutil.iter_modules(rig.__path__)]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(f"classifier.rig.{name}")
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
