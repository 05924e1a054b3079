"""The ``>>>`` examples in planner.pnp's docstrings run."""

import doctest
import importlib

import pytest

MODULES = ["planner.pnp", "planner.pnp.labels", "planner.pnp.model", "planner.pnp.rules",
           "planner.pnp.compiler", "planner.pnp.checks", "planner.pnp.executor",
           "planner.pnp.pnml", "planner.pnp.dot", "planner.pnp.trace", "planner.pnp.scripted"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name) -> None:
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
