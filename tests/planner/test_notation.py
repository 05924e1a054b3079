"""planner.notation: the name(arg, ...) notation of actions and facts."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner import ActionSyntaxError, format_action, format_fact, parse_action, parse_fact

NAMES = st.from_regex(r"[a-z][a-z0-9_]{0,10}", fullmatch=True)


def test_contract_examples() -> None:
    assert format_action(("goto", ("platform_a",))) == "goto(platform_a)"
    assert parse_action("goto(platform_a)") == ("goto", ("platform_a",))
    assert format_action(("pick", ("sd1", "platform_a"))) == "pick(sd1, platform_a)"
    assert parse_action(" pick( sd1 ,platform_a ) ") == ("pick", ("sd1", "platform_a"))
    assert parse_fact("hand_empty") == ("hand_empty",) == parse_fact("hand_empty()")
    assert format_fact(("hand_empty",)) == "hand_empty()"


@settings(max_examples=60, derandomize=True)
@given(NAMES, st.lists(NAMES, max_size=4).map(tuple))
def test_format_and_parse_are_inverse(name: str, args: tuple[str, ...]) -> None:
    assert parse_action(format_action((name, args))) == (name, args)
    assert parse_fact(format_fact((name, *args))) == (name, *args)


@pytest.mark.parametrize("text", ["Goto(a)", "goto(a", "goto(a,)", "goto(A)", "1go(a)",
                                  "goto(a b)", "", "goto(a)(b)"])
def test_malformed_text_is_a_clear_error(text: str) -> None:
    with pytest.raises(ActionSyntaxError, match="action") as info:
        parse_action(text)
    assert isinstance(info.value, ValueError)


def test_non_text_is_rejected() -> None:
    with pytest.raises(ActionSyntaxError):
        parse_action(42)  # type: ignore[arg-type]
