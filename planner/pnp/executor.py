"""Execute a Petri Net Plan by driving actions that follow the action protocol (thesis 2.3, 6.2.2).

Actions are duck-typed (docs/contracts.md, "The action protocol"): ``name``, ``start()``,
``step(dt) -> ActionStatus``, ``interrupt()``, ``resume()`` and ``failure_reason``. The
executor creates one with ``action_factory(name, args)`` at each ``A.start`` (a sub-plan
in ``net.subplans[A]`` runs instead, as a nested executor), asks ``condition(atom)`` for
guard atoms, and per :meth:`Executor.tick`:

1. **fires** transitions until none is enabled, one at a time, re-evaluating after each;
2. **steps** every running action by ``dt`` seconds of simulated time (in start order).

A transition is enabled when its input places hold enough tokens, its guard holds and its
calls allow it: an unguarded ``A.end`` waits for A to succeed, a guarded ``A.end`` fires
when its guard holds (stopping A if it still runs), ``A.fail`` waits for A to fail (or time
out), ``A.resume`` for A to be interrupted; ``A.start`` and ``A.interrupt`` need no action
state. Guard atoms ``A.done``, ``A.failed``, ``A.running`` and ``A.interrupted`` are A's own
conditions, computed by the executor; any other ``A.b`` is asked of the running action's
``condition(b)`` method when it has one, else of the callback.

**Firing order** (deterministic, unlike the C++ PNP executor's pointer order): among the
enabled transitions the first by (rank, position in the net) fires, where rank is 0 for a
transition with an ``A.fail`` call, 1 with ``A.interrupt``, 2 with ``A.end``, 3 for the
rest -- failures and monitors preempt normal progress, so a condition that holds as an
action ends is still handled. Position is the PNML document order.

**Ending**: a marked fail place gives ``FAIL`` (checked before goal places), a marked goal
place ``GOAL``; the other running actions are then interrupted. An action failure that no
``A.fail`` transition of the current marking handles ends the run at once with ``FAIL``
naming the action; an unhandled time-out gives ``TIMEOUT``. ``STUCK``: no action runs and
no marked transition can ever fire (each waits on an action state that cannot come; a
transition waiting only on a guard keeps the run going). :meth:`Executor.run` gives
``TIMEOUT`` after ``max_steps`` ticks.

**Monitoring and repair** (Alg. 1 loop): ``precondition(action)`` is asked before each
start -- if false the start does not fire -- and ``effect(action)`` after each end; a
mismatch ends the run with ``FAIL`` and a :class:`Failure` naming the action and why. The
agent replans from the current KB and calls :meth:`Executor.resume_with` with the new net:
the running actions are stopped, and the new net continues from a *safe marking* -- its own
initial marking (the new plan starts from the state the planner saw), or a marking given
explicitly (place ids of the new net). Steps, time, fired labels and the trace continue.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol, TextIO

from planner.pnp.errors import PNPExecutionError, PNPNetError
from planner.pnp.labels import OWN_CONDITIONS, Call, CallKind, PlaceKind, split_action
from planner.pnp.model import Marking, PetriNetPlan
from planner.pnp.trace import TraceWriter

__all__ = [
    "ActionStatus",
    "Action",
    "ExecutionStatus",
    "Failure",
    "ExecutionResult",
    "Executor",
    "SubPlanAction",
    "OWN_CONDITIONS",
]


class ActionStatus(enum.Enum):
    """What ``Action.step`` returns (the action protocol; sim2d has its own copy)."""

    RUNNING = "running"
    """The behaviour is still going."""
    SUCCEEDED = "succeeded"
    """The behaviour finished successfully."""
    FAILED = "failed"
    """The behaviour failed; ``failure_reason`` says why."""


class Action(Protocol):
    """The action protocol (docs/contracts.md): what the executor drives."""

    name: str
    failure_reason: str | None

    def start(self) -> None: ...

    def step(self, dt: float) -> Any: ...

    def interrupt(self) -> None: ...

    def resume(self) -> None: ...


class ExecutionStatus(enum.Enum):
    """The state of a plan run (thesis 2.3); values are the CLI's status words."""

    RUNNING = "running"
    """The plan is running: tick again."""
    GOAL = "goal"
    """A goal place is marked: the plan succeeded."""
    FAIL = "fail"
    """A fail place is marked, or an action failure / monitoring mismatch ended the run."""
    STUCK = "stuck"
    """No transition can ever fire again and no goal or fail place is marked."""
    TIMEOUT = "timeout"
    """The step limit of :meth:`Executor.run` was reached, or an unhandled action time-out."""
    INTERRUPTED = "interrupted"
    """:meth:`Executor.interrupt` stopped the run (Ctrl-C)."""



_RANK = {CallKind.FAIL: 0, CallKind.INTERRUPT: 1, CallKind.END: 2}


@dataclass
class Failure:
    """Why a run failed: the action (if any), a reason in words, and its kind.

    ``kind`` is ``action`` (the action failed), ``precondition``, ``effect``, ``timeout``,
    ``fail_place`` (a fail place was reached), ``stuck``, ``step_limit`` or ``livelock``.
    """

    kind: str
    reason: str
    action: str | None = None
    step: int = 0
    place: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)


@dataclass
class ExecutionResult:
    """The outcome of :meth:`Executor.run`: status, fired labels in order, ticks taken."""

    status: ExecutionStatus
    fired: list[str]
    steps: int
    failure: Failure | None = None
    marking: Marking = field(default_factory=dict)
    time: float = 0.0


def _status_word(status: Any) -> str:
    """Normalise a duck-typed ActionStatus (any enum with these names or values)."""
    for attr in ("value", "name"):
        value = getattr(status, attr, None)
        if isinstance(value, str):
            return value.lower()
    return str(status).lower()


@dataclass
class _Runtime:
    name: str
    action: Any
    state: str  # running | succeeded | failed | interrupted | ended
    order: int
    live: dict[str, _Runtime] = field(repr=False, compare=False, default_factory=dict)
    elapsed: float = 0.0
    reason: str | None = None
    kind: str = "action"
    succeeded: bool = False

    def __setattr__(self, key: str, value: Any) -> None:
        object.__setattr__(self, key, value)
        if key in ("state", "live") and hasattr(self, "live") and hasattr(self, "state"):
            if self.state == "running":
                self.live[self.name] = self
            elif self.live.get(self.name) is self:
                del self.live[self.name]


class Executor:
    """Runs a :class:`PetriNetPlan` tick by tick (see the module doc for the semantics).

    ``timeouts`` (action -> simulated seconds) add to ``net.timeouts``; ``trace`` receives
    JSON lines (:mod:`planner.pnp.trace`).
    """

    def __init__(
        self,
        net: PetriNetPlan,
        action_factory: Callable[[str, tuple[str, ...]], Any],
        condition: Callable[[str], bool],
        *,
        trace: TextIO | None = None,
        precondition: Callable[[str], bool] | None = None,
        effect: Callable[[str], bool] | None = None,
        timeouts: Mapping[str, float] | None = None,
    ) -> None:
        self.action_factory = action_factory
        self.condition = condition
        self.precondition = precondition
        self.effect = effect
        self.extra_timeouts = dict(timeouts or {})
        self.trace = TraceWriter(trace)
        self.steps = 0
        self.time = 0.0
        self.fired: list[str] = []
        self.failure: Failure | None = None
        self.status = ExecutionStatus.RUNNING
        self._paused: list[_Runtime] = []
        self._install(net, None)
        self._record("init", net=net.name, marking=dict(sorted(self.marking.items())))

    # ---------------------------------------------------------------- public API
    def tick(self, dt: float = 1.0) -> ExecutionStatus:
        """Fire what is enabled, then step every running action by ``dt`` simulated seconds
        (the driver steps the world after this, docs/contracts.md)."""
        if self.status is not ExecutionStatus.RUNNING:
            return self.status
        if dt < 0:
            raise PNPExecutionError(f"dt must not be negative, got {dt}")
        self.steps += 1
        self._cache: dict[str, bool] = {}
        self._fire_phase()
        if self.status is ExecutionStatus.RUNNING:
            self._step_phase(dt)
        self.time = round(self.time + dt, 9)
        if self.status is ExecutionStatus.RUNNING:
            self._check_stuck()
        return self.status

    def run(self, max_steps: int = 1000, dt: float = 1.0) -> ExecutionResult:
        """Tick until the run ends or ``max_steps`` ticks pass (then ``TIMEOUT``)."""
        while self.status is ExecutionStatus.RUNNING and self.steps < max_steps:
            self.tick(dt)
        if self.status is ExecutionStatus.RUNNING:
            self._finish(ExecutionStatus.TIMEOUT,
                         Failure("step_limit", f"no goal after {max_steps} steps", None,
                                 self.steps))
        return self.result()

    def result(self) -> ExecutionResult:
        """The run so far as an :class:`ExecutionResult`."""
        return ExecutionResult(self.status, list(self.fired), self.steps, self.failure,
                               dict(self.marking), self.time)

    def interrupt(self) -> ExecutionStatus:
        """Interrupt every running action (Ctrl-C); the status becomes ``INTERRUPTED``."""
        if self.status is ExecutionStatus.RUNNING:
            self._paused = [rt for _, rt in self._running()]
            for rt in self._paused:
                rt.action.interrupt()
                rt.state = "interrupted"
            self.status = ExecutionStatus.INTERRUPTED
            self._record("end", status=self.status.value, failure=None)
        return self.status

    def resume(self) -> ExecutionStatus:
        """Continue after :meth:`interrupt`: resume the actions it interrupted."""
        if self.status is ExecutionStatus.INTERRUPTED:
            for rt in self._paused:
                if rt.state == "interrupted":
                    rt.action.resume()
                    rt.state = "running"
            self._paused = []
            self.status = ExecutionStatus.RUNNING
            self._record("resume", net=self.net.name, marking=dict(sorted(self.marking.items())))
        return self.status

    def resume_with(self, net: PetriNetPlan, *, marking: Mapping[str, int] | None = None,
                    ) -> ExecutionStatus:
        """Continue with a replanned ``net`` from a safe marking (its initial marking unless
        ``marking`` is given); running actions are interrupted first."""
        for _, rt in self._running():
            rt.action.interrupt()
            rt.state = "interrupted"
        self._install(net, marking)
        self.failure = None
        self.status = ExecutionStatus.RUNNING
        self._record("resume", net=net.name, marking=dict(sorted(self.marking.items())))
        return self.status

    def running_actions(self) -> list[str]:
        """The actions running now, in start order."""
        return [name for name, _ in self._running()]

    # ------------------------------------------------------------------ internals
    def _install(self, net: PetriNetPlan, marking: Mapping[str, int] | None) -> None:
        try:
            self.marking: Marking = (net.initial_marking() if marking is None
                                     else net.validate_marking(marking))
        except PNPNetError as exc:
            raise PNPExecutionError(str(exc)) from None
        self.net = net
        self.timeouts = {**net.timeouts, **self.extra_timeouts}
        self.runtimes: dict[str, _Runtime] = {}
        self._live: dict[str, _Runtime] = {}
        self._starts = 0
        self._order = {t: k for k, t in enumerate(net.transitions)}
        self._place_order = {p: k for k, p in enumerate(net.places)}
        self._rank = {}
        for tid, t in net.transitions.items():
            kinds = [_RANK.get(c.kind, 3) for c in t.calls()]
            self._rank[tid] = (min(kinds, default=3), self._order[tid])
        self._no_input = [t for t in net.transitions if not net.pre(t)]
        self._actions = set(net.actions())
        self._goal = set(net.places_of_kind(PlaceKind.GOAL))
        self._fail = set(net.places_of_kind(PlaceKind.FAIL))
        self._cache = {}
        # the transitions whose input places hold enough tokens, in firing order; kept up
        # to date as transitions fire (only those next to the fired one can change)
        self._marked = {t for t in self._no_input}
        self._marked.update(t for p in self.marking for t in net.outputs_of(p)
                            if net.marking_enabled(self.marking, t))
        self._ordered: list[str] | None = None

    def _record(self, event: str, **fields: Any) -> None:
        self.trace.write({"event": event, "step": self.steps, "time": self.time, **fields})

    def _running(self) -> list[tuple[str, _Runtime]]:
        return sorted(self._live.items(), key=lambda item: item[1].order)

    def _candidates(self) -> list[str]:
        """The transitions the marking enables, by (rank, net position)."""
        if self._ordered is None:
            self._ordered = sorted(self._marked, key=self._rank.__getitem__)
        return self._ordered

    def _marking_changed(self, tid: str) -> None:
        """Update the marked candidates after ``tid`` fired: only the transitions taking
        tokens from its input or output places can have changed."""
        net = self.net
        for p in (*net.pre(tid), *net.post(tid)):
            for t in net.outputs_of(p):
                if net.marking_enabled(self.marking, t):
                    self._marked.add(t)
                else:
                    self._marked.discard(t)
        self._ordered = None

    def _value(self, atom: str) -> bool:
        action, dot, own = atom.rpartition(".")
        if dot and action:
            rt = self.runtimes.get(action)
            if own in OWN_CONDITIONS and (rt is not None or action in self._actions):
                state = rt.state if rt else "idle"
                return {"done": rt is not None and rt.succeeded,
                        "failed": state == "failed",
                        "running": state == "running",
                        "interrupted": state == "interrupted"}[own]
            if rt is not None and callable(getattr(rt.action, "condition", None)):
                answer = rt.action.condition(own)
                if answer is not None:
                    return bool(answer)
        if atom not in self._cache:
            self._cache[atom] = bool(self.condition(atom))
        return self._cache[atom]

    def _calls_allow(self, tid: str) -> bool:
        t = self.net.transitions[tid]
        guarded = t.parsed.guard is not None
        for call in t.parsed.calls:
            rt = self.runtimes.get(call.action)
            state = rt.state if rt else "idle"
            if call.kind is CallKind.END and not guarded and state != "succeeded":
                return False
            if call.kind is CallKind.END and guarded and state in ("failed", "idle"):
                return False
            if call.kind is CallKind.FAIL and state != "failed":
                return False
            if call.kind is CallKind.RESUME and state != "interrupted":
                return False
        return True

    def _enabled(self, tid: str) -> tuple[bool, dict[str, bool]]:
        if not self._calls_allow(tid):
            return False, {}
        guard = self.net.transitions[tid].parsed.guard
        if guard is None:
            return True, {}
        asked: dict[str, bool] = {}

        def value(atom: str) -> bool:
            asked[atom] = self._value(atom)
            return asked[atom]

        return guard.evaluate(value), asked

    def _fire_phase(self) -> None:
        limit = 10 * len(self.net.transitions) + 10
        for _ in range(limit):
            chosen: tuple[str, dict[str, bool]] | None = None
            for tid in self._candidates():
                ok, asked = self._enabled(tid)
                if ok:
                    chosen = (tid, asked)
                    break
            if chosen is None:
                return
            if not self._fire(*chosen) or self.status is not ExecutionStatus.RUNNING:
                return
        self._finish(ExecutionStatus.STUCK,
                     Failure("livelock", f"more than {limit} firings without time passing",
                             None, self.steps))

    def _fire(self, tid: str, asked: dict[str, bool]) -> bool:
        t = self.net.transitions[tid]
        calls = t.parsed.calls
        if self.precondition is not None:
            for call in calls:
                if call.kind is CallKind.START and not self.precondition(call.action):
                    self._finish(ExecutionStatus.FAIL, Failure(
                        "precondition", f"precondition of {call.action} does not hold",
                        call.action, self.steps))
                    return False
        for call in calls:
            self._apply(call)
        self.marking = self.net.fire(self.marking, tid)
        self._marking_changed(tid)
        self.fired.append(t.label)
        self._record("fire", transition=tid, label=t.label, conditions=asked,
                     marking=dict(sorted(self.marking.items())))
        if self.effect is not None:
            for call in calls:
                if call.kind is CallKind.END and not self.effect(call.action):
                    self._finish(ExecutionStatus.FAIL, Failure(
                        "effect", f"effects of {call.action} do not hold after it ended",
                        call.action, self.steps))
                    return False
        marked = set(self.marking)
        fail = sorted(marked & self._fail, key=self._place_order.__getitem__)
        goal = sorted(marked & self._goal, key=self._place_order.__getitem__)
        if fail:
            failure = self.failure or Failure(
                "fail_place", f"fail place {fail[0]!r} reached", None, self.steps, fail[0])
            failure.place = fail[0]
            self._finish(ExecutionStatus.FAIL, failure)
        elif goal:
            self._finish(ExecutionStatus.GOAL, None)
        return True

    def _apply(self, call: Call) -> None:
        rt = self.runtimes.get(call.action)
        if call.kind is CallKind.START:
            action = self._make(call.action)
            action.start()
            self._starts += 1
            if rt is not None and rt.state == "running":
                rt.state = "ended"  # a restart replaces the running instance
            self.runtimes[call.action] = _Runtime(call.action, action, "running", self._starts,
                                                  self._live)
        elif rt is None:
            return
        elif call.kind is CallKind.END:
            if rt.state == "running":
                rt.action.interrupt()
            rt.state = "ended"
        elif call.kind is CallKind.INTERRUPT:
            if rt.state == "running":
                rt.action.interrupt()
            rt.state = "interrupted"
        elif call.kind is CallKind.FAIL:
            self.failure = Failure(rt.kind, rt.reason or f"{call.action} failed", call.action,
                                   self.steps)
            rt.state = "ended"
            rt.reason = rt.reason or "failed"
        elif call.kind is CallKind.RESUME:
            rt.action.resume()
            rt.state = "running"

    def _make(self, action: str) -> Any:
        sub = self.net.subplans.get(action)
        if sub is not None:
            return SubPlanAction(action, sub, self.action_factory, self.condition,
                                 precondition=self.precondition, effect=self.effect)
        name, args = split_action(action)
        return self.action_factory(name, args)

    def _step_phase(self, dt: float) -> None:
        for name, rt in self._running():
            word = _status_word(rt.action.step(dt))
            rt.elapsed = round(rt.elapsed + dt, 9)
            if word == "succeeded":
                rt.state, rt.succeeded = "succeeded", True
                self._record("action", action=name, status="succeeded", reason=None)
                continue
            limit = self.timeouts.get(name)
            if word == "failed":
                rt.state, rt.kind = "failed", "action"
                rt.reason = getattr(rt.action, "failure_reason", None) or f"{name} failed"
                self._record("action", action=name, status="failed", reason=rt.reason)
            elif limit is not None and rt.elapsed >= limit:
                rt.action.interrupt()
                rt.state, rt.kind = "failed", "timeout"
                rt.reason = f"{name} timed out after {limit:g} s"
                self._record("action", action=name, status="timeout", reason=rt.reason)
            else:
                continue
            if not self._failure_handled(name):
                status = (ExecutionStatus.TIMEOUT if rt.kind == "timeout"
                          else ExecutionStatus.FAIL)
                self._finish(status, Failure(rt.kind, rt.reason, name, self.steps))
                return

    def _failure_handled(self, action: str) -> bool:
        for p in self.marking:
            for t in self.net.outputs_of(p):
                if any(c.action == action and c.kind is CallKind.FAIL
                       for c in self.net.transitions[t].parsed.calls):
                    return True
        return False

    def _check_stuck(self) -> None:
        if self._running():
            return
        for tid in self._candidates():
            if self._calls_allow(tid):
                return  # enabled now, or waiting only on its guard
        failed = [(n, r) for n, r in self.runtimes.items() if r.state == "failed"]
        if failed:
            name, rt = failed[0]
            self._finish(ExecutionStatus.FAIL, Failure(rt.kind, rt.reason or "failed", name,
                                                       self.steps))
        else:
            self._finish(ExecutionStatus.STUCK, Failure(
                "stuck", "no transition can fire again and no goal or fail place is marked",
                None, self.steps))

    def _finish(self, status: ExecutionStatus, failure: Failure | None) -> None:
        for _, rt in self._running():
            rt.action.interrupt()
            rt.state = "interrupted"
        self.status = status
        self.failure = failure
        self._record("end", status=status.value,
                     failure=failure.to_dict() if failure is not None else None)


class SubPlanAction:
    """A sub-plan run at an execution place (Def. 2.13), wrapped in the action protocol."""

    def __init__(self, name: str, net: PetriNetPlan,
                 action_factory: Callable[[str, tuple[str, ...]], Any],
                 condition: Callable[[str], bool], **monitors: Any) -> None:
        self.name = name
        self.net = net
        self.failure_reason: str | None = None
        self._factory = action_factory
        self._condition = condition
        self._monitors = monitors
        self.executor: Executor | None = None

    def start(self) -> None:
        """Start the sub-plan from its initial marking."""
        self.executor = Executor(self.net, self._factory, self._condition, **self._monitors)

    def step(self, dt: float) -> ActionStatus:
        """One tick of the sub-plan: GOAL is success, any other end a failure."""
        assert self.executor is not None, "start() first"
        status = self.executor.tick(dt)
        if status is ExecutionStatus.RUNNING:
            return ActionStatus.RUNNING
        if status is ExecutionStatus.GOAL:
            return ActionStatus.SUCCEEDED
        failure = self.executor.failure
        self.failure_reason = (f"sub-plan {self.name} ended {status.value}"
                               + (f": {failure.reason}" if failure else ""))
        return ActionStatus.FAILED

    def interrupt(self) -> None:
        """Interrupt the sub-plan's running actions."""
        if self.executor is not None:
            self.executor.interrupt()

    def resume(self) -> None:
        """Resume the sub-plan."""
        if self.executor is not None:
            self.executor.resume()
