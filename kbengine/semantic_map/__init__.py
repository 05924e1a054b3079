"""The semantic map SM = (R, M, P) -- thesis ch. 4 and 6.1.

Reference frames R (:mod:`~.frames`), the metric map M (:mod:`~.metric_map`), the
approximations of M_s (:mod:`~.approximation`: bounding boxes, grid, A-Grid), the map itself
(:mod:`~.model`), its facts P (:mod:`~.facts`), perception events (:mod:`~.events`), label
matching (:mod:`~.labels`), phi_ISM (:mod:`~.phi_ism`) and map comparison (:mod:`~.compare`).
"""

from kbengine.semantic_map.compare import SemanticMapDelta, compare
from kbengine.semantic_map.events import Event, EventLog, Perception, Recognition, absence_event
from kbengine.semantic_map.facts import Fact, dry_run, kb_dump, kb_facts, kb_restore
from kbengine.semantic_map.frames import MAP_FRAME, FrameTree, Transform2D
from kbengine.semantic_map.labels import COLOUR_WORDS, LabelMatch, match_label, singular_forms
from kbengine.semantic_map.metric_map import MetricMap, load_map, save_map
from kbengine.semantic_map.model import EntityGeometry, SemanticMap, fact_text
from kbengine.semantic_map.phi_ism import (
    MappingConfig,
    MappingResult,
    MappingStatus,
    OnlineMapper,
    Recovery,
    phi_ism,
    process_event,
    replay,
)

__all__ = [
    "COLOUR_WORDS", "MAP_FRAME", "EntityGeometry", "Event", "EventLog", "Fact", "FrameTree",
    "LabelMatch", "MappingConfig", "MappingResult", "MappingStatus", "MetricMap", "OnlineMapper",
    "Perception", "Recognition", "Recovery", "SemanticMap", "SemanticMapDelta", "Transform2D",
    "absence_event", "compare", "dry_run", "fact_text", "kb_dump", "kb_facts", "kb_restore",
    "load_map", "match_label", "phi_ism", "process_event", "replay", "save_map", "singular_forms",
]
