"""The ``>>>`` examples in sim2d's docstrings run."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["sim2d", "sim2d.world", "sim2d.worldfile", "sim2d.bodies", "sim2d.sensors",
           "sim2d.navigation", "sim2d.actions", "sim2d.errors"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0
