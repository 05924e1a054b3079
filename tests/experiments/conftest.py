"""Shared fixtures of the experiment tests: the default layout and its commands."""

from __future__ import annotations

import pytest

from kbengine.experiments.layout import generate_commands, generate_layout


@pytest.fixture(scope="module")
def layout():
    """The default 25-instance layout of seed 1."""
    return generate_layout(seed=1)


@pytest.fixture(scope="module")
def commands(layout):
    """The default 50 commands (95% ambiguous) of seed 1."""
    return generate_commands(layout, n_commands=50, ambiguous_fraction=0.95, seed=1)


@pytest.fixture(scope="module")
def full_kb(layout):
    """A KB and geometry holding every instance of the layout (through phi_ISM)."""
    from kbengine.experiments.grounding import _Run

    run = _Run(layout, [], "oracle", None, kb_cache=False)
    for t, inst in enumerate(layout.instances):
        run.insert(inst.name, t)
    yield run
    run.close()
