"""Property tests of phi_ISM: consistency, rejected events, replay (thesis Alg. 4, Def. 4.6)."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import box

from kbengine.kb import Var
from kbengine.semantic_map import (
    MappingConfig,
    MappingStatus,
    Recovery,
    kb_facts,
    phi_ism,
    process_event,
    replay,
)
from kbengine.semantic_map.events import Event, EventLog, absence_event, read_events
from kbengine.semantic_map.model import SemanticMap
from tests.semantic_map.conftest import make_kb, make_metric

LABELS = [
    "box", "boxes", "platform", "the yellow platform", "red platform", "stand", "slotted screwdriver",
    "screwdriver", "tool", "kettle", "platform a", "blue box", "a table", "sd1", "",
]
PLACES = ["platform_a", "box_1", "platform_1", "nowhere"]


@st.composite
def events(draw):
    kind = draw(st.sampled_from(["see", "see", "see", "absent"]))
    t = float(draw(st.integers(0, 100)))
    if kind == "absent":
        return absence_event(draw(st.sampled_from(LABELS)), draw(st.sampled_from(PLACES)), time=t)
    # a coarse lattice of places, so that events often fall on known entities
    x = draw(st.integers(2, 12)) / 2 + draw(st.sampled_from([0.0, 0.1]))
    y = draw(st.integers(2, 8)) / 2
    w = draw(st.sampled_from([0.1, 0.3, 1.2]))
    d = draw(st.sampled_from([0.1, 0.6]))
    entity = draw(st.sampled_from([None, None, "platform_a", "sd1"]))
    label = "platform" if entity == "platform_a" else draw(st.sampled_from(LABELS))
    return Event(label, box(x, y, x + w, y + d), "hypothesis", t, entity=entity)


def fresh(functional_colour: bool) -> SemanticMap:
    kb = make_kb()
    kb.declare_disjoint("furniture", "tool")  # so that some events contradict the map
    if functional_colour:
        kb.declare_relation("color", "physical_thing", "literal", functional=True)
    return SemanticMap(kb, make_metric())


SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.lists(events(), max_size=12), st.booleans(), st.sampled_from(list(Recovery)))
def test_random_event_sequences_never_leave_the_kb_inconsistent(stream, functional, recovery):
    sm = fresh(functional)
    config = MappingConfig(recovery=recovery)
    for e in stream:
        facts_before = kb_facts(sm.kb)
        geometry_before = {n: r.geometry.wkb for n, r in sm.entities.items()}
        result = process_event(sm, e, config)
        assert sm.kb.is_consistent(), (e, result)
        if not result.committed:
            # a rejected, unmatched or asked-about event changes nothing
            assert result.status in (MappingStatus.REJECTED, MappingStatus.UNMATCHED, MappingStatus.ASKED)
            assert kb_facts(sm.kb) == facts_before
            assert {n: r.geometry.wkb for n, r in sm.entities.items()} == geometry_before
        # every entity with M_s is an instance in the KB with exactly one pose
        for name in sm.entities:
            assert sm.kb.holds("instance", name)
            assert sm.kb.count("pose", name, Var("X"), Var("Y"), Var("H")) == 1
    sm.kb.close()


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow,
          HealthCheck.function_scoped_fixture])
@given(st.lists(events(), min_size=1, max_size=10))
def test_a_recorded_session_replays_to_the_same_semantic_map(tmp_path_factory, stream):
    folder = tmp_path_factory.mktemp("session")
    log_path = folder / "events.jsonl"
    live = fresh(True)
    with EventLog(log_path) as log:
        for e in stream:
            phi_ism(live, [e], log=log)
    recorded = read_events(log_path)
    assert recorded == stream
    again = fresh(True)
    replay(again, recorded)
    assert again.same_as(live)
    live.kb.close()
    again.kb.close()
