"""Shared fixtures of the qsr tests: the golden QSRlib data copied beside the tests."""

from __future__ import annotations

from pathlib import Path

import pytest

GOLDEN = Path(__file__).parent / "golden" / "qsrlib"


@pytest.fixture(scope="session")
def golden_dir() -> Path:
    """The folder with QSRlib's CSV traces and expected outputs."""
    return GOLDEN
