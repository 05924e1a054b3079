"""Heat maps of affordance distributions over a grid (thesis Fig. 7.9, Fig. 5.4).

Fig. 7.9 shows the spatial affordance distribution on a 5 cm grid, red for high and blue for
low values; Fig. 5.4 the follow affordance around a person at the origin. :func:`render_heatmap`
draws any map A_E over its :class:`~sim2d.affordance.sta.Grid`, with the world's footprints,
people and robot when a world is given, the target frame and the chosen pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim2d.affordance.sta import AffordanceState, Grid, Pose, SpatioTemporalAffordance

__all__ = ["render_heatmap", "render_affordance"]


def render_heatmap(
    values: np.ndarray,
    grid: Grid,
    path: str | Path,
    *,
    world: Any = None,
    target: Pose | None = None,
    pose: Sequence[float] | None = None,
    mask: np.ndarray | None = None,
    title: str | None = None,
    dpi: int = 100,
) -> Path:
    """Write a PNG heat map of ``values`` (``grid.shape``) to ``path`` and return the path.

    Masked-out cells (``mask`` False) are drawn grey; ``target`` is drawn as an arrow and
    ``pose`` (x, y, heading_deg) as the chosen robot pose.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arr = np.asarray(values, dtype=float).reshape(grid.shape)
    shown = np.ma.masked_array(arr, mask=None if mask is None else ~np.asarray(mask, dtype=bool))
    cmap = plt.get_cmap("jet").with_extremes(bad="0.6")
    fig, ax = plt.subplots(figsize=(6, 6))
    try:
        im = ax.imshow(shown, origin="lower", extent=grid.extent, cmap=cmap, interpolation="nearest")
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="affordance")
        if world is not None:
            _draw_world(ax, world)
        if target is not None:
            _arrow(ax, target.x, target.y, target.heading_deg, "white", "target")
        if pose is not None:
            _arrow(ax, float(pose[0]), float(pose[1]), float(pose[2]), "magenta", "chosen pose")
        xmin, xmax, ymin, ymax = grid.extent
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(ymin, ymax)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
        if title:
            ax.set_title(title)
        if target is not None or pose is not None:
            ax.legend(loc="upper right", fontsize=8)
        out = Path(path)
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return out


def _arrow(ax: Any, x: float, y: float, heading_deg: float, color: str, label: str) -> None:
    h = math.radians(heading_deg)
    ax.plot([x], [y], "o", color=color, markersize=6, markeredgecolor="black", label=label)
    ax.arrow(x, y, 0.3 * math.cos(h), 0.3 * math.sin(h), width=0.02, color=color, length_includes_head=True)


def _draw_world(ax: Any, world: Any) -> None:
    for entity in getattr(world, "entities", {}).values():
        fp = getattr(entity, "footprint", None)
        if fp is None or fp.is_empty or not hasattr(fp, "exterior"):
            continue
        xs, ys = fp.exterior.xy
        ax.plot(xs, ys, color="black", linewidth=1)
    for person in getattr(world, "people", {}).values():
        px, py, ph = (float(v) for v in person.pose)
        ax.add_patch(_circle((px, py), 0.25, "orange"))
    robot = getattr(world, "robot", None)
    if robot is not None:
        rx, ry, _ = (float(v) for v in robot.pose)
        ax.add_patch(_circle((rx, ry), float(getattr(robot, "radius", 0.25)), "cyan"))


def _circle(center: tuple[float, float], radius: float, color: str) -> Any:
    from matplotlib.patches import Circle

    return Circle(center, radius, fill=False, edgecolor=color, linewidth=1.5)


def render_affordance(
    model: SpatioTemporalAffordance,
    state: AffordanceState,
    path: str | Path,
    *,
    grid: Grid | None = None,
    world: Any = None,
    mask: np.ndarray | None = None,
    pose: Sequence[float] | None = None,
) -> Path:
    """The heat map of ``model`` in ``state`` (5 cm cells, 5 m square by default)."""
    g = grid or Grid.around((state.target.x, state.target.y), half_size=2.5, resolution=0.05)
    return render_heatmap(
        model.map(state, g),
        g,
        path,
        world=world,
        target=state.target,
        pose=pose,
        mask=mask,
        title=f"affordance of {model.task}",
    )
