"""Grounding and knowledge acquisition (thesis 6.2.1, Alg. 5; the motivating example of 1.1).

``ground(parse, kb, geometry, speaker=...)`` finds, for every frame element of a parsed
command, the entity of the semantic map it refers to:

1. **candidates by class** (with subsumption: a ``slotted_screwdriver`` is a
   ``screwdriver``), by **name**, by **properties** (``color``; a candidate whose value is
   unknown is kept as possible, one known to differ is dropped), by **possessor**
   ("Daniele's mug": property ``owner``);
2. **spatial relations** to other referring expressions: ``on``/``in`` from the KB's facts
   (then from geometry), every other relation (``next_to``, ``left_of``, ``between``...)
   with :mod:`qsr` over the per-entity geometry M_s -- a ``Mapping[str, qsr.Region]`` --
   through one :class:`qsr.SpatialIndex` per candidate set, so a map of 10k entities costs
   a few milliseconds; ``use_qsr=False`` switches this off (relations then never
   discriminate, which is what the thought experiment of 6.3.1 measures);
3. **typicality and world state** (thesis 1.1): the place of a placing ("put it in the
   box", "put it back") is the one that ``usually_stores`` the object's class, the exact
   class first and then its superclasses (:func:`candidate_places`); and of the two
   readings of "bring the slotted screwdriver on the platform", *Bringing it to the
   speaker* is kept when the screwdriver is (or may be) on a platform and *Placing it on
   its platform* when the speaker holds it (``held_by(sd, speaker)``).

Outcomes are values (:class:`GroundingStatus`). An ambiguous definite reference is never
grounded to one candidate: the result carries the candidates and a question naming what
tells them apart ("Which platform: platform A (the yellow one), or platform B (next to
door 1)?"), answered with :func:`kbengine.dialogue.resolve_answer`.

**Knowledge acquisition** (Alg. 5, P_NG). Predicates of the command that are not grounded
but consistent enter the KB in **one transaction** (``kb.apply``); if the KB rejects them
the status is INCONSISTENT, the message names the violated constraint and the KB is
unchanged. Exactly these facts are learned:

* a place of a known class with an ``on``/``in`` relation to a grounded entity that no
  known instance satisfies ("from the box on platform A"): ``instance_of(box_1, box)``,
  ``on(box_1, platform_a)``;
* the object taken from a Source where it was not known to be ("take a slotted
  screwdriver from the box ..."): ``usually_stores(box_1, slotted_screwdriver)``;
* a property or an ``on``/``in`` relation of the chosen referent that was unknown
  ("the yellow platform next to the wall" -> ``color(platform_a, yellow)``);
* statements: "there is a radio next to the bed" -> ``instance_of(radio_1, radio)``,
  ``next_to(radio_1, bed_1)`` (relations other than on/in are stored as property facts);
  "the box is on platform C" -> the box's old ``on``/``in``/``held_by`` retracted,
  ``on(box_c, platform_c)`` told; "this is the yellow platform" (pointing at X) ->
  ``instance_of(X, platform)`` when X's class was unknown or more general,
  ``color(X, yellow)``.

**Speed in large maps** (bench/grounding.py: p50 a few ms at 10k entities). The KB is
asked few, selective queries, never one per candidate: candidates of a large class are
seeded by the expression's most selective constraint (a property value joined with the
class in one query; the things on/in a ground; the entities of the map near a ground);
a large class none of which is known to stand in the expression's on/in relation is
counted, not listed; lists come back as one ``findall`` term; the names a question
describes are asked about together; a fresh name (``box_2001``) is found with a query
per growing batch of names. The STRtree over the whole map M_s is built once per
geometry mapping and rebuilt when the mapping changes (:class:`_MapTreeCache`). The
clarification question is built when ``GroundingResult.question`` is first read.

**Hypothetical referents.** A Theme of a known class with no known instance ("bring me the
slotted screwdriver" before any was seen) is still grounded: the role is bound to a new
name ``slotted_screwdriver_1``, listed in ``GroundingResult.hypothetical`` (placeholder
name -> class; the placeholder is *not* told to the KB) with the places to search in
``search_places`` (from :func:`candidate_places`, or the Source/relation ground given).
"""

from __future__ import annotations

import enum
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from kbengine.lexicon import humanize
from kbengine.parser import Frame, ParseResult, ParseStatus, RefExpr, Relation

__all__ = [
    "GroundingStatus",
    "GroundedFrame",
    "GroundingResult",
    "ground",
    "candidate_places",
]

#: Relations read from the KB's facts (then from geometry).
SYMBOLIC_RELATIONS = ("on", "in")
#: Roles whose filler is a place chosen by typicality when the expression is ambiguous.
PLACE_ROLES = ("Goal", "Source")
#: Roles that may be bound to a hypothetical (not yet seen) object of a known class.
THEME_ROLES = ("Theme", "Sought_entity")
#: Above this many candidates a relation is evaluated through a qsr.SpatialIndex.
INDEX_THRESHOLD = 24
#: Above this many instances of a class, candidates are seeded by the most selective
#: constraint of the expression (a relation's ground, a property value) instead of
#: listing the class: candidates not known to satisfy that constraint are not considered.
LARGE_CLASS = 150
#: In a large map, a spatial relation other than on/in seeds its candidates with the
#: entities within this many metres of the ground (then evaluated exactly with qsr).
SEED_RADIUS = 3.0
#: Bring-like verbs whose Placing reading needs the object in someone's hands.
_RETURN_VERBS = ("bring", "carry", "return", "take")
_SPEAKER_WORDS = ("me", "myself", "us", "here")
_ROBOT_WORDS = ("you", "yourself")
_ANAPHORS = ("it", "them", "those", "these", "him", "her", "they")
_DEICTIC = ("this", "that", "there")


class GroundingStatus(enum.Enum):
    """The outcome of grounding a command (Alg. 5)."""

    GROUNDED = "grounded"
    """Every role has one referent (or a hypothetical one to search for)."""
    AMBIGUOUS = "ambiguous"
    """A definite reference has several candidates; ``question`` asks which."""
    UNKNOWN = "unknown"
    """Nothing matches a reference and nothing consistent can be learned; ``message``."""
    INCONSISTENT = "inconsistent"
    """What the command says contradicts the KB; ``message`` names the constraint."""
    UNSUPPORTED = "unsupported"
    """The request is outside the robot's repertoire ("turn on the light")."""
    NOT_UNDERSTOOD = "not_understood"
    """The parser could not read the utterance; ``message`` names the unknown words."""


@dataclass
class GroundedFrame:
    """One frame of the chosen reading with its referents."""

    frame: str
    lexical_unit: str
    roles: dict[str, str] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """``{"frame", "lexical_unit", "roles", "groups"}``."""
        return {"frame": self.frame, "lexical_unit": self.lexical_unit,
                "roles": dict(self.roles), "groups": {k: list(v) for k, v in self.groups.items()}}


@dataclass
class GroundingResult:
    """What :func:`ground` returns (docs/contracts.md "kbengine language").

    ``roles``: frame element -> entity (for a coordinated command, the first frame's
    roles plus ``"Frame.Role"`` keys for every frame); ``candidates``: role -> every
    candidate still possible; ``explanations``: role -> one line per candidate considered
    (why kept or dropped); ``learned``/``retracted``: the facts the command taught, as
    tuples ``("on", "box_1", "platform_a")``; ``hypothetical``: placeholder entity ->
    class; ``search_places``: placeholder -> places to look, best first; ``regions``: role
    -> ``(relation, ground)`` when the role is a region ("to the left of the table");
    ``groups``: role -> every referent of a plural; ``pending_role``: the role the
    question is about.
    """

    status: GroundingStatus
    roles: dict[str, str] = field(default_factory=dict)
    candidates: dict[str, list[str]] = field(default_factory=dict)
    explanations: dict[str, list[str]] = field(default_factory=dict)
    question: str | None = None
    learned: list[tuple[str, ...]] = field(default_factory=list)
    retracted: list[tuple[str, ...]] = field(default_factory=list)
    hypothetical: dict[str, str] = field(default_factory=dict)
    search_places: dict[str, list[str]] = field(default_factory=dict)
    regions: dict[str, tuple[str, str]] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)
    frames: list[GroundedFrame] = field(default_factory=list)
    message: str | None = None
    violations: list[str] = field(default_factory=list)
    pending_role: str | None = None
    is_statement: bool = False
    reading: int = 0
    parse: ParseResult | None = field(default=None, repr=False)
    speaker: str | None = None
    robot: str = "robot"
    use_qsr: bool = True
    fixed: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The fields ``sandy ground --json`` adds to the parse (spec/cli.md)."""
        out: dict[str, Any] = {
            "status": self.status.value,
            "grounding": dict(self.roles),
            "candidates": {k: list(v) for k, v in self.candidates.items()},
            "question": self.question,
            "learned": [format_fact(f) for f in self.learned],
            "explanations": {k: list(v) for k, v in self.explanations.items()},
        }
        if self.retracted:
            out["retracted"] = [format_fact(f) for f in self.retracted]
        if self.hypothetical:
            out["hypothetical"] = dict(self.hypothetical)
            out["search_places"] = {k: list(v) for k, v in self.search_places.items()}
        if self.regions:
            out["regions"] = {k: {"relation": r, "ground": g} for k, (r, g) in self.regions.items()}
        if self.groups:
            out["groups"] = {k: list(v) for k, v in self.groups.items()}
        if len(self.frames) > 1:
            out["frames"] = [f.to_json() for f in self.frames]
        if self.message:
            out["message"] = self.message
        if self.violations:
            out["violations"] = list(self.violations)
        return out


def _get_question(self: GroundingResult) -> str | None:
    state = self.__dict__
    make = state.pop("_make_question", None)
    if make is not None:
        state["_question"] = make()
    return state.get("_question")


def _set_question(self: GroundingResult, value: str | None) -> None:
    self.__dict__.pop("_make_question", None)
    self.__dict__["_question"] = value


def _defer_question(result: GroundingResult, make: Callable[[], str | None]) -> None:
    """Let ``result.question`` be built by ``make`` when first read (it describes the
    candidates with several KB queries; the thought experiment of 6.3.1 never reads it)."""
    result.__dict__.pop("_question", None)
    result.__dict__["_make_question"] = make


if not TYPE_CHECKING:
    # ``question`` stays a dataclass field (constructor, replace, fields); reading it
    # builds a deferred question once, from the KB and map as they are then -- ground()
    # leaves the KB unchanged when it defers one (an AMBIGUOUS result learns nothing).
    GroundingResult.question = property(_get_question, _set_question,
                                        doc="The clarification question, or None.")


def format_fact(fact: Sequence[Any]) -> str:
    """``("on", "box_1", "platform_a")`` -> ``"on(box_1, platform_a)"``."""
    pred, *args = tuple(fact)
    return f"{pred}({', '.join(str(a) for a in args)})"


#: Prolog's operator atoms of the plain-name form: written quoted in a goal text.
_OPERATOR_ATOMS = frozenset({
    "as", "discontiguous", "div", "dynamic", "initialization", "is", "meta_predicate", "mod",
    "module_transparent", "multifile", "public", "rdiv", "rem", "table",
    "thread_initialization", "thread_local", "volatile", "xor",
})  # fmt: skip


def _plain_name(name: str) -> bool:
    from kbengine.terms import is_name

    return is_name(name) and name not in _OPERATOR_ATOMS


def _atom(name: str) -> str:
    """``name`` as a Prolog atom in a goal text: bare when it is a plain name (a goal text
    without quotes is sent to the KB without escaping it character by character), quoted
    otherwise (:func:`kbengine.terms.quote`)."""
    from kbengine.terms import quote

    return name if _plain_name(name) else quote(name)


# =========================================================================== map index
@dataclass
class _MapTree:
    """An STRtree over every region of one geometry mapping M_s, in the mapping's order."""

    geometry: Mapping[str, Any]
    names: list[str]
    regions: list[Any]
    geoms: Any  # numpy array of shapely geometries, aligned with ``names``
    tree: Any  # shapely.STRtree

    def valid_for(self, geometry: Mapping[str, Any]) -> bool:
        """True while ``geometry`` holds exactly the indexed regions (same names, same
        region objects -- regions are frozen, so a changed region is a new object)."""
        import operator

        return geometry is self.geometry and len(geometry) == len(self.names) and \
            all(map(operator.is_, map(geometry.get, self.names), self.regions))


class _MapTreeCache:
    """The STRtrees of the last few geometry mappings grounded against (thesis 6.2.1: M_s
    changes far less often than commands arrive). An entry is keyed on the mapping's
    identity, keeps the mapping alive (so the key cannot be reused) and is rebuilt when
    the mapping's content changed (:meth:`_MapTree.valid_for`, O(n) identity checks --
    much cheaper than building the tree)."""

    SIZE = 4

    def __init__(self) -> None:
        self._entries: dict[int, _MapTree] = {}

    def get(self, geometry: Mapping[str, Any]) -> _MapTree:
        """The tree over ``geometry``, built at most once while it does not change."""
        entry = self._entries.get(id(geometry))
        if entry is not None and entry.valid_for(geometry):
            return entry
        import numpy as np
        import shapely

        names = list(geometry)
        regions = [geometry[n] for n in names]
        geoms = np.array([r.geometry for r in regions], dtype=object)
        entry = _MapTree(geometry, names, regions, geoms, shapely.STRtree(geoms))
        self._entries.pop(id(geometry), None)
        while len(self._entries) >= self.SIZE:
            self._entries.pop(next(iter(self._entries)))
        self._entries[id(geometry)] = entry
        return entry


#: The one cache of map trees (a cache only: an answer never depends on it).
_MAP_TREES = _MapTreeCache()


# =========================================================================== KB view
class _View:
    """Cached read access to the KB for one grounding (few round trips, no per-candidate
    queries on large candidate sets)."""

    def __init__(self, kb: Any) -> None:
        from kbengine.kb import Var

        self.kb = kb
        self.Var = Var
        self._inst: dict[str, list[str]] = {}
        self._types: dict[str, list[str]] = {}
        self._rel_to: dict[tuple[str, str], set[str]] = {}
        self._loc: dict[str, dict[str, list[tuple[str, str]]]] | None = None
        self._props: dict[tuple[str, str], set[str]] = {}
        self._prop_all: dict[str, dict[str, str]] = {}
        self._ancestors: dict[str, list[str]] = {}
        self._all: set[str] | None = None
        self._count: dict[str, int] = {}
        self._props_of: dict[str, dict[str, str]] = {}
        self._seed_goals: dict[frozenset[str], str] = {}
        self._loc_of: dict[str, list[tuple[str, str]]] = {}

    def ask(self, pred: str, *args: Any) -> list[dict[str, Any]]:
        try:
            return self.kb.ask(pred, *args)
        except Exception:  # noqa: BLE001 - a predicate the KB does not know has no facts
            return []

    def collect(self, template: str, goal: str) -> list[Any]:
        """Every binding of ``template`` in the solutions of the Prolog ``goal``, as one
        list (``findall/3``: one reply term, much cheaper to read than one row per
        solution); raises what :meth:`KnowledgeBase.ask_text` raises."""
        rows = self.kb.ask_text(f"findall({template}, ({goal}), L__)")
        return list(rows[0]["L__"]) if rows else []

    def instances(self, cls: str) -> list[str]:
        """Every instance of ``cls`` (through the hierarchy), sorted; as
        :meth:`KnowledgeBase.instances` in one findall."""
        from kbengine.terms import is_name

        if cls not in self._inst:
            try:
                if not is_name(cls):
                    raise ValueError(cls)
                found = self.collect("E", f"type_of(E, {_atom(cls)})")
                self._inst[cls] = sorted({str(e) for e in found})
            except Exception:  # noqa: BLE001 - an unknown class has no instances
                self._inst[cls] = []
        return self._inst[cls]

    def count_instances(self, cls: str) -> int:
        if cls in self._inst:
            return len(self._inst[cls])
        if cls not in self._count:
            try:
                self._count[cls] = int(self.kb.count("type_of", self.Var("E"), cls))
            except Exception:  # noqa: BLE001
                self._count[cls] = 0
        return self._count[cls]

    def note_seed_goal(self, names: set[str], goal: str) -> None:
        """Remember that ``names`` are exactly the solutions E of the Prolog ``goal``:
        :meth:`members` then joins that goal with the class instead of sending every
        name."""
        self._seed_goals[frozenset(names)] = goal

    def members(self, names: Iterable[str], cls: str) -> list[str]:
        """Those of ``names`` that are instances of ``cls`` (one query)."""
        names = sorted(set(names))
        if not names:
            return []
        if cls in self._inst:
            inst = set(self._inst[cls])
            return [n for n in names if n in inst]
        seed_goal = self._seed_goals.get(frozenset(names)) if len(names) > 16 else None
        if seed_goal is not None:
            try:
                found = {str(e) for e in self.collect(
                    "E", f"{seed_goal}, type_of(E, {_atom(cls)})")}
                return [n for n in names if n in found]
            except Exception:  # noqa: BLE001 - ask with the names below
                pass
        goal = f"member(E, [{', '.join(_atom(n) for n in names)}]), type_of(E, {_atom(cls)})"
        try:
            return sorted({str(e) for e in self.collect("E", goal)})
        except Exception:  # noqa: BLE001 - fall back to the full list
            inst = set(self.instances(cls))
            return [n for n in names if n in inst]

    def all_entities(self) -> set[str]:
        if self._all is None:
            self._all = {str(e) for e in self.kb.instances()}
        return self._all

    def exists(self, name: str) -> bool:
        if self._all is not None:
            return name in self._all
        return bool(self.types(name))

    def first_not_existing(self, names: Sequence[str]) -> str | None:
        """The first of ``names`` that is no entity of the KB, or None (one query for all;
        the same answer as :meth:`exists` name by name)."""
        if self._all is not None:
            return next((n for n in names if n not in self._all), None)
        todo = [n for n in names if n not in self._types]
        found: str | None = None
        if todo:
            goal = (f"once((member(E, [{', '.join(_atom(n) for n in todo)}]), "
                    f"\\+ type_of(E, _)))")
            try:
                rows = self.kb.ask_text(goal)
                found = str(rows[0]["E"]) if rows else None
            except Exception:  # noqa: BLE001 - fall back to one query per name
                found = next((n for n in todo if not self.types(n)), None)
            if found is not None:
                self._types[found] = []
        for n in names:
            if n == found or (n in self._types and not self._types[n]):
                return n
        return None

    def types(self, entity: str) -> list[str]:
        if entity not in self._types:
            try:
                self._types[entity] = [str(c) for c in self.kb.type_of(entity)]
            except Exception:  # noqa: BLE001
                self._types[entity] = []
        return self._types[entity]

    def is_a(self, entity: str, cls: str) -> bool:
        return cls in self.types(entity)

    def class_of(self, entity: str) -> str | None:
        t = self.types(entity)
        return t[0] if t else None

    def ancestors(self, cls: str) -> list[str]:
        """Proper superclasses, nearest first."""
        if cls not in self._ancestors:
            out: list[str] = []
            frontier = [cls]
            while frontier:
                nxt: list[str] = []
                for c in frontier:
                    for row in self.ask("is_a", c, self.Var("P")):
                        p = str(row["P"])
                        if p not in out and p != cls:
                            out.append(p)
                            nxt.append(p)
                frontier = nxt
            self._ancestors[cls] = out
        return self._ancestors[cls]

    def related_to(self, rel: str, ground: str) -> set[str]:
        """X with rel(X, ground) (``in`` also reads ``at`` for rooms)."""
        key = (rel, ground)
        if key not in self._rel_to:
            xs = {str(r["X"]) for r in self.ask(rel, self.Var("X"), ground)}
            if rel == "in":
                xs |= {str(r["X"]) for r in self.ask("at", self.Var("X"), ground)}
            self._rel_to[key] = xs
        return self._rel_to[key]

    def rows_for(self, names: Sequence[str], goal: str, var: str) -> list[dict[str, Any]]:
        """The solutions of ``member(<var>, names), <goal>`` (one query for all ``names``;
        for each name the solutions come in the order ``goal`` alone gives them)."""
        if not names:
            return []
        text = f"member({var}, [{', '.join(_atom(n) for n in names)}]), {goal}"
        return self.kb.ask_text(text)

    def prefetch_related(self, rel: str, grounds: Sequence[str]) -> None:
        """Fill :meth:`related_to` for every one of ``grounds`` with one query (two for
        ``in``); on any error nothing is filled (each is then asked alone)."""
        todo = [g for g in dict.fromkeys(grounds) if (rel, g) not in self._rel_to]
        if len(todo) < 2 or not _plain_name(rel):
            return
        preds = (rel, "at") if rel == "in" else (rel,)
        found: dict[str, set[str]] = {g: set() for g in todo}
        try:
            for pred in preds:
                for r in self.rows_for(todo, f"{pred}(X, G)", "G"):
                    found[str(r["G"])].add(str(r["X"]))
        except Exception:  # noqa: BLE001 - a predicate the KB does not know: ask one by one
            return
        for g, xs in found.items():
            self._rel_to[(rel, g)] = xs

    def prefetch_props(self, entities: Sequence[str]) -> None:
        """Fill :meth:`props` for every one of ``entities`` with one query."""
        todo = [e for e in dict.fromkeys(entities) if e not in self._props_of]
        if len(todo) < 2:
            return
        found: dict[str, dict[str, str]] = {e: {} for e in todo}
        try:
            for r in self.rows_for(todo, "prop(E, K, V)", "E"):
                found[str(r["E"])][str(r["K"])] = str(r["V"])
        except Exception:  # noqa: BLE001 - ask one by one
            return
        self._props_of.update(found)

    def locations(self) -> dict[str, list[tuple[str, str]]]:
        """entity -> [(relation, support)] for on/in/held_by/at (one query each)."""
        if self._loc is None:
            loc: dict[str, list[tuple[str, str]]] = {}
            for pred in ("on", "in", "held_by", "at"):
                for r in self.ask(pred, self.Var("X"), self.Var("Y")):
                    loc.setdefault(str(r["X"]), []).append((pred, str(r["Y"])))
            self._loc = {"": []} | loc
        return self._loc

    def location_of(self, entity: str) -> list[tuple[str, str]]:
        """[(relation, support)] of ``entity`` for on/in/held_by/at, as in
        :meth:`locations` (asked for this entity alone unless prefetched)."""
        if self._loc is not None:
            return self._loc.get(entity, [])
        if entity not in self._loc_of:
            self.prefetch_locations([entity])
        return self._loc_of[entity]

    def prefetch_locations(self, entities: Sequence[str]) -> None:
        """Fill :meth:`location_of` for every one of ``entities`` with one query per
        relation (not every location of the map)."""
        if self._loc is not None:
            return
        todo = [e for e in dict.fromkeys(entities) if e not in self._loc_of]
        if not todo:
            return
        found: dict[str, list[tuple[str, str]]] = {e: [] for e in todo}
        for pred in ("on", "in", "held_by", "at"):
            try:
                rows = self.rows_for(todo, f"{pred}(E, Y)", "E")
            except Exception:  # noqa: BLE001 - a predicate the KB does not know has no facts
                rows = []
            for r in rows:
                found[str(r["E"])].append((pred, str(r["Y"])))
        self._loc_of.update(found)

    def with_property(self, key: str, value: str) -> set[str]:
        k = (key, value)
        if k not in self._props:
            try:
                found = self.collect("E", f"prop(E, {_atom(key)}, {_atom(value)})")
                self._props[k] = {str(e) for e in found}
            except Exception:  # noqa: BLE001 - a key the KB does not know has no facts
                self._props[k] = set()
        return self._props[k]

    def property_values(self, key: str) -> dict[str, str]:
        if key not in self._prop_all:
            self._prop_all[key] = {str(r["E"]): str(r["V"])
                                   for r in self.ask("prop", self.Var("E"), key, self.Var("V"))}
        return self._prop_all[key]

    def props(self, entity: str) -> dict[str, str]:
        if entity not in self._props_of:
            self._props_of[entity] = {str(r["K"]): str(r["V"]) for r in self.ask(
                "prop", entity, self.Var("K"), self.Var("V"))}
        return dict(self._props_of[entity])

    def held_by(self, entity: str) -> str | None:
        rows = self.ask("held_by", entity, self.Var("P"))
        return str(rows[0]["P"]) if rows else None


# =========================================================================== typicality
def candidate_places(kb: Any, cls: str, *, entity: str | None = None) -> list[str]:
    """The places where an object of class ``cls`` is usually stored, best first (thesis
    1.1): places that ``usually_stores`` the class itself, then its parent, and so on up
    the hierarchy (so a platform that stores ``screwdriver`` is the next candidate for a
    ``slotted_screwdriver``); ties by name. Places with a recorded negative observation
    (``not_on(X, P)`` / ``not_in(X, P)``, "looked and it was not there") for ``entity``
    -- or, without ``entity``, for the class or any of its instances -- are left out.
    """
    view = kb if isinstance(kb, _View) else _View(kb)
    chain = [cls, *view.ancestors(cls)]
    rank = {c: i for i, c in enumerate(chain)}
    rows = view.ask("usually_stores", view.Var("P"), view.Var("C"))
    scored = sorted({(rank[str(r["C"])], str(r["P"])) for r in rows if str(r["C"]) in rank})
    negative: set[str] = set()
    for pred in ("not_on", "not_in"):
        for r in view.ask(pred, view.Var("X"), view.Var("P")):
            x = str(r["X"])
            if entity is not None:
                if x == entity:
                    negative.add(str(r["P"]))
            elif x == cls or view.is_a(x, cls):
                negative.add(str(r["P"]))
    out: list[str] = []
    for _, place in scored:
        if place not in out and place not in negative:
            out.append(place)
    return out


def _typicality(view: _View, places: Sequence[str], cls: str | None) -> tuple[list[str], str]:
    """The best places among ``places`` for an object of class ``cls`` and why."""
    if not cls or len(places) < 2:
        return list(places), ""
    chain = [cls, *view.ancestors(cls)]
    stores: dict[str, set[str]] = {}
    for r in view.ask("usually_stores", view.Var("P"), view.Var("C")):
        stores.setdefault(str(r["P"]), set()).add(str(r["C"]))
    for depth, c in enumerate(chain):
        best = [p for p in places if c in stores.get(p, ())]
        if best:
            what = c if depth == 0 else f"{c} (a {cls.replace('_', ' ')} is a {c.replace('_', ' ')})"
            return best, f"usually stores {what}"
    return list(places), ""


# =========================================================================== resolution
@dataclass
class _Cands:
    names: list[str]
    notes: list[str] = field(default_factory=list)
    maybe: dict[str, list[tuple[str, ...]]] = field(default_factory=dict)
    fail: str | None = None
    status: str = "ok"  # ok | unknown | inconsistent


@dataclass
class _Role:
    status: str  # ok | ambiguous | unknown | inconsistent
    entity: str | None = None
    group: list[str] = field(default_factory=list)
    candidates: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    message: str | None = None
    learned: list[tuple[str, ...]] = field(default_factory=list)
    retracted: list[tuple[str, ...]] = field(default_factory=list)
    hypothetical: str | None = None
    search: list[str] = field(default_factory=list)
    region: tuple[str, str] | None = None
    question: str | None = None


class _Grounder:
    """Grounds one reading."""

    def __init__(self, view: _View, geometry: Mapping[str, Any], *, speaker: str | None,
                 robot: str, use_qsr: bool, pointed: str | None,
                 context: Mapping[str, str], fixed: Mapping[str, str]) -> None:
        self.view = view
        self.geometry = geometry
        self.speaker = speaker
        self.robot = robot
        self.use_qsr = use_qsr
        self.pointed = pointed
        self.context = dict(context)
        self.fixed = dict(fixed)
        self.new_names: set[str] = set()
        self.frame_roles: list[dict[str, _Role]] = []
        self._index_cache: dict[tuple[str, ...], Any] = {}

    # -------------------------------------------------------------- names
    def new_name(self, cls: str) -> str:
        """The first ``cls_<n>`` (n = 1, 2, ...) that no entity, region or earlier new name
        has; the KB is asked about a growing batch of names at a time (a few queries even
        when ``cls_1`` ... ``cls_1500`` exist)."""
        n, size = 1, 8
        while True:
            batch: list[str] = []
            while len(batch) < size:
                name = f"{cls}_{n}"
                n += 1
                if name not in self.new_names and name not in self.geometry:
                    batch.append(name)
            free = self.view.first_not_existing(batch)
            if free is not None:
                self.new_names.add(free)
                return free
            size = min(size * 4, 1024)

    # -------------------------------------------------------------- candidates
    def candidates(self, expr: RefExpr, *, pool: Sequence[str] | None = None,
                   frame_index: int = 0) -> _Cands:
        """Every entity ``expr`` may refer to, ranked, with notes."""
        view = self.view
        relations = expr.relations
        if expr.unknown:
            return _Cands([], fail=f"I don't know what '{expr.unknown}' means", status="unknown")
        if expr.pronoun or expr.implicit == "speaker":
            return self._pronoun(expr)
        if expr.name:
            if not view.exists(expr.name) and expr.name not in self.geometry \
                    and expr.name not in self.new_names:
                return _Cands([], fail=f"I don't know {humanize(expr.name)}", status="unknown")
            names = [expr.name]
            notes = [f"{expr.name}: named"]
            if expr.head and view.exists(expr.name) and not view.is_a(expr.name, expr.head):
                cls = view.class_of(expr.name)
                return _Cands([], notes, fail=(f"{humanize(expr.name)} is a {_words(cls)}, "
                                               f"not a {_words(expr.head)}"),
                              status="inconsistent")
        elif expr.head:
            seeded = None
            large = pool is None and bool(expr.relations or expr.properties) and \
                view.count_instances(expr.head) > LARGE_CLASS
            if large:
                seeded = self._seed(expr, frame_index)
            none_known = None
            if seeded is not None:
                names = [n for n in view.members(seeded, expr.head) if n != self.robot]
            elif large and (none_known := self._none_known(expr, frame_index)) is not None:
                # a large class none of which is known to stand in the relation: the
                # class is counted, not listed (what _filter_symbolic would conclude)
                count = view.count_instances(expr.head) - (1 if view.is_a(self.robot, expr.head) else 0)
                names = []
            else:
                names = [n for n in view.instances(expr.head) if n not in (self.robot,)]
            if pool is not None:
                allowed = set(pool)
                names = [n for n in names if n in allowed]
            if none_known is None:
                count = len(names)
            notes = [f"considered {count} "
                     f"{_words(expr.head, plural=count != 1)}"
                     + (f": {', '.join(names)}" if 0 < count <= 12 else "")]
            if none_known is not None:
                rel0 = expr.relations[0]
                notes.append(f"none of the {count} is known to be {rel0.relation} "
                             f"{none_known}")
                relations = expr.relations[1:]
        elif pool is not None:
            names = list(pool)
            notes = [f"considered {', '.join(names)}"]
        else:
            names = []
            notes = []
        cands = _Cands(names, notes)
        for key, value in expr.properties.items():
            self._filter_property(cands, key, value)
        if expr.owner is not None:
            self._filter_owner(cands, expr.owner)
        for rel in relations:
            self._filter_relation(cands, rel, frame_index)
            if cands.fail:
                return cands
        if expr.superlative and len(cands.names) > 1:
            self._superlative(cands, expr.superlative)
        if expr.ordinal and len(cands.names) >= abs(expr.ordinal) and pool is not None:
            pick = cands.names[expr.ordinal - 1 if expr.ordinal > 0 else -1]
            cands.notes.append(f"{pick}: kept, the {_ordinal_word(expr.ordinal)} one")
            cands.names = [pick]
        return cands

    def _seed(self, expr: RefExpr, frame_index: int) -> set[str] | None:
        """A small superset of the candidates in a large map, or None."""
        for rel in expr.relations:
            if rel.relation in SYMBOLIC_RELATIONS:
                g = self.candidates(rel.ground, frame_index=frame_index)
                if g.names and not g.fail and len(g.names) <= 64:
                    out: set[str] = set()
                    for name in g.names:
                        out |= self.view.related_to(rel.relation, name)
                    if out:
                        return out
        for key, value in expr.properties.items():
            out = self.view.with_property(key, value)
            if out:
                self.view.note_seed_goal(out, f"prop(E, {_atom(key)}, {_atom(value)})")
                return set(out)
        if not self.use_qsr or not self.geometry:
            return None
        for rel in expr.relations:
            if rel.relation in SYMBOLIC_RELATIONS or rel.relation in ("between", "far_from") \
                    or rel.observer:
                continue
            g = self.candidates(rel.ground, frame_index=frame_index)
            if g.fail or not g.names or len(g.names) > 16:
                continue
            names, tree = self._global_tree()
            out = set()
            for name in g.names:
                if name in self.geometry:
                    hits = tree.query(self.geometry[name].geometry, predicate="dwithin",
                                      distance=SEED_RADIUS)
                    out |= {names[int(i)] for i in hits}
            return out
        return None

    def _none_known(self, expr: RefExpr, frame_index: int) -> str | None:
        """For a large class whose seeding found nothing: when the expression's first
        constraint is an ``on``/``in`` relation to a few grounds with nothing known to be
        in that relation to them (and no property or owner comes first), the grounds'
        text of the note -- :meth:`_filter_symbolic` then keeps no candidate of a large
        class -- else None."""
        if expr.properties or expr.owner is not None or not expr.relations:
            return None
        rel = expr.relations[0]
        if rel.relation not in SYMBOLIC_RELATIONS or len(rel.grounds) != 1:
            return None
        g = self.candidates(rel.ground, frame_index=frame_index)
        if g.fail or not g.names or len(g.names) > 64:
            return None
        if any(self.view.related_to(rel.relation, name) for name in g.names):
            return None
        return ", ".join(g.names[:6]) + ("..." if len(g.names) > 6 else "")

    def _global_tree(self) -> tuple[list[str], Any]:
        t = _MAP_TREES.get(self.geometry)
        return t.names, t.tree

    def _pronoun(self, expr: RefExpr) -> _Cands:
        word = expr.pronoun or ""
        if expr.implicit == "speaker" or word in _SPEAKER_WORDS:
            if not self.speaker:
                return _Cands([], fail=f"I don't know who '{word or 'me'}' is", status="unknown")
            note = ("the speaker (understood)" if expr.implicit else f"'{word}' is the speaker")
            return _Cands([self.speaker], [f"{self.speaker}: {note}"])
        if word in _ROBOT_WORDS:
            return _Cands([self.robot], [f"{self.robot}: '{word}' is the robot"])
        if word in _ANAPHORS:
            if expr.antecedent is not None:
                j, role = expr.antecedent
                if j < len(self.frame_roles) and role in self.frame_roles[j]:
                    r = self.frame_roles[j][role]
                    names = r.group or ([r.entity] if r.entity else [])
                    return _Cands(list(names), [f"'{word}' refers to {', '.join(names)}"
                                                f" ({role} of the clause before)"])
            for key in (word, "them" if word in ("those", "these", "they") else "it"):
                if key in self.context:
                    ent = self.context[key]
                    return _Cands([ent], [f"'{word}' refers to {ent} (said before)"])
            held = sorted({str(r["X"]) for r in self.view.ask("held_by", self.view.Var("X"),
                                                               self.robot)})
            if word == "it" and len(held) == 1:
                return _Cands(held, [f"'it' is {held[0]}, the object the robot holds"])
            return _Cands([], fail=f"I don't know what '{word}' refers to", status="unknown")
        if word in _DEICTIC:
            if self.pointed:
                return _Cands([self.pointed], [f"'{word}' is {self.pointed}, pointed at"])
            return _Cands([], fail=f"I don't know what '{word}' is: please point at it",
                          status="unknown")
        return _Cands([], fail=f"I don't know what '{word}' refers to", status="unknown")

    def _filter_property(self, cands: _Cands, key: str, value: str) -> None:
        matching = self.view.with_property(key, value)
        known = [n for n in cands.names if n in matching]
        if known:
            for n in cands.names:
                if n not in matching:
                    cands.notes.append(f"{n}: dropped, not known to be {value}")
                else:
                    cands.notes.append(f"{n}: kept, {key} {value}")
            cands.names = known
            return
        values = self.view.property_values(key)
        kept = []
        for n in cands.names:
            v = values.get(n)
            if v is None:
                kept.append(n)
                cands.maybe.setdefault(n, []).append((key, n, value))
                cands.notes.append(f"{n}: kept, its {key} is unknown")
            else:
                cands.notes.append(f"{n}: dropped, it is {v}, not {value}")
        cands.names = kept

    def _filter_owner(self, cands: _Cands, owner: RefExpr) -> None:
        if owner.pronoun in ("it", "its"):
            return  # "its platform": the typicality of placing decides
        sub = self.candidates(owner)
        if sub.fail or not sub.names:
            cands.notes.append(f"owner '{owner.text}' unknown: not used")
            return
        person = sub.names[0]
        self._filter_property(cands, "owner", person)

    def _filter_relation(self, cands: _Cands, rel: Relation, frame_index: int) -> None:
        ground_lists: list[list[str]] = []
        for g in rel.grounds:
            sub = self.candidates(g, frame_index=frame_index)
            if sub.fail:
                cands.fail, cands.status = sub.fail, sub.status
                return
            if not sub.names:
                cands.fail = f"I don't know any {_describe(g)}"
                cands.status = "unknown"
                return
            ground_lists.append(sub.names)
        grounds = ground_lists[0]
        gtext = ", ".join(grounds[:6]) + ("..." if len(grounds) > 6 else "")
        if rel.relation in SYMBOLIC_RELATIONS:
            self._filter_symbolic(cands, rel.relation, grounds, gtext)
            return
        if not self.use_qsr:
            cands.notes.append(f"{rel.relation.replace('_', ' ')} {gtext}: not checked "
                               f"(spatial reasoning is off)")
            return
        self._filter_spatial(cands, rel, ground_lists, gtext)

    def _filter_symbolic(self, cands: _Cands, rel: str, grounds: list[str], gtext: str) -> None:
        holds: set[str] = set()
        for g in grounds[:64]:
            holds |= self.view.related_to(rel, g)
        keep = [n for n in cands.names if n in holds]
        if not keep and len(cands.names) > 64:
            cands.notes.append(f"none of the {len(cands.names)} is known to be {rel} {gtext}")
        if keep:
            dropped = [n for n in cands.names if n not in holds]
            if len(dropped) <= 12:
                self.view.prefetch_locations(dropped)
            for n in dropped[:12]:
                cands.notes.append(f"{n}: dropped, not {rel} {gtext}"
                                   + (self._where(n) if len(dropped) <= 12 else ""))
            if len(dropped) > 12:
                cands.notes.append(f"... and {len(dropped) - 12} more dropped")
            for n in keep:
                cands.notes.append(f"{n}: kept, {rel} {gtext}")
            cands.names = keep
            return
        kept: list[str] = []
        small = len(cands.names) <= 64
        if small:
            self.view.prefetch_locations(cands.names)
        for n in cands.names:
            if not small:  # a large class: only what is known to hold counts
                continue
            locs = self.view.location_of(n)
            geo = self._geometric(rel, n, grounds)
            if geo is not None and geo[0]:
                kept.append(n)
                cands.notes.append(f"{n}: kept, {geo[1]}")
                if len(grounds) == 1 and not locs:
                    cands.maybe.setdefault(n, []).append((rel, n, grounds[0]))
            elif not locs and geo is None:
                kept.append(n)
                cands.notes.append(f"{n}: kept, where it is is unknown")
                if len(grounds) == 1:
                    cands.maybe.setdefault(n, []).append((rel, n, grounds[0]))
            else:
                cands.notes.append(f"{n}: dropped, not {rel} {gtext}{self._where(n)}")
        cands.names = kept

    def _where(self, n: str) -> str:
        locs = [(r, s) for r, s in self.view.location_of(n) if r != "at"]
        return f" ({locs[0][0].replace('_', ' ')} {locs[0][1]})" if locs else ""

    def _geometric(self, rel: str, n: str, grounds: Sequence[str]) -> tuple[bool, str] | None:
        if not self.use_qsr or n not in self.geometry:
            return None
        regions = [self.geometry[g] for g in grounds if g in self.geometry]
        if not regions:
            return None
        import qsr

        best: tuple[bool, str] | None = None
        for region in regions[:16]:
            try:
                r = qsr.evaluate(rel, self.geometry[n], [region])
            except Exception:  # noqa: BLE001 - a degenerate geometry says nothing
                continue
            if r.holds:
                return True, r.explanation
            best = (False, r.explanation)
        return best

    def _filter_spatial(self, cands: _Cands, rel: Relation, ground_lists: list[list[str]],
                        gtext: str) -> None:
        import qsr

        relation = rel.relation
        observer = None
        if rel.observer:
            who = self.speaker if rel.observer == "speaker" else self.robot
            observer = self.geometry.get(who) if who else None
        if relation == "between":
            if len(ground_lists) < 2:
                return
            pairs = [[self.geometry[a], self.geometry[b]]
                     for a in ground_lists[0][:4] for b in ground_lists[1][:4]
                     if a in self.geometry and b in self.geometry and a != b]
        else:
            pairs = [[self.geometry[g]] for g in ground_lists[0][:64] if g in self.geometry]
        if not pairs:
            cands.notes.append(f"{relation} {gtext}: no geometry for the ground, not checked")
            return
        ground_names = {g.name for p in pairs for g in p}
        names = [n for n in cands.names if n not in ground_names]
        with_geo = [n for n in names if n in self.geometry]
        margins: dict[str, tuple[float, str]] = {}
        if len(with_geo) > INDEX_THRESHOLD:
            key = tuple(with_geo)
            index = self._index_cache.get(key)
            if index is None:
                index = qsr.SpatialIndex([self.geometry[n] for n in with_geo])
                self._index_cache[key] = index
            for grounds in pairs:
                try:
                    hits = index.query(relation, grounds if len(grounds) > 1 else grounds[0],
                                       **({"observer": observer} if observer else {}))
                except Exception:  # noqa: BLE001
                    hits = []
                for region, res in hits:
                    old = margins.get(region.name)
                    if old is None or res.margin > old[0]:
                        margins[region.name] = (res.margin, res.explanation)
            misses = {n: "" for n in with_geo if n not in margins}
        else:
            misses = {}
            for n in with_geo:
                best: tuple[float, str] | None = None
                miss = ""
                for grounds in pairs:
                    try:
                        res = qsr.evaluate(relation, self.geometry[n], grounds, observer=observer)
                    except Exception:  # noqa: BLE001
                        continue
                    if res.holds and (best is None or res.margin > best[0]):
                        best = (res.margin, res.explanation)
                    elif not res.holds and not miss:
                        miss = res.explanation
                if best is not None:
                    margins[n] = best
                else:
                    misses[n] = miss
        kept = sorted(margins, key=lambda n: (-margins[n][0], n))
        for n in kept:
            cands.notes.append(f"{n}: kept, {margins[n][1]}")
        shown = 0
        for n, why in misses.items():
            if shown < 12:
                cands.notes.append(f"{n}: dropped, not {relation.replace('_', ' ')} {gtext}"
                                   + (f" ({why})" if why else ""))
            shown += 1
        if shown > 12:
            cands.notes.append(f"... and {shown - 12} more dropped")
        no_geo = [n for n in names if n not in self.geometry]
        for n in no_geo:
            cands.notes.append(f"{n}: kept, no geometry to check {relation.replace('_', ' ')}")
        for n in cands.names:
            if n in ground_names:
                cands.notes.append(f"{n}: dropped, it is the ground itself")
        cands.names = kept + no_geo

    def _superlative(self, cands: _Cands, name: str) -> None:
        if not self.use_qsr:
            cands.notes.append(f"'{name}' not used (spatial reasoning is off)")
            return
        import qsr

        regions = [self.geometry[n] for n in cands.names if n in self.geometry]
        if len(regions) < 2:
            return
        observer = self.geometry.get(self.robot)
        try:
            ranked = qsr.superlative(name, regions, observer=observer)
        except Exception as exc:  # noqa: BLE001
            cands.notes.append(f"'{name}' not used ({exc})")
            return
        best = ranked[0][0].name
        cands.notes.append(f"{best}: kept, the {name} one")
        cands.names = [best]

    # -------------------------------------------------------------- roles
    def role(self, role: str, expr: RefExpr, frame: Frame, fi: int, *,
             theme: _Role | None, statement: bool, pool: Sequence[str] | None = None) -> _Role:
        """Ground one frame element."""
        key = role if fi == 0 else f"{frame.frame}.{role}"
        if key in self.fixed:
            ent = self.fixed[key]
            region = (expr.relations[0].relation, ent) if expr.is_region else None
            return _Role("ok", ent, candidates=[ent], notes=[f"{ent}: chosen by the speaker"],
                         region=region)
        if expr.is_region:
            return self._region_role(role, expr, fi)
        if expr.implicit == "usual_place":
            return self._usual_place(theme)
        c = self.candidates(expr, pool=pool, frame_index=fi)
        notes = list(c.notes)
        if c.fail and not (c.status == "unknown" and expr.head and not expr.unknown
                           and not expr.pronoun and not expr.name):
            return _Role(c.status if c.status != "ok" else "unknown", notes=notes,
                         message=c.fail)
        names = c.names if not c.fail else []
        theme_cls = self._theme_class(theme)
        if len(names) > 1 and role in PLACE_ROLES and expr.definite and expr.number == "sg":
            best, why = _typicality(self.view, names, theme_cls)
            if len(best) < len(names) and why:
                for n in names:
                    notes.append(f"{n}: {'kept, it ' + why if n in best else 'dropped, it does not ' + why.replace('usually stores', 'usually store')}")
                names = best
        if expr.number == "pl" and names:
            return _Role("ok", names[0], group=list(names), candidates=list(names), notes=notes,
                         learned=[])
        if len(names) == 1:
            ent = names[0]
            notes.append(f"-> {ent}")
            return _Role("ok", ent, candidates=[ent], notes=notes, learned=list(c.maybe.get(ent, [])))
        if len(names) > 1:
            if not expr.definite:
                notes.append(f"-> {names[0]} (any {_words(expr.head or 'one')} will do)")
                return _Role("ok", names[0], candidates=list(names), notes=notes)
            return _Role("ambiguous", candidates=list(names), notes=notes)
        # nothing matches: learn, or a hypothetical object to search for
        return self._unknown(role, expr, notes, c, statement=statement)

    def _theme_class(self, theme: _Role | None) -> str | None:
        if theme is None or theme.entity is None:
            return None
        if theme.hypothetical:
            return theme.hypothetical
        return self.view.class_of(theme.entity)

    def _unknown(self, role: str, expr: RefExpr, notes: list[str], c: _Cands, *,
                 statement: bool) -> _Role:
        head = expr.head
        if head and role in THEME_ROLES and not statement:
            name = self.new_name(head)
            ranked = candidate_places(self.view, head)
            grounds = self._places_from_relations(expr)
            places = ([p for p in ranked if p in grounds] + [p for p in grounds if p not in ranked]
                      if grounds else ranked)
            notes.append(f"-> {name}: no {_words(head)} known"
                         + (f", to be searched at {', '.join(places)}" if places else "")
                         + " (hypothetical)")
            return _Role("ok", name, candidates=[name], notes=notes, hypothetical=head,
                         search=places)
        symbolic = [r for r in expr.relations if r.relation in SYMBOLIC_RELATIONS]
        if head and (symbolic or statement):
            facts: list[tuple[str, ...]] = []
            name = self.new_name(head)
            facts.append(("instance_of", name, head))
            for r in symbolic:
                g = self.candidates(r.ground)
                if len(g.names) != 1:
                    return _Role("unknown", notes=notes,
                                 message=f"I don't know any {_describe(expr)}")
                facts.append((r.relation, name, g.names[0]))
            for key, value in expr.properties.items():
                facts.append((key, name, value))
            notes.append(f"-> {name}: no {_describe(expr)} was known; learned")
            return _Role("ok", name, candidates=[name], notes=notes, learned=facts)
        message = c.fail or (f"I don't know any {_describe(expr)}" if head or expr.relations
                             else f"I don't know what '{expr.text}' is")
        return _Role("unknown", notes=notes, message=message)

    def _places_from_relations(self, expr: RefExpr) -> list[str]:
        out: list[str] = []
        for r in expr.relations:
            if r.relation in SYMBOLIC_RELATIONS:
                g = self.candidates(r.ground)
                out += [n for n in g.names if n not in out]
        return out

    def _region_role(self, role: str, expr: RefExpr, fi: int) -> _Role:
        rel = expr.relations[0]
        g = self.candidates(rel.ground, frame_index=fi)
        if g.fail:
            return _Role(g.status if g.status != "ok" else "unknown", notes=g.notes,
                         message=g.fail)
        if not g.names:
            return _Role("unknown", notes=g.notes,
                         message=f"I don't know any {_describe(rel.ground)}")
        if len(g.names) > 1 and rel.ground.definite and rel.ground.number == "sg":
            return _Role("ambiguous", candidates=list(g.names), notes=g.notes)
        ent = g.names[0]
        notes = g.notes + [f"-> {rel.relation.replace('_', ' ')} {ent}"]
        return _Role("ok", ent, candidates=[ent], notes=notes, region=(rel.relation, ent))

    def _usual_place(self, theme: _Role | None) -> _Role:
        cls = self._theme_class(theme)
        if theme is None or theme.entity is None or cls is None:
            return _Role("unknown", message="I don't know what to put back")
        places = candidate_places(self.view, cls, entity=theme.entity)
        if not places:
            return _Role("unknown", message=f"I don't know where {_words(cls, article=True)} "
                                            f"usually goes")
        chain = [cls, *self.view.ancestors(cls)]
        tier: dict[str, int] = {}
        for row in self.view.ask("usually_stores", self.view.Var("P"), self.view.Var("C")):
            c = str(row["C"])
            if c in chain:
                p = str(row["P"])
                tier[p] = min(tier.get(p, 99), chain.index(c))
        best_tier = min(tier.get(p, 99) for p in places)
        best = [p for p in places if tier.get(p, 99) == best_tier]
        notes = [f"{p}: usually stores {chain[tier[p]]}" for p in places if p in tier]
        if len(best) == 1:
            notes.append(f"-> {best[0]} (its usual place)")
            return _Role("ok", best[0], candidates=best, notes=notes)
        return _Role("ambiguous", candidates=best, notes=notes)


# =========================================================================== frames
_ROLE_ORDER = ("Entity", "Source", "Theme", "Sought_entity", "Cotheme", "Ground", "Goal",
               "Beneficiary", "Recipient", "Location", "Label")


@dataclass
class _ReadingOutcome:
    status: GroundingStatus
    frames: list[GroundedFrame]
    roles: dict[int, dict[str, _Role]]
    learned: list[tuple[str, ...]]
    retracted: list[tuple[str, ...]]
    message: str | None = None
    implausible: str | None = None
    pending: str | None = None
    question: str | None = None


def _ground_reading(g: _Grounder, frames: list[Frame]) -> _ReadingOutcome:
    learned: list[tuple[str, ...]] = []
    retracted: list[tuple[str, ...]] = []
    all_roles: dict[int, dict[str, _Role]] = {}
    gframes: list[GroundedFrame] = []
    status = GroundingStatus.GROUNDED
    message: str | None = None
    pending: str | None = None
    implausible: str | None = None
    for fi, frame in enumerate(frames):
        statement = frame.frame in ("Being_located", "Labeling")
        roles: dict[str, _Role] = {}
        g.frame_roles.append(roles)
        if frame.frame == "Being_located":
            _being_located(g, frame, fi, roles)
        elif frame.frame == "Labeling":
            _labeling(g, frame, fi, roles)
        else:
            order = sorted(frame.elements, key=lambda r: (_ROLE_ORDER.index(r)
                                                          if r in _ROLE_ORDER else 99))
            for role in order:
                expr = frame.elements[role]
                theme = roles.get("Theme") or roles.get("Sought_entity")
                pool = None
                if role == "Theme" and frame.frame == "Taking" and "Source" in roles:
                    src = roles["Source"]
                    if src.status == "ok" and src.entity:
                        expr = _with_source(expr, src.entity, g)
                roles[role] = g.role(role, expr, frame, fi, theme=theme, statement=statement,
                                     pool=pool)
            _taking_learns(g, frame, roles)
        all_roles[fi] = roles
        gf = GroundedFrame(frame.frame, frame.lexical_unit)
        for role, r in roles.items():
            if r.entity:
                gf.roles[role] = r.entity
            if r.group:
                gf.groups[role] = list(r.group)
            learned += [f for f in r.learned if f not in learned]
            retracted += [f for f in r.retracted if f not in retracted]
            if status == GroundingStatus.GROUNDED or _worse(r.status, status):
                new = _status_of(r.status)
                if _rank(new) > _rank(status):
                    status, message = new, r.message
                    if new == GroundingStatus.AMBIGUOUS:
                        pending = role if fi == 0 else f"{frame.frame}.{role}"
        gframes.append(gf)
        implausible = implausible or _implausible(g, frame, roles)
    return _ReadingOutcome(status, gframes, all_roles, learned, retracted, message,
                           implausible, pending)


def _with_source(expr: RefExpr, source: str, g: _Grounder) -> RefExpr:
    """The Theme of a Taking restricted to what is in/on its Source."""
    import dataclasses

    if expr.relations or expr.name or expr.pronoun:
        return expr
    inside = g.view.related_to("in", source)
    rel = "in" if inside or g.view.is_a(source, "container") or \
        not g.view.related_to("on", source) else "on"
    if not g.view.exists(source):  # a place learned from this very command
        rel = "in"
    return dataclasses.replace(expr, relations=[Relation(rel, [RefExpr(text=source,
                                                                           name=source)])])


def _taking_learns(g: _Grounder, frame: Frame, roles: dict[str, _Role]) -> None:
    """"take a slotted screwdriver from the box": the box holds slotted screwdrivers."""
    if frame.frame != "Taking" or "Source" not in roles or "Theme" not in roles:
        return
    src, theme = roles["Source"], roles["Theme"]
    if src.status != "ok" or not src.entity or theme.status != "ok" or not theme.hypothetical:
        return
    fact = ("usually_stores", src.entity, theme.hypothetical)
    theme.learned.append(fact)
    theme.search = [src.entity]
    theme.notes.append(f"learned: {src.entity} holds {_words(theme.hypothetical, plural=True)}")


def _being_located(g: _Grounder, frame: Frame, fi: int, roles: dict[str, _Role]) -> None:
    """"there is a radio next to the bed", "the box is on platform C"."""
    theme_expr = frame.elements["Theme"]
    loc = frame.elements["Location"]
    if not loc.relations:
        if loc.pronoun == "here" and g.speaker:
            loc = RefExpr(text="here", relations=[Relation("near", [RefExpr(name=g.speaker)])])
        else:
            roles["Theme"] = _Role("unknown", message="I don't know where that is")
            return
    rel = loc.relations[0]
    lr = g._region_role("Location", loc, fi)
    roles["Location"] = lr
    if lr.status != "ok" or lr.entity is None:
        return
    where = lr.entity
    if theme_expr.unknown:
        roles["Theme"] = _Role("unknown", message=f"I don't know what '{theme_expr.unknown}' is")
        return
    c = g.candidates(theme_expr, frame_index=fi)
    if c.fail and c.status != "unknown":
        roles["Theme"] = _Role(c.status, notes=c.notes, message=c.fail)
        return
    names = [] if c.fail else c.names
    notes = list(c.notes)
    symbolic = rel.relation in SYMBOLIC_RELATIONS
    already = [n for n in names if symbolic and n in g.view.related_to(rel.relation, where)]
    if already:
        notes.append(f"-> {already[0]}: already known {rel.relation} {where}")
        roles["Theme"] = _Role("ok", already[0], candidates=already, notes=notes)
        return
    if theme_expr.definite and len(names) > 1 and not theme_expr.name:
        roles["Theme"] = _Role("ambiguous", candidates=list(names), notes=notes)
        return
    if theme_expr.definite and len(names) == 1:
        ent = names[0]
        learned = [(rel.relation, ent, where)]
        retracted = []
        if symbolic:
            retracted = [(p, ent, s) for p, s in g.view.location_of(ent)
                         if p in ("on", "in", "held_by")]
        for f in c.maybe.get(ent, []):
            learned.append(f)
        notes.append(f"-> {ent}: now {rel.relation} {where}")
        roles["Theme"] = _Role("ok", ent, candidates=[ent], notes=notes, learned=learned,
                               retracted=retracted)
        return
    if not theme_expr.head:
        roles["Theme"] = _Role("unknown", notes=notes,
                               message=f"I don't know what '{theme_expr.text}' is")
        return
    name = g.new_name(theme_expr.head)
    learned = [("instance_of", name, theme_expr.head), (rel.relation, name, where)]
    learned += [(k, name, v) for k, v in theme_expr.properties.items()]
    notes.append(f"-> {name}: a new {_words(theme_expr.head)} {rel.relation.replace('_', ' ')} "
                 f"{where}")
    roles["Theme"] = _Role("ok", name, candidates=[name], notes=notes, learned=learned)


def _labeling(g: _Grounder, frame: Frame, fi: int, roles: dict[str, _Role]) -> None:
    """"this is the yellow platform" while pointing at an entity."""
    label = frame.elements["Label"]
    if not g.pointed:
        roles["Entity"] = _Role("unknown", message="What do you mean by 'this'? Please point at it.")
        return
    ent = g.pointed
    notes = [f"{ent}: pointed at"]
    learned: list[tuple[str, ...]] = []
    retracted: list[tuple[str, ...]] = []
    if label.unknown:
        roles["Entity"] = _Role("unknown", message=f"I don't know what '{label.unknown}' is")
        return
    if label.name and label.name != ent:
        roles["Entity"] = _Role("inconsistent", notes=notes,
                                message=f"I thought this was {humanize(ent)}, not "
                                        f"{humanize(label.name)}")
        return
    known = g.view.exists(ent)
    if label.head:
        cls = g.view.class_of(ent) if known else None
        if cls is None:
            learned.append(("instance_of", ent, label.head))
        elif label.head != cls and label.head not in g.view.types(ent):
            if cls in g.view.ancestors(label.head):  # more specific than what was known
                retracted.append(("instance_of", ent, cls))
                learned.append(("instance_of", ent, label.head))
            else:
                roles["Entity"] = _Role("inconsistent", notes=notes,
                                        message=f"{humanize(ent)} is a {_words(cls)}, not a "
                                                f"{_words(label.head)}")
                return
    props = g.view.props(ent) if known else {}
    for key, value in label.properties.items():
        old = props.get(key)
        if old is not None and old != value:
            roles["Entity"] = _Role("inconsistent", notes=notes,
                                    message=f"{humanize(ent)} is {old}, not {value} "
                                            f"(a thing has one {key})")
            return
        if old is None:
            learned.append((key, ent, value))
    notes.append(f"-> {ent}" + (": learned " + ", ".join(format_fact(f) for f in learned)
                                if learned else ": nothing new"))
    roles["Entity"] = _Role("ok", ent, candidates=[ent], notes=notes, learned=learned,
                            retracted=retracted)


def _implausible(g: _Grounder, frame: Frame, roles: dict[str, _Role]) -> str | None:
    """World state against a reading (thesis 1.1)."""
    theme = roles.get("Theme")
    if theme is None or theme.status != "ok" or not theme.entity:
        return None
    holder = None if theme.hypothetical else g.view.held_by(theme.entity)
    verb = frame.lexical_unit.split()[0] if frame.lexical_unit else ""
    if frame.frame == "Placing" and verb in _RETURN_VERBS:
        if holder is None or holder not in (g.speaker, g.robot):
            return (f"'{frame.lexical_unit} it on ...' as putting it somewhere: nobody "
                    f"holds {theme.entity}")
    if frame.frame == "Bringing" and "Beneficiary" in roles:
        ben = roles["Beneficiary"]
        if ben.entity and holder == ben.entity:
            return f"bringing {theme.entity} to {ben.entity}: {ben.entity} already holds it"
    return None


_STATUS_RANK = {
    GroundingStatus.GROUNDED: 0, GroundingStatus.AMBIGUOUS: 1, GroundingStatus.UNKNOWN: 2,
    GroundingStatus.INCONSISTENT: 3, GroundingStatus.UNSUPPORTED: 4,
    GroundingStatus.NOT_UNDERSTOOD: 5,
}  # fmt: skip


def _status_of(s: str) -> GroundingStatus:
    return {"ok": GroundingStatus.GROUNDED, "ambiguous": GroundingStatus.AMBIGUOUS,
            "unknown": GroundingStatus.UNKNOWN,
            "inconsistent": GroundingStatus.INCONSISTENT}[s]


def _rank(s: GroundingStatus) -> int:
    return _STATUS_RANK[s]


def _worse(s: str, status: GroundingStatus) -> bool:
    return _rank(_status_of(s)) > _rank(status)


# =========================================================================== public API
def ground(parse: ParseResult, kb: Any, geometry: Mapping[str, Any] | None = None, *,
           speaker: str | None, use_qsr: bool = True, robot: str = "robot",
           learn: bool = True, pointed: str | None = None,
           context: Mapping[str, str] | None = None,
           fixed: Mapping[str, str] | None = None) -> GroundingResult:
    """Ground a parsed command in the semantic map (thesis 6.2.1, Alg. 5).

    ``geometry`` maps entity names to :class:`qsr.Region` (M_s; people and the robot
    included when known). ``speaker`` is who "me" is; ``pointed`` the entity a
    labelling gesture points at ("this is ..."); ``context`` earlier referents
    (``{"it": "sd1"}``); ``fixed`` role -> entity chosen in a clarification dialogue.
    With ``learn`` (default) the consistent non-grounded predicates P_NG are committed
    to ``kb`` in one transaction; otherwise they are only reported in ``learned``.
    """
    geometry = geometry or {}
    base = GroundingResult(GroundingStatus.NOT_UNDERSTOOD, parse=parse, speaker=speaker,
                           robot=robot, use_qsr=use_qsr, fixed=dict(fixed or {}))
    if parse.status == ParseStatus.NOT_UNDERSTOOD or not parse.readings:
        base.message = parse.message or "Sorry, I did not understand."
        return base
    if parse.status == ParseStatus.UNSUPPORTED:
        base.status = GroundingStatus.UNSUPPORTED
        base.message = f"Sorry, I can't do that: {parse.message}"
        return base
    view = _View(kb)
    outcomes: list[_ReadingOutcome] = []
    grounders: list[_Grounder] = []
    for frames in parse.readings:
        g = _Grounder(view, geometry, speaker=speaker, robot=robot, use_qsr=use_qsr,
                      pointed=pointed, context=context or {}, fixed=fixed or {})
        outcomes.append(_ground_reading(g, frames))
        grounders.append(g)
    idx = _choose(outcomes)
    chosen = outcomes[idx]
    result = _result_of(base, chosen, parse.readings[idx], idx)
    if chosen.pending:  # only the chosen reading's question is ever asked
        g, frames = grounders[idx], parse.readings[idx]
        _defer_question(result, lambda: _question_for(g, chosen, frames))
    for j, out in enumerate(outcomes):
        if j != idx:
            if out.implausible:
                why = out.implausible
            elif out.status == chosen.status and _hypotheticals(out) > _hypotheticals(chosen):
                why = (f"it refers to {_hypotheticals(out)} object(s) not seen yet, the chosen "
                       "reading to known ones")
            else:
                why = f"{out.status.value}" + (f": {out.message}" if out.message else "")
            result.explanations.setdefault("reading", []).append(
                f"reading {j + 1} ({_reading_text(parse.readings[j])}) dropped: {why}")
    if len(outcomes) > 1:
        result.explanations.setdefault("reading", []).insert(
            0, f"reading {idx + 1} ({_reading_text(parse.readings[idx])}) chosen")
    if result.status in (GroundingStatus.GROUNDED, GroundingStatus.UNKNOWN) and \
            (result.learned or result.retracted):
        if result.status == GroundingStatus.UNKNOWN:
            result.learned, result.retracted = [], []
        elif learn:
            _commit(kb, result)
    return result


def _hypotheticals(outcome: _ReadingOutcome) -> int:
    """How many referents of a reading are placeholders for unseen objects."""
    return sum(1 for roles in outcome.roles.values() for r in roles.values() if r.hypothetical)


def _choose(outcomes: list[_ReadingOutcome]) -> int:
    """The reading to keep: plausible first, then the best status, then the one that
    refers to known things rather than to objects still to be found (thesis 1.1: when
    Daniele holds the slotted screwdriver, "bring it on the platform" is about *that*
    screwdriver), then parse order."""
    def key(i: int) -> tuple[int, int, int, int]:
        o = outcomes[i]
        return (1 if o.implausible else 0, _rank(o.status), _hypotheticals(o), i)

    return min(range(len(outcomes)), key=key)


def _reading_text(frames: list[Frame]) -> str:
    parts = []
    for f in frames:
        els = ", ".join(f"{k}={v.text or v.implicit or '?'}" for k, v in f.elements.items())
        parts.append(f"{f.frame}({els})")
    return "; ".join(parts)


def _result_of(base: GroundingResult, out: _ReadingOutcome, frames: list[Frame],
               idx: int) -> GroundingResult:
    result = base
    result.status = out.status
    result.reading = idx
    result.frames = out.frames
    result.learned = list(out.learned)
    result.retracted = list(out.retracted)
    result.message = out.message
    result.pending_role = out.pending
    result.question = out.question
    result.is_statement = bool(frames) and all(f.frame in ("Being_located", "Labeling")
                                               for f in frames)
    multi = len(frames) > 1
    for fi, roles in out.roles.items():
        fname = frames[fi].frame
        for role, r in roles.items():
            key = role if fi == 0 else f"{fname}.{role}"
            keys = [key] if not multi else ([role, f"{fname}.{role}"] if fi == 0 else [key])
            if fi > 0 and role not in result.roles and r.entity:
                keys.append(role)
            for k in keys:
                if r.entity and k not in result.roles:
                    result.roles[k] = r.entity
                result.candidates.setdefault(k, list(r.candidates))
            result.explanations.setdefault(key, []).extend(r.notes)
            if r.group:
                result.groups[key] = list(r.group)
            if r.region:
                result.regions[key] = r.region
            if r.hypothetical and r.entity:
                result.hypothetical[r.entity] = r.hypothetical
                result.search_places[r.entity] = list(r.search)
    if out.status == GroundingStatus.AMBIGUOUS:
        # an ambiguous role has no referent; the others keep theirs
        if out.pending and out.pending in result.roles:
            del result.roles[out.pending]
    return result


def _commit(kb: Any, result: GroundingResult) -> None:
    """P_NG into the KB in one transaction (Alg. 5); a rejection leaves the KB unchanged."""
    from kbengine.terms import Change

    changes = [Change.retract(*f) for f in result.retracted]
    changes += [Change.tell(*f) for f in result.learned]
    try:
        tx = kb.apply(changes)
    except Exception as exc:  # noqa: BLE001 - a malformed fact is a rejection, not a crash
        result.status = GroundingStatus.INCONSISTENT
        result.message = f"That contradicts what I know: {exc}"
        result.violations = [str(exc)]
        result.learned, result.retracted = [], []
        return
    if not tx.committed:
        msgs = [v.message for v in tx.violations]
        result.status = GroundingStatus.INCONSISTENT
        result.violations = msgs
        result.message = "That contradicts what I know: " + "; ".join(msgs)
        result.explanations.setdefault("learning", []).append(
            "rejected " + ", ".join(format_fact(f) for f in result.learned) + ": "
            + "; ".join(msgs))
        result.learned, result.retracted = [], []


# =========================================================================== questions
def _question_for(g: _Grounder, out: _ReadingOutcome, frames: list[Frame]) -> str | None:
    pending = out.pending
    if pending is None:
        return None
    if "." in pending:
        fname, role = pending.split(".", 1)
        fi = next(i for i, f in enumerate(frames) if f.frame == fname and i > 0)
    else:
        fi, role = 0, pending
    r = out.roles[fi][role]
    expr = frames[fi].elements.get(role)
    head = expr.head if expr is not None and expr.head else None
    if head is None and expr is not None and expr.is_region:
        head = expr.relations[0].ground.head
    return make_question(g.view, g.geometry, head, r.candidates)


#: At most this many candidates are described in a question.
QUESTION_ITEMS = 5


def make_question(view: Any, geometry: Mapping[str, Any], head: str | None,
                  candidates: Sequence[str]) -> str:
    """A question naming what tells the candidates apart (names, distinguishing property
    values, what stands next to them, what lies on them): "Which platform: platform A
    (next to the outer wall), platform B, or platform C (by door 1, with box C on it)?"."""
    v = view if isinstance(view, _View) else _View(view)
    what = _words(head) if head else "one"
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


def describe_candidates(view: _View, geometry: Mapping[str, Any],
                        candidates: Sequence[str]) -> dict[str, str]:
    """For each candidate, a description that tells it from the others."""
    view.prefetch_props(candidates)
    props = {c: view.props(c) for c in candidates}
    keys = sorted({k for p in props.values() for k in p if k not in ("owner",)})
    distinguishing = [k for k in keys
                      if len({props[c].get(k) for c in candidates}) > 1]
    located = _locations_of(view, candidates)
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


def _location(view: _View, entity: str) -> list[tuple[str, str]]:
    out = []
    for pred in ("on", "in", "at"):
        out += [(pred, str(r["Y"])) for r in view.ask(pred, entity, view.Var("Y"))]
    return out


def _locations_of(view: _View, entities: Sequence[str]) -> dict[str, list[tuple[str, str]]]:
    """:func:`_location` of each of ``entities``, with one query per relation."""
    names = list(dict.fromkeys(entities))
    if len(names) < 2:
        return {e: _location(view, e) for e in names}
    out: dict[str, list[tuple[str, str]]] = {e: [] for e in names}
    for pred in ("on", "in", "at"):
        try:
            rows = view.rows_for(names, f"{pred}(E, Y)", "E")
        except Exception:  # noqa: BLE001 - a predicate the KB does not know has no facts
            rows = []
        for r in rows:
            out[str(r["E"])].append((pred, str(r["Y"])))
    return out


def _landmarks(view: _View, geometry: Mapping[str, Any], candidates: Sequence[str]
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
        mt = _MAP_TREES.get(geometry)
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


def _the(name: str, view: _View) -> str:
    h = humanize(name)
    if re.search(r"\d", name) or len(name.split("_")[-1]) == 1:
        return h
    return f"the {h.lower()}" if name.count("_") else h


# =========================================================================== helpers
def _words(cls: str | None, *, plural: bool = False, article: bool = False) -> str:
    from kbengine.lexicon import plural as _plural

    if not cls:
        return "thing"
    w = cls.replace("_", " ")
    if plural:
        parts = w.split(" ")
        w = " ".join(parts[:-1] + [_plural(parts[-1])])
    if article:
        w = ("an " if w[0] in "aeiou" else "a ") + w
    return w


def _describe(expr: RefExpr) -> str:
    if expr.text:
        t = re.sub(r"^(the|a|an|some|any)\s+", "", expr.text)
        return t
    return _words(expr.head)


def _ordinal_word(n: int) -> str:
    return {1: "first", 2: "second", 3: "third", -1: "last"}.get(n, str(n))


def facts_of(result: GroundingResult) -> Iterable[str]:
    """The learned facts of a result in Prolog syntax."""
    return [format_fact(f) for f in result.learned]
