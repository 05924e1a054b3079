"""The ``>>>`` examples in sim2d.dynamics's docstrings run."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import sim2d.dynamics

MODULES = ["sim2d.dynamics"] + sorted(
    m.name for m in pkgutil.walk_packages(sim2d.dynamics.__path__, "sim2d.dynamics."))


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0
