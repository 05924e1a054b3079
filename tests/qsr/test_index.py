"""The spatial index: same answers as evaluating every region, from fewer candidates."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import qsr
from qsr import DistanceModel, SpatialIndex, box_region


def _random_boxes(n: int, seed: int, size: float = 20.0) -> list[qsr.Region]:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, size, (n, 2))
    wl = rng.uniform(0.2, 1.5, (n, 2))
    return [box_region(f"r{i}", *p, *s) for i, (p, s) in enumerate(zip(xy, wl))]


@settings(max_examples=25, deadline=None, derandomize=True)
@given(st.integers(0, 10_000), st.sampled_from(["near", "by", "next_to", "on", "in", "far_from"]))
def test_index_query_equals_exhaustive_evaluation(seed, relation):
    regions = _random_boxes(60, seed, size=10.0)
    index = SpatialIndex(regions)
    ground = regions[seed % len(regions)]
    fast = [(r.name, res) for r, res in index.query(relation, ground)]
    slow = [(r.name, res) for r, res in index.query_all(relation, ground)]
    assert fast == slow


def test_index_prefilters_near_candidates():
    regions = _random_boxes(2000, 3, size=200.0)
    index = SpatialIndex(regions)
    ground = regions[0]
    candidates = index.candidates("near", ground)
    assert len(candidates) < 20
    limit = DistanceModel().max_near_limit()
    assert all(r.geometry.distance(ground.geometry) <= limit for r in candidates)
    hits = index.query("near", ground)
    assert all(res.holds for _, res in hits)
    assert ground.name not in {r.name for r, _ in hits}


def test_query_orders_by_margin_and_passes_keywords():
    ground = box_region("table", 0, 0, 1, 1)
    regions = [ground] + [box_region(f"c{i}", 0.8 + 0.1 * i, 0, 0.2, 0.2) for i in range(5)]
    index = SpatialIndex(regions)
    names = [r.name for r, _ in index.query("near", ground)]
    assert names == ["c0", "c1", "c2", "c3", "c4"]
    model = DistanceModel(near_min=0.35, near_factor=0.0)  # gaps are 0.2, 0.3, ... 0.6
    assert [r.name for r, _ in index.query("near", ground, model=model)] == ["c0", "c1"]


def test_query_between_and_observer_relations():
    a, b = box_region("a", 0, 0, 1, 1), box_region("b", 10, 0, 1, 1)
    mid = box_region("mid", 5, 0, 1, 1)
    robot = qsr.Region("robot", box_region("r", 5, -5, 0.5, 0.5).geometry, 90)
    index = SpatialIndex([a, b, mid])
    assert [r.name for r, _ in index.query("between", [a, b])] == ["mid"]
    assert [r.name for r, _ in index.query("left_of", mid, observer=robot)] == ["a"]


def test_duplicate_names_are_rejected():
    with pytest.raises(qsr.QSRValueError):
        SpatialIndex([box_region("x", 0, 0, 1, 1), box_region("x", 3, 0, 1, 1)])


def test_superlative_query_returns_only_the_best():
    regions = _random_boxes(50, 11)
    index = SpatialIndex(regions)
    me = qsr.Region("me", box_region("m", 10, 10, 0.1, 0.1).geometry)
    hits = index.query("nearest", me)
    best = qsr.superlative("nearest", regions, reference=me)[0][0]
    assert [r.name for r, _ in hits] == [best.name]
    assert index.query_all("nearest", me)[0][0].name == best.name
