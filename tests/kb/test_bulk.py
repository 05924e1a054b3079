"""Bulk paths of the KB: requests as runs, compact replies, flat listings -- same results."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from kbengine.kb import Change, KnowledgeBase, Var
from kbengine.kb.terms import Text, quote, quote_all

values = st.one_of(
    st.text(st.characters(codec="utf-8"), max_size=8),
    st.sampled_from(["plain", "x1", "object", "it's", 'say "hi"', "back\\slash", "a\nb"]),
    st.integers(-5, 5),
    st.floats(allow_nan=False, allow_infinity=False),
    st.builds(Text, st.text(max_size=5)),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(values, max_size=6))
def test_quote_all_writes_what_quote_writes(items: list[object]) -> None:
    assert quote_all(items) == ",".join(map(quote, items))


def test_a_mixed_bulk_transaction_reports_the_effective_changes_in_order() -> None:
    kb = KnowledgeBase()
    try:
        kb.apply([Change.tell("instance_of", "p1", "object")])
        changes = [
            Change.tell("instance_of", "a", "object"),
            Change.tell("instance_of", "p1", "object"),  # already there: no effect
            Change.tell("instance_of", "b", "object"),
            Change.tell("color", "a", "red"),  # stored as prop(a, color, red)
            Change.tell("color", "b", "blue"),
            Change.tell("on", "a", "p1"),
            Change.tell("instance_of", "c", "object"),
            Change.tell("instance_of", "d", "object"),
            Change.retract("on", "a", Var("_")),
        ]
        result = kb.apply(changes)
        assert result.committed
        assert result.changes == (
            changes[0], changes[2],
            Change("tell", "prop", ("a", "color", "red")),
            Change("tell", "prop", ("b", "color", "blue")),
            changes[5], changes[6], changes[7],
            Change("retract", "on", ("a", "p1")),
        )
        assert kb.instances() == ["a", "b", "c", "d", "p1"]
    finally:
        kb.close()


def test_a_bulk_insert_of_many_instances_commits_whole_and_lists_back() -> None:
    kb = KnowledgeBase()
    try:
        names = [f"x{i}" for i in range(2000)]
        result = kb.apply([Change.tell("instance_of", n, "object") for n in names])
        assert result.committed and len(result.changes) == 2000
        assert kb.instances("object") == sorted(names)
        assert kb.instances("person") == []
        refused = kb.apply([Change.tell("instance_of", "y", "object"),
                            Change.tell("instance_of", "z", "no_such_class")])
        assert not refused.committed and "y" not in kb.instances()
    finally:
        kb.close()


def test_listing_names_with_newlines_spaces_and_quotes() -> None:
    kb = KnowledgeBase()
    try:
        odd = ["a\nb", "two words", "it's", "", "\n"]
        kb.apply([Change.tell("instance_of", n, "object") for n in odd if n]
                 + [Change.tell("instance_of", "plain", "object")])
        assert kb.instances() == sorted({*odd, "plain"} - {""})
        assert kb.instances("object") == sorted({*odd, "plain"} - {""})
    finally:
        kb.close()
