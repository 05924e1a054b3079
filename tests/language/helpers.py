"""Helpers of the language tests: a scenario's KB, geometry and lexicon."""

from __future__ import annotations

from typing import Any

from kbengine.app.commands.understand import scenario_robot
from kbengine.language.grounding import GroundingResult, ground
from kbengine.language.lexicon import Lexicon
from kbengine.language.parser import parse
from tests.examples.commands import CLASSES, NAMES, SCENARIOS


def parse_lexicon() -> Lexicon:
    """The lexicon of the parsing-only examples."""
    return Lexicon.from_lists(classes=CLASSES, names=NAMES)


class World:
    """A scenario's initial knowledge: KB, geometry, lexicon."""

    def __init__(self, scenario: str, setup: tuple[str, ...] = ()) -> None:
        self.robot = scenario_robot(SCENARIOS[scenario])
        self.kb = self.robot.kb
        for fact in setup:
            result = self.kb.apply([self.kb.parse_fact(fact)])
            assert result.committed, (fact, result.violations)
        self.geometry = self.robot.geometry
        self.lexicon = Lexicon.from_kb(self.kb)

    def ground(self, utterance: str, **kw: Any) -> GroundingResult:
        kw.setdefault("speaker", "daniele")
        parsed = parse(utterance, Lexicon.from_kb(self.kb))
        return ground(parsed, self.kb, self.geometry, **kw)

    def holds(self, fact: str) -> bool:
        return bool(self.kb.ask_text(fact))
