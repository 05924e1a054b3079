"""Shared helpers for the planner.pnp tests: scripted actions that record what happened."""

from __future__ import annotations

from dataclasses import dataclass, field

from planner.pnp import ActionStatus, Executor, PetriNetPlan


@dataclass
class Script:
    """How each action behaves: steps to success, or failure."""

    steps: dict[str, int] = field(default_factory=dict)
    fails: set[str] = field(default_factory=set)
    log: list[str] = field(default_factory=list)

    def factory(self):
        def make(name: str, args: tuple[str, ...]) -> RecordingAction:
            full = f"{name}({','.join(args)})" if args else name
            return RecordingAction(full, self)

        return make


@dataclass
class RecordingAction:
    """Follows the action protocol and logs every call into the script's log."""

    name: str
    script: Script
    failure_reason: str | None = None
    done: int = 0

    def start(self) -> None:
        self.script.log.append(f"start {self.name}")

    def step(self, dt: float) -> ActionStatus:
        self.done += 1
        self.script.log.append(f"step {self.name}")
        if self.name in self.script.fails:
            self.failure_reason = f"{self.name} could not finish"
            return ActionStatus.FAILED
        need = self.script.steps.get(self.name, 1)
        return ActionStatus.SUCCEEDED if self.done >= need else ActionStatus.RUNNING

    def interrupt(self) -> None:
        self.script.log.append(f"interrupt {self.name}")

    def resume(self) -> None:
        self.script.log.append(f"resume {self.name}")


def run(net: PetriNetPlan, script: Script | None = None, conditions=None, max_steps=200,
        **kw):
    """Run ``net`` with scripted actions and a dict (or callable) of conditions."""
    script = script or Script()
    cond = conditions if callable(conditions) else (conditions or {}).get
    ex = Executor(net, script.factory(), lambda a: bool(cond(a)), **kw)
    return ex.run(max_steps), script, ex


def hand_net(places, transitions, arcs) -> PetriNetPlan:
    """A hand-written net: ``places`` (id, label, tokens), ``transitions`` (id, label), arcs."""
    net = PetriNetPlan("hand")
    for pid, label, tokens in places:
        net.add_place(pid, label, tokens=tokens)
    for tid, label in transitions:
        net.add_transition(tid, label)
    for arc in arcs:
        net.add_arc(*arc)
    return net
