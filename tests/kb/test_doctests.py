"""The ``>>>`` examples in the knowledge-base modules run."""

from __future__ import annotations

import doctest

import pytest

import kbengine.kb.engine
import kbengine.kb.terms


@pytest.mark.parametrize("module", [kbengine.kb.terms, kbengine.kb.engine])
def test_doctests(module):
    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
