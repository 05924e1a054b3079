"""The greedy affordance-guided policy: the pose that maximises the affordance (section 5.3).

"The agent can select the pose that greedily maximizes its utility over the probability map
and reach it by following the shortest path" (5.3); 6.3.2 uses such a policy for the
approach behaviour. Here the STA of an action is evaluated over a grid of candidate poses
around the target (:func:`candidate_grid`), cells the robot cannot occupy or cannot reach
from where it stands are masked out using the world's occupancy grid (:func:`free_mask`),
and the best remaining cell, with the heading the model finds most typical there, is the
goal (:func:`choose_pose`). The world's navigation then drives the shortest path to it.

Every target is reduced to a frame (:func:`target_frame`), computed on the geometry the
caller believes (the robot's semantic map, not the simulator's truth): the front face of
furniture, the
point of a support's front face in line with an item to pick, a person's pose (their walking
direction when they move), so one model serves every target.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from shapely.geometry import LineString, Point

from sim2d.affordance.sta import (
    POSITION_DIMS,
    AffordanceState,
    Grid,
    Pose,
    SpatioTemporalAffordance,
)

__all__ = [
    "ChoiceStatus",
    "PoseChoice",
    "ActionBinding",
    "ACTION_BINDINGS",
    "TargetKind",
    "front_frame",
    "target_frame",
    "target_state",
    "candidate_grid",
    "occupancy_free_mask",
    "free_mask",
    "choose_pose",
]

DEFAULT_ROBOT_RADIUS = 0.25
PERSON_CLEARANCE = 0.75
"""Robot centre to person centre distance below which a pose is occupied: both radii (0.25)
and the 0.25 m comfort gap the path follower keeps (sim2d.navigation.PathFollower)."""
CLEARANCE_MARGIN = 0.02
"""Extra distance (m) kept from obstacles beyond the robot radius."""
WALKING_SPEED = 0.05
"""Above this speed (m/s) a person's frame follows their walking direction."""


class ChoiceStatus(enum.Enum):
    """The outcome of choosing a pose for an action (an expected result, not an error)."""

    FOUND = "found"
    """A free, reachable pose that affords the action."""
    NO_FREE_POSE = "no_free_pose"
    """Every pose that affords the action is occupied or unreachable."""
    UNKNOWN_TARGET = "unknown_target"
    """The target named in the arguments is not in the world."""
    UNSUPPORTED = "unsupported"
    """No model for this action or this kind of target (e.g. a room): use plain navigation."""


@dataclass(frozen=True)
class PoseChoice:
    """The policy's choice: ``pose`` (x, y, heading_deg) when ``status`` is FOUND.

    ``value`` is the affordance at the pose, ``peak`` the best value ignoring obstacles,
    ``model`` the STA used and ``frame`` the target frame it was evaluated in.
    """

    status: ChoiceStatus
    pose: tuple[float, float, float] | None = None
    value: float = 0.0
    peak: float = 0.0
    model: str | None = None
    frame: Pose | None = None
    reason: str | None = None


class TargetKind(enum.Enum):
    """How an action argument becomes a target frame."""

    PLACE = "place"
    """Furniture, a container or a person to go to (goto): its front or the person."""
    SUPPORT = "support"
    """The support or container of the object (front face)."""
    ITEM = "item"
    """An item to pick: its support's front face in line with it, or the item on the floor."""
    PERSON = "person"
    """A person (handover, receive, follow)."""


@dataclass(frozen=True)
class ActionBinding:
    """Which model serves an action and which of its arguments is the target."""

    model: str
    argument: int
    kind: TargetKind


ACTION_BINDINGS: Mapping[str, ActionBinding] = {
    "goto": ActionBinding("approach", 0, TargetKind.PLACE),
    "approach": ActionBinding("approach", 0, TargetKind.PLACE),
    "search": ActionBinding("approach", 1, TargetKind.PLACE),
    "pick": ActionBinding("pick", 0, TargetKind.ITEM),
    "place": ActionBinding("approach", 1, TargetKind.SUPPORT),
    "take_out": ActionBinding("approach", 1, TargetKind.SUPPORT),
    "put_in": ActionBinding("approach", 1, TargetKind.SUPPORT),
    "handover": ActionBinding("handover", 1, TargetKind.PERSON),
    "receive": ActionBinding("handover", 1, TargetKind.PERSON),
    "follow": ActionBinding("follow", 0, TargetKind.PERSON),
}
"""The plan vocabulary (scenario spec) bound to the default models of the library."""


# --------------------------------------------------------------------------- target frames


def front_frame(entity: Any, toward: Sequence[float] | None = None) -> Pose:
    """The frame at the middle of an entity's front face, x along its front normal.

    An entity without a heading faces ``toward`` (the robot) instead; its "front face" is
    then where the line to that point leaves the footprint.
    """
    cx, cy = (float(v) for v in entity.center)
    heading = entity.heading
    if heading is None:
        tx, ty = (toward[0], toward[1]) if toward is not None else (cx + 1.0, cy)
        heading = math.degrees(math.atan2(ty - cy, tx - cx)) if (tx, ty) != (cx, cy) else 0.0
    h = math.radians(float(heading))
    far = (cx + 50.0 * math.cos(h), cy + 50.0 * math.sin(h))
    footprint = getattr(entity, "footprint", None)
    if footprint is None or footprint.is_empty:
        return Pose(cx, cy, float(heading))
    hit = footprint.exterior.intersection(LineString([(cx, cy), far]))
    if hit.is_empty:
        return Pose(cx, cy, float(heading))
    pts = [hit] if isinstance(hit, Point) else [g for g in getattr(hit, "geoms", []) if isinstance(g, Point)]
    if not pts:
        return Pose(cx, cy, float(heading))
    best = max(pts, key=lambda p: (p.x - cx) ** 2 + (p.y - cy) ** 2)
    return Pose(float(best.x), float(best.y), float(heading))


def _person_frame(person: Any) -> tuple[Pose, tuple[float, ...]]:
    x, y, heading = (float(v) for v in person.pose)
    vx, vy = (float(v) for v in getattr(person, "velocity", (0.0, 0.0)))
    speed = math.hypot(vx, vy)
    if speed > WALKING_SPEED:
        heading = math.degrees(math.atan2(vy, vx))
    return Pose(x, y, heading), (speed,)


def _item_frame(entities: Mapping[str, Any], item: Any, robot_xy: Sequence[float]) -> Pose | None:
    support_name = item.on or item.in_
    if support_name is not None and support_name in entities:
        support = entities[support_name]
        face = front_frame(support, robot_xy)
        h = math.radians(face.heading_deg)
        tx, ty = -math.sin(h), math.cos(h)
        offset = (item.center[0] - face.x) * tx + (item.center[1] - face.y) * ty
        half_width = 0.5 * float(support.size[0]) if support.size else abs(offset)
        offset = max(-half_width, min(half_width, offset))
        return Pose(face.x + offset * tx, face.y + offset * ty, face.heading_deg)
    if item.held_by is not None:
        return None
    return front_frame(item, robot_xy)


def target_frame(
    world: Any, action_name: str, args: Sequence[str], beliefs: Any = None
) -> tuple[ActionBinding | None, Pose | None, tuple[float, ...], ChoiceStatus, str | None]:
    """The binding, target frame and descriptor features for an action, or why there are none.

    The target's geometry is read from ``beliefs`` (anything with ``entities`` and
    ``people`` mappings: the robot's semantic map, thesis 6.2.2) and, without it, from
    ``world`` itself; the robot's own pose always from ``world``. Returns
    ``(binding, frame, features, status, reason)`` with ``status`` FOUND when a frame exists.
    """
    binding = ACTION_BINDINGS.get(action_name)
    if binding is None:
        return None, None, (), ChoiceStatus.UNSUPPORTED, f"no affordance for action {action_name!r}"
    if binding.argument >= len(args):
        return binding, None, (), ChoiceStatus.UNKNOWN_TARGET, (
            f"{action_name} needs argument {binding.argument + 1}"
        )
    name = args[binding.argument]
    robot_xy = tuple(float(v) for v in world.robot.pose[:2])
    scene = world if beliefs is None else beliefs
    people = getattr(scene, "people", {})
    entities = getattr(scene, "entities", {})
    if name in people:
        if binding.kind in (TargetKind.PERSON, TargetKind.PLACE):
            frame, feats = _person_frame(people[name])
            model = binding.model if binding.kind is TargetKind.PERSON else "handover"
            return ActionBinding(model, binding.argument, TargetKind.PERSON), frame, feats, (
                ChoiceStatus.FOUND
            ), None
        return binding, None, (), ChoiceStatus.UNSUPPORTED, f"{name} is a person"
    if name not in entities:
        return binding, None, (), ChoiceStatus.UNKNOWN_TARGET, f"{name!r} is not in the world"
    if binding.kind is TargetKind.PERSON:
        return binding, None, (), ChoiceStatus.UNSUPPORTED, f"{name} is not a person"
    entity = entities[name]
    kind = getattr(entity, "kind", None)
    if kind in ("area", "door", "wall"):
        return binding, None, (), ChoiceStatus.UNSUPPORTED, f"{name} is a {kind}: plain navigation"
    if binding.kind is TargetKind.ITEM or (binding.kind is TargetKind.PLACE and kind == "item"):
        frame = _item_frame(entities, entity, robot_xy)
        if frame is None:
            return binding, None, (), ChoiceStatus.UNSUPPORTED, f"{name} is held by someone"
        return ActionBinding("pick", binding.argument, TargetKind.ITEM), frame, (), (
            ChoiceStatus.FOUND
        ), None
    return binding, front_frame(entity, robot_xy), (), ChoiceStatus.FOUND, None


def target_state(
    world: Any, action_name: str, args: Sequence[str], beliefs: Any = None
) -> tuple[ActionBinding | None, AffordanceState | None, ChoiceStatus, str | None]:
    """The STA state s_t (target frame, robot pose, features) for an action in ``world``,
    the target as ``beliefs`` has it (see :func:`target_frame`)."""
    binding, frame, feats, status, reason = target_frame(world, action_name, args, beliefs)
    if frame is None:
        return binding, None, status, reason
    robot = Pose(*(float(v) for v in world.robot.pose))
    t = int(round(float(getattr(world, "time", 0.0)) * 10))
    return binding, AffordanceState(frame, robot, feats, t), status, reason


# --------------------------------------------------------------------------- masking


def candidate_grid(frame: Pose, *, half_size: float = 2.5, resolution: float = 0.05) -> Grid:
    """The candidate poses: a square grid around the target (100 × 100 by default)."""
    return Grid.around((frame.x, frame.y), half_size=half_size, resolution=resolution)


def _grid_arrays(grid_obj: Any) -> tuple[np.ndarray, float, float, float]:
    data = np.asarray(grid_obj.data)
    origin = grid_obj.origin
    ox, oy = float(origin[0]), float(origin[1])
    res = float(grid_obj.resolution)
    if data.ndim == 1:
        width = int(grid_obj.width)
        data = data.reshape(-1, width)
    return data, ox, oy, res


def occupancy_free_mask(
    occupancy: Any, robot_xy: Sequence[float] | None, *, robot_radius: float
) -> tuple[np.ndarray, float, float, float]:
    """Cells where the robot fits and that it can reach from ``robot_xy``.

    ``occupancy`` is a :class:`sim2d.navigation.OccupancyGrid` (its ``blocked(radius)`` is
    the configuration space the navigation plans in) or any grid with ``data[row, col]``,
    ``resolution`` and ``origin`` (row 0 at origin y) where 0 means free (the ROS
    OccupancyGrid message). Free cells closer than ``robot_radius`` (+ a 2 cm margin) to an
    obstacle are removed, then only the connected free region containing the robot (or the
    one nearest to it) is kept. Returns ``(mask, origin_x, origin_y, resolution)``.
    """
    from scipy import ndimage  # loaded when first needed: it takes a while to import

    data, ox, oy, res = _grid_arrays(occupancy)
    radius = robot_radius + CLEARANCE_MARGIN
    blocked = getattr(occupancy, "blocked", None)
    if callable(blocked):
        fits = ~np.asarray(blocked(radius), dtype=bool)
    else:
        clearance = ndimage.distance_transform_edt(data == 0) * res
        fits = clearance > radius
    if robot_xy is None or not fits.any():
        return fits, ox, oy, res
    labels, count = ndimage.label(fits)
    if count == 0:
        return fits, ox, oy, res
    col = int(math.floor((robot_xy[0] - ox) / res))
    row = int(math.floor((robot_xy[1] - oy) / res))
    row = min(max(row, 0), fits.shape[0] - 1)
    col = min(max(col, 0), fits.shape[1] - 1)
    label = labels[row, col]
    if label == 0:
        _, (rows, cols) = ndimage.distance_transform_edt(labels == 0, return_indices=True)
        label = labels[rows[row, col], cols[row, col]]
    return labels == label, ox, oy, res


def free_mask(
    world: Any,
    grid: Grid,
    *,
    robot_radius: float | None = None,
    person_clearance: float = PERSON_CLEARANCE,
    occupancy_resolution: float = 0.05,
    occupancy: Any = None,
) -> np.ndarray:
    """``grid.shape`` booleans: candidate poses that are free and reachable in ``world``.

    A :class:`sim2d.World` gives its own ``navigation_mask`` and ``reachable_mask`` (the
    space its A* plans in); any other world, or an explicit ``occupancy`` or
    ``robot_radius``, goes through ``world.occupancy_grid(resolution)`` and
    :func:`occupancy_free_mask`. Cells outside the map are not free; poses closer than
    ``person_clearance`` to a person are occupied.
    """
    radius = float(
        robot_radius if robot_radius is not None else getattr(world.robot, "radius", DEFAULT_ROBOT_RADIUS)
    )
    nav = getattr(world, "navigation_mask", None)
    reach = getattr(world, "reachable_mask", None)
    if occupancy is None and robot_radius is None and callable(nav) and callable(reach):
        # The world's own configuration space: what its A* plans in (people, floor items).
        occ, blocked = nav(occupancy_resolution)
        mask = np.asarray(reach(blocked, occ), dtype=bool)
        _, ox, oy, res = _grid_arrays(occ)
    else:
        occ = occupancy if occupancy is not None else world.occupancy_grid(resolution=occupancy_resolution)
        mask, ox, oy, res = occupancy_free_mask(occ, world.robot.pose[:2], robot_radius=radius)
    pts = grid.points()
    cols = np.floor((pts[:, 0] - ox) / res).astype(int)
    rows = np.floor((pts[:, 1] - oy) / res).astype(int)
    inside = (rows >= 0) & (rows < mask.shape[0]) & (cols >= 0) & (cols < mask.shape[1])
    ok = np.zeros(pts.shape[0], dtype=bool)
    ok[inside] = mask[rows[inside], cols[inside]]
    for person in getattr(world, "people", {}).values():
        px, py = float(person.pose[0]), float(person.pose[1])
        ok &= np.hypot(pts[:, 0] - px, pts[:, 1] - py) >= person_clearance
    return ok.reshape(grid.shape)


# --------------------------------------------------------------------------- the greedy choice


def choose_pose(
    model: SpatioTemporalAffordance,
    state: AffordanceState,
    grid: Grid,
    mask: np.ndarray | None = None,
    *,
    min_relative: float = 1e-6,
    refine: bool = True,
) -> PoseChoice:
    """The greedy policy: the free grid pose of highest affordance, with its typical heading.

    A pose whose value is below ``min_relative`` times the unmasked peak does not afford the
    task: if no free pose reaches it the result is NO_FREE_POSE. With ``refine`` the best cell
    is moved to the mode of the map it lies under (mean-shift), when that point is free too,
    so the goal is not quantised to the grid.
    """
    values = model.map(state, grid)
    peak = float(values.max())
    masked = values if mask is None else np.where(mask, values, -np.inf)
    i = int(np.argmax(masked))
    best = float(masked.ravel()[i])
    if not math.isfinite(best) or best <= 0.0 or best < min_relative * peak:
        return PoseChoice(
            ChoiceStatus.NO_FREE_POSE,
            None,
            0.0,
            peak,
            model.task,
            state.target,
            "every pose that affords the task is occupied or unreachable",
        )
    xy = grid.points()[i : i + 1]
    if refine:
        xy = _refine(model, state, grid, mask, xy)
    heading = float(model.heading_at(state, xy)[0])
    return PoseChoice(
        ChoiceStatus.FOUND,
        (float(xy[0, 0]), float(xy[0, 1]), heading),
        best,
        peak,
        model.task,
        state.target,
        None,
    )


def _refine(
    model: SpatioTemporalAffordance,
    state: AffordanceState,
    grid: Grid,
    mask: np.ndarray | None,
    xy: np.ndarray,
) -> np.ndarray:
    marginal = model.signature_for(state).marginal(POSITION_DIMS)
    start = state.target.to_local(xy)[0]
    local = marginal.mode_near(start)
    if marginal.log_density(local[None])[0] < marginal.log_density(start[None])[0]:
        return xy
    world = state.target.to_world(local[None])
    col = int(math.floor((world[0, 0] - grid.x0) / grid.resolution))
    row = int(math.floor((world[0, 1] - grid.y0) / grid.resolution))
    if not (0 <= row < grid.ny and 0 <= col < grid.nx):
        return xy
    if mask is not None and not mask[row, col]:
        return xy
    return world
