"""The ``>>>`` examples in the semantic map modules run."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["kbengine.frames", "kbengine.metric_map", "kbengine.approximation", "kbengine.semantic_map",
           "kbengine.compare", "kbengine.events", "kbengine.mapping"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
