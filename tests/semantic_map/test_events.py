"""Events (Remark 6.1) and their generators (Alg. 2 speech + pointing, Alg. 3 recognition)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapely.geometry import Point, box

from kbengine.errors import KBInputError
from kbengine.semantic_map.events import (
    SOURCE_RECOGNITION,
    SOURCE_SPEECH_POINTING,
    Event,
    EventLog,
    Recognition,
    absence_event,
    read_events,
    recognition_events,
    segment_points,
    speech_label,
    speech_pointing_event,
)
from kbengine.semantic_map.model import SemanticMap


@pytest.mark.parametrize(
    "text, label",
    [("This is the yellow platform.", "yellow platform"), ("that's a slotted screwdriver", "slotted screwdriver"),
     ("Sandy, this is called the kitchen", "kitchen"), ("box", "box"), ("these are my screwdrivers!", "screwdrivers")],
)
def test_speech_label(text, label):
    assert speech_label(text) == label


def test_segmentation_keeps_the_object_under_the_spot():
    rng = np.random.default_rng(0)
    obj = rng.uniform([2.0, 2.0], [2.3, 2.2], size=(60, 2))
    other = rng.uniform([3.0, 2.0], [3.3, 2.2], size=(60, 2))
    scene = np.vstack([obj, other])
    seg = segment_points(scene, (2.1, 2.1), gap=0.15)
    assert len(seg) == 60 and seg[:, 0].max() <= 2.3
    assert len(segment_points(scene, (8.0, 8.0))) == 0


def test_speech_pointing_event_from_points_or_geometry():
    rng = np.random.default_rng(1)
    obj = rng.uniform([2.0, 2.0], [2.3, 2.2], size=(60, 2))
    e = speech_pointing_event(None, "this is a box", obj, spot=(2.1, 2.1), time=3.0)
    assert e.label == "box" and e.source == SOURCE_SPEECH_POINTING and e.time == 3.0
    assert e.points.shape == (60, 2) and e.geometry.area > 0
    g = speech_pointing_event(None, "the stand", box(0, 0, 1, 1))
    assert g.geometry.equals(box(0, 0, 1, 1))
    assert speech_pointing_event(None, "this is", box(0, 0, 1, 1)) is None
    assert speech_pointing_event(None, "a box", obj, spot=(9.0, 9.0)) is None


def test_recognition_labels_only_known_classes(kb):
    sm = SemanticMap(kb)
    seen = [Recognition("box", box(1, 1, 1.3, 1.3)), Recognition("kettle", box(2, 2, 2.2, 2.2)),
            Recognition("slotted_screwdriver", box(3, 3, 3.25, 3.05), heading=90.0),
            Recognition("box", box(4, 4, 4.3, 4.3), confidence=0.2)]
    events = recognition_events(sm, seen, time=2.0, min_confidence=0.5)
    assert [e.label for e in events] == ["box", "slotted screwdriver"]
    assert all(e.source == SOURCE_RECOGNITION and e.time == 2.0 for e in events)
    assert events[1].heading == 90.0
    kb.add_class("kettle", "object")  # once the class is learned, the robot can recognise it
    assert len(recognition_events(sm, seen)) == 4


def test_events_round_trip_through_json_lines(tmp_path):
    events = [
        Event("box", box(0.1, 0.2, 0.3 + 1e-12, 0.4), "test", 1.5, heading=12.5),
        Event.from_points("stand", np.array([[0.1, 0.1], [1.0 / 3.0, 0.7], [0.9, 0.2]]), "test", 2.0, frame="base"),
        absence_event("sd1", "platform_a", time=3.0),
        Event("tool", Point(1, 2), "oracle", 4.0, entity="sd9"),
    ]
    with EventLog(tmp_path / "log.jsonl") as log:
        for e in events:
            log.record(e)
    back = read_events(tmp_path / "log.jsonl")
    assert back == events
    assert back[0].geometry.equals_exact(events[0].geometry, 0.0)
    assert json.loads((tmp_path / "log.jsonl").read_text().splitlines()[0])["wkt"].startswith("POLYGON")


def test_a_bad_event_line_names_the_line(tmp_path):
    path = tmp_path / "log.jsonl"
    path.write_text(json.dumps(Event("box", Point(0, 0), "t", 0.0).to_dict()) + "\n{\"label\": 1}\nnot json\n")
    with pytest.raises(KBInputError, match=r"log.jsonl:2"):
        read_events(path)
    with pytest.raises(KBInputError, match="cannot read"):
        read_events(tmp_path / "missing.jsonl")


def test_footprint_follows_the_heading():
    from kbengine.semantic_map.events import footprint

    assert footprint((0, 0), (1.2, 0.6), -90.0).bounds == pytest.approx((-0.6, -0.3, 0.6, 0.3))
    assert footprint((0, 0), (1.2, 0.6), 0.0).bounds == pytest.approx((-0.3, -0.6, 0.3, 0.6))
    assert footprint((0, 0), (1.2, 0.6)).bounds == pytest.approx((-0.6, -0.3, 0.6, 0.3))
    assert footprint((2, 3), (0, 0), 45.0).equals(Point(2, 3))
