"""Place kinds, transition calls and guards (thesis 2.3)."""

import pytest

from planner.pnp import PNPLabelError, parse_guard, parse_place_label, parse_transition_label
from planner.pnp.labels import CallKind, PlaceKind, split_action


@pytest.mark.parametrize(
    ("label", "kind", "action", "index"),
    [
        ("init", PlaceKind.INIT, None, None),
        ("goto(platform_a).exec", PlaceKind.EXEC, "goto(platform_a)", None),
        ("say_hello.ex", PlaceKind.EXEC, "say_hello", None),
        ("ex.wave", PlaceKind.EXEC, "wave", None),
        ("goal", PlaceKind.GOAL, None, None),
        ("goal(3)", PlaceKind.GOAL, None, 3),
        ("fail", PlaceKind.FAIL, None, None),
        ("fail(2)", PlaceKind.FAIL, None, 2),
        ("X12", PlaceKind.PLAIN, None, None),
        ("", PlaceKind.PLAIN, None, None),
        ("goalkeeper", PlaceKind.PLAIN, None, None),
    ],
)
def test_place_labels_give_the_place_its_role(label, kind, action, index) -> None:
    parsed = parse_place_label(label)
    assert (parsed.kind, parsed.action, parsed.index) == (kind, action, index)


def test_transition_label_with_guard_anywhere_and_several_calls() -> None:
    t = parse_transition_label("wait_30.interrupt [obstacle] goto(a, b).end")
    assert [(c.action, c.kind) for c in t.calls] == [
        ("wait_30", CallKind.INTERRUPT),
        ("goto(a,b)", CallKind.END),
    ]
    assert t.guard is not None and t.guard.atoms() == ["obstacle"]


def test_interr_is_an_alias_of_interrupt_and_unknown_words_are_kept() -> None:
    t = parse_transition_label("goto.interr X7")
    assert t.calls[0].kind is CallKind.INTERRUPT
    assert t.unknown == ("X7",)


def test_more_than_one_guard_is_an_error() -> None:
    with pytest.raises(PNPLabelError, match="more than one guard"):
        parse_transition_label("[a] goto.end [b]")


def test_empty_label_and_empty_guard() -> None:
    assert parse_transition_label("").calls == ()
    assert parse_transition_label("[]").guard.evaluate(lambda a: False) is True


@pytest.mark.parametrize(
    ("text", "values", "expected"),
    [
        ("not obstacle", {"obstacle": True}, False),
        ("(not obstacle)", {"obstacle": False}, True),
        ("and personhere (not closetotarget)", {"personhere": True, "closetotarget": False}, True),
        ("(and personhere (not closetotarget))", {"personhere": True, "closetotarget": True}, False),
        ("(or a b c)", {"a": False, "b": False, "c": True}, True),
        ("on(sd1, platform_b)", {"on(sd1,platform_b)": True}, True),
        ("goto(a).blocked", {"goto(a).blocked": True}, True),
        ("((a))", {"a": True}, True),
    ],
)
def test_guards_in_prefix_form_evaluate_through_the_callback(text, values, expected) -> None:
    assert parse_guard(text).evaluate(values.__getitem__) is expected


def test_guard_text_round_trips() -> None:
    g = parse_guard("and a (or b (not c)) on(x,y)")
    assert parse_guard(g.to_text()) == g


@pytest.mark.parametrize("bad", ["(and a", "a b", "(not a b)", "(and)", "not", "a)"])
def test_malformed_guards_raise_a_label_error(bad) -> None:
    with pytest.raises(PNPLabelError):
        parse_guard(bad)


def test_split_action_separates_functor_and_arguments() -> None:
    assert split_action("handover(sd1, alice)") == ("handover", ("sd1", "alice"))
    assert split_action("say_hello") == ("say_hello", ())
