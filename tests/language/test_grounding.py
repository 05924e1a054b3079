"""Grounding and knowledge acquisition (thesis 6.2.1, Alg. 5; 1.1)."""

from __future__ import annotations

import pytest

from kbengine.language.grounding import GroundingStatus, candidate_places, format_fact
from tests.examples.commands import EXAMPLES
from tests.language.helpers import World

GROUNDED_EXAMPLES = [e for e in EXAMPLES if e.scenario and e.grounding_status]


@pytest.mark.parametrize("example", GROUNDED_EXAMPLES,
                         ids=lambda e: f"{e.utterance} [{e.phenomenon}]")
def test_example_grounds_as_expected(example):
    world = World(example.scenario, example.setup)
    result = world.ground(example.utterance, speaker=example.speaker, pointed=example.pointed,
                          context=example.context)
    assert result.status.value == example.grounding_status, (result.message,
                                                             result.explanations)
    for role, entity in example.grounded.items():
        assert result.roles.get(role) == entity, (role, result.roles, result.explanations)
    learned = [format_fact(f) for f in result.learned]
    for fact in example.learned:
        assert fact in learned, (fact, learned)
        assert world.holds(fact), f"{fact} not in the KB after grounding"
    for role, cands in example.candidates.items():
        assert sorted(result.candidates[role]) == sorted(cands)
        assert role not in result.roles  # an ambiguous role is never silently grounded
        assert result.question
    if example.message_mentions:
        assert example.message_mentions in (result.message or "")


def test_yellow_platform_is_ambiguous_without_qsr_and_nothing_is_learned():
    world = World("sandy")
    result = world.ground("go to the yellow platform next to the wall", use_qsr=False)
    assert result.status is GroundingStatus.AMBIGUOUS
    assert sorted(result.candidates["Goal"]) == ["platform_a", "platform_b", "platform_c"]
    assert not world.holds("color(platform_a, yellow)")


def test_explanations_say_why_each_candidate_was_kept_or_dropped():
    world = World("sandy")
    result = world.ground("go to the yellow platform next to the wall")
    lines = result.explanations["Goal"]
    assert any(line.startswith("platform_b: dropped") and "next to" in line for line in lines)
    assert any(line.startswith("platform_c: dropped") for line in lines)
    assert any(line.startswith("platform_a: kept") for line in lines)


def test_the_learned_box_resolves_the_later_put_command():
    world = World("sandy")
    first = world.ground("take a slotted screwdriver from the box on platform A")
    assert first.status is GroundingStatus.GROUNDED
    box = first.roles["Source"]
    assert world.holds(f"instance_of({box}, box), on({box}, platform_a)")
    assert first.hypothetical == {first.roles["Theme"]: "slotted_screwdriver"}
    assert first.search_places[first.roles["Theme"]] == [box]
    # the robot then holds a screwdriver it found there
    world.kb.apply([world.kb.parse_fact("instance_of(sd7, slotted_screwdriver)"),
                    world.kb.parse_fact("held_by(sd7, robot)")])
    second = world.ground("put the slotted screwdriver in the box")
    assert second.status is GroundingStatus.GROUNDED
    assert second.roles == {"Theme": "sd7", "Goal": box}


def test_a_statement_moves_the_belief_in_one_transaction():
    world = World("sandy")
    assert world.holds("on(hammer_1, platform_c)")
    result = world.ground("the hammer is on platform A")
    assert result.status is GroundingStatus.GROUNDED
    assert result.retracted == [("on", "hammer_1", "platform_c")]
    assert result.learned == [("on", "hammer_1", "platform_a")]
    assert world.holds("on(hammer_1, platform_a)")
    assert not world.holds("on(hammer_1, platform_c)")


def test_inconsistent_label_is_rejected_naming_the_conflict_and_kb_unchanged():
    world = World("sandy")
    world.kb.apply([world.kb.parse_fact("color(platform_b, red)")])
    before = sorted(map(str, world.kb.facts()))
    result = world.ground("this is the yellow platform", pointed="platform_b")
    assert result.status is GroundingStatus.INCONSISTENT
    assert "red" in result.message and "yellow" in result.message
    assert sorted(map(str, world.kb.facts())) == before


def test_kb_rejection_gives_inconsistent_naming_the_violation_and_kb_unchanged():
    # the robot looked for the hammer on platform A and did not find it
    world = World("sandy", ("not_on(hammer_1, platform_a)",))
    before = sorted(map(str, world.kb.facts()))
    result = world.ground("the hammer is on platform A")
    assert result.status is GroundingStatus.INCONSISTENT
    assert result.violations and "looked for" in result.message
    assert result.learned == [] and result.retracted == []
    assert sorted(map(str, world.kb.facts())) == before


def test_candidate_places_rank_exact_class_then_superclasses_and_skip_negatives():
    world = World("sandy")
    assert candidate_places(world.kb, "slotted_screwdriver") == ["platform_a", "platform_b"]
    assert candidate_places(world.kb, "screwdriver") == ["platform_b"]
    world.kb.apply([world.kb.parse_fact("instance_of(sd1, slotted_screwdriver)"),
                    world.kb.parse_fact("not_on(sd1, platform_a)")])
    assert candidate_places(world.kb, "slotted_screwdriver", entity="sd1") == ["platform_b"]
    assert candidate_places(world.kb, "slotted_screwdriver") == ["platform_b"]


def test_hypothetical_theme_of_a_known_class_gets_search_places():
    world = World("sandy")
    result = world.ground("bring me the slotted screwdriver")
    assert result.status is GroundingStatus.GROUNDED
    theme = result.roles["Theme"]
    assert theme == "slotted_screwdriver_1"
    assert result.hypothetical == {theme: "slotted_screwdriver"}
    assert result.search_places[theme] == ["platform_a", "platform_b"]
    assert not world.kb.instances("slotted_screwdriver")  # not told to the KB


def test_bring_reading_follows_who_holds_the_screwdriver():
    on_b = World("sandy", ("instance_of(sd1, slotted_screwdriver)", "on(sd1, platform_b)"))
    r = on_b.ground("bring the slotted screwdriver on the platform")
    assert r.frames[0].frame == "Bringing" and r.roles["Beneficiary"] == "daniele"
    held = World("sandy", ("instance_of(sd1, slotted_screwdriver)", "held_by(sd1, daniele)"))
    r = held.ground("bring the slotted screwdriver on the platform")
    assert r.frames[0].frame == "Placing" and r.roles["Goal"] == "platform_a"
    assert any("dropped" in line for line in r.explanations["reading"])


def test_superclass_storage_is_the_next_candidate_for_put_it_back():
    world = World("sandy", ("instance_of(sd2, cross_head_screwdriver)", "held_by(sd2, robot)"))
    r = world.ground("put it back", context={"it": "sd2"})
    assert r.status is GroundingStatus.GROUNDED
    assert r.roles["Goal"] == "platform_b"  # stores screwdriver, a superclass


def test_unknown_reference_without_learnable_content_is_unknown():
    world = World("sandy")
    r = world.ground("go to the bed")
    assert r.status is GroundingStatus.UNKNOWN
    assert "bed" in r.message


def test_question_names_what_tells_candidates_apart():
    world = World("sandy")
    r = world.ground("go to the platform")
    q = r.question
    assert q.startswith("Which platform")
    assert "platform A" in q and "outer wall" in q
    assert "door" in q  # platform C stands by the door
