"""Shared fixtures of the semantic map tests: a small KB and a walled metric map."""

from __future__ import annotations

import numpy as np
import pytest

from kbengine.kb import KnowledgeBase
from kbengine.semantic_map.metric_map import OCCUPIED, MetricMap

#: [child, parent] pairs of the scenario spec's example knowledge plus a container.
CLASSES = [
    ("furniture", "object"), ("platform", "furniture"), ("table", "furniture"),
    ("tool", "object"), ("screwdriver", "tool"), ("slotted_screwdriver", "screwdriver"),
    ("container", "object"), ("box", "container"),
]


def make_kb() -> KnowledgeBase:
    """A fresh KB with the example classes and one lexical reference."""
    kb = KnowledgeBase()
    for child, parent in CLASSES:
        kb.add_class(child, parent)
    kb.add_word("stand", "platform")
    return kb


def make_metric() -> MetricMap:
    """An 8 m x 6 m room (0.05 m cells) with outer walls."""
    data = np.zeros((120, 160), dtype=np.int16)
    data[:2, :] = data[-2:, :] = OCCUPIED
    data[:, :2] = data[:, -2:] = OCCUPIED
    return MetricMap(data, 0.05, (0.0, 0.0, 0.0))


@pytest.fixture
def kb():
    k = make_kb()
    yield k
    k.close()


@pytest.fixture
def metric():
    return make_metric()
