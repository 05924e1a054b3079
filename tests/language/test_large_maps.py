"""The fast paths of grounding and parsing in large maps (issue 5, bench/grounding.py) give
exactly what the plain paths give (thesis 6.2.1, Alg. 5): the same groundings, candidates,
explanations and questions.

Each test grounds in a seeded map with more than ``LARGE_CLASS`` instances of a class and
compares with the plain computation, switched on by monkeypatching the fast path away.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import qsr
from kbengine.kb import KnowledgeBase
from kbengine.kb.terms import Change
from kbengine.language import parser
from kbengine.language.grounding import (
    GroundingStatus,
    KBView,
    candidates,
    ground,
    make_question,
    questions,
)
from kbengine.language.lexicon import Lexicon
from kbengine.language.parser import parse

N_MUGS = candidates.LARGE_CLASS + 40
N_PLATFORMS = candidates.LARGE_CLASS + 30
N_TABLES = 30
N_DOORS = 8
SIDE = 30.0


@pytest.fixture(scope="module")
def world():
    """A KB and geometry with >LARGE_CLASS mugs and platforms (seeded); mugs stand on the
    first 20 tables only, every tenth platform is yellow, mug_5 is known but not mapped."""
    rng = np.random.default_rng(3)
    kb = KnowledgeBase()
    changes = [Change.tell("is_a", c, p) for c, p in (
        ("platform", "furniture"), ("table", "furniture"), ("furniture", "object"),
        ("mug", "object"), ("box", "object"))]
    changes += [Change.tell("instance_of", "robot", "robot"),
                Change.tell("instance_of", "dan", "person")]
    geometry: dict[str, qsr.Region] = {}
    for cls, count in (("table", N_TABLES), ("platform", N_PLATFORMS), ("door", N_DOORS)):
        for i in range(count):
            name = f"{cls}_{i}"
            x, y = rng.uniform(1, SIDE - 1, size=2)
            changes.append(Change.tell("instance_of", name, cls))
            geometry[name] = qsr.box_region(name, float(x), float(y), 0.8, 0.6)
            if cls == "platform" and i % 10 == 0:
                changes.append(Change.tell("color", name, "yellow"))
    for i in range(N_MUGS):
        name = f"mug_{i}"
        table = f"table_{i % 20}"
        changes += [Change.tell("instance_of", name, "mug"), Change.tell("on", name, table)]
        if i != 5:
            c = geometry[table].geometry.centroid
            geometry[name] = qsr.box_region(name, c.x, c.y, 0.1, 0.1)
    for i in range(5):  # box_0 on table_1, the others on table_2
        name = f"box_{i}"
        changes += [Change.tell("instance_of", name, "box"),
                    Change.tell("on", name, "table_1" if i == 0 else "table_2")]
    changes += [Change.tell("instance_of", "box_9", "box")]  # somewhere unknown
    assert kb.apply(changes).committed
    yield kb, geometry, Lexicon.from_kb(kb)
    kb.close()


def _ground(world, text: str, **kw):
    kb, geometry, lex = world
    kw.setdefault("learn", False)
    result = ground(parse(text, lex), kb, geometry, speaker="dan", **kw)
    return result.to_json()


COMMANDS = (
    "take the mug on table 25",  # a large class, nothing known on the ground
    "take the mug from table 26",
    "take the mug on table 3",
    "go to the yellow platform",  # seeded by the property
    "go to the yellow platform near door 1",
    "go to the platform near door 2",
    "go to the door",  # ambiguous: the question describes the candidates
    "take the box on table 1",  # a small class: the others are dropped, saying where they are
    "take the box on table 7",  # nothing known on table 7: geometry and unknown places
    "go to the door on table 4",
    "bring it to me",  # 'it': the one thing the robot holds, if any
)


@pytest.mark.parametrize("text", COMMANDS)
@pytest.mark.parametrize("use_qsr", [True, False])
def test_counting_a_large_class_instead_of_listing_it_changes_nothing(world, monkeypatch,
                                                                     text, use_qsr):
    fast = _ground(world, text, use_qsr=use_qsr)
    monkeypatch.setattr(candidates.Grounder, "_none_known", lambda self, expr, fi: None)
    assert _ground(world, text, use_qsr=use_qsr) == fast


@pytest.mark.parametrize("text", COMMANDS)
def test_batched_and_joined_queries_change_nothing(world, monkeypatch, text):
    fast = _ground(world, text)
    monkeypatch.setattr(KBView, "prefetch_related", lambda self, rel, grounds: None)
    monkeypatch.setattr(KBView, "prefetch_props", lambda self, entities: None)
    monkeypatch.setattr(KBView, "note_seed_goal", lambda self, names, goal: None)
    monkeypatch.setattr(questions, "locations_of",
                        lambda view, es: {e: questions.location(view, e) for e in es})
    monkeypatch.setattr(KBView, "prefetch_locations", lambda self, entities: None)
    monkeypatch.setattr(KBView, "location_of",
                        lambda self, e: self.locations().get(e, []))
    assert _ground(world, text) == fast


def test_the_large_class_note_counts_the_class(world):
    r = _ground(world, "take the mug on table 25")
    assert f"considered {N_MUGS} mugs" in r["explanations"]["Theme"]
    assert f"none of the {N_MUGS} is known to be on table_25" in r["explanations"]["Theme"]


def test_a_new_name_skips_every_known_and_mapped_name(world):
    kb, geometry, _ = world
    view = KBView(kb)
    g = candidates.Grounder(view, geometry, speaker="dan", robot="robot", use_qsr=True,
                            pointed=None, context={}, fixed={})
    # mug_1 ... mug_{N-1} exist (mug_5 in the KB only): the first free one is mug_N
    assert g.new_name("mug") == f"mug_{N_MUGS}"
    assert g.new_name("mug") == f"mug_{N_MUGS + 1}"  # not twice the same
    assert g.new_name("radio") == "radio_1"
    assert all(view.exists(f"mug_{i}") for i in (1, 5, N_MUGS - 1))
    assert not view.exists(f"mug_{N_MUGS}")


def test_a_changed_map_is_seen_by_the_next_grounding(world):
    kb, geometry, lex = world
    geo = dict(geometry)
    parsed = parse("go to the platform near door 3", lex)
    before = ground(parsed, kb, geo, speaker="dan", learn=False)
    door = geo["door_3"].geometry.centroid
    # platform_7 moves next to door 3 (a new region object, same mapping, same size)
    geo["platform_7"] = qsr.box_region("platform_7", door.x + 0.9, door.y, 0.8, 0.6)
    after = ground(parsed, kb, geo, speaker="dan", learn=False)
    fresh = ground(parsed, kb, dict(geo), speaker="dan", learn=False)
    assert after.to_json() == fresh.to_json()
    assert "platform_7" in (after.candidates.get("Goal", []) + list(after.roles.values()))
    assert before.to_json() != after.to_json()
    # a region added under a new name is seen as well
    geo["platform_x"] = qsr.box_region("platform_x", door.x - 0.9, door.y, 0.8, 0.6)
    assert ground(parsed, kb, geo, speaker="dan", learn=False).to_json() == \
        ground(parsed, kb, dict(geo), speaker="dan", learn=False).to_json()


def test_the_deferred_question_is_the_question_of_the_candidates(world):
    kb, geometry, lex = world
    result = ground(parse("go to the door", lex), kb, geometry, speaker="dan", learn=False)
    assert result.status is GroundingStatus.AMBIGUOUS
    expected = make_question(kb, geometry, "door", result.candidates["Goal"])
    copy = dataclasses.replace(result, message="x")
    assert result.question == expected
    assert copy.question == expected
    result.question = "Which one?"
    assert result.question == "Which one?"


SENTENCES = (
    ("take the mug on table 3", "take the mug on table 12"),
    ("go to the yellow platform near door 1", "go to the yellow table near door 2"),
    ("bring the mug on the platform", "bring the door on the table"),
    ("take the mugs and bring them to the platform", "take the doors and bring them to the table"),
    ("go to the gizmo next to table 3", "go to the wug next to door 2"),
    ("go to the 2 platforms", "go to the 3 tables"),
)


@pytest.mark.parametrize("first, second", SENTENCES)
def test_reused_trees_give_the_parse_of_a_fresh_earley_parse(world, first, second):
    _, _, lex = world
    parser._canonical_trees.cache_clear()
    cold = parse(second, lex).to_json()
    parser._canonical_trees.cache_clear()
    parse(first, lex)  # the same kinds of words: its trees are reused for the second
    warm = parse(second, lex)
    assert warm.to_json() == cold
    toks, _ = parser.tokenize(second, lex, correct=False)
    rendered = " ".join(t.tag for t in toks)
    assert [_shape(t) for t in parser._parse_trees(rendered, "start")] == \
        [_shape(t) for t in parser._parse_trees_direct(rendered, "start")]


def _shape(t):
    """A tree as nested tuples, with every token's kind, value and position and every
    node's span."""
    if isinstance(t, parser.Token):
        return (t.type, str(t), t.start_pos, t.end_pos, t.column, t.end_column)
    if not isinstance(t, parser.Tree):
        return t
    m = t.meta
    span = None if getattr(m, "empty", True) else (m.start_pos, m.end_pos, m.column,
                                                   m.end_column)
    return (str(t.data), span, type(t.children).__name__, [_shape(c) for c in t.children])
