"""What the robot reports: the outcome of a command and of a scenario step (docs/cli.md)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from kbengine.scenario.format import CommandStatus

__all__ = ["CommandOutcome", "CommandStatus", "StepOutcome"]


@dataclass
class CommandOutcome:
    """What became of one command: the step status plus what the runner reports."""

    status: CommandStatus
    reply: str
    grounded: dict[str, str] = field(default_factory=dict)
    plan: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)


@dataclass
class StepOutcome:
    """The result of one scenario step (docs/cli.md, ``sandy run --json``)."""

    index: int
    status: CommandStatus
    reply: str
    grounded: dict[str, str]
    plan: list[str]
    failures: list[str]
    time: float

    def as_json(self) -> dict[str, Any]:
        """The step as the runner's JSON document shows it."""
        return {
            "index": self.index,
            "status": str(self.status),
            "reply": self.reply,
            "grounded": dict(self.grounded),
            "plan": list(self.plan),
            "failures": list(self.failures),
            "time": round(self.time, 3),
        }
