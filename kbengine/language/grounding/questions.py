"""Clarification questions: what tells ambiguous candidates apart (names, distinguishing property
values, landmarks next to them, what lies on them) -- thesis 6.2.1, 1.1.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

from kbengine.errors import KBError
from kbengine.language.grounding.view import MAP_TREES, KBView
from kbengine.language.lexicon import humanize
from kbengine.language.parser import RefExpr

__all__ = [
    "QUESTION_ITEMS",
    "class_words",
    "describe_candidates",
    "describe_expr",
    "location",
    "locations_of",
    "make_question",
    "ordinal_word",
]


#: At most this many candidates are described in a question.
QUESTION_ITEMS = 5


def make_question(view: Any, geometry: Mapping[str, Any], head: str | None,
                  candidates: Sequence[str]) -> str:
    """A question naming what tells the candidates apart (names, distinguishing property
    values, what stands next to them, what lies on them): "Which platform: platform A
    (next to the outer wall), platform B, or platform C (by door 1, with box C on it)?"."""
    v = view if isinstance(view, KBView) else KBView(view)
    what = class_words(head) if head else "one"
    shown = list(candidates[:QUESTION_ITEMS])
    descs = describe_candidates(v, geometry, shown)
    items = [descs[c] for c in shown]
    rest = len(candidates) - len(shown)
    if rest > 0:
        items.append(f"one of {rest} other{'s' if rest > 1 else ''}")
    if len(items) <= 1:
        return f"Which {what} do you mean?"
    listed = ", ".join(items[:-1]) + (", or " if len(items) > 2 else " or ") + items[-1]
    return f"Which {what}: {listed}?"


def describe_candidates(view: KBView, geometry: Mapping[str, Any],
                        candidates: Sequence[str]) -> dict[str, str]:
    """For each candidate, a description that tells it from the others."""
    view.prefetch_props(candidates)
    props = {c: view.props(c) for c in candidates}
    keys = sorted({k for p in props.values() for k in p if k not in ("owner",)})
    distinguishing = [k for k in keys
                      if len({props[c].get(k) for c in candidates}) > 1]
    located = locations_of(view, candidates)
    locs = {c: [(r, s) for r, s in located[c] if r in ("on", "in", "at")]
            for c in candidates}
    loc_differs = len({tuple(v) for v in locs.values()}) > 1
    landmarks = _landmarks(view, geometry, candidates)
    out: dict[str, str] = {}
    for c in candidates:
        parts: list[str] = []
        for k in distinguishing:
            val = props[c].get(k)
            if val is not None:
                parts.append(f"the {val} one")
        if loc_differs and locs[c]:
            r, s = locs[c][0]
            parts.append(f"{r} {humanize(s)}")
        elif c in landmarks:
            parts.append(landmarks[c])
        name = humanize(c)
        out[c] = f"{name} ({', '.join(parts)})" if parts else name
    return out


def location(view: KBView, entity: str) -> list[tuple[str, str]]:
    out = []
    for pred in ("on", "in", "at"):
        out += [(pred, str(r["Y"])) for r in view.ask(pred, entity, view.Var("Y"))]
    return out


def locations_of(view: KBView, entities: Sequence[str]) -> dict[str, list[tuple[str, str]]]:
    """:func:`location` of each of ``entities``, with one query per relation."""
    names = list(dict.fromkeys(entities))
    if len(names) < 2:
        return {e: location(view, e) for e in names}
    out: dict[str, list[tuple[str, str]]] = {e: [] for e in names}
    for pred in ("on", "in", "at"):
        try:
            rows = view.rows_for(names, f"{pred}(E, Y)", "E")
        except KBError:  # a predicate the KB does not know has no facts
            rows = []
        for r in rows:
            out[str(r["E"])].append((pred, str(r["Y"])))
    return out


def _landmarks(view: KBView, geometry: Mapping[str, Any], candidates: Sequence[str]
               ) -> dict[str, str]:
    """What stands next to each candidate ("next to the outer wall", "by door 1") and
    what lies on it ("with box C on it")."""
    cand_set = set(candidates)
    on_candidate: dict[str, list[str]] = {}
    for rel in ("on", "in"):
        view.prefetch_related(rel, candidates)
    for c in candidates:
        for rel in ("on", "in"):
            for x in sorted(view.related_to(rel, c)):
                on_candidate.setdefault(c, []).append(f"with {humanize(x)} {rel} it")
    placed = {x for c in candidates for rel in ("on", "in") for x in view.related_to(rel, c)}
    near: dict[str, str] = {}
    located = [c for c in candidates if c in geometry]
    if located:
        import shapely

        classes = {view.class_of(c) for c in candidates} - {None}
        people = set(view.instances("person"))
        mt = MAP_TREES.get(geometry)
        names, geoms, tree = mt.names, mt.geoms, mt.tree
        chosen: dict[str, str] = {}
        hits_of = {c: [int(i) for i in tree.query(geometry[c].geometry, predicate="dwithin",
                                                  distance=1.0)] for c in located}
        near_names = {names[i] for hs in hits_of.values() for i in hs}
        same = {n for cls in classes for n in view.members(near_names, cls)}
        for c in located:
            g = geometry[c].geometry
            best: tuple[float, str] | None = None
            for i in hits_of[c]:
                n = names[i]
                if n in cand_set or n in placed or n in same or n in people or n == "robot":
                    continue
                d = float(shapely.distance(geoms[int(i)], g))
                if best is None or d < best[0]:
                    best = (d, n)
            if best is not None:
                chosen[c] = best[1]
                near[c] = f"{'next to' if best[0] <= 0.3 else 'by'} {_the(best[1], view)}"
        # a landmark shared by every candidate does not tell them apart
        if len(set(chosen.values())) == 1 and len(chosen) == len(candidates):
            near = {}
    out: dict[str, str] = {}
    for c in candidates:
        parts = ([near[c]] if c in near else []) + on_candidate.get(c, [])
        if parts:
            out[c] = ", ".join(parts)
    return out


def _the(name: str, view: KBView) -> str:
    h = humanize(name)
    if re.search(r"\d", name) or len(name.split("_")[-1]) == 1:
        return h
    return f"the {h.lower()}" if name.count("_") else h


# =========================================================================== helpers
def class_words(cls: str | None, *, plural: bool = False, article: bool = False) -> str:
    from kbengine.language.lexicon import plural as _plural

    if not cls:
        return "thing"
    w = cls.replace("_", " ")
    if plural:
        parts = w.split(" ")
        w = " ".join(parts[:-1] + [_plural(parts[-1])])
    if article:
        w = ("an " if w[0] in "aeiou" else "a ") + w
    return w


def describe_expr(expr: RefExpr) -> str:
    if expr.text:
        t = re.sub(r"^(the|a|an|some|any)\s+", "", expr.text)
        return t
    return class_words(expr.head)


def ordinal_word(n: int) -> str:
    return {1: "first", 2: "second", 3: "third", -1: "last"}.get(n, str(n))


