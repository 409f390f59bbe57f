"""Public names of a package imported on first use (PEP 562), so that importing one of its modules does not
import all of them: ``classifier.model`` (scikit-learn, pandas) and ``classifier.rig`` (pandas, npTDMS, pyuff,
h5py) stay off ``clamp predict``'s start-up (``benchmarks/bench_startup.py``).

Example
-------
>>> getattr_, dir_ = lazy_exports("classifier", {"peak_of": "curves"})
>>> getattr_("peak_of").__name__
'peak_of'
"""
from __future__ import annotations

import importlib
import sys
from typing import Callable, Mapping


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable, Callable]:
    """``__getattr__`` and ``__dir__`` for ``package``, whose public name N lives in its module
    ``exports[N]``; a name is imported when first asked for and then kept in the package's namespace."""

    def __getattr__(name: str):
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{module}", package), name)
        vars(sys.modules[package])[name] = value
        return value

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
