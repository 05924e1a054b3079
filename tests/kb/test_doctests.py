"""The ``>>>`` examples in the knowledge-base modules run."""

from __future__ import annotations

import doctest

import pytest

import kbengine.kb
import kbengine.terms


@pytest.mark.parametrize("module", [kbengine.terms, kbengine.kb])
def test_doctests(module):
    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
