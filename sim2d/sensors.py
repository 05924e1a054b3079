"""The robot's sensors with the noise models of the scenario spec (thesis 6.3.2, Alg. 2).

The prototype robots of 6.3.2 carry an RGB-D camera with a low-cost segmentation and
recognition system (detection rate about 0.8, false alarm rate about 0.13, size error
about 25%), a laser range finder, a microphone with speech recognition (word error rate
about 0.26 in this simulation), and perceive a person's laser pointer (Alg. 2). Each
function takes the world and a ``numpy.random.Generator``; :class:`sim2d.World` wraps
them as methods.

>>> from sim2d.worldfile import SensorModel
>>> SensorModel(detection_rate=0.8, false_alarm_rate=0.13, size_error=0.25,
...             word_error_rate=0.26).detection_rate
0.8
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pymunk
from shapely.geometry import Point

from .bodies import CATEGORY_PERSON, CATEGORY_STATIC, wrap_degrees
from .errors import UnknownNameError
from .worldfile import EntityKind

if TYPE_CHECKING:
    from .world import World

__all__ = ["Detection", "LaserScan", "camera", "laser_scan", "pointer_spot", "segment_at",
           "speech", "COMMON_WORDS"]

COMMON_WORDS = ("the", "a", "on", "in", "to", "me", "bring", "take", "go", "put", "this",
                "is", "there", "find", "follow", "give", "of", "and", "box", "it")
"""Words the simulated recogniser may insert or substitute besides the world's names."""


@dataclass(frozen=True)
class Detection:
    """One recognised object: class, perceived centre, extent and heading (degrees).

    ``truth`` names the entity really seen (for tests and evaluation only; a false alarm
    has ``truth=None``).
    """

    cls: str
    center: tuple[float, float]
    size: tuple[float, float]
    heading: float | None
    truth: str | None


@dataclass(frozen=True)
class LaserScan:
    """A planar laser scan: beam angles (radians, world frame), ranges (metres) and the
    sensor pose; beams that hit nothing report ``range_max``."""

    origin: tuple[float, float, float]
    angles: np.ndarray
    ranges: np.ndarray
    range_max: float

    def points(self) -> np.ndarray:
        """The hit points (N x 2) of beams shorter than ``range_max``."""
        hit = self.ranges < self.range_max
        a, r = self.angles[hit], self.ranges[hit]
        return np.stack([self.origin[0] + r * np.cos(a), self.origin[1] + r * np.sin(a)], 1)


_OCCLUDERS = pymunk.ShapeFilter(mask=CATEGORY_STATIC | CATEGORY_PERSON)
_LASER = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ 0b0010)


def _size_noise(size: tuple[float, float], err: float,
                rng: np.random.Generator) -> tuple[float, float]:
    if err <= 0:
        return size
    # Gaussian relative error whose mean absolute value is ``err``.
    sigma = err * math.sqrt(math.pi / 2.0)
    e = rng.normal(0.0, sigma, 2)
    return (max(0.01, size[0] * (1 + e[0])), max(0.01, size[1] * (1 + e[1])))


def _supports(world: World, name: str) -> set[str]:
    chain = {name}
    ent = world.entities.get(name)
    while ent is not None:
        nxt = ent.on or ent.in_
        if nxt is None or nxt in chain:
            break
        chain.add(nxt)
        ent = world.entities.get(nxt)
    return chain


def _visible(world: World, name: str, center: tuple[float, float]) -> bool:
    rx, ry, rh = world.robot_pose()
    s = world.sensors
    dx, dy = center[0] - rx, center[1] - ry
    d = math.hypot(dx, dy)
    if d > s.camera_range:
        return False
    if d > 1e-9 and abs(wrap_degrees(math.degrees(math.atan2(dy, dx)) - rh)) > s.camera_fov / 2:
        return False
    allowed = _supports(world, name)
    for hit in world.space_query().segment_query((rx, ry), center, 0.0, _OCCLUDERS):
        label = getattr(hit.shape, "sim_name", None)
        if label not in allowed:
            return False
    return True


def camera(world: World, rng: np.random.Generator) -> list[Detection]:
    """Recognised objects in the camera's view cone (thesis 6.3.2 vision system).

    Every visible entity (items not inside a closed container or in the robot's gripper,
    furniture, people as class ``person``) is detected with ``detection_rate``; its size
    has ``size_error``, its centre ``position_error``. Each visible object adds a false
    alarm with probability ``false_alarm_rate``: a random class of the world at a random
    point of the view cone, ``truth=None``.
    """
    s = world.sensors
    candidates: list[tuple[str, str, tuple[float, float], tuple[float, float], float | None]] = []
    for name, e in sorted(world.entities.items()):
        if e.kind in (EntityKind.AREA, EntityKind.WALL, EntityKind.DOOR):
            continue
        if e.held_by == "robot":
            continue
        if e.in_ is not None:
            cont = world.entities.get(e.in_)
            if cont is None or cont.properties.get("open") is not True:
                continue
        candidates.append((name, e.cls, e.center, e.size, e.heading))
    for name, p in sorted(world.people.items()):
        candidates.append((name, "person", (p.pose[0], p.pose[1]), (0.5, 0.5), p.pose[2]))
    classes = sorted({c[1] for c in candidates}) or ["object"]
    out: list[Detection] = []
    false_alarms: list[Detection] = []
    rx, ry, rh = world.robot_pose()
    for name, cls, center, size, heading in candidates:
        if not _visible(world, name, center):
            continue
        if rng.random() < s.detection_rate:
            c = center
            if s.position_error > 0:
                n = rng.normal(0.0, s.position_error, 2)
                c = (center[0] + float(n[0]), center[1] + float(n[1]))
            out.append(Detection(cls, (float(c[0]), float(c[1])),
                                 _size_noise((float(size[0]), float(size[1])), s.size_error, rng),
                                 heading, name))
        if s.false_alarm_rate > 0 and rng.random() < s.false_alarm_rate:
            a = math.radians(rh + rng.uniform(-s.camera_fov / 2, s.camera_fov / 2))
            r = rng.uniform(0.3, s.camera_range)
            fsize = float(rng.uniform(0.05, 0.3))
            false_alarms.append(Detection(
                classes[int(rng.integers(len(classes)))],
                (rx + r * math.cos(a), ry + r * math.sin(a)), (fsize, fsize),
                float(rng.uniform(-180, 180)), None))
    return out + false_alarms


def laser_scan(world: World, rng: np.random.Generator) -> LaserScan:
    """A scan of ``laser_beams`` rays over ``laser_fov`` centred on the robot's heading."""
    s = world.sensors
    x, y, h = world.robot_pose()
    n = int(s.laser_beams)
    half = math.radians(s.laser_fov) / 2
    rel = np.linspace(-half, half, n) if n > 1 else np.zeros(1)
    angles = rel + math.radians(h)
    ranges = np.full(n, s.laser_range)
    space = world.space_query()
    for i, a in enumerate(angles):
        end = (x + s.laser_range * math.cos(a), y + s.laser_range * math.sin(a))
        hit = space.segment_query_first((x, y), end, 0.0, _LASER)
        if hit is not None:
            ranges[i] = hit.alpha * s.laser_range
    if s.laser_noise > 0:
        ranges = np.minimum(s.laser_range, np.maximum(0.0, ranges + rng.normal(
            0.0, s.laser_noise, n)))
    return LaserScan((x, y, h), angles, ranges, float(s.laser_range))


def pointer_spot(world: World, target: str | Sequence[float],
                 rng: np.random.Generator) -> tuple[float, float]:
    """The laser-pointer spot (Alg. 2): the target's centre (or point) plus Gaussian
    noise of std ``pointing_error`` metres per axis."""
    if isinstance(target, str):
        if not world.has(target):
            raise UnknownNameError(f"unknown entity {target!r}")
        x, y = world.position(target)
    else:
        if len(target) < 2:
            raise ValueError(f"a pointed location needs [x, y], got {target!r}")
        x, y = float(target[0]), float(target[1])
    e = world.sensors.pointing_error
    if e > 0:
        n = rng.normal(0.0, e, 2)
        x, y = x + float(n[0]), y + float(n[1])
    return (float(x), float(y))


def segment_at(world: World, xy: Sequence[float],
               rng: np.random.Generator | None) -> Detection | None:
    """The object segmented under a spot: the smallest visible item whose footprint is
    within 5 cm of it, else the furniture there; None on the bare floor.

    With a generator the perceived size has ``size_error``; without, it is exact.
    """
    p = Point(float(xy[0]), float(xy[1]))
    best = None
    for name, e in world.entities.items():
        if e.kind in (EntityKind.AREA, EntityKind.WALL, EntityKind.DOOR):
            continue
        if e.in_ is not None or e.held_by == "robot":
            continue
        d = e.footprint.distance(p)
        if d > 0.05:
            continue
        rank = (0 if e.kind == EntityKind.ITEM else 1, e.footprint.area, name)
        if best is None or rank < best[0]:
            best = (rank, e)
    if best is None:
        return None
    e = best[1]
    size = (float(e.size[0]), float(e.size[1]))
    if rng is not None:
        size = _size_noise(size, world.sensors.size_error, rng)
    return Detection(e.cls, (float(e.center[0]), float(e.center[1])), size, e.heading, e.name)


def _vocabulary(world: World) -> list[str]:
    words = set(COMMON_WORDS)
    for name, e in world.entities.items():
        words.update(name.split("_"))
        words.update(e.cls.split("_"))
    words.update(world.people)
    return sorted(w for w in words if w)


def speech(world: World, text: str, rng: np.random.Generator) -> str:
    """Speech recognition with word errors at ``word_error_rate``.

    Each spoken word is, with that probability, substituted (1/2), deleted (1/4), or
    followed by an inserted word (1/4); substitutes and insertions come from the world's
    vocabulary (names, classes, common command words), so the expected word error rate
    equals ``word_error_rate``.
    """
    wer = world.sensors.word_error_rate
    words = text.split()
    if wer <= 0 or not words:
        return " ".join(words)
    vocab = _vocabulary(world)
    out: list[str] = []
    for w in words:
        if rng.random() >= wer:
            out.append(w)
            continue
        kind = rng.random()
        if kind < 0.5:
            choices = [v for v in vocab if v != w.lower()] or vocab
            out.append(choices[int(rng.integers(len(choices)))])
        elif kind < 0.75:
            continue
        else:
            out.append(w)
            out.append(vocab[int(rng.integers(len(vocab)))])
    return " ".join(out)
