"""Clarification dialogue: answering the robot's question about an ambiguous reference
(thesis 6.2.1: "an interaction can be triggered"; Alg. 5's recovery by asking the user).

:func:`resolve_answer` takes the AMBIGUOUS :class:`~kbengine.language.grounding.GroundingResult`
and the person's reply -- "the yellow one", "the one by the door", "platform A", "A",
"the second one", "the left one" -- narrows the candidates of the pending role with the
same machinery as grounding (properties, names, qsr relations), and, when one candidate
is left, grounds the original command again with that choice fixed (so the other roles
and the learned facts follow). What the answer says about the chosen entity and was
unknown ("the yellow one" when its colour was unknown) is learned too.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from typing import Any

from kbengine.language.grounding.acquisition import commit_learned
from kbengine.language.grounding.candidates import Grounder
from kbengine.language.grounding.questions import make_question
from kbengine.language.grounding.readings import ground
from kbengine.language.grounding.result import GroundingResult, GroundingStatus
from kbengine.language.grounding.view import KBView
from kbengine.language.lexicon import Lexicon, phrase_of
from kbengine.language.parser import RefExpr, normalise, parse_answer

__all__ = ["resolve_answer", "filter_by_answer"]

_NEGATIVE = ("no", "none", "neither", "nevermind", "never mind", "cancel", "forget it")


def filter_by_answer(candidates: list[str], answer: str, kb: Any,
                     geometry: Mapping[str, Any] | None = None, *,
                     lexicon: Lexicon | None = None, use_qsr: bool = True,
                     speaker: str | None = None, robot: str = "robot"
                     ) -> tuple[list[str], list[str], list[tuple[str, ...]]]:
    """The candidates that fit the answer, the notes, and what the answer teaches."""
    view = KBView(kb)
    lexicon = lexicon or Lexicon.from_kb(kb)
    words = normalise(answer)
    notes: list[str] = []
    # "A", "b", "1": the last word of a candidate's name
    if len(words) in (1, 2) and words[-1] not in ("one", "it"):
        tail = words[-1]
        hits = [c for c in candidates if phrase_of(c) and phrase_of(c)[-1] == tail]
        if len(hits) == 1 and len(tail) <= 2:
            return hits, [f"{hits[0]}: named '{answer}'"], []
    if len(words) > 1 and words[0] == "not":  # "not the red one": a correction
        rest = " ".join(words[1:])
        matching, _, _ = filter_by_answer(candidates, rest, kb, geometry, lexicon=lexicon,
                                          use_qsr=use_qsr, speaker=speaker, robot=robot)
        kept = [c for c in candidates if c not in matching]
        return kept, [f"{c}: {'kept' if c in kept else 'dropped, it is ' + rest}"
                      for c in candidates], []
    expr = parse_answer(answer, lexicon)
    if expr is None:
        return [], [f"could not read the answer '{answer}'"], []
    g = Grounder(view, geometry or {}, speaker=speaker, robot=robot, use_qsr=use_qsr,
                  pointed=None, context={}, fixed={})
    if expr.name:
        if expr.name in candidates:
            return [expr.name], [f"{expr.name}: named"], []
        return [], [f"{expr.name} is not one of {', '.join(candidates)}"], []
    probe = dataclasses.replace(expr, head=_head_for(expr, candidates, view))
    c = g.candidates(probe, pool=candidates)
    notes += c.notes
    if c.fail:
        return [], notes + [c.fail], []
    kept = [n for n in candidates if n in c.names]
    learned = list(c.maybe.get(kept[0], [])) if len(kept) == 1 else []
    return kept, notes, learned


def _head_for(expr: RefExpr, candidates: list[str], view: KBView) -> str | None:
    """"the yellow one" keeps the candidates' class; "the box" must fit them."""
    if expr.head is None:
        return None
    if all(view.is_a(c, expr.head) for c in candidates):
        return None  # every candidate is one: the head does not discriminate
    return expr.head


def resolve_answer(result: GroundingResult, answer_text: str, kb: Any,
                   geometry: Mapping[str, Any] | None = None, *,
                   lexicon: Lexicon | None = None, use_qsr: bool | None = None,
                   speaker: str | None = None, learn: bool = True) -> GroundingResult:
    """Resolve the person's reply to ``result.question`` (thesis 6.2.1).

    Returns a new :class:`GroundingResult`: GROUNDED when the answer picks one candidate
    (the command grounded again with that choice), AMBIGUOUS with a narrower question when
    several still fit, and AMBIGUOUS with the same candidates and a message when none does
    ("no" or an unreadable reply included).
    """
    if result.status != GroundingStatus.AMBIGUOUS or not result.pending_role:
        return result
    role = result.pending_role
    candidates = list(result.candidates.get(role, []))
    use_qsr = result.use_qsr if use_qsr is None else use_qsr
    speaker = speaker or result.speaker
    text = answer_text.strip().lower()
    if re.sub(r"[^a-z ]", "", text).strip() in _NEGATIVE:
        return dataclasses.replace(result, message="Then I will not do it.",
                                   status=GroundingStatus.UNKNOWN)
    kept, notes, taught = filter_by_answer(candidates, answer_text, kb, geometry,
                                           lexicon=lexicon, use_qsr=use_qsr, speaker=speaker,
                                           robot=result.robot)
    explanations = {k: list(v) for k, v in result.explanations.items()}
    explanations.setdefault(role, []).extend(f"answer '{answer_text}': {n}" for n in notes)
    view = KBView(kb)
    head = None
    if candidates:
        head = view.class_of(candidates[0])
    if len(kept) != 1:
        pool = kept or candidates
        question = make_question(view, geometry or {}, head, pool)
        message = (f"None of them is '{answer_text}'." if not kept
                   else "Several still fit.")
        new = dataclasses.replace(result, candidates={**result.candidates, role: pool},
                                  question=question, message=message,
                                  explanations=explanations)
        return new
    choice = kept[0]
    if result.parse is None:
        roles = {**result.roles, role: choice}
        return dataclasses.replace(result, status=GroundingStatus.GROUNDED, roles=roles,
                                   candidates={**result.candidates, role: [choice]},
                                   question=None, pending_role=None,
                                   explanations=explanations)
    fixed = {**result.fixed, role: choice}
    new = ground(result.parse, kb, geometry or {}, speaker=speaker, use_qsr=use_qsr,
                 robot=result.robot, learn=False, fixed=fixed)
    for k, v in explanations.items():
        new.explanations[k] = v + [x for x in new.explanations.get(k, []) if x not in v]
    for f in taught:
        if f not in new.learned:
            new.learned.append(f)
    if learn and new.status == GroundingStatus.GROUNDED and (new.learned or new.retracted):
        commit_learned(kb, new)
    return new
