"""The ``>>>`` examples in qsr's docstrings run."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import qsr

MODULES = ["qsr"] + [f"qsr.{m.name}" for m in pkgutil.iter_modules(qsr.__path__)]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_every_public_symbol_has_a_docstring():
    missing = []
    for name in MODULES:
        module = importlib.import_module(name)
        assert module.__doc__, name
        for symbol in getattr(module, "__all__", []):
            obj = getattr(module, symbol)
            if callable(obj) and not obj.__doc__:
                missing.append(f"{name}.{symbol}")
    assert missing == []
