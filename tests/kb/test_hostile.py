"""Hostile strings are data, never code (ARCHITECTURE principles; issue 2)."""

from __future__ import annotations

import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kbengine.errors import KBError, KBValueError
from kbengine.kb import Change, KnowledgeBase, Text, Var, export_rdf, import_rdf
from kbengine.kb.terms import is_name, quote
from kbengine.scenario.knowledge import load_knowledge

HOSTILE = [
    "'", '"', "it's", "), halt, (", "'), halt, ('", '"), halt, ("', ":- halt.",
    "a :- shell('touch /tmp/pwned')", "line\nbreak", "back\\slash", "\\'", "tab\tand\r",
    "ünïcödé 中文 🤖", "nul\x00byte", "X", "_", "[]", "'[]'", "{|html||<b>|}", "0'a",
    "x" * 10_000, "% comment", "/* open", "end.", ".", "\\", "a\\nb",
]


@pytest.fixture
def hostile_kb():
    kb = KnowledgeBase()
    kb.add_class("box", "object")
    yield kb
    kb.close()


def _alive_and_untouched(kb: KnowledgeBase, expected_instances: int) -> None:
    assert len(kb.instances()) == expected_instances
    assert not os.path.exists("/tmp/pwned")


@pytest.mark.parametrize("s", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_string_round_trips_through_every_entry_point(hostile_kb, s, tmp_path):
    kb = hostile_kb
    kb.add_instance(s, "box")                               # entity name
    kb.set_property(s, "label", s)                          # atom value
    kb.set_property(s, "note", Text(s))                     # string value
    kb.add_word(s, s)                                       # word and target
    assert kb.instances("box") == [s]
    assert kb.properties(s) == {"label": s, "note": Text(s)}
    assert kb.words(s) == [(s, s)]
    assert kb.ask("label", Var("E"), s) == [{"E": s}]
    assert kb.holds("instance_of", s, "box")
    assert kb.type_of(s)[0] == "box"
    # through the one audited quoting function into ask_text
    rows = kb.ask_text(f"instance_of(E, box), note(E, {quote(Text(s))}), E == {quote(s)}")
    assert rows == [{"E": s}]
    assert kb.ask_text(f"X = {quote(s)}") == [{"X": s}]
    # a hostile goal text is refused or just data, never executed
    try:
        kb.ask_text(s)
    except KBError:
        pass
    # as a fact text (scenario knowledge): refused or stored as data
    try:
        kb.parse_fact(s)
    except KBError:
        pass
    # journal and RDF keep it exactly
    kb2 = KnowledgeBase(tmp_path / "j")
    kb2.apply([c for c in _changes_of(kb)])
    kb2.close()
    kb3 = KnowledgeBase(tmp_path / "j")
    assert sorted(map(repr, kb3.facts())) == sorted(map(repr, kb.facts()))
    for fmt, name in [("turtle", "k.ttl"), ("rdfxml", "k.rdf")]:
        export_rdf(kb, tmp_path / name, fmt)
        kb4 = KnowledgeBase()
        import_rdf(kb4, tmp_path / name)
        assert kb4.properties(s) == {"label": s, "note": Text(s)}, fmt
        assert kb4.words(s) == [(s, s)], fmt
        kb4.close()
    kb3.close()
    # the other entry points
    assert kb.count("label", Var("E"), s) == 1
    assert kb.ask_one("note", s, Var("N")) == {"N": Text(s)}
    with kb.transaction() as tx:
        tx.set_property(s, "copy", s)
        tx.set_geometry(s, 1.0, 2.0)
    assert tx.result is not None and tx.result.committed
    assert kb.properties(s)["copy"] == s and kb.geometry(s) == (1.0, 2.0, 0.0, 0.0, 0.0)
    kb.add_instance(s + "#aff", "affordance")
    kb.add_affordance(s, s + "#aff", {"descriptor": Text(s), "name": s})
    assert kb.affordances(s) == {s + "#aff": {"descriptor": Text(s), "name": s}}
    rejected = kb.apply([Change.tell("on", s, "nowhere")])
    assert not rejected.committed and any(s in v.message for v in rejected.violations)
    if not is_name(s):  # class and relation names must be names; anything else refused
        with pytest.raises(KBValueError):
            kb.add_class(s, "object")
        with pytest.raises(KBValueError):
            kb.declare_relation(s, "object", "object")
    assert kb.retract("copy", s, Var("_")) == 1
    _alive_and_untouched(kb, 2)
    fresh = KnowledgeBase()
    load_knowledge(fresh,
        {"classes": [["box", "object"]], "known": "all", "words": {s: [s]},
         "facts": [f"lexical_reference({quote(s)}, {quote(s)})", f"tag({quote(s)}, {quote(s)})"]},
        entities=[{"name": s, "class": "box", "color": s}])
    assert fresh.properties(s) == {"color": s, "tag": s}
    assert fresh.words(s) == [(s, s)]
    fresh.close()


def _changes_of(kb):
    return [Change.tell(pred, *args) for pred, args in kb.facts()]


@pytest.mark.parametrize("goal", [
    "halt", "shell('touch /tmp/pwned')", "true, halt", "(true ; halt)", "\\+ halt",
    "findall(X, halt, L)", "call(halt)", "assertz(instance_of(x, box))",
    "retract(instance_of(_, _))", "on(a, b) :- halt", "X = 1, X", "forall(true, halt)",
    "aggregate_all(count, shell(ls), N)", "{|sh||ls|}", "consult('/etc/passwd')",
    "open('/tmp/pwned', write, S)", "instance_of(X, box), halt",
    "sandy_kb_0:prop(A, B, C)", "user:halt", "catch(halt, _, true)",
])
def test_hostile_goals_are_refused(hostile_kb, goal):
    kb = hostile_kb
    kb.add_instance("b1", "box")
    with pytest.raises(KBError):
        kb.ask_text(goal)
    _alive_and_untouched(kb, 1)


_TEXT = st.text(st.characters(exclude_categories=("Cs",)), max_size=40)
_VALUE = st.recursive(
    st.one_of(_TEXT, _TEXT.map(Text), st.integers(), st.floats(allow_nan=False,
                                                              allow_infinity=False)),
    lambda inner: st.lists(inner, max_size=4), max_leaves=8)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(name=_TEXT.filter(bool), value=_VALUE)
def test_any_value_round_trips_as_data(name, value):
    kb = KnowledgeBase()
    try:
        kb.add_instance(name, "object")
        kb.set_property(name, "v", value)
        got = kb.properties(name)["v"]
        assert got == value and repr(got) == repr(value)
        assert kb.ask_text(f"v(E, {quote(value)})") == [{"E": name}]
    finally:
        kb.close()
