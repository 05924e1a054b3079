"""The KB's stored facts as data: listing, dumping, restoring and trial changes.

These are the P side of SM = (R, M, P) seen as plain tuples ``(pred, *args)``: what
``semantic_map.json``'s companion ``knowledge.json`` holds, and the dry runs that phi_ISM
(thesis Alg. 4) and map comparison use to ask "would this be consistent?" without changing P.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from kbengine.errors import KBInputError, KBValueError
from kbengine.kb.terms import Change, decode_value, encode_value

if TYPE_CHECKING:
    from kbengine.kb.engine import KnowledgeBase, Violation

__all__ = ["Fact", "fact_of", "dry_run", "dry_run_entails", "kb_dump", "kb_facts", "kb_restore"]

#: A fact as a tuple ``(pred, *args)``.
Fact = tuple[Any, ...]

#: TBox predicates of kb.facts(): left out of the ABox view.
_TBOX = frozenset({"is_a", "relation", "functional", "disjoint"})


def fact_of(pred: str, args: Sequence[Any]) -> Fact:
    """A stored ``(pred, args)`` as a fact tuple, properties ``prop(e, k, v)`` as ``(k, e, v)``."""
    if pred == "prop" and len(args) == 3:
        return (args[1], args[0], *args[2:])
    return (pred, *args)


def kb_facts(kb: KnowledgeBase, *, tbox: bool = True) -> list[Fact]:
    """Every stored fact of the KB as a tuple ``(pred, *args)``, properties as ``(key, e, v)``, sorted."""
    out = [fact_of(p, a) for p, a in kb.facts() if tbox or p not in _TBOX]
    return sorted(out, key=repr)


def kb_dump(kb: KnowledgeBase) -> dict[str, Any]:
    """The KB's stored facts as JSON-ready data (``knowledge.json`` of a semantic map folder)."""
    return {
        "version": 1,
        "facts": [{"pred": p, "args": [encode_value(a) for a in args]} for p, args in kb.facts()],
    }


def kb_restore(kb: KnowledgeBase, data: Mapping[str, Any], *, where: str = "knowledge") -> None:
    """Tell the facts of :func:`kb_dump` into ``kb`` as one checked transaction."""
    try:
        changes = [Change.tell(str(f["pred"]), *(decode_value(a) for a in f["args"])) for f in data["facts"]]
    except (KeyError, TypeError) as exc:
        raise KBInputError(f"{where}: malformed knowledge ({exc})") from None
    try:
        result = kb.apply(changes)
    except KBValueError as exc:
        raise KBInputError(f"{where}: {exc}") from None
    if not result.committed:
        raise KBInputError(f"{where}: inconsistent knowledge: {'; '.join(str(v) for v in result.violations)}")


def _inverse(changes: Iterable[Change]) -> list[Change]:
    return [Change("retract" if c.op == "tell" else "tell", c.pred, c.args) for c in reversed(list(changes))]


def dry_run(kb: KnowledgeBase, changes: Sequence[Change]) -> list[Violation]:
    """The violations ``changes`` would cause; the KB ends exactly as it was.

    A consistent trial is committed and then undone with the inverse of the effective
    changes (so a journalled KB records both).
    """
    result = kb.apply(changes)
    if not result.committed:
        return list(result.violations)
    if result.changes:
        kb.apply(_inverse(result.changes), check=False)
    return []


def dry_run_entails(kb: KnowledgeBase, changes: Sequence[Change], goals: Sequence[Fact]) -> bool:
    """Whether the KB after ``changes`` is consistent and entails every goal; the KB is unchanged."""
    result = kb.apply(changes)
    if not result.committed:
        return False
    try:
        return all(_entails(kb, g) for g in goals)
    finally:
        if result.changes:
            kb.apply(_inverse(result.changes), check=False)


def _entails(kb: KnowledgeBase, fact: Fact) -> bool:
    if fact[0] == "instance_of":
        return kb.holds("type_of", *fact[1:])
    if fact[0] == "is_a":
        return kb.holds("kind_of", *fact[1:])
    return kb.holds(fact[0], *fact[1:])
