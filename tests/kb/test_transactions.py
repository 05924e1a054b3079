"""Transactions (thesis 6.1, Alg. 1: check consistency, roll back on conflict)."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kbengine.kb import Change, KnowledgeBase, Var

ENTITIES = ["e1", "e2", "e3", "r1"]
CLASSES = ["object", "room", "person", "furniture", "ghost_class", "thing"]

change_strategy = st.one_of(
    st.builds(lambda e, c: Change.tell("instance_of", e, c),
              st.sampled_from(ENTITIES), st.sampled_from(CLASSES)),
    st.builds(lambda e: Change.retract("instance_of", e, Var("_")), st.sampled_from(ENTITIES)),
    st.builds(lambda r, a, b: Change.tell(r, a, b),
              st.sampled_from(["on", "in", "at", "held_by", "not_on"]),
              st.sampled_from(ENTITIES), st.sampled_from(ENTITIES)),
    st.builds(lambda r, a: Change.retract(r, a, Var("_")),
              st.sampled_from(["on", "in", "at"]), st.sampled_from(ENTITIES)),
    st.builds(lambda a, b: Change.tell("is_a", a, b),
              st.sampled_from(["furniture", "gadget", "room"]), st.sampled_from(CLASSES)),
    st.builds(lambda e, v: Change.tell("color", e, v),
              st.sampled_from(ENTITIES), st.sampled_from(["red", "blue"])),
    st.builds(lambda a, b: Change.tell("disjoint", a, b),
              st.sampled_from(["object", "furniture", "gadget"]),
              st.sampled_from(["room", "person", "furniture"])),
    st.builds(lambda a: Change.retract("is_a", a, Var("_")),
              st.sampled_from(["furniture", "gadget", "room", "person"])),
    st.builds(lambda d, r: Change.tell("relation", "likes", d, r),
              st.sampled_from(["object", "person", "ghost_class"]),
              st.sampled_from(["object", "room", "class"])),
    st.builds(lambda a, b: Change.tell("likes", a, b),
              st.sampled_from(ENTITIES), st.sampled_from(ENTITIES + ["furniture"])),
    st.just(Change.tell("functional", "on")),
    st.just(Change.tell("functional", "likes")),
)


def _base() -> KnowledgeBase:
    kb = KnowledgeBase()
    kb.add_class("furniture", "object")
    for e, c in [("e1", "object"), ("e2", "furniture"), ("r1", "room")]:
        kb.add_instance(e, c)
    kb.tell("on", "e1", "e2")
    kb.tell("at", "e1", "r1")
    kb.declare_relation("likes", "physical_thing", "physical_thing")
    return kb


def _state(kb: KnowledgeBase) -> list:
    return [repr(f) for f in kb.facts()]  # in Prolog clause order: "exactly as before"


def _answers(kb: KnowledgeBase) -> tuple:
    # as sets: a recomputed table may list its answers in another order
    return (sorted(map(repr, kb.ask("subclass_of", Var("C"), Var("D")))),
            sorted(map(repr, kb.ask("type_of", Var("E"), Var("C")))))


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(change_strategy, min_size=1, max_size=6))
def test_rollback_leaves_the_kb_exactly_as_before(changes):
    kb = _base()
    try:
        before, answers = _state(kb), _answers(kb)
        result = kb.apply(changes)
        if result.committed:
            assert kb.violations() == []          # the incremental check missed nothing
        else:
            assert result.violations
            assert _state(kb) == before
            assert _answers(kb) == answers         # tables were invalidated back too
    finally:
        kb.close()


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(change_strategy, min_size=1, max_size=6))
def test_incremental_check_finds_what_the_full_check_finds(changes):
    kb = _base()
    try:
        result = kb.apply(changes, check=False)
        full = {(v.kind, repr(v.details)) for v in kb.violations()}
        incremental = kb._call("kb_check_changes",
                               [Change_term(c) for c in result.changes])
        found = {(v.args[0], repr(tuple(v.args[1]))) for v in incremental}
        assert found == full
    finally:
        kb.close()


def Change_term(c: Change):  # noqa: N802 - mirrors kb._change_term
    from kbengine.kb.engine import _change_term

    return _change_term(c)


def test_apply_reports_only_effective_changes():
    kb = _base()
    try:
        result = kb.apply([Change.tell("on", "e1", "e2"), Change.tell("color", "e1", "red")])
        assert result.committed
        assert result.changes == (Change("tell", "prop", ("e1", "color", "red")),)
    finally:
        kb.close()
