"""The relations the grounder uses: qsr.evaluate, qsr.superlative (thesis 6.2.1, Fig. 6.4)."""

from __future__ import annotations

import pytest
from shapely import LineString, Point, Polygon

import qsr
from qsr import Region, box_region, evaluate, superlative


def _point(name: str, x: float, y: float, heading: float | None = None) -> Region:
    return Region(name, Point(x, y), heading)


def _sandy_world() -> dict[str, Region]:
    """Thesis 1.1 / 6.2.1: three platforms, A the only one by the outer wall."""
    ring = LineString([(0, 0), (8, 0), (8, 6), (0, 6), (0, 0)]).buffer(0.05, cap_style="flat")
    return {
        "outer_wall": Region("outer_wall", ring),
        "platform_a": box_region("platform_a", 1.0, 5.2, 1.2, 0.6, heading=-90),
        "platform_b": box_region("platform_b", 4.0, 3.0, 1.2, 0.6, heading=90),
        "platform_c": box_region("platform_c", 6.0, 1.5, 1.2, 0.6, heading=180),
    }


def test_only_platform_a_is_next_to_the_wall():
    w = _sandy_world()
    held = {n: evaluate("next_to", w[n], [w["outer_wall"]]) for n in w if n != "outer_wall"}
    assert [n for n, r in held.items() if r.holds] == ["platform_a"]
    assert held["platform_a"].margin > 0 > held["platform_b"].margin
    assert "platform_a is next to outer_wall (0.35 m" in held["platform_a"].explanation


def test_near_by_close_to_are_one_relation_and_symmetric():
    a = box_region("a", 0, 0, 1, 1)
    b = box_region("b", 1.6, 0, 1, 1)  # gap 0.6
    results = [evaluate(r, a, [b]) for r in ("near", "by", "close_to")]
    assert {(r.holds, r.margin) for r in results} == {(True, results[0].margin)}
    assert evaluate("near", b, [a]).margin == pytest.approx(results[0].margin)
    assert results[0].margin == pytest.approx((0.8 - 0.6) / 0.8)


def test_near_band_is_relative_to_size():
    cup = box_region("cup", 0, 0, 0.08, 0.08)
    other_cup = box_region("other_cup", 0.5, 0, 0.08, 0.08)  # gap 0.42
    table = box_region("table", 1.0, 0, 1.0, 1.0)  # gap to cup 0.46
    assert not evaluate("near", cup, [other_cup]).holds
    assert evaluate("near", cup, [table]).holds


def test_far_from_and_near_exclude_each_other():
    a = box_region("a", 0, 0, 1, 1)
    for x, near, far in ((1.5, True, False), (3.0, False, False), (9.0, False, True)):
        b = box_region("b", x, 0, 1, 1)
        assert (evaluate("near", a, [b]).holds, evaluate("far_from", a, [b]).holds) == (near, far)


def test_next_to_is_false_for_an_object_on_its_ground():
    table = box_region("table", 0, 0, 2, 1)
    cup = box_region("cup", 0.2, 0.1, 0.1, 0.1)
    assert evaluate("near", cup, [table]).holds
    result = evaluate("next_to", cup, [table])
    assert not result.holds and result.margin < 0
    assert "cup is on/in table" in result.explanation
    assert not evaluate("next_to", table, [cup]).holds


@pytest.mark.parametrize("relation", ["on", "in", "under"])
def test_support_is_footprint_inside(relation):
    table = box_region("table", 0, 0, 2, 1)
    inside = box_region("cup", 0.5, 0.2, 0.2, 0.2)
    half_out = box_region("book", 1.0, 0, 0.4, 0.4)  # exactly half inside
    mostly_out = box_region("pen", 1.1, 0, 0.4, 0.4)
    assert evaluate(relation, inside, [table]).margin == pytest.approx(1.0)
    assert evaluate(relation, half_out, [table]).holds
    assert evaluate(relation, half_out, [table]).margin == pytest.approx(0.0)
    assert not evaluate(relation, mostly_out, [table]).holds
    assert not evaluate(relation, table, [inside]).holds  # the larger is never on the smaller


def test_point_on_a_support_has_depth_margin():
    table = box_region("table", 0, 0, 2, 2)
    centre = evaluate("on", _point("p", 0, 0), [table])
    edge = evaluate("on", _point("q", 0.9, 0), [table])
    outside = evaluate("on", _point("r", 1.5, 0), [table])
    assert centre.holds and edge.holds and not outside.holds
    assert centre.margin > edge.margin > 0 > outside.margin


def test_intrinsic_left_is_the_grounds_own_left():
    # a chair facing north (heading 90): its own left is west
    chair = box_region("chair", 0, 0, 0.5, 0.5, heading=90)
    west = box_region("w", -2, 0, 0.3, 0.3)
    north = box_region("n", 0, 2, 0.3, 0.3)
    south = box_region("s", 0, -2, 0.3, 0.3)
    east = box_region("e", 2, 0.4, 0.3, 0.3)
    assert evaluate("left_of", west, [chair]).holds
    assert evaluate("in_front_of", north, [chair]).holds
    assert evaluate("behind", south, [chair]).holds
    right = evaluate("right_of", east, [chair])
    assert right.holds and 0 < right.margin < 1
    assert not evaluate("left_of", east, [chair]).holds
    assert evaluate("left_of", west, [chair]).margin == pytest.approx(1.0)


def test_intrinsic_without_front_or_observer_is_undefined_not_an_error():
    box = box_region("box", 0, 0, 1, 1)
    result = evaluate("left_of", box_region("x", -3, 0, 1, 1), [box])
    assert (result.holds, result.margin) == (False, -1.0)
    assert "no front" in result.explanation


def test_deictic_uses_the_observers_line_of_sight():
    robot = _point("robot", 0, 0, heading=0)  # looks east at the table
    table = box_region("table", 4, 0, 1, 1)
    near_side = box_region("a", 2.5, 0, 0.3, 0.3)
    far_side = box_region("b", 5.5, 0, 0.3, 0.3)
    north = box_region("c", 4, 2, 0.3, 0.3)
    assert evaluate("in_front_of", near_side, [table], observer=robot).holds
    assert evaluate("behind", far_side, [table], observer=robot).holds
    assert evaluate("left_of", north, [table], observer=robot).holds
    assert evaluate("right_of", box_region("d", 4, -2, 0.3, 0.3), [table], observer=robot).holds
    assert "seen from robot" in evaluate("left_of", north, [table], observer=robot).explanation


def test_egocentric_the_box_on_your_left():
    robot = _point("robot", 0, 0, heading=90)  # looks north: its left is west
    box_w = box_region("box_w", -2, 0.3, 0.5, 0.5)
    box_e = box_region("box_e", 2, 0.3, 0.5, 0.5)
    assert evaluate("left_of", box_w, [], observer=robot).holds
    assert not evaluate("left_of", box_e, [], observer=robot).holds
    assert evaluate("right_of", box_e, [robot], observer=robot).holds


@pytest.mark.parametrize(
    ("relation", "xy"),
    [("north_of", (0, 5)), ("east_of", (5, 1)), ("south_of", (-1, -5)), ("west_of", (-5, 0)),
     ("northeast_of", (3, 3)), ("southwest_of", (-3, -2)), ("northwest_of", (-2, 3)),
     ("southeast_of", (2, -3))],
)  # fmt: skip
def test_cardinal_relations(relation, xy):
    ground = box_region("g", 0, 0, 1, 1)
    assert evaluate(relation, box_region("t", *xy, 0.5, 0.5), [ground]).holds
    opposite = box_region("o", -xy[0], -xy[1], 0.5, 0.5)
    assert not evaluate(relation, opposite, [ground]).holds


def test_between_two_grounds():
    left = box_region("left", 0, 0, 1, 1)
    right = box_region("right", 6, 0, 1, 1)
    mid = box_region("mid", 3, 0.2, 0.5, 0.5)
    off = box_region("off", 3, 3, 0.5, 0.5)
    beyond = box_region("beyond", 8, 0, 0.5, 0.5)
    assert evaluate("between", mid, [left, right]).holds
    assert evaluate("between", mid, [right, left]).margin == pytest.approx(
        evaluate("between", mid, [left, right]).margin
    )
    assert not evaluate("between", off, [left, right]).holds
    assert not evaluate("between", beyond, [left, right]).holds
    with pytest.raises(qsr.QSRValueError):
        evaluate("between", mid, [left])


def test_unknown_relation_and_wrong_grounds_raise_qsr_errors():
    a, b = box_region("a", 0, 0, 1, 1), box_region("b", 3, 0, 1, 1)
    with pytest.raises(qsr.UnknownRelationError) as info:
        evaluate("beneath_the_stars", a, [b])
    assert isinstance(info.value, KeyError) and "beneath_the_stars" in str(info.value)
    with pytest.raises(qsr.QSRValueError):
        evaluate("near", a, [])
    with pytest.raises(qsr.QSRValueError):
        Region("bad", Polygon())


def test_relations_cover_the_contract_names():
    contract = {"near", "next_to", "by", "far_from", "on", "in", "under", "left_of",
                "right_of", "in_front_of", "behind", "between", "north_of"}  # fmt: skip
    assert contract <= set(qsr.RELATIONS)
    assert set(qsr.SUPERLATIVES) == {"nearest", "farthest", "leftmost", "rightmost", "closest_to"}


def test_superlatives_rank_best_first():
    me = _point("me", 0, 0, heading=90)
    boxes = [box_region(n, x, y, 0.4, 0.4) for n, x, y in (("a", -3, 4), ("b", 1, 2), ("c", 4, 6))]
    assert [r.name for r, _ in superlative("nearest", boxes, observer=me)] == ["b", "a", "c"]
    assert [r.name for r, _ in superlative("farthest", boxes, observer=me)] == ["c", "a", "b"]
    assert [r.name for r, _ in superlative("leftmost", boxes, observer=me)] == ["a", "b", "c"]
    ranked = superlative("rightmost", boxes, observer=me)
    assert [r.name for r, _ in ranked] == ["c", "b", "a"] and ranked[0][1] == pytest.approx(4.0)
    c = superlative("closest_to", boxes, reference=boxes[2])
    assert [r.name for r, _ in c] == ["c", "b", "a"] and c[0][1] == 0.0
    with pytest.raises(qsr.QSRValueError):
        superlative("closest_to", boxes, observer=me)


def test_leftmost_depends_on_where_the_observer_looks():
    boxes = [box_region("a", 0, 5, 1, 1), box_region("b", 3, 5, 1, 1)]
    facing_north = _point("r", 1.5, 0, heading=90)
    facing_south = _point("r", 1.5, 10, heading=-90)
    assert superlative("leftmost", boxes, observer=facing_north)[0][0].name == "a"
    assert superlative("leftmost", boxes, observer=facing_south)[0][0].name == "b"


def test_superlative_through_evaluate_uses_context():
    me = _point("me", 0, 0)
    a, b = box_region("a", 2, 0, 1, 1), box_region("b", 5, 0, 1, 1)
    win = evaluate("nearest", a, [me], context=[a, b])
    lose = evaluate("nearest", b, [me], context=[a, b])
    assert win.holds and win.margin > 0 and not lose.holds and lose.margin < 0
    assert "best other b" in win.explanation


@pytest.mark.parametrize(
    ("alias", "relation"),
    [("by", "near"), ("close_to", "near"), ("beside", "next_to"), ("inside", "in"),
     ("front_of", "in_front_of"), ("back_of", "behind")],
)  # fmt: skip
def test_aliases_evaluate_as_the_relation_they_name(alias, relation):
    ground = box_region("g", 0, 0, 2, 2, heading=0)
    for target in (box_region("t", 0.2, 0.1, 0.3, 0.3), box_region("u", 1.8, 0, 1, 1),
                   box_region("v", -2.5, 0, 1, 1)):  # fmt: skip
        a, r = evaluate(alias, target, [ground]), evaluate(relation, target, [ground])
        assert (a.holds, a.margin) == (r.holds, r.margin)
    assert alias in qsr.RELATIONS
