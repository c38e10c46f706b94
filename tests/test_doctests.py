"""The Examples sections of the public API's docstrings run, and give what they show."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import ridecomfort_mj


def _modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(ridecomfort_mj.__path__, "ridecomfort_mj."):
        if ".native" in info.name or info.name.endswith("__main__"):
            continue
        names.append(info.name)
    return sorted(names)


def _with_examples() -> list[str]:
    out = []
    for name in _modules():
        module = importlib.import_module(name)
        finder = doctest.DocTestFinder(exclude_empty=True)
        runnable = [
            e
            for t in finder.find(module, name)
            for e in t.examples
            if not e.options.get(doctest.SKIP)
        ]
        if runnable:
            out.append(name)
    return out


WITH_EXAMPLES = _with_examples()


def test_the_public_api_shows_examples():
    # the typed results' base and the standards' weightings at least (grows with the docs)
    assert "ridecomfort_mj.results" in WITH_EXAMPLES


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_examples_run(name):
    module = importlib.import_module(name)
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    runner = doctest.DocTestRunner(optionflags=flags)
    for test in doctest.DocTestFinder(exclude_empty=True).find(module, name):
        runner.run(test)
    failed, tried = runner.summarize(verbose=False)
    assert tried > 0
    assert failed == 0, f"{failed} of {tried} examples in {name} failed"
