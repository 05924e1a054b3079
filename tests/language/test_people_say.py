"""Commands as people say them (issue 14): sentences of our own, one group per phenomenon.

The silent-wrong-grounding cases come first: a role whose head noun nobody knows never
takes its landmark as the referent.
"""

from __future__ import annotations

import pytest

from kbengine.language.lexicon import Lexicon
from kbengine.language.parser import ParseStatus, parse
from kbengine.language.repair import correct_typo, damerau, repair_words
from tests.language.helpers import World


@pytest.fixture(scope="module")
def home() -> World:
    return World("home")


# ---------------------------------------------------------------- never guess silently
@pytest.mark.parametrize("utterance", [
    "take the stapler from the table",
    "bring me the stapler on the table",
    "look for my stapler in the kitchen",
    "pick up the stapler that is on the side table",
])
def test_an_unknown_head_noun_is_unknown_naming_the_word_never_its_landmark(
        home: World, utterance: str) -> None:
    r = home.ground(utterance, learn=False)
    assert r.status.value == "unknown"
    assert "stapler" in (r.message or "")
    theme = r.roles.get("Theme") or r.roles.get("Sought_entity")
    assert theme not in ("table_1", "side_table_1", "kitchen")


def test_a_known_head_with_a_relation_still_grounds(home: World) -> None:
    r = home.ground("take the book from the table", learn=False)
    assert r.status.value == "grounded" and r.roles["Theme"] == "book_1"


# ---------------------------------------------------------------- questions
@pytest.mark.parametrize(("utterance", "words"), [
    ("where is the phone?", ["phone 1", "side table 1"]),
    ("Where's the book", ["book 1", "table 1"]),
    ("what is on the side table?", ["mug 2", "phone 1"]),
    ("is there a bottle on the table?", ["yes", "bottle 1"]),
    ("how many mugs are there?", ["2 mugs"]),
    ("which mug is red?", ["mug 2"]),
])
def test_questions_are_answered_from_the_map_and_never_planned(
        home: World, utterance: str, words: list[str]) -> None:
    before = home.kb.ask_text("findall(F, on(F, _), L)")
    r = home.ground(utterance)
    assert r.status.value == "answered"
    assert not r.frames and not r.learned
    for w in words:
        assert w in (r.message or "").lower(), r.message
    assert home.kb.ask_text("findall(F, on(F, _), L)") == before


def test_a_question_about_something_unseen_says_so(home: World) -> None:
    r = home.ground("is there a hammer in the bathroom?")
    assert r.status.value == "answered" and (r.message or "").startswith("No")


# ---------------------------------------------------------------- disfluency, typos, vocatives
def test_repetitions_and_self_corrections_are_repaired() -> None:
    assert repair_words("bring me the the mug".split()) == "bring me the mug".split()
    assert repair_words("go to the kitchen i mean the bathroom".split()) == \
        "go to the bathroom".split()
    kind = {"red": "color", "blue": "color"}.get
    assert repair_words("take the red box i mean blue".split(), kind) == \
        "take the blue box".split()


@pytest.mark.parametrize(("utterance", "theme"), [
    ("bring me the, the book", "book_1"),
    ("bring me the phone, I mean the book", "book_1"),
    ("Sandy, bring me teh book", "book_1"),
    ("brign me the book, robot", "book_1"),
])
def test_disfluent_and_mistyped_commands_ground(home: World, utterance: str, theme: str) -> None:
    r = home.ground(utterance, learn=False)
    assert r.status.value == "grounded", r.message
    assert r.roles["Theme"] == theme


def test_damerau_counts_a_swap_as_one_edit() -> None:
    assert damerau("mgu", "mug") == 1 and damerau("mug", "gum") == 2
    assert correct_typo("yelow", ["yellow", "below"]) == "yellow"
    assert correct_typo("mud", ["mug"]) is None  # three letters: only swaps


# ---------------------------------------------------------------- open vocabulary
@pytest.mark.parametrize(("utterance", "frame", "role", "entity"), [
    ("please head over to the dining table", "Motion", "Goal", "table_1"),
    ("enter the bathroom", "Motion", "Goal", "bathroom"),
    ("grasp the phone", "Taking", "Theme", "phone_1"),
    ("could you fetch me the book real quick", "Bringing", "Theme", "book_1"),
])
def test_commands_outside_the_grammar_are_read_by_the_frame_model(
        home: World, utterance: str, frame: str, role: str, entity: str) -> None:
    r = home.ground(utterance, learn=False)
    assert r.status.value == "grounded", (r.message, r.parse.to_json())
    assert r.parse.frames[0].frame == frame
    assert r.roles[role] == entity


def test_wordnet_synonyms_and_hypernyms_name_known_classes() -> None:
    lex = Lexicon.from_lists(classes=["phone", "fridge", "table"])
    r = parse("bring me the cellphone", lex)
    assert r.status == ParseStatus.PARSED
    assert r.frames[0].elements["Theme"].head == "phone"
    r = parse("go to the refrigerator", lex)
    assert r.frames[0].elements["Goal"].head == "fridge"


def test_the_robot_answers_a_question_as_a_step_with_status_answered() -> None:
    world = World("home")
    outcome = world.robot.hear("where is the phone?", speaker="daniele")
    assert outcome.status == "answered"
    assert "side table 1" in outcome.reply.lower() and not outcome.plan
