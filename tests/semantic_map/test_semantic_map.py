"""The semantic map SM = (R, M, P) as one folder (thesis Def. 4.2)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapely.geometry import Point, box

from kbengine.errors import KBInputError, KBValueError
from kbengine.kb import KnowledgeBase, Var
from kbengine.semantic_map.events import Event
from kbengine.semantic_map.frames import Transform2D
from kbengine.semantic_map.metric_map import load_map
from kbengine.semantic_map.model import SemanticMap, fact_text
from kbengine.semantic_map.phi_ism import process_event


def populated(kb, metric) -> SemanticMap:
    sm = SemanticMap(kb, metric, approximation="agrid", approximation_params={"max_cell": 0.4})
    sm.frames.set("base", Transform2D(1.0, 2.0, 30.0))
    kb.add_class("kettle", "object")
    kb.add_word("boiler", "kettle")
    process_event(sm, Event("yellow platform", box(1.4, 4.4, 2.6, 5.0), "test", 0.0, entity="platform_a", heading=-90.0))
    process_event(sm, Event.from_points("boiler", np.array([[2.0, 4.6], [2.2, 4.6], [2.1, 4.8]]), "test", 1.0))
    process_event(sm, Event("box", Point(6.0, 1.0), "test", 2.0))
    return sm


def test_save_and_load_give_the_same_semantic_map(kb, metric, tmp_path):
    sm = populated(kb, metric)
    folder = sm.save(tmp_path / "sm")
    assert {p.name for p in folder.iterdir()} == {"semantic_map.json", "knowledge.json", "map.yaml", "map.pgm"}
    back = SemanticMap.load(folder)
    assert back.same_as(sm)
    assert back.approximation == "agrid" and back.approximation_params == {"max_cell": 0.4}
    assert back.kb.holds("color", "platform_a", "yellow") and back.kb.holds("on", "kettle_1", "platform_a")
    assert back.kb.words("kettle") == [("boiler", "kettle")]
    # the metric map folder is a ROS map
    np.testing.assert_array_equal(load_map(folder / "map.yaml").data, metric.data)
    # new names continue where the saved map stopped
    assert back.new_name("kettle") == "kettle_2"
    back.kb.close()


def test_a_changed_map_is_not_the_same(kb, metric, tmp_path):
    sm = populated(kb, metric)
    back = SemanticMap.load(sm.save(tmp_path / "sm"))
    process_event(back, Event("box", Point(3.0, 1.0), "test", 3.0))
    assert not back.same_as(sm)
    back.kb.close()


def test_loading_a_bad_folder_is_one_clear_error(tmp_path):
    with pytest.raises(KBInputError, match="not a semantic map folder"):
        SemanticMap.load(tmp_path)
    (tmp_path / "semantic_map.json").write_text("{not json")
    with pytest.raises(KBInputError, match="cannot read"):
        SemanticMap.load(tmp_path)
    (tmp_path / "semantic_map.json").write_text(json.dumps({"version": 1, "entities": [{"name": "x"}]}))
    with pytest.raises(KBInputError, match="malformed"):
        SemanticMap.load(tmp_path)


def test_a_map_without_a_metric_map_uses_a_fixed_grid(tmp_path):
    kb = KnowledgeBase()
    sm = SemanticMap(kb)
    assert sm.approximation == "grid"
    with pytest.raises(KBValueError, match="needs a metric map"):
        SemanticMap(kb, approximation="agrid")
    back = SemanticMap.load(sm.save(tmp_path / "empty"))
    assert back.metric is None and back.same_as(sm)
    kb.close()
    back.kb.close()


def test_entities_known_only_from_the_kb_get_a_footprint(kb, metric):
    kb.add_instance("platform_c", "platform")
    kb.set_geometry("platform_c", 4.0, 3.0, 90.0, 1.2, 0.6)
    sm = SemanticMap(kb, metric)
    assert sm.sync_from_kb() == ["platform_c"]
    g = sm.geometry("platform_c")
    assert g.area == pytest.approx(0.72)
    x0, y0, x1, y1 = g.bounds  # heading 90: the 1.2 m front face runs along x
    assert (round(x1 - x0, 6), round(y1 - y0, 6)) == (1.2, 0.6)
    assert kb.ask_one("bounding_box", "platform_c", *[Var(v) for v in ("A", "B", "C", "D")]) == {
        "A": pytest.approx(x0), "B": pytest.approx(y0), "C": pytest.approx(x1), "D": pytest.approx(y1)}


def test_regions_for_spatial_reasoning(kb, metric):
    qsr = pytest.importorskip("qsr")
    if not hasattr(qsr, "Region"):
        pytest.skip("qsr.Region not available yet")
    sm = populated(kb, metric)
    regions = sm.regions()
    assert regions["platform_a"].heading == -90.0 and regions["platform_a"].geometry.equals(sm.geometry("platform_a"))


def test_fact_text_quotes_what_is_not_a_name():
    assert fact_text(("color", "platform_a", "yellow")) == "color(platform_a, yellow)"
    assert fact_text(("in_cell", "e", [1, 2])) == "in_cell(e, [1, 2])"
    assert fact_text(("label", "e", "Hello world")) == "label(e, 'Hello world')"


def test_reapproximating_after_the_map_changed_rewrites_the_cells(kb, metric):
    from kbengine.semantic_map.metric_map import OCCUPIED

    sm = SemanticMap(kb, metric)
    process_event(sm, Event("box", box(3.0, 2.0, 3.3, 2.3), "test", 0.0, entity="box_a"))
    new = metric.data.copy()
    new[:, 62:64] = OCCUPIED  # a new wall at x = 3.1 m cuts the A-Grid there
    from kbengine.semantic_map.metric_map import MetricMap

    assert sm.set_metric(MetricMap(new, metric.resolution, metric.origin)).committed
    cells = [tuple(b["C"]) for b in kb.ask("in_cell", "box_a", Var("C"))]
    assert sorted(cells) == sorted(sm.abstraction.cover(box(3.0, 2.0, 3.3, 2.3)))
    assert sm.back_project("box_a").covers(box(3.0, 2.0, 3.3, 2.3))
    assert 3.1 in set(np.round(sm.abstraction.xs, 6))
