"""The knowledge base of a semantic map (thesis 4.1, Def. 4.1-4.3): hierarchy, queries."""

from __future__ import annotations

import threading

import pytest

from kbengine.errors import KBConsistencyError, KBQueryError, KBSyntaxError, KBValueError
from kbengine.kb import Change, KnowledgeBase, Term, Text, Var


def test_basic_concept_hierarchy_of_figure_4_1(kb):
    for cls, parent in [("physical_thing", "thing"), ("abstract_thing", "thing"),
                        ("location", "physical_thing"), ("object", "physical_thing"),
                        ("connecting_architecture", "physical_thing"),
                        ("person", "physical_thing"), ("affordance", "abstract_thing"),
                        ("room", "location"), ("door", "connecting_architecture")]:
        assert kb.holds("is_a", cls, parent)
    for spatial in ("size", "position", "shape", "bounding_box"):
        assert kb.subclass_of(spatial, "abstract_thing")
    assert not kb.subclass_of("object", "abstract_thing")
    assert kb.violations() == []


def test_subclass_of_is_strict_and_kind_of_reflexive(kb):
    assert not kb.subclass_of("object", "object")
    assert kb.kind_of("object", "object")
    assert kb.subclass_of("room", "thing")


def test_subclass_of_follows_every_assert_and_retract(kb):
    kb.add_class("furniture", "object")
    kb.add_class("platform", "furniture")
    assert kb.subclass_of("platform", "physical_thing")
    assert [r["D"] for r in kb.ask("subclass_of", Var("D"), "furniture")] == ["platform"]
    kb.retract("is_a", "platform", "furniture")
    kb.add_class("platform", "location")
    assert not kb.subclass_of("platform", "furniture")
    assert not kb.subclass_of("platform", "object")
    assert kb.subclass_of("platform", "location")
    assert kb.ask("subclass_of", Var("D"), "furniture") == []


def test_mall_example_of_section_4_1_1(mall):
    kb = mall
    assert kb.holds("has_advertisement", "shop_1", "ad_1")
    assert kb.type_of("shop_1") == ["shop", "location", "physical_thing", "thing"]
    assert kb.instances("location") == ["corridor_1", "shop_1"]
    rows = kb.ask_text("connects(D, S), instance_of(S, shop), connects(D, C), "
                       "instance_of(C, corridor)")
    assert rows == [{"D": "door_1", "S": "shop_1", "C": "corridor_1"}]
    with pytest.raises(KBConsistencyError) as err:
        kb.tell("has_advertisement", "corridor_1", "ad_1")
    assert err.value.violations[0].kind == "domain"
    assert "corridor_1 is not known to be a shop" in str(err.value)
    assert not kb.holds("has_advertisement", "corridor_1", "ad_1")


def test_properties_as_prop_and_as_named_goal(kb):
    kb.add_instance("platform_a", "object")
    kb.set_property("platform_a", "color", "yellow")
    assert kb.ask_text("color(platform_a, yellow)") == [{}]
    assert kb.ask_text("color(platform_a, red)") == []
    assert kb.ask("color", Var("E"), Var("C")) == [{"E": "platform_a", "C": "yellow"}]
    kb.set_property("platform_a", "color", "red")  # replaces
    assert kb.properties("platform_a") == {"color": "red"}
    kb.tell("weight", "platform_a", 2.5)
    assert kb.ask_one("prop", "platform_a", "weight", Var("W")) == {"W": 2.5}


def test_strict_text_queries_catch_unknown_property_keys(kb):
    kb.add_instance("platform_a", "object")
    kb.set_property("platform_a", "color", "yellow")
    assert kb.ask_text("colour(platform_a, yellow)") == []  # lenient: just no solution
    with pytest.raises(KBQueryError, match="no entity has this property"):
        kb.ask_text("colour(platform_a, yellow)", strict=True)
    assert kb.ask_text("\\+ color(platform_a, red)", strict=True) == [{}]
    assert kb.ask_text("colour(platform_a, yellow)") == []  # strictness does not stick


def test_values_round_trip_with_their_types(kb):
    kb.add_instance("e", "object")
    values = {"atom": "yellow", "text": Text("yellow"), "int": -7, "big": 2**80,
              "float": 0.1, "list": [1, "a", Text("b"), [2.5]],
              "term": Term("point", (1, 2))}
    for key, value in values.items():
        kb.set_property("e", key, value)
    props = kb.properties("e")
    assert props == values
    assert isinstance(props["text"], Text) and not isinstance(props["atom"], Text)
    assert isinstance(props["int"], int) and isinstance(props["float"], float)


def test_ask_shares_named_variables(kb):
    kb.add_instance("a", "object")
    kb.add_instance("b", "object")
    kb.tell("on", "a", "b")
    assert kb.ask("on", Var("X"), Var("X")) == []
    assert kb.ask("on", Var("X"), Var("Y")) == [{"X": "a", "Y": "b"}]
    assert kb.count("instance_of", Var("_"), "object") == 2
    assert kb.holds("on", "a", Var("_"))
    assert kb.ask_one("on", "b", Var("_")) is None


def test_violation_kinds_each_explained_in_words(kb):
    kb.declare_disjoint("location", "object")
    kb.declare_relation("owned_by", "object", "person", functional=True)
    kb.add_instance("alice", "person")
    kb.add_instance("bob", "person")
    kb.add_instance("mug", "object")
    kb.add_instance("box", "object")
    cases = [
        ([Change.tell("instance_of", "x", "nonexistent")], "unknown_class",
         "nonexistent is not a known class"),
        ([Change.tell("is_a", "a1", "b1"), Change.tell("is_a", "b1", "a1")], "is_a_cycle",
         "a1, b1 form an is_a cycle"),
        ([Change.tell("instance_of", "mug", "room")], "disjoint_instance",
         "mug cannot be both a location and a object"),
        ([Change.tell("owned_by", "mug", "alice"), Change.tell("owned_by", "mug", "bob")],
         "functional", "mug has more than one owned_by"),
        ([Change.tell("on", "mug", "box"), Change.tell("in", "mug", "box")],
         "multiple_supports", "mug cannot be at two places at once"),
        ([Change.tell("on", "mug", "box"), Change.tell("not_on", "mug", "box")],
         "contradiction", "not found"),
        ([Change.tell("owned_by", "alice", "bob")], "domain", "alice is not known to be a object"),
        ([Change.tell("owned_by", "mug", "box")], "range", "box is not known to be a person"),
        ([Change.tell("is_a", "hybrid", "room"), Change.tell("is_a", "hybrid", "object")],
         "disjoint_class", "hybrid is under both location and object"),
    ]
    before = kb.facts()
    for changes, kind, words in cases:
        result = kb.apply(changes)
        assert not result.committed, kind
        kinds = {v.kind for v in result.violations}
        assert kind in kinds, (kind, result.violations)
        assert any(words in v.message for v in result.violations), result.violations
        assert kb.facts() == before
    assert kb.violations() == []


def test_unchecked_changes_show_up_in_the_full_check(kb):
    kb.apply([Change.tell("instance_of", "x", "nothing_like_it")], check=False)
    violations = kb.violations()
    assert [v.kind for v in violations] == ["unknown_class"]
    assert not kb.is_consistent()


def test_bad_calls_raise_kb_errors_with_the_prolog_message(kb):
    with pytest.raises(KBValueError, match="must be ground"):
        kb.tell("on", Var("X"), "b")
    with pytest.raises(KBQueryError, match="halt/0"):
        kb.ask_text("halt")
    with pytest.raises(KBQueryError, match="assertz/1"):
        kb.ask_text("assertz(on(a, b))")
    with pytest.raises(KBSyntaxError, match="Syntax error"):
        kb.ask_text("on(a, ")
    with pytest.raises(KBValueError):
        kb.tell("type_of", "a", "b")  # derived, not stored
    with pytest.raises(KBValueError):
        kb.add_class("Bad Name", "object")
    with pytest.raises(KBValueError, match="Arguments are not sufficiently"):
        kb.ask_text("X < 3")
    with pytest.raises(KBValueError, match="number"):
        kb.ask_text("2 ** 100000000 > 1")


def test_knowledge_bases_do_not_share_state():
    a, b = KnowledgeBase(), KnowledgeBase()
    try:
        a.add_class("gadget", "object")
        a.add_instance("g1", "gadget")
        assert b.instances() == []
        assert "gadget" not in b.classes()
        assert not b.subclass_of("gadget", "object") if "gadget" in b.classes() else True
        b.add_class("gadget", "location")
        assert a.subclass_of("gadget", "object") and not a.subclass_of("gadget", "location")
        assert b.subclass_of("gadget", "location")
    finally:
        a.close()
        b.close()


def test_closed_kb_is_forgotten_by_prolog():
    a = KnowledgeBase()
    a.add_instance("ghost", "object")
    module = a.module
    a.close()
    fresh = KnowledgeBase()
    assert fresh.module != module and fresh.instances() == []
    fresh.close()


def test_many_threads_share_one_kb(kb):
    kb.add_class("widget", "object")
    errors: list[BaseException] = []

    def work(i: int) -> None:
        try:
            for j in range(30):
                kb.add_instance(f"w{i}_{j}", "widget")
                assert kb.holds("type_of", f"w{i}_{j}", "object")
                kb.ask("instance_of", Var("E"), "widget")
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert len(kb.instances("widget")) == 120


def test_affordances_and_geometry_are_stored_as_data(kb):
    kb.add_instance("handle", "object")
    kb.add_affordance("handle", "grasp_1", {"signature": [0.1, 0.2, 0.3],
                                            "descriptor": Text("pull"), "gain": 2})
    assert kb.affordances("handle") == {
        "grasp_1": {"descriptor": Text("pull"), "gain": 2, "signature": [0.1, 0.2, 0.3]}}
    kb.set_geometry("handle", 1.0, 2.0, 90.0, 2.0, 1.0)
    assert kb.geometry("handle") == (1.0, 2.0, 90.0, 2.0, 1.0)
    box = kb.ask_one("bounding_box", "handle", Var("X0"), Var("Y0"), Var("X1"), Var("Y1"))
    # heading 90: the front faces +y, so the 2 m width runs along x and the 1 m depth along y
    assert box == pytest.approx({"X0": 0.0, "Y0": 1.5, "X1": 2.0, "Y1": 2.5})


def test_transaction_context_commits_or_rolls_back(kb):
    kb.add_instance("box", "object")
    with kb.transaction() as tx:
        tx.add_instance("mug", "object")
        tx.tell("on", "mug", "box")
    assert tx.result is not None and tx.result.committed
    assert kb.holds("on", "mug", "box")
    with kb.transaction() as tx:
        tx.retract("on", "mug", Var("_"))
        tx.tell("in", "mug", "nowhere")
    assert not tx.result.committed
    assert kb.holds("on", "mug", "box") and not kb.holds("in", "mug", Var("_"))
    with pytest.raises(RuntimeError), kb.transaction() as tx:
        tx.tell("on", "box", "mug")
        raise RuntimeError("discard")
    assert not kb.holds("on", "box", "mug")


def test_retract_counts_and_relation_retract_cascades(kb):
    kb.declare_relation("likes", "person", "object")
    kb.add_instance("p", "person")
    kb.add_instance("o1", "object")
    kb.add_instance("o2", "object")
    kb.tell("likes", "p", "o1")
    kb.tell("likes", "p", "o2")
    assert kb.retract("likes", "p", Var("_")) == 2
    kb.tell("likes", "p", "o1")
    assert kb.retract("relation", "likes", Var("_"), Var("_")) == 2
    assert not any(name == "likes" for name, _ in kb.facts())
