"""Property tests of each calculus (issue 4): converses, RCC8 jointly exhaustive and
pairwise disjoint, symmetric distances, intrinsic relations invariant under rotating and
translating the whole scene, vectorised path = per-pair path."""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely import affinity

import qsr
from qsr import ObjectArrays, Region, compute, evaluate, relate
from qsr.calculi import CALCULI, tuples_for
from qsr.topology import RCC8, rcc8_box_scalar, rcc8_boxes, rcc8_exact

FAST = settings(max_examples=60, deadline=None, derandomize=True)

# small integer grids make touching, sharing edges and equality frequent
coord = st.integers(-6, 6).map(float)
extent = st.integers(1, 6).map(float)
box = st.tuples(coord, coord, extent, extent)  # x, y, w, l
scene = st.lists(box, min_size=2, max_size=6)
heading = st.one_of(st.none(), st.integers(-180, 180).map(float))


def _objs(rows, headings=None) -> ObjectArrays:
    names = [f"o{i}" for i in range(len(rows))]
    return ObjectArrays.from_xywl(names, np.array(rows, dtype=float), headings)


def _poly(draw) -> shapely.Polygon:
    pts = draw(st.lists(st.tuples(coord, coord), min_size=3, max_size=6))
    poly = shapely.convex_hull(shapely.MultiPoint(pts))
    assume(poly.geom_type == "Polygon" and poly.area > 0)
    return poly


polygon = st.composite(lambda draw: _poly(draw))()


@FAST
@given(scene)
def test_binary_calculi_converses(rows):
    objs = _objs(rows, np.zeros(len(rows)))
    for calc in CALCULI.values():
        if calc.arity != 2 or calc.converse is None:
            continue
        tuples, codes, names = compute(calc.id, objs)
        rel = {tuple(t): names[c] for t, c in zip(tuples.tolist(), codes.tolist())}
        for (i, j), r in rel.items():
            if calc.id == "support" and rel[(j, i)] == r == "on":
                continue  # equal footprints: each is on the other
            assert rel[(j, i)] == calc.converse[r], (calc.id, rows[i], rows[j])


@FAST
@given(polygon, polygon)
def test_rcc8_is_jointly_exhaustive_and_pairwise_disjoint_on_polygons(a, b):
    # each relation defined on its own, from shapely's predicates
    boundary_meet = a.boundary.intersects(b.boundary)
    holds = {
        "dc": a.disjoint(b),
        "ec": a.touches(b),
        "po": a.overlaps(b),
        "eq": a.equals(b),
        "tpp": a.within(b) and not a.equals(b) and boundary_meet,
        "ntpp": a.within(b) and not boundary_meet,
        "tppi": b.within(a) and not a.equals(b) and boundary_meet,
        "ntppi": b.within(a) and not boundary_meet,
    }
    assert sum(holds.values()) == 1
    assert [r for r, h in holds.items() if h] == [rcc8_exact(a, b)]


@FAST
@given(box, box)
def test_rcc8_on_boxes_qsrlib_mode_equals_exact_and_scalar(p, q):
    objs = _objs([p, q])
    a, b = objs.boxes
    exact = rcc8_exact(shapely.box(*a), shapely.box(*b))
    assert RCC8[int(rcc8_boxes(a, b))] == exact == rcc8_box_scalar(tuple(a), tuple(b))
    exactly_one = [rcc8_boxes(a, b) == k for k in range(8)]
    assert sum(bool(x) for x in exactly_one) == 1


@FAST
@given(scene)
def test_distances_are_symmetric(rows):
    objs = _objs(rows)
    for cid in ("argd", "reld"):
        tuples, codes, _ = compute(cid, objs)
        rel = dict(zip(map(tuple, tuples.tolist()), codes.tolist()))
        assert all(rel[(i, j)] == rel[(j, i)] for i, j in rel)
    regions = [qsr.box_region(f"o{i}", *r) for i, r in enumerate(rows)]
    for a in regions:
        for b in regions:
            if a is b:
                continue
            for name in ("near", "far_from", "next_to"):
                ab, ba = evaluate(name, a, [b]), evaluate(name, b, [a])
                assert ab.holds == ba.holds and math.isclose(ab.margin, ba.margin, abs_tol=1e-9)


def _edge_free(beta: float, sectors: int) -> bool:
    width = 360.0 / sectors
    off = (beta + width / 2.0) % width
    return 1e-6 < off < width - 1e-6


def _transform(region: Region, angle: float, dx: float, dy: float) -> Region:
    g = affinity.translate(affinity.rotate(region.geometry, angle, origin=(0, 0)), dx, dy)
    h = None if region.heading is None else region.heading + angle
    return Region(region.name, g, h)


scene_with_headings = st.lists(st.tuples(box, heading), min_size=3, max_size=5)
motion = st.tuples(st.integers(-179, 180).map(float), coord, coord)


@FAST
@given(scene_with_headings, motion)
def test_intrinsic_and_deictic_relations_survive_rotation_and_translation(items, move):
    angle, dx, dy = move
    regions = [qsr.box_region(f"o{i}", *b, heading=h) for i, (b, h) in enumerate(items)]
    centres = [r.centre for r in regions]
    assume(len(set(centres)) == len(centres))
    for t in regions:
        for g in regions:
            if t is g or g.heading is None:
                continue
            beta = (qsr.base.bearing_deg(g.centre, t.centre) - g.heading) % 360
            assume(_edge_free(beta, 8))
    moved = [_transform(r, angle, dx, dy) for r in regions]
    observer, moved_observer = regions[0], moved[0]
    for i, t in enumerate(regions):
        for j, g in enumerate(regions):
            if i == j:
                continue
            for cid in ("intrinsic4", "intrinsic8"):
                assert relate(cid, t, g) == relate(cid, moved[i], moved[j])
            for rel in ("left_of", "right_of", "in_front_of", "behind"):
                before = evaluate(rel, t, [g])
                after = evaluate(rel, moved[i], [moved[j]])
                assert before.holds == after.holds
                assert math.isclose(before.margin, after.margin, abs_tol=1e-6)
                if 0 in (i, j):
                    continue
                sight = qsr.base.bearing_deg(observer.centre, g.centre)
                beta = (qsr.base.bearing_deg(g.centre, t.centre) - sight) % 360
                if _edge_free(beta, 4):
                    d0 = evaluate(rel, t, [g], observer=observer)
                    d1 = evaluate(rel, moved[i], [moved[j]], observer=moved_observer)
                    assert d0.holds == d1.holds


@FAST
@given(scene)
def test_vectorised_relations_equal_per_pair_relations(rows):
    objs = _objs(rows)
    regions = [qsr.box_region(f"o{i}", *r) for i, r in enumerate(rows)]
    for cid in ("rcc8", "rcc5", "cardir", "ra", "argd", "support", "projection", "cone8"):
        tuples, codes, names = compute(cid, objs)
        for (i, j), c in zip(tuples.tolist(), codes.tolist()):
            assert names[c] == relate(cid, regions[i], regions[j]), (cid, rows[i], rows[j])


def test_tpcc_mirror_image_swaps_left_and_right():
    rng = np.random.default_rng(7)
    for _ in range(40):
        pts = rng.uniform(-10, 10, (4, 2))
        rows = [(x, y, 1.0, 1.0) for x, y in pts]
        mirrored = [(-x, y, 1.0, 1.0) for x, y in pts]
        t, codes, names = compute("tpcc", _objs(rows))
        _, mcodes, _ = compute("tpcc", _objs(mirrored), t)
        swap = str.maketrans("lr", "rl")
        assert [names[c].translate(swap) for c in codes] == [names[m] for m in mcodes]


def test_tpcc_distance_letter_and_straight_lines():
    names = qsr.calculi.calculus("tpcc").relations
    objs = _objs([(0, 0, 1, 1), (2, 0, 1, 1), (5, 0, 1, 1), (2, 1, 1, 1), (2, 0, 1, 1)])
    t = np.array([[0, 1, 2], [0, 1, 3], [2, 1, 0], [0, 2, 1], [0, 1, 4]])
    _, codes, _ = compute("tpcc", objs, t)
    # beyond the relatum on the line: straight back ("b"); left of it and closer than the
    # origin: close straight left; between origin and relatum: close straight front
    assert [names[c] for c in codes] == ["dsb", "csl", "csb", "csf", "sam"]


def test_every_calculus_declares_its_relations_and_answers_in_them():
    rng = np.random.default_rng(4)
    rows = np.column_stack([rng.uniform(0, 10, (6, 2)), rng.uniform(0.5, 2, (6, 2))])
    objs = _objs(rows, rng.uniform(-180, 180, 6))
    for calc in CALCULI.values():
        tuples, codes, names = compute(calc.id, objs)
        assert len(tuples) == len(tuples_for(6, calc.arity))
        assert names == calc.relations
        assert codes.min() >= -1 and codes.max() < len(names)
        assert calc.summary and calc.arity in (2, 3)


@FAST
@given(scene_with_headings)
def test_batch_direction_calculi_agree_with_evaluate(items):
    regions = [qsr.box_region(f"o{i}", *b, heading=h) for i, (b, h) in enumerate(items)]
    objs = ObjectArrays.from_regions(regions)
    intrinsic = {"front": "in_front_of", "left": "left_of", "back": "behind", "right": "right_of"}
    deictic = {"front": "in_front_of", "left": "left_of", "back": "behind", "right": "right_of"}
    tuples, codes, names = compute("intrinsic4", objs)
    for (i, j), c in zip(tuples.tolist(), codes.tolist()):
        t, g = regions[i], regions[j]
        if g.heading is None:
            assert c == -1
            continue
        label = names[c]
        for word, relation in intrinsic.items():
            assert evaluate(relation, t, [g]).holds == (label == word)
    tuples, codes, names = compute("deictic", objs)
    for (o, j, i), c in zip(tuples.tolist(), codes.tolist()):
        observer, g, t = regions[o], regions[j], regions[i]
        if c < 0 or g.centre == observer.centre:
            continue
        for word, relation in deictic.items():
            assert evaluate(relation, t, [g], observer=observer).holds == (names[c] == word)


def test_deictic_is_tpcc_with_its_sectors_grouped():
    group = {"lb": "back", "rb": "back", "sb": "back", "bl": "left", "fl": "left", "sl": "left",
             "lf": "front", "rf": "front", "sf": "front", "fr": "right", "br": "right",
             "sr": "right"}  # fmt: skip
    rng = np.random.default_rng(12)
    objs = _objs([(x, y, 1.0, 1.0) for x, y in rng.uniform(-10, 10, (8, 2))])
    triples, tp, tp_names = compute("tpcc", objs)
    _, de, de_names = compute("deictic", objs, triples)
    assert len(triples) == 336
    for c_tpcc, c_deictic in zip(tp.tolist(), de.tolist()):
        assert group[tp_names[c_tpcc][1:]] == de_names[c_deictic]
