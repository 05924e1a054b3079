"""Execution rules in PNPgen's syntax (thesis 2.3, interrupt operator; Fig. 2.5b).

A rule says what to do when a condition becomes true while an action runs::

    *if* COND *during* ACTION *do* r1; r2; ...; FINAL

``COND`` is a guard (:func:`planner.pnp.labels.parse_guard`) or ``action_failed``; the rule
adds an interrupt transition ``ACTION.interrupt [COND]`` from the action's execution place
(``action_failed`` gives a failure transition ``ACTION.fail`` instead), then the recovery
actions ``r1; r2; ...`` in sequence, then ``FINAL``:

* ``fail_plan`` -- end in a fail place; ``goal`` -- end in a goal place;
* ``restart_plan`` -- back to the init place; ``restart_action`` -- start the action again;
* ``skip_action`` -- continue after the action as if it had ended;
* ``GOTO_x`` -- jump to the place labelled ``LABEL_x`` of an inline plan.

``ACTION`` names an action by its full call (``goto(platform_a)``), its functor
(``goto``), the PNPgen prefix before the first ``_`` (``goto`` for ``goto_printer``), or
``*`` for every action. Lines starting with ``#`` are comments.

>>> parse_rules("*if* obstacle *during* goto *do* say_excuse_me; restart_action")[0].recovery
('say_excuse_me',)
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from planner.pnp.errors import PNPLabelError, PNPRuleError
from planner.pnp.labels import action_functor, parse_guard

__all__ = ["Rule", "FINALS", "parse_rules", "parse_rule", "default_rules", "ACTION_FAILED"]

#: The finals a recovery procedure may end with (besides ``GOTO_x``).
FINALS = ("fail_plan", "goal", "restart_plan", "restart_action", "skip_action")
#: The condition that turns a rule into a failure transition instead of an interrupt.
ACTION_FAILED = "action_failed"

_KEYWORD = re.compile(r"\*[^ *]*\*")


@dataclass(frozen=True)
class Rule:
    """One execution rule: condition, action it watches, recovery steps and final step."""

    condition: str
    action: str
    recovery: tuple[str, ...] = ()
    final: str = "fail_plan"

    @property
    def is_failure(self) -> bool:
        """True for ``action_failed`` rules (a fail transition, not a guarded interrupt)."""
        return self.condition.strip() == ACTION_FAILED

    @property
    def goto_label(self) -> str | None:
        """The label ``x`` of a ``GOTO_x`` final, else None."""
        m = re.match(r"^GOTO[_ ]\s*(.+)$", self.final)
        return m.group(1).strip() if m else None

    def matches(self, action: str) -> bool:
        """Whether the rule applies to an occurrence of ``action``."""
        watched = self.action.strip()
        if watched in ("*", action):
            return True
        functor = action_functor(action)
        if watched == functor:
            return True
        return "(" not in action and functor.split("_")[0] == watched

    def to_text(self) -> str:
        """The rule in PNPgen's syntax."""
        steps = "; ".join([*self.recovery, self.final])
        return f"*if* {self.condition} *during* {self.action} *do* {steps}"


def _split_steps(text: str) -> list[str]:
    return [s.strip() for s in text.split(";") if s.strip()]


def _check_final(final: str, where: str) -> None:
    if final in FINALS or re.match(r"^GOTO[_ ]\s*\S+$", final):
        return
    raise PNPRuleError(
        f"{where}: the recovery must end with one of {', '.join(FINALS)} or GOTO_x, "
        f"not {final!r}"
    )


def _check_condition(condition: str, where: str) -> None:
    if not condition:
        raise PNPRuleError(f"{where}: empty condition after *if*")
    if condition == ACTION_FAILED:
        return
    try:
        parse_guard(condition)
    except PNPLabelError as exc:
        raise PNPRuleError(f"{where}: {exc}") from None


def parse_rule(line: str, *, where: str = "rule", action: str | None = None) -> Rule:
    """Parse one rule; ``action`` is given for inline rules ``*if* C *do* ...`` (no *during*)."""
    parts = _KEYWORD.split(line)
    keywords = _KEYWORD.findall(line)
    if parts and parts[0].strip():
        raise PNPRuleError(f"{where}: text before *if*: {parts[0].strip()!r}")
    expected = ["*if*", "*during*", "*do*"] if action is None else ["*if*", "*do*"]
    if keywords != expected:
        raise PNPRuleError(
            f"{where}: expected {' COND '.join(expected[:2])} ... {expected[-1]} ..., "
            f"found keywords {keywords or 'none'} in {line.strip()!r}"
        )
    condition = parts[1].strip()
    watched = parts[2].strip() if action is None else action
    steps = _split_steps(parts[-1])
    if not watched:
        raise PNPRuleError(f"{where}: empty action after *during*")
    if not steps:
        raise PNPRuleError(f"{where}: empty recovery after *do*")
    _check_condition(condition, where)
    _check_final(steps[-1], where)
    return Rule(condition, watched, tuple(steps[:-1]), steps[-1])


def parse_rules(text: str, *, source: str = "rules") -> list[Rule]:
    """Parse an execution-rules file (one rule per line, ``#`` comments, blank lines)."""
    rules: list[Rule] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        rules.append(parse_rule(line, where=f"{source}:{number}"))
    return rules


def coerce_rules(rules: str | Sequence[Rule] | Iterable[Rule]) -> list[Rule]:
    """Rules given as text (parsed) or as :class:`Rule` objects."""
    if isinstance(rules, str):
        return parse_rules(rules)
    result = list(rules)
    for r in result:
        if not isinstance(r, Rule):
            raise PNPRuleError(f"expected Rule objects or rule text, got {type(r).__name__}")
    return result


def default_rules(actions: Iterable[str] = ("*",), *,
                  interrupt_conditions: Iterable[str] = ()) -> list[Rule]:
    """The robot's default rules: a failed or interrupted action leads to the fail place.

    For every action functor in ``actions`` (``*`` by default: every action) a failure goes to
    a fail place, and so does each condition of ``interrupt_conditions`` while it runs. The
    agent then replans from the current KB (thesis Alg. 1, the repair loop of 6.2.2).

    >>> [r.to_text() for r in default_rules(["goto(a)", "goto(b)", "pick(sd1,a)"])]
    ['*if* action_failed *during* goto *do* fail_plan', '*if* action_failed *during* pick *do* fail_plan']
    """
    functors = list(dict.fromkeys("*" if a == "*" else action_functor(a) for a in actions))
    conditions = list(interrupt_conditions)
    rules: list[Rule] = []
    for f in functors:
        rules.append(Rule(ACTION_FAILED, f, (), "fail_plan"))
        for c in conditions:
            _check_condition(c, "default rule")
            rules.append(Rule(c, f, (), "fail_plan"))
    return rules
