"""Generated environments and commands for the grounding-rate thought experiment (thesis 6.3.1).

The thesis's oracle "chooses among 25 different instances belonging to one of the classes
Location, Object, Connecting_Architecture"; here the instances are *generated*, not
hand-written:

* :func:`generate_layout` places, seeded, instances of classes under ``location``,
  ``object`` and ``connecting_architecture`` on a plane, each with a rectangular
  footprint and a front normal (heading, a multiple of 45 degrees), without overlap. The
  relations of Fig. 6.4 ("next to", "far from", "left of", "in front of", "behind" --
  directions intrinsic to the landmark's front, distances from the footprints' gap) then
  hold for some pairs and not for others.
* :func:`generate_commands` builds "go to the <class> [<relation> the <landmark>]"
  commands with a known intended referent. An **ambiguous** command names a class with
  several instances and one spatial relation to a landmark of a class with a single
  instance, such that, over the *whole* layout and with the real :func:`qsr.evaluate`,
  exactly the intended instance satisfies it: resolvable only with spatial reasoning. An
  **unambiguous** command names a class with a single instance.

>>> layout = generate_layout(seed=1)
>>> len(layout.instances), layout.class_counts()["chair"]
(25, 4)
>>> commands = generate_commands(layout, n_commands=50, ambiguous_fraction=0.95, seed=1)
>>> sum(c.ambiguous for c in commands), sum(not c.ambiguous for c in commands)
(48, 2)
>>> all(satisfying(layout, c) == [c.target] for c in commands)
True
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

import numpy as np
from shapely.affinity import rotate, translate
from shapely.geometry import box

import qsr
from kbengine.errors import KBInputError

__all__ = [
    "CLASS_POOL",
    "COMMAND_RELATIONS",
    "DEFAULT_COUNTS",
    "MIN_INSTANCES",
    "MAX_INSTANCES",
    "Command",
    "Instance",
    "Layout",
    "class_counts_for",
    "generate_commands",
    "generate_layout",
    "relation_words",
    "satisfying",
]

#: Classes of the thought experiment: name -> (basic class of Fig. 4.1, width range,
#: depth range in metres). The first group has several instances in a layout, the second
#: one instance each (the landmarks and the targets of unambiguous commands).
CLASS_POOL: dict[str, tuple[str, tuple[float, float], tuple[float, float]]] = {
    "chair": ("object", (0.45, 0.6), (0.45, 0.6)),
    "table": ("object", (1.0, 1.6), (0.6, 0.9)),
    "box": ("object", (0.3, 0.6), (0.3, 0.5)),
    "door": ("connecting_architecture", (0.8, 1.0), (0.1, 0.15)),
    "plant": ("object", (0.3, 0.5), (0.3, 0.5)),
    "shelf": ("object", (0.8, 1.4), (0.3, 0.45)),
    "window": ("connecting_architecture", (1.0, 1.4), (0.1, 0.15)),
    # one instance each
    "sofa": ("object", (1.6, 2.0), (0.8, 0.95)),
    "fridge": ("object", (0.6, 0.8), (0.6, 0.7)),
    "lamp": ("object", (0.3, 0.4), (0.3, 0.4)),
    "desk": ("object", (1.2, 1.6), (0.6, 0.8)),
    "corridor": ("location", (1.5, 2.5), (1.2, 1.6)),
    "staircase": ("location", (1.2, 1.6), (1.2, 2.0)),
    "bed": ("object", (1.4, 1.8), (1.9, 2.1)),
    "wardrobe": ("object", (1.0, 1.6), (0.55, 0.65)),
    "sink": ("object", (0.5, 0.8), (0.4, 0.55)),
    "printer": ("object", (0.4, 0.6), (0.4, 0.5)),
    "television": ("object", (0.9, 1.3), (0.3, 0.45)),
    "elevator": ("connecting_architecture", (1.1, 1.5), (1.1, 1.5)),
    "kitchen": ("location", (2.0, 2.6), (1.6, 2.2)),
    "bathroom": ("location", (1.6, 2.2), (1.4, 1.8)),
}

#: Classes with several instances, with their weight in a layout (the default counts).
_MULTI_WEIGHTS: tuple[tuple[str, int], ...] = (
    ("chair", 4), ("table", 3), ("box", 3), ("door", 3), ("plant", 2), ("shelf", 2),
    ("window", 2),
)  # fmt: skip
#: Classes with one instance, in the order a layout takes them.
_SINGLE_CLASSES: tuple[str, ...] = (
    "sofa", "fridge", "lamp", "desk", "corridor", "staircase", "bed", "wardrobe", "sink",
    "printer", "television", "elevator", "kitchen", "bathroom",
)  # fmt: skip

#: How many instances of each class the default layout holds (25 in all, as in 6.3.1).
DEFAULT_COUNTS: dict[str, int] = {
    **dict(_MULTI_WEIGHTS), **dict.fromkeys(_SINGLE_CLASSES[:6], 1),
}  # fmt: skip

#: Bounds of the number of instances a layout can hold.
MIN_INSTANCES = 3
MAX_INSTANCES = 60

#: Relations commands use (Fig. 6.4: directions intrinsic to the landmark's front normal,
#: distances from the gap between footprints).
COMMAND_RELATIONS = ("next_to", "far_from", "in_front_of", "behind", "left_of", "right_of")

_WORDS = {"next_to": "next to", "far_from": "far from", "in_front_of": "in front of",
          "behind": "behind", "left_of": "left of", "right_of": "right of"}


def relation_words(relation: str) -> str:
    """How a command says a relation ("in_front_of" -> "in front of")."""
    return _WORDS.get(relation, relation.replace("_", " "))


@dataclass(frozen=True)
class Instance:
    """One instance of the layout: its name, class, basic class and region (M_s, front)."""

    name: str
    cls: str
    basic: str
    region: qsr.Region


@dataclass(frozen=True)
class Layout:
    """A generated environment: the instances and the size of the area they stand in."""

    instances: tuple[Instance, ...]
    size: tuple[float, float]
    seed: int

    def by_name(self) -> dict[str, Instance]:
        """Instances by name."""
        return {i.name: i for i in self.instances}

    def class_counts(self) -> Counter[str]:
        """How many instances each class has."""
        return Counter(i.cls for i in self.instances)

    def siblings(self, name: str) -> list[str]:
        """The other instances of ``name``'s class."""
        cls = self.by_name()[name].cls
        return [i.name for i in self.instances if i.cls == cls and i.name != name]


@dataclass(frozen=True)
class Command:
    """A generated command: "go to the <cls> [<relation> the <landmark cls>]".

    ``target`` is the intended referent; ``relation`` and ``landmark`` are None for an
    unambiguous command.
    """

    text: str
    cls: str
    target: str
    relation: str | None
    landmark: str | None
    landmark_cls: str | None

    @property
    def ambiguous(self) -> bool:
        """True when the class alone does not identify the target (in the whole layout)."""
        return self.relation is not None


def class_counts_for(n: int) -> dict[str, int]:
    """Class counts of an ``n``-instance layout, in the proportions of the default one.

    About a quarter of the instances (6 of 25) are of classes with one instance; the rest
    are spread over classes with at least two. ``n = 25`` gives :data:`DEFAULT_COUNTS`.

    >>> class_counts_for(25) == DEFAULT_COUNTS
    True
    >>> sorted(class_counts_for(3).items())
    [('chair', 2), ('sofa', 1)]
    """
    if not MIN_INSTANCES <= n <= MAX_INSTANCES:
        raise KBInputError(f"a layout holds {MIN_INSTANCES} to {MAX_INSTANCES} instances, not {n}")
    if n == sum(DEFAULT_COUNTS.values()):
        return dict(DEFAULT_COUNTS)
    n_single = min(len(_SINGLE_CLASSES), max(1, round(n * 6 / 25)), n - 2)
    n_multi = n - n_single
    k = min(len(_MULTI_WEIGHTS), n_multi // 2)
    classes = _MULTI_WEIGHTS[:k]
    total = sum(w for _, w in classes)
    extra = n_multi - 2 * k
    # largest remainder over the extra instances, proportional to the weights
    shares = [extra * w / total for _, w in classes]
    counts = {c: 2 + math.floor(s) for (c, _), s in zip(classes, shares)}
    left = n_multi - sum(counts.values())
    by_remainder = sorted(range(k), key=lambda i: (-(shares[i] - math.floor(shares[i])), i))
    for i in by_remainder[:left]:
        counts[classes[i][0]] += 1
    counts.update(dict.fromkeys(_SINGLE_CLASSES[:n_single], 1))
    return counts


def _footprint(center: tuple[float, float], size: tuple[float, float], heading: float):
    w, d = size
    # width along the front face, depth along the front normal (spec: size = [width, depth])
    rect = box(-d / 2, -w / 2, d / 2, w / 2)
    return translate(rotate(rect, heading, origin=(0, 0)), center[0], center[1])


def generate_layout(
    *, seed: int, counts: dict[str, int] | None = None, size: tuple[float, float] | None = None,
    clearance: float = 0.35, max_tries: int = 4000,
) -> Layout:
    """Place instances without overlap (``clearance`` metres apart), seeded.

    ``counts`` defaults to :data:`DEFAULT_COUNTS`; ``size`` (metres) to 14 x 10 for 25
    instances, grown with the square root of the number of instances. Headings are
    multiples of 45 degrees. Names are ``<class>_<n>`` in placement order. Raises
    :class:`~kbengine.errors.KBInputError` when an instance cannot be placed.
    """
    counts = dict(DEFAULT_COUNTS if counts is None else counts)
    n = sum(counts.values())
    if size is None:
        scale = math.sqrt(max(n, 25) / 25)
        size = (14.0 * scale, 10.0 * scale)
    rng = np.random.default_rng(seed)
    placed: list[Instance] = []
    order = [cls for cls, k in sorted(counts.items()) for _ in range(k)]
    numbers: Counter[str] = Counter()
    for cls in order:
        basic, wr, dr = CLASS_POOL.get(cls, ("object", (0.4, 0.8), (0.4, 0.8)))
        for _ in range(max_tries):
            w = float(rng.uniform(*wr))
            d = float(rng.uniform(*dr))
            heading = float(rng.integers(0, 8) * 45.0)
            margin = max(w, d)
            if 2 * margin >= min(size):
                continue  # does not fit in the area at all
            center = (float(rng.uniform(margin, size[0] - margin)),
                      float(rng.uniform(margin, size[1] - margin)))
            shape = _footprint(center, (w, d), heading)
            if all(shape.distance(p.region.geometry) >= clearance for p in placed):
                numbers[cls] += 1
                name = f"{cls}_{numbers[cls]}"
                placed.append(Instance(name, cls, basic, qsr.Region(name, shape, heading)))
                break
        else:
            raise KBInputError(f"could not place a {cls} in a {size[0]:.1f} x {size[1]:.1f} m area")
    return Layout(tuple(placed), size, seed)


def _holds(relation: str, target: Instance, ground: Instance) -> bool:
    return qsr.evaluate(relation, target.region, [ground.region]).holds


def satisfying(layout: Layout, command: Command) -> list[str]:
    """Every instance of the layout the command may refer to, *with* spatial reasoning:
    the instances of its class, filtered by its relation (real :func:`qsr.evaluate`) to
    its landmark. A well-formed command gives ``[command.target]``."""
    by_name = layout.by_name()
    names = [i.name for i in layout.instances if i.cls == command.cls]
    if command.relation is None or command.landmark is None:
        return names
    ground = by_name[command.landmark]
    return [n for n in names if _holds(command.relation, by_name[n], ground)]


def generate_commands(
    layout: Layout, *, n_commands: int = 50, ambiguous_fraction: float = 0.95, seed: int = 0,
) -> list[Command]:
    """``n_commands`` commands with known intended referents (see the module docstring),
    ``round(n_commands * ambiguous_fraction)`` of them ambiguous, in a seeded order.

    Distinct commands are used while the layout supplies them, then repeated. Raises
    :class:`~kbengine.errors.KBInputError` when the layout supplies none of a needed kind.
    """
    rng = np.random.default_rng(seed)
    counts = layout.class_counts()
    n_ambiguous = int(math.floor(n_commands * ambiguous_fraction + 0.5))
    n_plain = n_commands - n_ambiguous
    unique = [i for i in layout.instances if counts[i.cls] == 1]
    multi = [i for i in layout.instances if counts[i.cls] > 1]
    options: list[Command] = []
    for target in multi:
        siblings = [i for i in multi if i.cls == target.cls and i is not target]
        for landmark in unique:
            for relation in COMMAND_RELATIONS:
                if not _holds(relation, target, landmark):
                    continue
                if any(_holds(relation, s, landmark) for s in siblings):
                    continue  # not identifying: another instance satisfies it too
                text = f"go to the {target.cls} {relation_words(relation)} the {landmark.cls}"
                options.append(Command(text, target.cls, target.name, relation, landmark.name,
                                       landmark.cls))
    plain = [Command(f"go to the {i.cls}", i.cls, i.name, None, None, None) for i in unique]
    if n_ambiguous and not options:
        raise KBInputError("the layout supplies no identifying spatial description; "
                           "try another seed or more instances")
    if n_plain and not plain:
        raise KBInputError("the layout has no class with a single instance for the "
                           "unambiguous commands")
    commands = _sample(options, n_ambiguous, rng) + _sample(plain, n_plain, rng)
    order = rng.permutation(len(commands))
    return [commands[i] for i in order]


def _sample(pool: list[Command], n: int, rng: np.random.Generator) -> list[Command]:
    """n items of ``pool``: without repetition while it lasts, then repeated (seeded)."""
    if n == 0:
        return []
    if n <= len(pool):
        return [pool[i] for i in rng.choice(len(pool), size=n, replace=False)]
    picks = list(pool)
    picks += [pool[i] for i in rng.choice(len(pool), size=n - len(pool), replace=True)]
    return picks
