"""Every ``>>>`` example in kbengine's docstrings runs (the leaf packages have their own)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import kbengine

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(kbengine.__path__, "kbengine.")
    if not m.name.endswith("__main__")
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name: str) -> None:
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
