"""The shared example commands: utterances with their expected frames and groundings
(thesis 1.1 and 6.2.1; issue 5). Used by tests/language and by any suite that needs
commands with known answers.

Two scenarios (``tests/language/data``): ``sandy`` -- Sandy's three platforms, a box on
platform C, platform A the only one next to the wall (thesis 6.2.1) -- and ``home`` -- a
flat with a table, a side table, a bed, a kitchen and a bathroom.

Each :class:`ExampleCommand` gives the expected frames of the preferred reading as
``(frame, {role: {field: value}})`` where the fields are those of
:meth:`kbengine.language.parser.RefExpr.to_json` that matter (``head``, ``name``, ``pronoun``,
``properties``, ``relation`` = the first relation's name, ``ground`` = its ground's head or
name, ``antecedent`` ...), and, when ``scenario`` is set, the expected grounding: status,
role -> entity and the learned facts (Prolog syntax). ``setup`` facts are told to the KB
before grounding (``held_by(sd1, daniele)``: the speaker holds the screwdriver).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

DATA = Path(__file__).resolve().parent.parent / "language" / "data"
SCENARIOS = {"sandy": DATA / "sandy.toml", "home": DATA / "home.toml"}

#: Class words of the parsing-only examples (no KB needed).
CLASSES = (
    "platform", "wall", "box", "slotted_screwdriver", "screwdriver", "book", "table",
    "side_table", "bottle", "radio", "bed", "phone", "mug", "hammer", "door", "room",
    "person", "light",
)  # fmt: skip
#: Known names of the parsing-only examples.
NAMES = ("platform_a", "platform_b", "platform_c", "daniele", "bathroom", "outer_wall",
         "box_c", "kitchen")


@dataclass(frozen=True)
class ExampleCommand:
    """An utterance with its expected parse and (optionally) grounding."""

    utterance: str
    phenomenon: str
    frames: tuple[tuple[str, dict[str, dict[str, Any]]], ...] = ()
    status: str = "parsed"
    scenario: str | None = None
    speaker: str = "daniele"
    pointed: str | None = None
    setup: tuple[str, ...] = ()
    context: dict[str, str] = field(default_factory=dict)
    grounding_status: str | None = None
    grounded: dict[str, str] = field(default_factory=dict)
    learned: tuple[str, ...] = ()
    candidates: dict[str, tuple[str, ...]] = field(default_factory=dict)
    message_mentions: str | None = None
    readings: int | None = None


def _e(**kw: Any) -> dict[str, Any]:
    return kw


EXAMPLES: tuple[ExampleCommand, ...] = (
    # ---------------------------------------------------------------- the thesis's own
    ExampleCommand(
        "go to the yellow platform next to the wall", "qsr disambiguation + learning (6.2.1)",
        (("Motion", {"Goal": _e(head="platform", properties={"color": "yellow"},
                                relation="next_to", ground="wall")}),),
        scenario="sandy", grounding_status="grounded", grounded={"Goal": "platform_a"},
        learned=("color(platform_a, yellow)",)),
    ExampleCommand(
        "take a slotted screwdriver from the box on platform A", "Alg. 5 learning",
        (("Taking", {"Theme": _e(head="slotted_screwdriver", determiner="a"),
                     "Source": _e(head="box", relation="on", ground="platform_a")}),),
        scenario="sandy", grounding_status="grounded",
        grounded={"Source": "box_1", "Theme": "slotted_screwdriver_1"},
        learned=("instance_of(box_1, box)", "on(box_1, platform_a)",
                 "usually_stores(box_1, slotted_screwdriver)")),
    ExampleCommand(
        "bring the slotted screwdriver on the platform", "two readings: typicality (1.1)",
        (("Bringing", {"Theme": _e(head="slotted_screwdriver", relation="on",
                                   ground="platform"),
                       "Beneficiary": _e(implicit="speaker")}),),
        scenario="sandy", setup=("instance_of(sd1, slotted_screwdriver)", "on(sd1, platform_b)"),
        grounding_status="grounded", grounded={"Theme": "sd1", "Beneficiary": "daniele"},
        readings=2),
    ExampleCommand(
        "bring the slotted screwdriver on the platform", "world state: the speaker holds it",
        (("Bringing", {"Theme": _e(head="slotted_screwdriver")}),),
        scenario="sandy",
        setup=("instance_of(sd1, slotted_screwdriver)", "held_by(sd1, daniele)"),
        grounding_status="grounded", grounded={"Theme": "sd1", "Goal": "platform_a"},
        readings=2),
    ExampleCommand(
        "put the slotted screwdriver in the box", "typicality picks the box (6.2.1)",
        (("Placing", {"Theme": _e(head="slotted_screwdriver"),
                      "Goal": _e(head="box", preposition="in")}),),
        scenario="sandy",
        setup=("instance_of(sd1, slotted_screwdriver)", "held_by(sd1, robot)",
               "instance_of(box_1, box)", "on(box_1, platform_a)",
               "usually_stores(box_1, slotted_screwdriver)"),
        grounding_status="grounded", grounded={"Theme": "sd1", "Goal": "box_1"}),
    ExampleCommand(
        "put the slotted screwdriver in the box", "ambiguous without knowledge",
        (("Placing", {"Theme": _e(head="slotted_screwdriver"), "Goal": _e(head="box")}),),
        scenario="sandy",
        setup=("instance_of(sd1, slotted_screwdriver)", "held_by(sd1, robot)",
               "instance_of(box_1, box)", "on(box_1, platform_a)"),
        grounding_status="ambiguous", grounded={"Theme": "sd1"},
        candidates={"Goal": ("box_1", "box_c")}),
    # ---------------------------------------------------------------- home commands
    ExampleCommand(
        "could you please bring me the book that is on the table", "politeness, relative clause",
        (("Bringing", {"Theme": _e(head="book", relation="on", ground="table"),
                       "Beneficiary": _e(pronoun="me")}),),
        scenario="home", grounding_status="grounded",
        grounded={"Theme": "book_1", "Beneficiary": "daniele"}),
    ExampleCommand(
        "can you find the mug for me", "Locating with beneficiary; ambiguous",
        (("Locating", {"Sought_entity": _e(head="mug"), "Beneficiary": _e(pronoun="me")}),),
        scenario="home", grounding_status="ambiguous",
        candidates={"Sought_entity": ("mug_1", "mug_2")}),
    ExampleCommand(
        "go get the phone", "go get = Bringing to the speaker",
        (("Bringing", {"Theme": _e(head="phone"), "Beneficiary": _e(implicit="speaker")}),),
        scenario="home", grounding_status="grounded",
        grounded={"Theme": "phone_1", "Beneficiary": "daniele"}),
    ExampleCommand(
        "move to the left of the table", "region goal",
        (("Motion", {"Goal": _e(head=None, relation="left_of", ground="table")}),),
        scenario="home", grounding_status="grounded", grounded={"Goal": "table_1"}),
    ExampleCommand(
        "follow me", "Cotheme",
        (("Cotheme", {"Cotheme": _e(pronoun="me")}),),
        scenario="home", grounding_status="grounded", grounded={"Cotheme": "daniele"}),
    ExampleCommand(
        "give me the hammer", "Giving",
        (("Giving", {"Theme": _e(head="hammer"), "Recipient": _e(pronoun="me")}),),
        scenario="home", grounding_status="grounded",
        grounded={"Theme": "hammer_1", "Recipient": "daniele"}),
    ExampleCommand(
        "take the bottles and bring them to the side table", "coordination, plural, anaphora",
        (("Taking", {"Theme": _e(head="bottle", number="pl")}),
         ("Bringing", {"Theme": _e(pronoun="them", antecedent={"frame": 0, "element": "Theme"}),
                       "Goal": _e(head="side_table")})),
        scenario="home", grounding_status="grounded",
        grounded={"Theme": "bottle_1", "Bringing.Goal": "side_table_1"}),
    ExampleCommand(
        "get the phone and take it to the bathroom", "coordination, anaphora",
        (("Taking", {"Theme": _e(head="phone")}),
         ("Bringing", {"Theme": _e(pronoun="it", antecedent={"frame": 0, "element": "Theme"}),
                       "Goal": _e(name="bathroom")})),
        scenario="home", grounding_status="grounded",
        grounded={"Theme": "phone_1", "Bringing.Theme": "phone_1",
                  "Bringing.Goal": "bathroom"}),
    ExampleCommand(
        "look for Daniele's mug", "possessive",
        (("Locating", {"Sought_entity": _e(head="mug", owner="daniele")}),),
        scenario="home", grounding_status="grounded", grounded={"Sought_entity": "mug_1"}),
    ExampleCommand(
        "bring me the red mug", "property",
        (("Bringing", {"Theme": _e(head="mug", properties={"color": "red"})}),),
        scenario="home", grounding_status="grounded", grounded={"Theme": "mug_2"}),
    # ---------------------------------------------------------------- statements
    ExampleCommand(
        "there is a radio next to the bed", "statement that teaches",
        (("Being_located", {"Theme": _e(head="radio"),
                            "Location": _e(relation="next_to", ground="bed")}),),
        scenario="home", grounding_status="grounded", grounded={"Theme": "radio_1"},
        learned=("instance_of(radio_1, radio)", "next_to(radio_1, bed_1)")),
    ExampleCommand(
        "the box is on platform B", "statement that moves a belief",
        (("Being_located", {"Theme": _e(head="box"),
                            "Location": _e(relation="on", ground="platform_b")}),),
        scenario="sandy", grounding_status="grounded", grounded={"Theme": "box_c"},
        learned=("on(box_c, platform_b)",)),
    ExampleCommand(
        "this is the yellow platform", "labelling with pointing",
        (("Labeling", {"Entity": _e(pronoun="this"),
                       "Label": _e(head="platform", properties={"color": "yellow"})}),),
        scenario="sandy", pointed="platform_b", grounding_status="grounded",
        grounded={"Entity": "platform_b"}, learned=("color(platform_b, yellow)",)),
    # ---------------------------------------------------------------- attachment, context
    ExampleCommand(
        "take the box on platform C", "relation restricts the noun",
        (("Taking", {"Theme": _e(head="box", relation="on", ground="platform_c")}),),
        scenario="sandy", grounding_status="grounded", grounded={"Theme": "box_c"}),
    ExampleCommand(
        "put it on platform A", "relation is the Goal; anaphora from context",
        (("Placing", {"Theme": _e(pronoun="it"),
                      "Goal": _e(name="platform_a", preposition="on")}),),
        scenario="sandy", context={"it": "hammer_1"}, grounding_status="grounded",
        grounded={"Theme": "hammer_1", "Goal": "platform_a"}),
    ExampleCommand(
        "go to the platform", "ambiguous by class",
        (("Motion", {"Goal": _e(head="platform")}),),
        scenario="sandy", grounding_status="ambiguous",
        candidates={"Goal": ("platform_a", "platform_b", "platform_c")}),
    # ---------------------------------------------------------------- noise, limits
    ExampleCommand(
        "uh brnig me the hamer please", "word errors and fillers",
        (("Bringing", {"Theme": _e(head="hammer"), "Beneficiary": _e(pronoun="me")}),),
        scenario="home", grounding_status="grounded", grounded={"Theme": "hammer_1"}),
    ExampleCommand(
        "turn on the light", "unsupported", (("Change_operational_state", {}),),
        status="unsupported", scenario="home", grounding_status="unsupported"),
    ExampleCommand(
        "open the door", "unsupported", (("Closure", {"Containing_object": _e(head="door")}),),
        status="unsupported", scenario="sandy", grounding_status="unsupported"),
    ExampleCommand(
        "juggle the balls", "not understood", status="not_understood", scenario="home",
        grounding_status="not_understood", message_mentions="juggle"),
    ExampleCommand(
        "bring me the gizmo", "unknown word in a known frame",
        (("Bringing", {"Theme": _e(unknown="gizmo")}),),
        scenario="home", grounding_status="unknown", message_mentions="gizmo"),
)


def expr_matches(expr: dict[str, Any], expected: dict[str, Any]) -> list[str]:
    """The differences between a RefExpr's JSON and the expected fields (empty = match)."""
    problems: list[str] = []
    for key, want in expected.items():
        if key == "relation":
            got = expr["relations"][0]["relation"] if expr["relations"] else None
        elif key == "ground":
            if not expr["relations"]:
                got = None
            else:
                g = expr["relations"][0]["ground"]
                got = g.get("head") or g.get("name")
        elif key == "owner":
            got = (expr.get("owner") or {}).get("name")
        else:
            got = expr.get(key)
        if got != want:
            problems.append(f"{key}: expected {want!r}, got {got!r}")
    return problems
