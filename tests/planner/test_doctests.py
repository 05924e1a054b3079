"""The >>> examples in the planner's docstrings run as tests."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["planner", "planner.notation", "planner.snapshot", "planner.pddl_io",
           "planner.simplify", "planner.solve"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
    assert result.attempted > 0
