"""Labels of Petri Net Plans: place kinds, action calls and guards (thesis 2.3, Def. 2.13).

Place labels (the ``name`` of a PNML place) give the place its role:

* ``init`` -- an input place of the whole plan (it usually holds the initial token);
* ``A.exec`` (also ``A.ex`` and the older ``ex.A``) -- the execution place of action ``A``;
* ``goal``, ``goal(n)`` -- a goal place; ``fail``, ``fail(n)`` -- a failure place;
* anything else is an inert (plain) place.

Transition labels are space-separated action calls ``A.start``, ``A.end``,
``A.interrupt`` (or ``A.interr``), ``A.fail`` and ``A.resume``, with at most one guard
``[cond]`` anywhere in the label. Guards are in prefix form -- ``(and c c ...)``,
``(or c ...)``, ``(not c)`` or a bare atom -- and the outermost parentheses may be left
out: ``[not obstacle]`` is ``[(not obstacle)]``. An atom is a KB query such as
``obstacle`` or ``on(sd1,platform_b)``, or ``a.b``: action ``a``'s own condition ``b``.
``[]`` (an empty guard), ``true`` and ``false`` are constants.

>>> parse_transition_label("goto(a).interrupt [not path_free]").guard.to_text()
'(not path_free)'
>>> parse_place_label("ex.goto").action
'goto'
"""

from __future__ import annotations

import enum
import itertools
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from planner.pnp.errors import PNPLabelError

__all__ = [
    "PlaceKind",
    "PlaceLabel",
    "CallKind",
    "Call",
    "Guard",
    "Atom",
    "Not",
    "And",
    "Or",
    "Const",
    "TRUE",
    "TransitionLabel",
    "parse_place_label",
    "parse_transition_label",
    "parse_guard",
    "split_action",
    "action_functor",
    "format_transition_label",
    "OWN_CONDITIONS",
]


class PlaceKind(enum.Enum):
    """The role of a place in a Petri Net Plan (Def. 2.13)."""

    INIT = "init"
    """An input place of the plan; the initial marking usually puts a token here."""
    EXEC = "exec"
    """The execution place of an action (or of a sub-plan called at this place)."""
    GOAL = "goal"
    """A goal place: a token here ends the plan successfully."""
    FAIL = "fail"
    """A failure place: a token here ends the plan with a failure (the agent replans)."""
    PLAIN = "plain"
    """Any other place: an inert condition between transitions."""


@dataclass(frozen=True)
class PlaceLabel:
    """A parsed place label: its kind, the action of an execution place, a goal/fail index."""

    kind: PlaceKind
    action: str | None = None
    index: int | None = None


_INDEXED = re.compile(r"^(goal|fail)\s*\(\s*(\d+)\s*\)$")


def parse_place_label(label: str) -> PlaceLabel:
    """Classify a place label (thesis 2.3): init, ``A.exec``/``A.ex``/``ex.A``, goal, fail, plain.

    >>> parse_place_label("goal(2)")
    PlaceLabel(kind=<PlaceKind.GOAL: 'goal'>, action=None, index=2)
    """
    text = label.strip()
    if text == "init":
        return PlaceLabel(PlaceKind.INIT)
    if text in ("goal", "fail"):
        return PlaceLabel(PlaceKind(text))
    m = _INDEXED.match(text)
    if m:
        return PlaceLabel(PlaceKind(m.group(1)), index=int(m.group(2)))
    for suffix in (".exec", ".ex"):
        if text.endswith(suffix) and len(text) > len(suffix):
            return PlaceLabel(PlaceKind.EXEC, action=text[: -len(suffix)])
    if text.startswith("ex.") and len(text) > 3:
        return PlaceLabel(PlaceKind.EXEC, action=text[3:])
    return PlaceLabel(PlaceKind.PLAIN)


#: An action's own conditions, computed by the executor: ``A.done``, ``A.failed``, ...
OWN_CONDITIONS = ("done", "failed", "running", "interrupted")


class CallKind(enum.Enum):
    """What a transition does to an action (thesis 2.3, Fig. 2.4)."""

    START = "start"
    """Start the action (a new instance from the action factory)."""
    END = "end"
    """End it: unguarded, wait until it succeeds; guarded, fire when the guard holds."""
    INTERRUPT = "interrupt"
    """Interrupt it (it keeps its state and may be resumed)."""
    FAIL = "fail"
    """Take the failure branch: enabled once the action has failed (or timed out)."""
    RESUME = "resume"
    """Resume an interrupted action."""


_CALL_ALIASES = {
    "start": CallKind.START,
    "end": CallKind.END,
    "interrupt": CallKind.INTERRUPT,
    "interr": CallKind.INTERRUPT,
    "fail": CallKind.FAIL,
    "resume": CallKind.RESUME,
}


@dataclass(frozen=True)
class Call:
    """One action call of a transition label, such as ``goto(platform_a).start``."""

    action: str
    kind: CallKind

    def to_text(self) -> str:
        """The call as written in a label."""
        return f"{self.action}.{self.kind.value}"


# ---------------------------------------------------------------------------- guards


class Guard:
    """A condition over atoms, in PNP's prefix form (thesis 2.3: conditions verified at run time)."""

    def evaluate(self, value: Callable[[str], bool]) -> bool:  # pragma: no cover - abstract
        """Truth of the guard, asking ``value(atom)`` for each atom (lazily, left to right)."""
        raise NotImplementedError

    def atoms(self) -> list[str]:  # pragma: no cover - abstract
        """The atoms the guard mentions, in order of first appearance."""
        raise NotImplementedError

    def to_text(self) -> str:  # pragma: no cover - abstract
        """The guard in canonical prefix form (what :func:`parse_guard` reads back)."""
        raise NotImplementedError


@dataclass(frozen=True)
class Const(Guard):
    """``true`` or ``false``; ``[]`` is ``true``."""

    value: bool

    def evaluate(self, value: Callable[[str], bool]) -> bool:
        return self.value

    def atoms(self) -> list[str]:
        return []

    def to_text(self) -> str:
        return "true" if self.value else "false"


TRUE = Const(True)


@dataclass(frozen=True)
class Atom(Guard):
    """An atomic condition: a KB query (``on(sd1,platform_b)``) or ``a.b`` (action a's own)."""

    name: str

    def evaluate(self, value: Callable[[str], bool]) -> bool:
        return bool(value(self.name))

    def atoms(self) -> list[str]:
        return [self.name]

    def to_text(self) -> str:
        return self.name


@dataclass(frozen=True)
class Not(Guard):
    """``(not c)``."""

    operand: Guard

    def evaluate(self, value: Callable[[str], bool]) -> bool:
        return not self.operand.evaluate(value)

    def atoms(self) -> list[str]:
        return self.operand.atoms()

    def to_text(self) -> str:
        return f"(not {self.operand.to_text()})"


@dataclass(frozen=True)
class And(Guard):
    """``(and c1 c2 ...)``."""

    operands: tuple[Guard, ...]

    def evaluate(self, value: Callable[[str], bool]) -> bool:
        return all(g.evaluate(value) for g in self.operands)

    def atoms(self) -> list[str]:
        return _unique(a for g in self.operands for a in g.atoms())

    def to_text(self) -> str:
        return "(and " + " ".join(g.to_text() for g in self.operands) + ")"


@dataclass(frozen=True)
class Or(Guard):
    """``(or c1 c2 ...)``."""

    operands: tuple[Guard, ...]

    def evaluate(self, value: Callable[[str], bool]) -> bool:
        return any(g.evaluate(value) for g in self.operands)

    def atoms(self) -> list[str]:
        return _unique(a for g in self.operands for a in g.atoms())

    def to_text(self) -> str:
        return "(or " + " ".join(g.to_text() for g in self.operands) + ")"


def _unique(items: Iterator[str]) -> list[str]:
    return list(dict.fromkeys(items))


def _tokenize_guard(text: str) -> list[str]:
    """Split a guard into ``(``, ``)`` and atoms; ``name(args)`` stays one atom."""
    tokens: list[str] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
        elif c in "()":
            tokens.append(c)
            i += 1
        else:
            j = i
            depth = 0
            while j < n:
                ch = text[j]
                if ch == "(":
                    if j == i:
                        break
                    depth += 1
                elif ch == ")":
                    if depth == 0:
                        break
                    depth -= 1
                elif ch.isspace() and depth == 0:
                    break
                j += 1
            if depth != 0:
                raise PNPLabelError(f"unbalanced parentheses in condition {text!r}")
            tokens.append(re.sub(r"\s+", "", text[i:j]))
            i = j
    return tokens


_OPERATORS = ("and", "or", "not")


MAX_GUARD_DEPTH = 32
"""Parenthesis nesting of a guard (the parser is recursive)."""


def parse_guard(text: str) -> Guard:
    """Parse a guard in prefix form; outer parentheses are optional; empty is true.

    >>> parse_guard("and personhere (not closetotarget)").to_text()
    '(and personhere (not closetotarget))'
    >>> parse_guard("on(sd1, platform_b)").to_text()
    'on(sd1,platform_b)'
    """
    tokens = _tokenize_guard(text)
    if not tokens:
        return TRUE
    depth = deepest = 0
    for tok in tokens:
        depth += 1 if tok == "(" else -1 if tok == ")" else 0
        deepest = max(deepest, depth)
    if deepest > MAX_GUARD_DEPTH:
        raise PNPLabelError(f"guard nested {deepest} levels deep (at most {MAX_GUARD_DEPTH})")
    if tokens[0] in _OPERATORS:  # outer parentheses left out
        tokens = ["(", *tokens, ")"]
    pos = 0

    def expr() -> Guard:
        nonlocal pos
        if pos >= len(tokens):
            raise PNPLabelError(f"condition {text!r} ends too early")
        tok = tokens[pos]
        pos += 1
        if tok == ")":
            raise PNPLabelError(f"unexpected ')' in condition {text!r}")
        if tok != "(":
            if tok in _OPERATORS:
                raise PNPLabelError(f"operator {tok!r} needs parentheses in condition {text!r}")
            if tok == "true":
                return TRUE
            if tok == "false":
                return Const(False)
            return Atom(tok)
        if pos >= len(tokens):
            raise PNPLabelError(f"condition {text!r} ends too early")
        head = tokens[pos]
        if head not in _OPERATORS:  # a parenthesised single condition: (c)
            inner = expr()
            if pos >= len(tokens) or tokens[pos] != ")":
                raise PNPLabelError(
                    f"expected ')' after {inner.to_text()!r} in condition {text!r} "
                    "(operators are written first: (and a b))"
                )
            pos += 1
            return inner
        pos += 1
        args: list[Guard] = []
        while pos < len(tokens) and tokens[pos] != ")":
            args.append(expr())
        if pos >= len(tokens):
            raise PNPLabelError(f"missing ')' in condition {text!r}")
        pos += 1
        if head == "not":
            if len(args) != 1:
                raise PNPLabelError(f"'not' takes one condition in {text!r}")
            return Not(args[0])
        if not args:
            raise PNPLabelError(f"{head!r} needs at least one condition in {text!r}")
        return And(tuple(args)) if head == "and" else Or(tuple(args))

    guard = expr()
    if pos != len(tokens):
        raise PNPLabelError(f"unexpected {tokens[pos]!r} in condition {text!r}")
    return guard


# ------------------------------------------------------------------------ transitions


@dataclass(frozen=True)
class TransitionLabel:
    """A parsed transition label: its calls, its guard (or None) and words it did not know."""

    calls: tuple[Call, ...] = ()
    guard: Guard | None = None
    unknown: tuple[str, ...] = field(default=())

    def calls_of(self, kind: CallKind) -> list[Call]:
        """The calls of one kind."""
        return [c for c in self.calls if c.kind is kind]

    def actions(self) -> list[str]:
        """The actions this transition calls."""
        return _unique(c.action for c in self.calls)


def _split_words(text: str) -> list[str]:
    """Whitespace-separated words, keeping ``goto(a, b).start`` together."""
    words: list[str] = []
    current: list[str] = []
    depth = 0
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth = max(0, depth - 1)
        if ch.isspace() and depth == 0:
            if current:
                words.append("".join(current))
                current = []
        elif not (ch.isspace() and depth > 0):
            current.append(ch)
    if current:
        words.append("".join(current))
    return words


def parse_transition_label(label: str) -> TransitionLabel:
    """Parse a transition label: space-separated calls and at most one ``[guard]`` anywhere.

    Words that are not calls are kept in ``unknown`` (the static checks report them).

    >>> t = parse_transition_label("[(and personhere closetotarget)] goto.interrupt")
    >>> t.calls[0].kind.value, t.guard.atoms()
    ('interrupt', ['personhere', 'closetotarget'])
    """
    opens = label.count("[")
    if opens != label.count("]"):
        raise PNPLabelError(f"unbalanced brackets in transition label {label!r}")
    if opens > 1:
        raise PNPLabelError(f"transition label {label!r} has more than one guard")
    guard: Guard | None = None
    rest = label
    if opens == 1:
        start, end = label.index("["), label.index("]")
        if end < start:
            raise PNPLabelError(f"unbalanced brackets in transition label {label!r}")
        guard = parse_guard(label[start + 1 : end])
        rest = label[:start] + " " + label[end + 1 :]
    calls: list[Call] = []
    unknown: list[str] = []
    for word in _split_words(rest):
        action, dot, kind = word.rpartition(".")
        if dot and action and kind in _CALL_ALIASES:
            calls.append(Call(action, _CALL_ALIASES[kind]))
        else:
            unknown.append(word)
    return TransitionLabel(tuple(calls), guard, tuple(unknown))


def format_transition_label(calls: Iterator[Call] | tuple[Call, ...] | list[Call],
                            guard: Guard | None = None) -> str:
    """Write a transition label: the calls, then the guard in brackets.

    >>> format_transition_label([Call("goto(a)", CallKind.END)], parse_guard("not obstacle"))
    'goto(a).end [(not obstacle)]'
    """
    parts = [c.to_text() for c in calls]
    if guard is not None:
        parts.append(f"[{'' if guard == TRUE else guard.to_text()}]")
    return " ".join(parts)


_ACTION = re.compile(r"^\s*([^()\s]+)\s*(?:\((.*)\))?\s*$")


def split_action(action: str) -> tuple[str, tuple[str, ...]]:
    """``"goto(platform_a)"`` -> ``("goto", ("platform_a",))``; ``"say_hello"`` -> ``("say_hello", ())``.

    >>> split_action("search(sd1, platform_a)")
    ('search', ('sd1', 'platform_a'))
    """
    m = _ACTION.match(action)
    if not m:
        return action.strip(), ()
    name, args = m.group(1), m.group(2)
    if args is None or not args.strip():
        return name, ()
    return name, tuple(a.strip() for a in args.split(","))


def action_functor(action: str) -> str:
    """The action's name without its arguments: ``goto(platform_a)`` -> ``goto``."""
    return split_action(action)[0]


def truth_assignments(atoms: list[str]) -> Iterator[dict[str, bool]]:
    """Every assignment of truth values to ``atoms`` (for the sensing-branch checks)."""
    for values in itertools.product((False, True), repeat=len(atoms)):
        yield dict(zip(atoms, values))
