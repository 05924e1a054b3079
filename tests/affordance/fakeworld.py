"""A minimal stand-in for :class:`sim2d.World` with the attributes the policy reads.

It follows the sim2d contract (entities with footprints and front normals, people, robot,
``occupancy_grid(resolution)``) with a ROS-message grid (0 free, 100 occupied), so the
policy is tested against the contract and not against one world implementation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from shapely.geometry import LineString, Polygon
from shapely.ops import unary_union


def rect(center: tuple[float, float], size: tuple[float, float], heading: float) -> Polygon:
    cx, cy = center
    w, d = size[0] / 2, size[1] / 2
    h = math.radians(heading)
    fx, fy = math.cos(h), math.sin(h)
    lx, ly = -fy, fx
    return Polygon(
        [(cx + sx * w * lx + sd * d * fx, cy + sx * w * ly + sd * d * fy)
         for sx, sd in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    )


@dataclass
class Entity:
    name: str
    cls: str
    kind: str
    footprint: Polygon
    center: tuple[float, float]
    size: tuple[float, float]
    heading: float | None
    on: str | None = None
    in_: str | None = None
    held_by: str | None = None


@dataclass
class Person:
    name: str
    pose: tuple[float, float, float]
    attention: bool = False
    velocity: tuple[float, float] = (0.0, 0.0)


@dataclass
class Robot:
    pose: tuple[float, float, float]
    holding: str | None = None
    radius: float = 0.25


@dataclass
class Grid:
    data: np.ndarray
    resolution: float
    origin: tuple[float, float]


@dataclass
class FakeWorld:
    size: tuple[float, float] = (8.0, 6.0)
    walls: list[Any] = field(default_factory=list)
    entities: dict[str, Entity] = field(default_factory=dict)
    people: dict[str, Person] = field(default_factory=dict)
    robot: Robot = field(default_factory=lambda: Robot((4.0, 3.0, 0.0)))
    time: float = 0.0

    def __post_init__(self) -> None:
        w, h = self.size
        self.walls.append(LineString([(0, 0), (w, 0), (w, h), (0, h), (0, 0)]).buffer(0.05))

    def furniture(self, name: str, center: tuple[float, float], size: tuple[float, float],
                  heading: float, cls: str = "platform") -> Entity:
        e = Entity(name, cls, "furniture", rect(center, size, heading), center, size, heading)
        self.entities[name] = e
        return e

    def item(self, name: str, on: str, offset: float = 0.0) -> Entity:
        s = self.entities[on]
        h = math.radians(s.heading or 0.0)
        c = (s.center[0] - offset * math.sin(h), s.center[1] + offset * math.cos(h))
        e = Entity(name, "screwdriver", "item", rect(c, (0.1, 0.1), 0.0), c, (0.1, 0.1), None,
                   on=on)
        self.entities[name] = e
        return e

    def room(self, name: str, polygon: list[tuple[float, float]]) -> Entity:
        p = Polygon(polygon)
        c = (p.centroid.x, p.centroid.y)
        e = Entity(name, "room", "area", p, c, (0.0, 0.0), None)
        self.entities[name] = e
        return e

    def wall(self, a: tuple[float, float], b: tuple[float, float]) -> None:
        self.walls.append(LineString([a, b]).buffer(0.05))

    def occupancy_grid(self, resolution: float = 0.05) -> Grid:
        w, h = self.size
        nx, ny = int(round(w / resolution)), int(round(h / resolution))
        obstacles = unary_union(
            self.walls + [e.footprint for e in self.entities.values() if e.kind == "furniture"]
        )
        xs = (np.arange(nx) + 0.5) * resolution
        ys = (np.arange(ny) + 0.5) * resolution
        data = np.zeros((ny, nx), dtype=np.uint8)
        from shapely import contains_xy

        gx, gy = np.meshgrid(xs, ys)
        data[contains_xy(obstacles, gx, gy)] = 100
        return Grid(data, resolution, (0.0, 0.0))

    def is_occupied(self, x: float, y: float, radius: float) -> bool:
        obstacles = unary_union(
            self.walls + [e.footprint for e in self.entities.values() if e.kind == "furniture"]
        )
        from shapely.geometry import Point

        return obstacles.distance(Point(x, y)) < radius


def open_room() -> FakeWorld:
    """An 8 × 6 room with two platforms against the walls and a person."""
    w = FakeWorld()
    w.furniture("platform_a", (1.0, 5.45), (1.2, 0.6), -90.0)
    w.furniture("platform_b", (7.45, 3.0), (1.2, 0.6), 180.0)
    w.item("sd1", on="platform_b", offset=0.3)
    w.people["daniele"] = Person("daniele", (4.0, 1.2, 90.0))
    w.room("kitchen", [(0, 0), (4, 0), (4, 6), (0, 6)])
    return w


