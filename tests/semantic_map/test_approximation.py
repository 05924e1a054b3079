"""Approximation functions, compression and structural bias (thesis 4.1.3, 6.1.2, Fig. 6.3)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon, box

from kbengine.errors import KBInputError, KBValueError
from kbengine.semantic_map import approximation as ap
from kbengine.semantic_map.metric_map import OCCUPIED, MetricMap, load_map

DATA = Path(__file__).parent / "data"


def walled_map() -> MetricMap:
    """A 10 m x 6 m map (0.05 m) with outer walls and an inner wall at x = 4.2 m."""
    data = np.zeros((120, 200), dtype=np.int16)
    data[:2, :] = data[-2:, :] = OCCUPIED
    data[:, :2] = data[:, -2:] = OCCUPIED
    data[:, 84:86] = OCCUPIED  # vertical wall at x = 4.2 .. 4.3 (off a 0.5 m grid)
    return MetricMap(data, 0.05, (0.0, 0.0, 0.0))


@pytest.mark.parametrize("method", sorted(ap.APPROXIMATIONS))
def test_every_registered_approximation_covers_what_it_represents(method):
    m = walled_map()
    a = ap.build(method, m)
    assert a.cells > 0
    assert 0.0 < a.compression(m) < 1.0
    for geom in (box(1.0, 1.0, 2.3, 1.7), box(5.0, 2.0, 5.1, 2.05), Point(7.2, 3.3)):
        keys = a.cover(geom)
        assert keys, f"{method} gives no P_s for {geom}"
        back = a.back_project(keys)
        assert back.buffer(1e-9).covers(geom)
        assert a.keys_of_facts(a.facts("e", geom)) == keys


def test_unknown_method_and_parameter_are_input_errors():
    with pytest.raises(KBInputError, match="unknown approximation"):
        ap.build("octree", walled_map())
    with pytest.raises(KBInputError, match="no parameter"):
        ap.build("grid", walled_map(), max_cell=1.0)
    with pytest.raises(KBValueError, match="positive"):
        ap.build("grid", walled_map(), cell_size=-1)
    with pytest.raises(KBValueError, match="needs a metric map"):
        ap.build("agrid", None)


def test_agrid_lines_follow_the_walls():
    m = walled_map()
    a = ap.build("agrid", m, max_cell=0.5)
    xs = set(np.round(a.xs, 6))
    # both faces of the wall become grid lines
    assert {4.2, 4.3} <= xs
    # a regular 0.5 m grid does not have them
    g = ap.build("grid", m, cell_size=0.5)
    assert not {4.2, 4.3} & set(np.round(g.xs, 6))
    # no interval is longer than max_cell
    assert np.diff(a.xs).max() <= 0.5 + 1e-9 and np.diff(a.ys).max() <= 0.5 + 1e-9


def test_agrid_does_not_cut_at_isolated_occupied_pixels():
    m = walled_map()
    m.data[60, 150] = OCCUPIED  # speckle at x = 7.5
    a = ap.build("agrid", m)
    b = ap.build("agrid", walled_map())
    np.testing.assert_array_equal(a.xs, b.xs)


def test_object_against_a_wall_has_less_bias_with_agrid_than_with_a_fixed_grid():
    m = walled_map()
    agrid, grid = ap.build("agrid", m), ap.build("grid", m, cell_size=0.5)
    # shelves against the wall's right face, at many heights along it
    shelves = [box(4.3, y, 4.7, y + 1.0) for y in np.linspace(0.2, 4.8, 24)]
    bias_agrid = np.mean([ap.structural_bias(agrid, s) for s in shelves])
    bias_grid = np.mean([ap.structural_bias(grid, s) for s in shelves])
    assert bias_agrid < bias_grid


def test_bbox_bias_is_zero_for_axis_aligned_boxes_and_positive_for_rotated_ones():
    a = ap.build("bbox", walled_map())
    assert ap.structural_bias(a, box(1, 1, 2, 1.5)) == pytest.approx(0.0)
    diamond = Polygon([(3, 2), (3.5, 2.5), (3, 3), (2.5, 2.5)])
    assert ap.structural_bias(a, diamond) == pytest.approx(1.0)  # the box is twice the diamond
    assert ap.structural_bias(a, Point(1, 1)) is None


def test_bbox_abstraction_of_the_map_is_its_occupied_components():
    a = ap.build("bbox", walled_map())
    assert a.cells == 1  # walls all touch: one component


def test_measure_reports_compression_and_bias_on_a_generated_world():
    plan = ap.generate_floor_plan(5)
    for method in ap.APPROXIMATIONS:
        r = ap.measure(method, plan.metric, plan.geometries())
        assert r.method == method and r.cells > 0
        assert 0.9 < r.compression < 1.0
        assert len(r.biases) == len(plan.entities)
        assert r.bias_mean >= -1e-9 and r.bias_std >= 0
    grid = ap.measure("grid", plan.metric, plan.geometries(), cell_size=0.5)
    fine = ap.measure("grid", plan.metric, plan.geometries(), cell_size=0.1)
    # a finer grid compresses less and biases less
    assert fine.compression < grid.compression and fine.bias_mean < grid.bias_mean


def test_measure_on_the_real_floor_plan():
    m = load_map(DATA / "floor.yaml")
    truth = {n: Polygon(e["polygon"]) for n, e in json.loads((DATA / "floor_entities.json").read_text()).items()}
    r = ap.measure("agrid", m, truth)
    assert len(r.biases) == len(truth)
    assert r.compression > 0.95
    assert 0.0 < r.bias_mean < 2.0


def test_generated_floor_plans_are_seeded():
    a, b, c = ap.generate_floor_plan(11), ap.generate_floor_plan(11), ap.generate_floor_plan(12)
    np.testing.assert_array_equal(a.metric.data, b.metric.data)
    assert {k: g.wkt for k, g in a.geometries().items()} == {k: g.wkt for k, g in b.geometries().items()}
    assert not np.array_equal(a.metric.data, c.metric.data)


def test_grid_cells_follow_a_rotated_origin():
    m = MetricMap(np.zeros((40, 40), dtype=np.int16), 0.05, (1.0, 0.0, np.pi / 2))
    a = ap.build("grid", m, cell_size=0.5)
    # the grid's x axis points along +y of the map: map point (0.75, 0.25) is grid (0.25, 0.25)
    assert a.cover(Point(0.75, 0.25)) == [(0, 0)]
    assert a.back_project([(0, 0)]).symmetric_difference(box(0.5, 0.0, 1.0, 0.5)).area < 1e-12


def test_render_png_draws_the_map(tmp_path):
    m = walled_map()
    for method in ap.APPROXIMATIONS:
        out = ap.render_png(ap.build(method, m), m, tmp_path / f"{method}.png")
        assert out.stat().st_size > 0
