"""Anaphora inside one utterance: "take the bottles and bring *them* to me" (thesis 6.2.1).

A pronoun of a later clause ("it", "them") refers to the Theme (or the Sought_entity) of
the nearest clause before it that has one; its ``antecedent`` becomes ``(frame index,
role)`` and grounding gives it that role's referent.
"""

from __future__ import annotations

from typing import Any

__all__ = ["ANAPHORS", "resolve_anaphora"]

#: Pronouns that refer back to something said before.
ANAPHORS = ("it", "them", "those", "these", "him", "her", "they")


def resolve_anaphora(frames: list[Any]) -> None:
    """Link "it"/"them" in a later clause to the Theme (or Sought_entity) before it."""
    for i, frame in enumerate(frames):
        if i == 0:
            continue
        for expr in _all_exprs(frame):
            if expr.pronoun in ANAPHORS and expr.antecedent is None:
                for j in range(i - 1, -1, -1):
                    prev = frames[j].elements
                    role = next((r for r in ("Theme", "Sought_entity") if r in prev), None)
                    if role is not None:
                        expr.antecedent = (j, role)
                        break


def _all_exprs(frame: Any) -> list[Any]:
    out: list[Any] = []

    def walk(e: Any) -> None:
        out.append(e)
        for r in e.relations:
            for g in r.grounds:
                walk(g)
        if e.owner is not None:
            walk(e.owner)

    for e in frame.elements.values():
        walk(e)
    return out
