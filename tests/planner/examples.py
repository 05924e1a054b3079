"""Example planning problems with known valid plans, shared by the planner tests.

Each :class:`Example` is a small fetch-and-carry situation in the thesis's office (the
screwdriver on platform A or B, Daniele waiting; thesis 1, 6.2.2). ``natural`` is the plan
every engine must return (the natural, shortest one, unique for these examples);
``length`` the optimal plan length when several plans of that length exist, in which case
``known`` is one valid plan.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from planner import Snapshot

TYPES = {
    "platform": "place",
    "room": "place",
    "tool": "item",
    "screwdriver": "tool",
    "slotted_screwdriver": "screwdriver",
    "cup": "item",
    "box": "container",
    "researcher": "person",
}
OBJECTS = {
    "start": "room",
    "platform_a": "platform",
    "platform_b": "platform",
    "platform_c": "platform",
    "sd1": "slotted_screwdriver",
    "cup_2": "cup",
    "box_1": "box",
    "daniele": "researcher",
}


def office(*facts: tuple[str, ...], robot_at: str | None = "start") -> Snapshot:
    """The office with the given facts (and the robot at ``robot_at``)."""
    all_facts = set(facts)
    if robot_at is not None:
        all_facts.add(("robot_at", robot_at))
    return Snapshot(types=dict(TYPES), objects=dict(OBJECTS), facts=all_facts)


@dataclass(frozen=True)
class Example:
    """A snapshot, goal facts and the plan(s) known for them."""

    name: str
    snapshot: Snapshot
    goals: tuple[tuple[str, ...], ...]
    natural: tuple[str, ...] | None = None
    known: tuple[str, ...] = ()
    length: int | None = None
    notes: tuple[str, ...] = field(default=())

    @property
    def valid_plan(self) -> tuple[str, ...]:
        """A plan known to be valid."""
        return self.natural if self.natural is not None else self.known

    @property
    def optimal_length(self) -> int:
        """The length of the shortest plans."""
        return len(self.natural) if self.natural is not None else int(self.length or 0)


SOLVABLE: tuple[Example, ...] = (
    Example(
        "fetch_unseen_screwdriver",
        office(("maybe_on", "sd1", "platform_a"), ("on", "cup_2", "platform_b"),
               ("on", "box_1", "platform_c"), ("person_at", "daniele", "platform_c")),
        (("held_by", "sd1", "daniele"),),
        natural=("goto(platform_a)", "search(sd1, platform_a)", "pick(sd1, platform_a)",
                 "goto(daniele)", "handover(sd1, daniele)"),
    ),
    Example(
        "fetch_after_failed_search",  # the KB dropped platform A as a candidate: try B
        office(("maybe_on", "sd1", "platform_b"), ("usually_stores", "platform_a", "tool")),
        (("held_by", "sd1", "daniele"),),
        natural=("goto(platform_b)", "search(sd1, platform_b)", "pick(sd1, platform_b)",
                 "goto(daniele)", "handover(sd1, daniele)"),
    ),
    Example(
        "fetch_known_screwdriver",
        office(("on", "sd1", "platform_b")),
        (("held_by", "sd1", "daniele"),),
        natural=("goto(platform_b)", "pick(sd1, platform_b)", "goto(daniele)",
                 "handover(sd1, daniele)"),
    ),
    Example(
        "move_to_platform",
        office(("on", "sd1", "platform_a")),
        (("on", "sd1", "platform_c"),),
        natural=("goto(platform_a)", "pick(sd1, platform_a)", "goto(platform_c)",
                 "place(sd1, platform_c)"),
    ),
    Example(
        "go_to_platform",
        office(),
        (("robot_at", "platform_a"),),
        natural=("goto(platform_a)",),
    ),
    Example(
        "put_in_box",
        office(("on", "sd1", "platform_a"), ("on", "box_1", "platform_c")),
        (("in", "sd1", "box_1"),),
        natural=("goto(platform_a)", "pick(sd1, platform_a)", "goto(box_1)",
                 "put_in(sd1, box_1)"),
    ),
    Example(
        "take_out_of_box",
        office(("in", "sd1", "box_1")),
        (("held_by", "sd1", "daniele"),),
        natural=("goto(box_1)", "take_out(sd1, box_1)", "goto(daniele)",
                 "handover(sd1, daniele)"),
    ),
    Example(
        "search_in_box",
        office(("maybe_in", "sd1", "box_1")),
        (("holding", "sd1"),),
        natural=("goto(box_1)", "search(sd1, box_1)", "take_out(sd1, box_1)"),
    ),
    Example(
        "receive_and_place",
        office(("held_by", "cup_2", "daniele"), ("person_at", "daniele", "platform_c")),
        (("on", "cup_2", "platform_a"),),
        natural=("goto(daniele)", "receive(cup_2, daniele)", "goto(platform_a)",
                 "place(cup_2, platform_a)"),
    ),
    Example(
        "follow_person",
        office(),
        (("followed", "daniele"),),
        natural=("goto(daniele)", "follow(daniele)"),
    ),
    Example(
        "already_holding",
        office(("holding", "sd1")),
        (("held_by", "sd1", "daniele"),),
        natural=("goto(daniele)", "handover(sd1, daniele)"),
    ),
    Example(
        "goal_already_holds",
        office(("on", "sd1", "platform_a")),
        (("on", "sd1", "platform_a"), ("robot_at", "start")),
        natural=(),
    ),
    Example(
        "two_goals",
        office(("on", "sd1", "platform_a"), ("on", "cup_2", "platform_a")),
        (("on", "sd1", "platform_b"), ("on", "cup_2", "platform_b")),
        known=("goto(platform_a)", "pick(sd1, platform_a)", "goto(platform_b)",
               "place(sd1, platform_b)", "goto(platform_a)", "pick(cup_2, platform_a)",
               "goto(platform_b)", "place(cup_2, platform_b)"),
        length=8,
    ),
    Example(
        "hand_full_first",  # the cup must be put down somewhere before picking sd1
        office(("holding", "cup_2"), ("on", "sd1", "platform_a")),
        (("holding", "sd1"),),
        known=("goto(platform_a)", "place(cup_2, platform_a)", "pick(sd1, platform_a)"),
        length=3,
    ),
)
"""Problems with a plan; ``natural`` plans are unique shortest plans."""

UNSOLVABLE: tuple[Example, ...] = (
    Example(
        "whereabouts_unknown",  # every candidate place was searched and dropped
        office(),
        (("held_by", "sd1", "daniele"),),
        notes=("nothing is known about where sd1 is",),
    ),
    Example(
        "robot_place_unknown",
        office(("on", "sd1", "platform_a"), robot_at=None),
        (("holding", "sd1"),),
        notes=("the robot's place is unknown",),
    ),
    Example(
        "contradictory_goals",
        office(("on", "sd1", "platform_a")),
        (("holding", "sd1"), ("on", "sd1", "platform_a")),
    ),
)
"""Problems without a plan; ``notes`` are phrases the reason must contain."""

EXAMPLES: dict[str, Example] = {example.name: example for example in (*SOLVABLE, *UNSOLVABLE)}
