"""Pictures of the world: the map with entities, people, robot and path; affordance
heat maps (thesis Fig. 1.2, Fig. 7.9).

matplotlib is imported lazily (headless ``Agg`` backend) so that building worlds stays
fast.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .worldfile import EntityKind

if TYPE_CHECKING:
    from .world import World

__all__ = ["render_png", "render_heatmap", "draw_world"]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def draw_world(world: World, ax: Any, *, show_path: bool = True, labels: bool = True,
               show_grid: bool = False, alpha: float = 1.0, fill_areas: bool = True) -> None:
    """Draw walls, areas, furniture (with front normals), items, people and the robot.

    With ``fill_areas=False`` rooms are outlines only (for heat maps underneath).
    """
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as MplPolygon

    if show_grid:
        fill_areas = False
        g = world.occupancy_grid()
        ax.imshow(g.data, origin="lower", cmap="gray", vmin=0, vmax=255,
                  extent=(0, g.data.shape[1] * g.resolution, 0, g.data.shape[0] * g.resolution),
                  alpha=0.6)
    ents = world.entities
    order = {EntityKind.AREA: 0, EntityKind.DOOR: 1, EntityKind.WALL: 2,
             EntityKind.FURNITURE: 3, EntityKind.ITEM: 4}
    for wall in world.spec.walls:
        pts = np.asarray(wall.points, dtype=float)
        ax.plot(pts[:, 0], pts[:, 1], "-", color="#333333", solid_capstyle="butt",
                lw=max(1.5, wall.thickness * 40), zorder=2)
    for e in sorted(ents.values(), key=lambda e: (order.get(e.kind, 5), e.name)):
        if e.kind == EntityKind.WALL:
            continue
        coords = np.asarray(e.footprint.exterior.coords)
        style = {
            EntityKind.AREA: dict(facecolor="#e8f0ff", edgecolor="#9ab", lw=0.8, zorder=0),
            EntityKind.DOOR: dict(facecolor="#d9f2d9", edgecolor="#6a6", lw=0.8, zorder=1),
            EntityKind.WALL: dict(facecolor="#333333", edgecolor="#333333", lw=0.5, zorder=2),
            EntityKind.FURNITURE: dict(facecolor="#d8c39a", edgecolor="#7a5c2e", lw=1.0,
                                       zorder=3),
            EntityKind.ITEM: dict(facecolor="#c0392b" if not e.is_container else "#8e6c3a",
                                  edgecolor="black", lw=0.6, zorder=5),
        }[e.kind]
        if e.kind == EntityKind.AREA and not fill_areas:
            style["facecolor"] = "none"
        ax.add_patch(MplPolygon(coords, closed=True, alpha=alpha, **style))
        if e.kind == EntityKind.FURNITURE and e.heading is not None:
            r = math.radians(e.heading)
            ax.arrow(e.center[0], e.center[1], 0.35 * math.cos(r), 0.35 * math.sin(r),
                     head_width=0.08, color="#7a5c2e", zorder=4, length_includes_head=True)
        if labels and e.kind != EntityKind.WALL:
            dy = 0.0 if e.kind != EntityKind.ITEM else 0.12
            ax.text(e.center[0], e.center[1] + dy, e.name,
                    fontsize=6 if e.kind == EntityKind.ITEM else 7, ha="center",
                    va="center", zorder=8, color="#223" if e.kind != EntityKind.AREA
                    else "#568")
    for p in world.people.values():
        x, y, h = p.pose
        color = "#27ae60" if p.attention else "#e67e22"
        ax.add_patch(Circle((x, y), 0.25, facecolor=color, edgecolor="black", zorder=6,
                            alpha=alpha))
        r = math.radians(h)
        ax.arrow(x, y, 0.4 * math.cos(r), 0.4 * math.sin(r), head_width=0.08, color="black",
                 zorder=7, length_includes_head=True)
        if labels:
            ax.text(x, y - 0.4, p.name, fontsize=7, ha="center", zorder=8)
    robot = world.robot
    if show_path and len(robot.path) > 1:
        pts = np.asarray([(q[0], q[1]) for q in robot.path])
        ax.plot(pts[:, 0], pts[:, 1], "-", color="#2c7fb8", lw=1.2, zorder=6)
    x, y, h = robot.pose
    ax.add_patch(Circle((x, y), robot.radius, facecolor="#3498db", edgecolor="black",
                        zorder=7, alpha=alpha))
    r = math.radians(h)
    ax.arrow(x, y, (robot.radius + 0.15) * math.cos(r), (robot.radius + 0.15) * math.sin(r),
             head_width=0.08, color="white", zorder=8, length_includes_head=True)
    if labels:
        ax.text(x, y - robot.radius - 0.15, "robot", fontsize=7, ha="center", zorder=8)
    ax.set_xlim(0, world.size[0])
    ax.set_ylim(0, world.size[1])
    ax.set_aspect("equal")


def render_png(world: World, path: str | Path, *, show_path: bool = True,
               show_grid: bool = False, title: str | None = None, dpi: int = 120) -> Path:
    """Write a PNG of the map, entities, people, robot and (optionally) its path."""
    plt = _pyplot()
    w, h = world.size
    fig, ax = plt.subplots(figsize=(min(12.0, 1.0 * w + 1), min(10.0, 1.0 * h + 1)))
    try:
        draw_world(world, ax, show_path=show_path, show_grid=show_grid)
        ax.set_title(title or f"t = {world.time:.1f} s")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return out


def render_heatmap(world: World, values_grid: np.ndarray, path: str | Path, *,
                   extent: Sequence[float] | None = None, title: str | None = None,
                   trajectories: Sequence[Sequence[Sequence[float]]] = (),
                   cmap: str = "jet", dpi: int = 120) -> Path:
    """Write an affordance heat map over the world, as in thesis Fig. 7.9.

    ``values_grid[row, col]`` covers ``extent = (xmin, xmax, ymin, ymax)`` (default the
    whole world) with row 0 at ``ymin``; red is high, blue is low. The world is drawn on
    top (translucent) and optional ``trajectories`` (lists of (x, y, ...) points, e.g.
    demonstrations) as lines.
    """
    values = np.asarray(values_grid, dtype=float)
    if values.ndim != 2:
        raise ValueError(f"values_grid must be 2-D, got shape {values.shape}")
    plt = _pyplot()
    ext = tuple(extent) if extent is not None else (0.0, world.size[0], 0.0, world.size[1])
    w, h = world.size
    fig, ax = plt.subplots(figsize=(min(12.0, 1.0 * w + 2), min(10.0, 1.0 * h + 1)))
    try:
        im = ax.imshow(values, origin="lower", extent=ext, cmap=cmap, zorder=-1,
                       interpolation="nearest", aspect="equal")
        fig.colorbar(im, ax=ax, fraction=0.035, pad=0.02, label="affordance")
        draw_world(world, ax, show_path=False, alpha=0.55, fill_areas=False)
        for traj in trajectories:
            pts = np.asarray([(p[0], p[1]) for p in traj])
            if len(pts):
                ax.plot(pts[:, 0], pts[:, 1], "-", color="white", lw=1.0, zorder=9)
                ax.plot(pts[-1, 0], pts[-1, 1], "o", color="white", ms=3, zorder=9)
        ax.set_xlim(0, world.size[0])
        ax.set_ylim(0, world.size[1])
        ax.set_title(title or "affordance")
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return out
