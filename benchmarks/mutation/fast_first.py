"""A pytest plugin for the mutation runs only: the test files of a mutant's run ordered by their mean test
duration in mutmut's stats run (fastest file first), the tests inside a file kept in their order.

With ``-x`` a mutant stops at its first failing test, so a mutant that a fast exact test kills no longer
waits for a slow file (or its fixtures: a model trained, FMU sweeps) that happened to come first. Files stay
whole, so a module-scoped fixture is set up once per run as before. Loaded with ``-p
benchmarks.mutation.fast_first`` (see :data:`benchmarks.mutation.python_mutants.PYTEST_ARGS`); without
mutmut's stats file (``mutmut-stats.json`` in the working folder) it changes nothing.
"""
from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import pytest

STATS = "mutmut-stats.json"


def file_order(nodeids: list[str], duration: dict[str, float]) -> list[str]:
    """``nodeids`` grouped by file, the files by their tests' mean duration (s; unknown tests count 0),
    ties and the tests within a file in their first order."""
    by_file: dict[str, list[str]] = defaultdict(list)
    for n in nodeids:
        by_file[n.split("::", 1)[0]].append(n)
    mean = {f: sum(duration.get(n, 0.0) for n in ns) / len(ns) for f, ns in by_file.items()}
    order = sorted(by_file, key=lambda f: mean[f])            # sorted() is stable: ties keep their order
    return [n for f in order for n in by_file[f]]


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(session, config, items):
    stats = Path(STATS)
    if not stats.is_file():
        return
    try:
        duration = json.loads(stats.read_text()).get("duration_by_test", {})
    except (OSError, ValueError):
        return
    rank = {n: i for i, n in enumerate(file_order([it.nodeid for it in items], duration))}
    items.sort(key=lambda it: rank[it.nodeid])
