"""The ``>>>`` examples in the semantic map modules run."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["kbengine.semantic_map.frames", "kbengine.semantic_map.metric_map", "kbengine.semantic_map.approximation", "kbengine.semantic_map.model",
           "kbengine.semantic_map.compare", "kbengine.semantic_map.events", "kbengine.semantic_map.labels", "kbengine.semantic_map.facts",
           "kbengine.semantic_map.phi_ism"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
