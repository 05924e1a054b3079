"""Generated environments and commands for the grounding-rate thought experiment (thesis 6.3.1).

A seeded layout generator places instances of classes under Location, Object and
Connecting_Architecture on a plane, with footprints and front normals, so that spatial
relations ("next to", "left of", "in front of") hold for some pairs and not for others.
A command generator then picks referring expressions over the *whole* layout: an
ambiguous command names a class with several instances plus one spatial relation to an
unambiguous landmark such that exactly one instance satisfies it under the qualitative
spatial reasoner; an unambiguous command names a class with a single instance.

>>> layout = generate_layout(seed=1)
>>> len(layout.instances)
25
>>> commands = generate_commands(layout, n_commands=50, ambiguous_fraction=0.95, seed=1)
>>> sum(c.ambiguous for c in commands)
48
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

import numpy as np
from shapely.affinity import rotate, translate
from shapely.geometry import box

import qsr

__all__ = ["Instance", "Layout", "Command", "CLASS_POOL", "generate_layout", "generate_commands"]

#: Classes of the thought experiment, each under a basic class of Fig. 4.1, with the
#: footprint size range (width, depth in metres) of its instances.
CLASS_POOL: dict[str, tuple[str, tuple[float, float], tuple[float, float]]] = {
    # name: (basic class, width range, depth range)
    "chair": ("object", (0.45, 0.6), (0.45, 0.6)),
    "table": ("object", (1.0, 1.6), (0.6, 0.9)),
    "box": ("object", (0.3, 0.6), (0.3, 0.5)),
    "plant": ("object", (0.3, 0.5), (0.3, 0.5)),
    "shelf": ("object", (0.8, 1.4), (0.3, 0.45)),
    "sofa": ("object", (1.6, 2.0), (0.8, 0.95)),
    "fridge": ("object", (0.6, 0.8), (0.6, 0.7)),
    "lamp": ("object", (0.3, 0.4), (0.3, 0.4)),
    "desk": ("object", (1.2, 1.6), (0.6, 0.8)),
    "door": ("connecting_architecture", (0.8, 1.0), (0.1, 0.15)),
    "window": ("connecting_architecture", (1.0, 1.4), (0.1, 0.15)),
    "corridor": ("location", (1.5, 2.5), (1.2, 1.6)),
    "staircase": ("location", (1.2, 1.6), (1.2, 2.0)),
}

#: How many instances of each class the default layout holds (25 in all).
DEFAULT_COUNTS: dict[str, int] = {
    "chair": 4, "table": 3, "box": 3, "plant": 2, "shelf": 2, "door": 3, "window": 2,
    "sofa": 1, "fridge": 1, "lamp": 1, "desk": 1, "corridor": 1, "staircase": 1,
}  # fmt: skip

#: Relations commands use; intrinsic directions are taken against the landmark's front.
COMMAND_RELATIONS = ("next_to", "in_front_of", "behind", "left_of", "right_of")


@dataclass(frozen=True)
class Instance:
    """One instance of the layout: its name, class, basic class and region."""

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


def _footprint(center: tuple[float, float], size: tuple[float, float], heading: float):
    w, d = size
    # width along the front face, depth along the front normal (spec: size = [width, depth])
    rect = box(-d / 2, -w / 2, d / 2, w / 2)
    return translate(rotate(rect, heading, origin=(0, 0)), center[0], center[1])


def generate_layout(
    *, seed: int, counts: dict[str, int] | None = None, size: tuple[float, float] = (14.0, 10.0),
    clearance: float = 0.35, max_tries: int = 4000,
) -> Layout:
    """Place instances without overlap (``clearance`` metres apart), seeded.

    Headings are multiples of 45 degrees so that intrinsic relations hold for some pairs
    and not others.
    """
    counts = dict(DEFAULT_COUNTS if counts is None else counts)
    rng = np.random.default_rng(seed)
    placed: list[Instance] = []
    order = [cls for cls, n in sorted(counts.items()) for _ in range(n)]
    numbers: Counter[str] = Counter()
    for cls in order:
        basic, wr, dr = CLASS_POOL.get(cls, ("object", (0.4, 0.8), (0.4, 0.8)))
        for _ in range(max_tries):
            w = float(rng.uniform(*wr))
            d = float(rng.uniform(*dr))
            heading = float(rng.integers(0, 8) * 45.0)
            margin = max(w, d)
            center = (float(rng.uniform(margin, size[0] - margin)), float(rng.uniform(margin, size[1] - margin)))
            shape = _footprint(center, (w, d), heading)
            if all(shape.distance(p.region.geometry) >= clearance for p in placed):
                numbers[cls] += 1
                name = f"{cls}_{numbers[cls]}"
                placed.append(Instance(name, cls, basic, qsr.Region(name, shape, heading)))
                break
        else:
            raise ValueError(f"could not place a {cls} in a {size[0]} x {size[1]} m area")
    return Layout(tuple(placed), size, seed)


def _holds(relation: str, target: Instance, ground: Instance) -> bool:
    return qsr.evaluate(relation, target.region, [ground.region]).holds


def generate_commands(
    layout: Layout, *, n_commands: int = 50, ambiguous_fraction: float = 0.95, seed: int = 0,
) -> list[Command]:
    """Commands with known intended referents (see the module docstring).

    Raises ``ValueError`` when the layout cannot supply enough distinct commands.
    """
    rng = np.random.default_rng(seed)
    counts = layout.class_counts()
    n_ambiguous = int(math.floor(n_commands * ambiguous_fraction + 0.5))
    n_plain = n_commands - n_ambiguous
    unique = [i for i in layout.instances if counts[i.cls] == 1]
    multi = [i for i in layout.instances if counts[i.cls] > 1]
    options: list[Command] = []
    for target in multi:
        siblings = [i for i in layout.instances if i.cls == target.cls and i is not target]
        for landmark in unique:
            for relation in COMMAND_RELATIONS:
                if not _holds(relation, target, landmark):
                    continue
                if any(_holds(relation, s, landmark) for s in siblings):
                    continue  # not identifying: another instance satisfies it too
                text = f"go to the {target.cls} {relation.replace('_', ' ')} the {landmark.cls}"
                options.append(Command(text, target.cls, target.name, relation, landmark.name, landmark.cls))
    plain = [Command(f"go to the {i.cls}", i.cls, i.name, None, None, None) for i in unique]
    if len(options) < 1 or (n_plain and not plain):
        raise ValueError("the layout supplies no identifying spatial descriptions; try another seed")
    ambiguous = _sample(options, n_ambiguous, rng)
    plain_cmds = _sample(plain, n_plain, rng) if n_plain else []
    commands = ambiguous + plain_cmds
    order = rng.permutation(len(commands))
    return [commands[i] for i in order]


def _sample(pool: list[Command], n: int, rng: np.random.Generator) -> list[Command]:
    """n items of ``pool``: without repetition while it lasts, then cycling (seeded)."""
    if n <= len(pool):
        return [pool[i] for i in rng.choice(len(pool), size=n, replace=False)]
    picks = list(pool)
    picks += [pool[i] for i in rng.choice(len(pool), size=n - len(pool), replace=True)]
    return picks
