"""Scripted actions and conditions for running a net without a world (``sandy pnp run``).

The outcomes document (docs/cli.md)::

    {"actions": {NAME: "success" | "fail" | STEPS},
     "conditions": {ATOM: true | false | [value per step]}}

``STEPS`` is the number of steps after which the action succeeds (``"success"`` = 1,
``"fail"`` fails after 1 step). ``NAME`` is a full action (``goto(platform_a)``) or its
functor (``goto``); the full name wins. Actions not listed succeed after one step;
conditions not listed are false; a list gives the value at each executor step (1-based),
its last value holding afterwards.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from planner.pnp.errors import PNPFormatError
from planner.pnp.executor import ActionStatus
from planner.pnp.model import PetriNetPlan

__all__ = ["ScriptedAction", "Outcomes", "parse_outcomes", "load_outcomes"]


@dataclass
class ScriptedAction:
    """An action that succeeds after ``steps`` steps, or fails after one if ``fail``."""

    name: str
    steps: int = 1
    fail: bool = False
    failure_reason: str | None = None
    done_steps: int = 0
    started: bool = False
    interrupted: bool = False

    def start(self) -> None:
        """Start counting steps."""
        self.started = True
        self.done_steps = 0

    def step(self, dt: float) -> ActionStatus:
        """Advance one step."""
        self.done_steps += 1
        if self.fail:
            self.failure_reason = f"{self.name} failed (scripted)"
            return ActionStatus.FAILED
        return ActionStatus.SUCCEEDED if self.done_steps >= self.steps else ActionStatus.RUNNING

    def interrupt(self) -> None:
        """Stop (keeps the step count)."""
        self.interrupted = True

    def resume(self) -> None:
        """Go on counting."""
        self.interrupted = False


@dataclass
class Outcomes:
    """Parsed outcomes: per-action scripts and per-condition values."""

    actions: dict[str, int | str] = field(default_factory=dict)
    conditions: dict[str, bool | list[bool]] = field(default_factory=dict)

    def check_against(self, net: PetriNetPlan, *, source: str = "outcomes") -> None:
        """Refuse an outcome for an action or a condition the net does not have (a typo
        would otherwise be ignored silently); raises :class:`PNPFormatError`."""
        actions = set(net.actions())
        functors = {a.split("(", 1)[0] for a in actions}
        for name in self.actions:
            if name not in actions and name not in functors:
                raise PNPFormatError(f"{source}: actions.{name}: no such action in the net "
                                     f"(its actions: {', '.join(sorted(actions)) or 'none'})")
        conditions = set(net.conditions())
        for atom in self.conditions:
            if atom not in conditions:
                raise PNPFormatError(f"{source}: conditions.{atom}: no guard of the net reads it "
                                     f"(its conditions: {', '.join(sorted(conditions)) or 'none'})")

    def factory(self) -> Callable[[str, tuple[str, ...]], ScriptedAction]:
        """An action factory for :class:`planner.pnp.Executor`."""

        def make(name: str, args: tuple[str, ...]) -> ScriptedAction:
            full = f"{name}({','.join(args)})" if args else name
            script = self.actions.get(full, self.actions.get(name, "success"))
            if script == "fail":
                return ScriptedAction(full, fail=True)
            return ScriptedAction(full, steps=1 if script == "success" else int(script))

        return make

    def condition(self, step: Callable[[], int]) -> Callable[[str], bool]:
        """A condition callback reading the executor's step count through ``step()``."""

        def value(atom: str) -> bool:
            v = self.conditions.get(atom, False)
            if isinstance(v, list):
                if not v:
                    return False
                k = min(max(step(), 1), len(v)) - 1
                return v[k]
            return v

        return value


def parse_outcomes(data: Any, *, source: str = "outcomes") -> Outcomes:
    """Validate an outcomes document (see the module doc); errors name the field."""
    if not isinstance(data, Mapping):
        raise PNPFormatError(f"{source}: expected a JSON object with 'actions' and 'conditions'")
    unknown = set(data) - {"actions", "conditions"}
    if unknown:
        raise PNPFormatError(f"{source}: unknown field(s) {sorted(unknown)}")
    actions = data.get("actions", {})
    conditions = data.get("conditions", {})
    if not isinstance(actions, Mapping) or not isinstance(conditions, Mapping):
        raise PNPFormatError(f"{source}: 'actions' and 'conditions' must be objects")
    out = Outcomes()
    for name, script in actions.items():
        ok = script in ("success", "fail") or (
            isinstance(script, int) and not isinstance(script, bool) and script >= 1)
        if not ok:
            raise PNPFormatError(
                f"{source}: actions.{name}: expected \"success\", \"fail\" or a number of "
                f"steps >= 1, got {json.dumps(script)}")
        out.actions[name] = script
    for atom, value in conditions.items():
        if isinstance(value, bool):
            out.conditions[atom] = value
        elif isinstance(value, list) and all(isinstance(v, bool) for v in value):
            out.conditions[atom] = list(value)
        else:
            raise PNPFormatError(
                f"{source}: conditions.{atom}: expected true, false or a list of them, "
                f"got {json.dumps(value)}")
    return out


def load_outcomes(path: str | Path) -> Outcomes:
    """Read and validate an outcomes JSON file."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise PNPFormatError(f"{path}: cannot read: {exc.strerror or exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PNPFormatError(f"{path}:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from None
    except RecursionError:
        raise PNPFormatError(f"{path}: JSON nested too deeply") from None
    return parse_outcomes(data, source=str(path))
