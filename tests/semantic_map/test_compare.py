"""delta(SM_1, SM_GT) of thesis 4.3: Table 4.1 distances and the sets Delta, Gamma (Eq. 4.2, 4.3)."""

from __future__ import annotations

import math

import pytest
from shapely.geometry import LineString, Point, box

from kbengine.errors import KBInputError
from kbengine.semantic_map.compare import compare, element_distance, element_kind, geometric_delta
from kbengine.semantic_map.events import Event
from kbengine.semantic_map.model import SemanticMap
from kbengine.semantic_map.phi_ism import process_event
from tests.semantic_map.conftest import make_kb, make_metric


def build(shift: float = 0.0, table: bool = True, colour: str = "yellow") -> SemanticMap:
    kb = make_kb()
    kb.declare_relation("color", "physical_thing", "literal", functional=True)
    sm = SemanticMap(kb, make_metric())
    process_event(sm, Event(f"{colour} platform", box(1.4 + shift, 4.4, 2.6 + shift, 5.0), "gt", 0, entity="platform_a"))
    if table:
        process_event(sm, Event("table", box(4, 2, 5.2, 2.8), "gt", 0, entity="table_1"))
    return sm


def test_table_4_1_distances():
    p, q = Point(0, 0), Point(3, 4)
    line = LineString([(0, 1), (10, 1)])
    square = box(0, 0, 2, 2)
    assert [element_kind(g) for g in (p, line, square)] == ["point", "line", "plane"]
    assert element_distance(p, q) == 5.0
    assert element_distance(q, line) == element_distance(line, q) == 3.0
    assert element_distance(Point(1, 1), square) == 0.0
    assert element_distance(Point(5, 1), square) == 3.0
    assert element_distance(square, box(0.5, 0, 2.5, 2)) == pytest.approx(0.5)
    assert element_distance(LineString([(0, 0), (1, 0)]), LineString([(0, 2), (1, 2)])) == pytest.approx(2.0)
    assert element_distance(LineString([(0, 1), (1, 1)]), square) == 0.0


def test_oracles_find_correspondences():
    a = {"x": ("box", Point(0, 0)), "y": ("table", Point(5, 0))}
    gt = {"b1": ("box", Point(0.1, 0)), "t1": ("table", Point(5, 0.2)), "z": ("box", Point(9, 9))}
    by_name = geometric_delta(a, gt, oracle="name")
    assert by_name.pairs == [] and by_name.missing == ["b1", "t1", "z"]
    near = geometric_delta(a, gt, oracle="nearest", max_distance=1.0)
    assert sorted((x, g) for x, g, *_ in near.pairs) == [("x", "b1"), ("y", "t1")]
    assert near.total == pytest.approx(0.3) and near.missing == ["z"]
    crossed = {"x": ("table", Point(0, 0)), "y": ("box", Point(5, 0))}
    by_class = geometric_delta(crossed, gt, oracle="class")
    assert sorted((x, g) for x, g, *_ in by_class.pairs) == [("x", "t1"), ("y", "b1")]
    with pytest.raises(KBInputError, match="unknown correspondence oracle"):
        geometric_delta(a, gt, oracle="psychic")


def test_identical_maps_are_at_distance_zero():
    gt, same = build(), build()
    d = compare(same, gt)
    assert d.value == 0.0 and d.geometric.total == 0.0
    assert d.predicates.delta == [] and d.predicates.gamma == [] and d.predicates.entailed


def test_a_missing_table_gives_one_delta_and_spatial_predicates_are_apart():
    gt, partial = build(), build(table=False)
    d = compare(partial, gt)
    assert d.predicates.delta == [("instance_of", "table_1", "table")]  # |Delta| = 1, as in 4.3
    assert d.predicates.gamma == [] and d.predicates.entailed
    assert d.predicates.spatial_missing == ["table_1"]
    assert d.geometric.missing == ["table_1"]


def test_a_wrong_colour_is_gamma_and_the_right_one_delta():
    gt, wrong = build(), build(colour="red")
    facts_before = wrong.facts()
    d = compare(wrong, gt)
    assert d.predicates.delta == [("color", "platform_a", "yellow")]
    assert d.predicates.gamma == [("color", "platform_a", "red")]
    assert d.predicates.entailed
    assert wrong.facts() == facts_before  # the comparison leaves the map unchanged


def test_a_displaced_entity_shows_in_both_geometric_and_spatial_distances():
    gt, moved = build(), build(shift=0.3)
    d = compare(moved, gt)
    assert d.geometric.total == pytest.approx(0.3)
    assert d.geometric.table["plane"]["plane"] == pytest.approx(0.3)
    assert d.predicates.spatial_pairs["platform_a"] == pytest.approx(0.3)
    assert d.predicates.spatial_pairs["table_1"] == 0.0
    assert math.isclose(d.value, 0.6, abs_tol=1e-9)
