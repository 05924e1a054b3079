"""Loading a scenario's [knowledge] section (docs/scenario.md "Knowledge vocabulary")."""

from __future__ import annotations

import pytest

from kbengine.errors import KBInputError
from kbengine.kb import KnowledgeBase
from kbengine.scenario.knowledge import load_knowledge

SECTION = {
    "classes": [["slotted_screwdriver", "screwdriver"], ["screwdriver", "tool"],
                ["tool", "object"], ["platform", "furniture"], ["furniture", "object"]],
    "known": ["platform_a", "platform_b", "platform_c"],
    "facts": ["usually_stores(platform_a, slotted_screwdriver)"],
    "words": {"platform": ["stand", "shelf"]},
}
ENTITIES = [
    {"name": "platform_a", "class": "platform", "center": [1.0, 5.2], "size": [1.2, 0.6],
     "heading": -90, "color": "yellow"},
    {"name": "platform_b", "class": "platform", "center": [4.0, 5.2], "size": [1.2, 0.6]},
    {"name": "platform_c", "class": "platform", "center": [7.0, 5.2], "size": [1.2, 0.6]},
    {"name": "sd1", "class": "slotted_screwdriver", "on": "platform_b"},
    {"name": "box_1", "class": "box", "on": "platform_c"},
]
PEOPLE = [{"name": "daniele", "pose": [4.0, 1.0, 90], "attention": False}]


def test_the_spec_example_loads():
    kb = KnowledgeBase()
    load_knowledge(kb, SECTION, entities=ENTITIES, people=PEOPLE)
    assert kb.ask_text("color(platform_a, yellow)") == [{}]
    assert kb.ask_text("usually_stores(platform_a, slotted_screwdriver)") == [{}]
    assert kb.instances("platform") == ["platform_a", "platform_b", "platform_c"]
    assert kb.instances("person") == ["daniele"]
    assert kb.holds("instance_of", "robot", "robot")
    assert not kb.holds("instance_of", "sd1", Var_()) and "sd1" not in kb.instances()
    assert kb.words("platform") == [("stand", "platform"), ("shelf", "platform")]
    assert kb.geometry("platform_a") == (1.0, 5.2, -90.0, 1.2, 0.6)
    assert kb.subclass_of("slotted_screwdriver", "object")
    kb.close()


def Var_():  # noqa: N802
    from kbengine.kb import Var

    return Var("_")


def test_known_all_includes_placements_between_known_entities():
    kb = KnowledgeBase()
    section = dict(SECTION, known="all", classes=SECTION["classes"] + [["box", "object"]])
    load_knowledge(kb, section, entities=ENTITIES, people=PEOPLE)
    assert kb.holds("on", "sd1", "platform_b")
    assert kb.ask_text("instance_of(B, box), on(B, platform_c)") == [{"B": "box_1"}]
    kb.close()


@pytest.mark.parametrize("section,match", [
    ({"facts": ["on(X, platform_a)"]}, "must be ground"),
    ({"facts": ["on(a, b) :- true"]}, "a rule or directive is not a fact"),
    ({"facts": [":- halt"]}, "a rule or directive is not a fact"),
    ({"facts": ["halt"]}, "kb_fact"),
    ({"facts": ["on(a, b), on(c, d)"]}, "not a fact"),
    ({"facts": ["on(a"]}, "Syntax error"),
    ({"facts": ["type_of(a, b)"]}, "derived_predicate"),
    ({"classes": [["a", "b", "c"]]}, r"knowledge.classes\[0\]"),
    ({"classes": [["gizmo", "nonexistent"]]}, "nonexistent is not a known class"),
    ({"known": ["nobody"]}, "no world entity named nobody"),
    ({"known": 3}, "known"),
    ({"words": {"platform": [3]}}, "words.platform"),
    ({"bogus": 1}, "unknown keys"),
    ({"known": ["sd1"]}, "slotted_screwdriver is not a known class"),
])
def test_bad_knowledge_is_refused_with_a_clear_message_and_nothing_loads(section, match):
    kb = KnowledgeBase()
    with pytest.raises(KBInputError, match=match):
        load_knowledge(kb, section, entities=ENTITIES, people=PEOPLE)
    assert kb.instances() == []
    kb.close()
