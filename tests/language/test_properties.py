"""Property tests: parsing never raises; an ambiguous reference is never silently grounded."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kbengine.kb import KnowledgeBase
from kbengine.language.grounding import GroundingStatus, ground
from kbengine.language.parser import ParseStatus, parse
from tests.examples.commands import EXAMPLES
from tests.language.helpers import parse_lexicon

LEX = parse_lexicon()
WORDS = sorted({w for e in EXAMPLES for w in e.utterance.split()} | {"'s", "and", "the"})


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.text(max_size=80))
def test_parsing_never_raises_on_arbitrary_text(text):
    result = parse(text, LEX)
    assert isinstance(result.status, ParseStatus)
    if result.status is ParseStatus.NOT_UNDERSTOOD:
        assert result.message


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.lists(st.sampled_from(WORDS), max_size=14))
def test_parsing_never_raises_on_shuffled_command_words(words):
    result = parse(" ".join(words), LEX)
    assert isinstance(result.status, ParseStatus)
    for frame in result.frames:
        frame.to_json()


_TEMPLATES = ("go to the {c}", "take the {c}", "bring me the {c}", "put the hammer on the {c}",
              "find the {c}", "go to the {c} next to the wall")


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(2, 6), template=st.sampled_from(_TEMPLATES), qsr=st.booleans(),
       cls=st.sampled_from(["platform", "box", "table"]))
def test_an_ambiguous_reference_is_never_silently_grounded(n, template, qsr, cls):
    from kbengine.language.lexicon import Lexicon

    kb = KnowledgeBase()
    kb.apply([kb.parse_fact(f) for f in (
        "is_a(platform, object)", "is_a(box, object)", "is_a(table, object)",
        "is_a(hammer, object)", "instance_of(hammer_1, hammer)", "held_by(hammer_1, robot)",
        "instance_of(robot, robot)", "instance_of(outer_wall, wall)", "instance_of(dan, person)",
    )])
    names = [f"{cls}_{i}" for i in range(n)]
    kb.apply([kb.parse_fact(f"instance_of({x}, {cls})") for x in names])
    # no geometry: nothing tells the candidates apart, with or without spatial reasoning
    parsed = parse(template.format(c=cls), Lexicon.from_kb(kb))
    result = ground(parsed, kb, {}, speaker="dan", use_qsr=qsr)
    role = next(r for r, c in result.candidates.items() if set(c) == set(names))
    assert result.status is GroundingStatus.AMBIGUOUS
    assert role not in result.roles
    assert result.question and result.pending_role == role
