"""Parsing commands into FrameNet frames (thesis 6.2.1; issue 5)."""

from __future__ import annotations

import pytest

from kbengine.language.lexicon import Lexicon, plural
from kbengine.language.parser import ParseStatus, grammar_words, parse, parse_answer
from tests.examples.commands import EXAMPLES, expr_matches
from tests.language.helpers import parse_lexicon

LEX = parse_lexicon()


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda e: e.utterance)
def test_example_parses_to_expected_frames(example):
    lex = LEX
    result = parse(example.utterance, lex)
    assert result.status.value == example.status, result.message
    if example.status == "not_understood":
        assert example.message_mentions in (result.message or "")
        return
    got = [f.to_json() for f in result.frames]
    assert [f["frame"] for f in got] == [f for f, _ in example.frames]
    for frame, (_, roles) in zip(got, example.frames, strict=True):
        for role, fields in roles.items():
            assert role in frame["elements"], (role, frame)
            assert expr_matches(frame["elements"][role], fields) == []
    if example.readings is not None:
        assert len(result.readings) == example.readings


def test_relation_attaches_to_the_noun_in_take_and_to_the_goal_in_put():
    take = parse("take the box on platform A", LEX)
    assert len(take.readings) == 1
    theme = take.frames[0].elements["Theme"]
    assert theme.head == "box" and theme.relations[0].relation == "on"
    assert "Source" not in take.frames[0].elements
    put = parse("put it on platform A", LEX)
    assert len(put.readings) == 1
    goal = put.frames[0].elements["Goal"]
    assert goal.name == "platform_a" and goal.preposition == "on"


def test_bring_on_the_platform_has_a_bringing_and_a_placing_reading():
    result = parse("bring the slotted screwdriver on the platform", LEX)
    frames = sorted(r[0].frame for r in result.readings)
    assert frames == ["Bringing", "Placing"]
    assert result.frames[0].frame == "Bringing"  # the preferred reading


def test_fillers_politeness_and_vocatives_do_not_change_the_frame():
    plain = parse("bring me the book", LEX).frames[0].to_json()
    for text in ("Sandy, could you please bring me the book?", "uh, bring me the book, thanks",
                 "I would like you to bring me the book"):
        r = parse(text, LEX)
        assert r.status is ParseStatus.PARSED, text
        assert r.frames[0].to_json()["elements"]["Theme"]["head"] == plain["elements"]["Theme"]["head"]
        assert r.frames[0].frame == "Bringing"


def test_word_errors_are_corrected_and_reported():
    r = parse("brng me the slottd screwdriver", LEX)
    assert r.status is ParseStatus.PARSED
    assert r.frames[0].elements["Theme"].head == "slotted_screwdriver"
    assert ("brng", "bring") in r.corrections


def test_unknown_noun_is_kept_as_unknown_not_corrected_into_a_grammar_word():
    r = parse("turn on the light", Lexicon.from_lists(classes=["wall"]))
    assert r.status is ParseStatus.UNSUPPORTED
    assert r.frames[0].elements["Device"].unknown == "light"
    assert r.corrections == []


def test_unknown_verb_is_not_understood_and_named():
    r = parse("juggle the platforms", LEX)
    assert r.status is ParseStatus.NOT_UNDERSTOOD
    assert "juggle" in r.message


def test_unsupported_requests_are_never_forced_into_a_supported_frame():
    for text in ("turn on the light", "switch the radio off", "open the door",
                 "close the door please", "cook dinner"):
        r = parse(text, LEX)
        assert r.status is ParseStatus.UNSUPPORTED, text
        assert all(not f.supported for f in r.frames), text


def test_plural_and_singular_class_words():
    assert plural("box") == "boxes" and plural("shelf") == "shelves"
    lex = Lexicon.from_lists(classes=["side_table", "box"])
    r = parse("take the boxes to the side tables", lex)
    el = r.frames[0].elements
    assert el["Theme"].head == "box" and el["Theme"].number == "pl"
    assert el["Goal"].head == "side_table" and el["Goal"].number == "pl"


def test_multi_word_names_and_lexical_references_from_the_lexicon():
    lex = Lexicon.from_lists(classes=["platform"], names=["platform_a"],
                             words={"platform": ["stand"], "platform_a": ["the big stand"]})
    assert parse("go to the stand", lex).frames[0].elements["Goal"].head == "platform"
    assert parse("go to platform a", lex).frames[0].elements["Goal"].name == "platform_a"


def test_the_lexicon_grows_with_learned_facts():
    lex = Lexicon.from_lists(classes=["box"])
    assert parse("go to box 7", lex).status is ParseStatus.NOT_UNDERSTOOD
    lex.learn([("instance_of", "box_7", "box"), ("color", "box_7", "teal")])
    goal = parse("go to box 7", lex).frames[0].elements["Goal"]
    assert goal.name == "box_7"
    assert parse("go to the teal box", lex).frames[0].elements["Goal"].properties == {
        "color": "teal"}


def test_deictic_relation_and_between():
    r = parse("take the box on my left", LEX)
    rel = r.frames[0].elements["Theme"].relations[0]
    assert rel.relation == "left_of" and rel.observer == "speaker"
    r = parse("go between the bed and the table", LEX)
    rel = r.frames[0].elements["Goal"].relations[0]
    assert rel.relation == "between" and [g.head for g in rel.grounds] == ["bed", "table"]


def test_answers_parse_as_referring_expressions():
    a = parse_answer("the yellow one", LEX)
    assert a.properties == {"color": "yellow"} and a.head is None
    a = parse_answer("the one by the door", LEX)
    assert a.relations[0].relation == "by" and a.relations[0].ground.head == "door"
    assert parse_answer("platform A", LEX).name == "platform_a"


def test_grammar_file_words_are_the_closed_vocabulary():
    words = grammar_words()
    assert {"bring", "take", "put", "the", "next", "follow"} <= words
    assert "platform" not in words  # nouns come from the lexicon, not the grammar


def test_parse_json_has_the_fields_of_the_cli_spec():
    doc = parse("go to the yellow platform next to the wall", LEX).to_json()
    frame = doc["frames"][0]
    assert set(frame) >= {"frame", "lexical_unit", "elements"}
    goal = frame["elements"]["Goal"]
    assert set(goal) >= {"text", "head", "name", "properties", "relations"}
    assert goal["relations"][0]["ground"]["head"] == "wall"
    assert goal["text"] == "the yellow platform next to the wall"
