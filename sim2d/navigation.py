"""The metric map and navigation: occupancy grid, A* planning, path following (thesis 6.3.2).

The robots of 6.3.2 navigate with the ROS navigation stack on a map_server map; here the
world is rasterised into the same trinary occupancy grid (:class:`OccupancyGrid`, written
as ``map.yaml`` + ``map.pgm``), paths are planned by A* on the grid inflated by the
robot's radius, and a holonomic path-following controller (:class:`PathFollower`) drives
the base along the path while keeping clear of people.

>>> import numpy as np
>>> g = OccupancyGrid(np.full((4, 6), FREE, dtype=np.uint8), 0.5, (0.0, 0.0))
>>> g.world_to_cell(1.2, 0.7)
(1, 2)
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

__all__ = [
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "OccupancyGrid",
    "rasterise",
    "astar",
    "smooth_path",
    "PathFollower",
    "plan_path",
]

FREE = 254
"""Grid value (and PGM pixel) of a free cell."""
OCCUPIED = 0
"""Grid value (and PGM pixel) of an occupied cell."""
UNKNOWN = 205
"""Grid value (and PGM pixel) of an unknown cell."""


@dataclass
class OccupancyGrid:
    """A ROS map_server occupancy grid (trinary): ``data[row, col]`` with row 0 at ``origin``.

    Values are the PGM pixels: :data:`FREE` (254), :data:`OCCUPIED` (0), :data:`UNKNOWN`
    (205). ``origin`` is the world position of the lower-left corner of cell (0, 0).
    """

    data: np.ndarray
    resolution: float
    origin: tuple[float, float]

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return (int(self.data.shape[0]), int(self.data.shape[1]))

    @property
    def occupied(self) -> np.ndarray:
        """Boolean mask of occupied cells."""
        return self.data == OCCUPIED

    @property
    def unknown(self) -> np.ndarray:
        """Boolean mask of unknown cells."""
        return self.data == UNKNOWN

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        """The (row, col) of the cell containing world point (x, y) (may be outside)."""
        col = int(math.floor((x - self.origin[0]) / self.resolution))
        row = int(math.floor((y - self.origin[1]) / self.resolution))
        return (row, col)

    def cell_to_world(self, row: int, col: int) -> tuple[float, float]:
        """The world position of a cell's centre."""
        return (self.origin[0] + (col + 0.5) * self.resolution,
                self.origin[1] + (row + 0.5) * self.resolution)

    def inside(self, row: int, col: int) -> bool:
        """Whether a cell index lies on the grid."""
        return 0 <= row < self.data.shape[0] and 0 <= col < self.data.shape[1]

    def blocked(self, radius: float) -> np.ndarray:
        """Cells whose centre is within ``radius`` of an occupied or unknown cell.

        The configuration space of a disc robot of that radius: a cell is free for the
        robot's centre when it is not blocked.
        """
        obstacle = self.data != FREE
        if radius <= 0:
            return obstacle
        from scipy import ndimage

        dist = ndimage.distance_transform_edt(~obstacle) * self.resolution
        return dist <= radius

    def write_ros_map(self, directory: str | Path, name: str = "map") -> tuple[Path, Path]:
        """Write ``NAME.yaml`` and ``NAME.pgm`` as ROS map_server reads them.

        The PGM's first row is the top of the map (largest y), so rows are flipped; the
        YAML gives image, resolution, origin [x, y, yaw], negate, thresholds, mode trinary.
        """
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        pgm = d / f"{name}.pgm"
        yml = d / f"{name}.yaml"
        img = np.flipud(self.data).astype(np.uint8)
        rows, cols = img.shape
        with pgm.open("wb") as fh:
            fh.write(f"P5\n# sandy sim2d occupancy grid\n{cols} {rows}\n255\n".encode("ascii"))
            fh.write(img.tobytes())
        yml.write_text(
            f"image: {pgm.name}\n"
            f"resolution: {self.resolution:.6g}\n"
            f"origin: [{self.origin[0]:.6g}, {self.origin[1]:.6g}, 0.0]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n"
            "mode: trinary\n",
            encoding="utf-8",
        )
        return yml, pgm

    @classmethod
    def read_ros_map(cls, yaml_path: str | Path) -> OccupancyGrid:
        """Read a map written by :meth:`write_ros_map` (P5 PGM, trinary thresholds)."""
        import yaml

        yp = Path(yaml_path)
        meta = yaml.safe_load(yp.read_text(encoding="utf-8"))
        raw = (yp.parent / meta["image"]).read_bytes()
        tokens: list[bytes] = []
        pos = 0
        while len(tokens) < 4:
            while raw[pos:pos + 1].isspace():
                pos += 1
            if raw[pos:pos + 1] == b"#":
                pos = raw.index(b"\n", pos) + 1
                continue
            end = pos
            while not raw[end:end + 1].isspace():
                end += 1
            tokens.append(raw[pos:end])
            pos = end
        pos += 1
        cols, rows = int(tokens[1]), int(tokens[2])
        img = np.frombuffer(raw[pos:pos + rows * cols], dtype=np.uint8).reshape(rows, cols)
        occ = (255 - img.astype(float)) / 255.0
        if meta.get("negate", 0):
            occ = 1.0 - occ
        data = np.full(img.shape, UNKNOWN, dtype=np.uint8)
        data[occ > float(meta.get("occupied_thresh", 0.65))] = OCCUPIED
        data[occ < float(meta.get("free_thresh", 0.196))] = FREE
        origin = meta.get("origin", [0.0, 0.0, 0.0])
        return cls(np.flipud(data).copy(), float(meta["resolution"]),
                   (float(origin[0]), float(origin[1])))


def rasterise(size: tuple[float, float], resolution: float,
              obstacles: Sequence[shapely.Geometry],
              known_area: shapely.Geometry | None = None) -> OccupancyGrid:
    """Rasterise obstacle geometry into an :class:`OccupancyGrid` covering ``[0, size]``.

    A cell is occupied when its square touches an obstacle; cells outside ``known_area``
    (when given) are unknown.
    """
    cols = max(1, int(math.ceil(size[0] / resolution - 1e-9)))
    rows = max(1, int(math.ceil(size[1] / resolution - 1e-9)))
    xs = (np.arange(cols) + 0.5) * resolution
    ys = (np.arange(rows) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    data = np.full((rows, cols), FREE, dtype=np.uint8)
    if known_area is not None and not known_area.is_empty:
        inside = shapely.contains_xy(known_area.buffer(resolution / 2), gx, gy)
        data[~inside] = UNKNOWN
    if obstacles:
        half = resolution / 2.0
        grown = shapely.union_all([g.buffer(half, join_style="mitre", cap_style="square")
                                   for g in obstacles])
        shapely.prepare(grown)
        data[shapely.contains_xy(grown, gx, gy)] = OCCUPIED
    return OccupancyGrid(data, resolution, (0.0, 0.0))


_NEIGHBOURS = [(-1, -1, math.sqrt(2)), (-1, 0, 1.0), (-1, 1, math.sqrt(2)), (0, -1, 1.0),
               (0, 1, 1.0), (1, -1, math.sqrt(2)), (1, 0, 1.0), (1, 1, math.sqrt(2))]


def astar(blocked: np.ndarray, start: tuple[int, int],
          goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """A* over the 8-connected free cells of ``blocked`` (octile heuristic).

    Returns the cells from ``start`` to ``goal`` inclusive, or None when unreachable.
    Diagonal moves may not cut blocked corners.

    >>> import numpy as np
    >>> b = np.zeros((3, 3), dtype=bool); b[1, 1] = True
    >>> astar(b, (0, 0), (2, 2))[-1]
    (2, 2)
    """
    rows, cols = blocked.shape
    if not (0 <= start[0] < rows and 0 <= start[1] < cols):
        return None
    if not (0 <= goal[0] < rows and 0 <= goal[1] < cols):
        return None
    if blocked[goal] or blocked[start]:
        return None
    free = ~blocked
    flat_free = free.ravel().tolist()
    n = rows * cols
    g_cost = [math.inf] * n
    parent = [-1] * n
    s = start[0] * cols + start[1]
    t = goal[0] * cols + goal[1]
    gr, gc = goal
    sqrt2m2 = math.sqrt(2) - 2.0
    g_cost[s] = 0.0
    heap = [(0.0, s)]
    closed = bytearray(n)
    while heap:
        _, u = heapq.heappop(heap)
        if u == t:
            break
        if closed[u]:
            continue
        closed[u] = 1
        ur, uc = divmod(u, cols)
        gu = g_cost[u]
        for dr, dc, w in _NEIGHBOURS:
            vr, vc = ur + dr, uc + dc
            if vr < 0 or vr >= rows or vc < 0 or vc >= cols:
                continue
            v = vr * cols + vc
            if not flat_free[v] or closed[v]:
                continue
            if dr and dc and not (flat_free[ur * cols + vc] and flat_free[vr * cols + uc]):
                continue
            nv = gu + w
            if nv < g_cost[v]:
                g_cost[v] = nv
                parent[v] = u
                ar, ac = abs(gr - vr), abs(gc - vc)
                h = ar + ac + sqrt2m2 * min(ar, ac)
                heapq.heappush(heap, (nv + h, v))
    if g_cost[t] == math.inf:
        return None
    cells = []
    u = t
    while u != -1:
        cells.append(divmod(u, cols))
        u = parent[u]
    cells.reverse()
    return [(int(r), int(c)) for r, c in cells]


def _line_free(blocked: np.ndarray, grid: OccupancyGrid, a: tuple[float, float],
               b: tuple[float, float]) -> bool:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    n = max(2, int(length / (grid.resolution * 0.5)) + 1)
    for i in range(n + 1):
        t = i / n
        r, c = grid.world_to_cell(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        if not grid.inside(r, c) or blocked[r, c]:
            return False
    return True


def smooth_path(blocked: np.ndarray, grid: OccupancyGrid,
                points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """Shortcut a polyline greedily where the straight segment stays in free cells."""
    pts = list(points)
    if len(pts) <= 2:
        return pts
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not _line_free(blocked, grid, pts[i], pts[j]):
            j -= 1
        out.append(pts[j])
        i = j
    return out


def nearest_free(blocked: np.ndarray, cell: tuple[int, int],
                 max_radius: int = 10) -> tuple[int, int] | None:
    """The free cell closest to ``cell`` within ``max_radius`` cells (or None)."""
    rows, cols = blocked.shape
    r0, c0 = cell
    if 0 <= r0 < rows and 0 <= c0 < cols and not blocked[r0, c0]:
        return (r0, c0)
    best = None
    for rad in range(1, max_radius + 1):
        for dr in range(-rad, rad + 1):
            for dc in range(-rad, rad + 1):
                if max(abs(dr), abs(dc)) != rad:
                    continue
                r, c = r0 + dr, c0 + dc
                if 0 <= r < rows and 0 <= c < cols and not blocked[r, c]:
                    d = dr * dr + dc * dc
                    if best is None or d < best[0]:
                        best = (d, (r, c))
        if best is not None:
            return best[1]
    return None


def plan_path(blocked: np.ndarray, grid: OccupancyGrid, start: tuple[float, float],
              goal: tuple[float, float]) -> list[tuple[float, float]] | None:
    """A shortest smoothed path of world points from ``start`` to ``goal`` (or None).

    A start inside the inflated obstacles (the robot brushing a table) starts from the
    nearest free cell; the goal must be free.
    """
    s_cell = nearest_free(blocked, grid.world_to_cell(*start), 6)
    g_cell = grid.world_to_cell(*goal)
    if s_cell is None or not grid.inside(*g_cell) or blocked[g_cell]:
        return None
    cells = astar(blocked, s_cell, g_cell)
    if cells is None:
        return None
    pts = [start] + [grid.cell_to_world(r, c) for r, c in cells[1:-1]] + [goal]
    return smooth_path(blocked, grid, pts)


@dataclass
class PathFollower:
    """A holonomic path-following controller (pure pursuit with people avoidance).

    ``command(pose, people)`` returns a world-frame velocity (vx, vy, omega in rad/s) and
    whether the goal pose is reached (within ``tolerance`` metres and
    ``heading_tolerance`` degrees). Near a person the robot slows down and is pushed
    away so as to keep ``clearance`` metres between its edge and theirs.
    """

    path: list[tuple[float, float]]
    goal_heading: float | None
    max_speed: float = 0.6
    max_omega: float = 2.0
    lookahead: float = 0.35
    tolerance: float = 0.04
    heading_tolerance: float = 4.0
    clearance: float = 0.25
    robot_radius: float = 0.25
    index: int = 0

    def remaining(self, pose: Sequence[float]) -> float:
        """Length of the path still to travel from ``pose``."""
        x, y = pose[0], pose[1]
        if self.index >= len(self.path):
            return 0.0
        total = math.hypot(self.path[self.index][0] - x, self.path[self.index][1] - y)
        for a, b in zip(self.path[self.index:-1], self.path[self.index + 1:]):
            total += math.hypot(b[0] - a[0], b[1] - a[1])
        return total

    def command(self, pose: Sequence[float],
                people: Sequence[tuple[float, float]] = ()) -> tuple[float, float, float, bool]:
        """Velocity command toward the path; ``done`` when the goal pose is reached."""
        x, y, heading = float(pose[0]), float(pose[1]), float(pose[2])
        goal = self.path[-1]
        # Advance along the path past waypoints already within the lookahead.
        while self.index < len(self.path) - 1 and math.hypot(
                self.path[self.index][0] - x, self.path[self.index][1] - y) < self.lookahead:
            self.index += 1
        tx, ty = self.path[self.index]
        dist_goal = math.hypot(goal[0] - x, goal[1] - y)
        want_h = self.goal_heading
        if want_h is None:
            want_h = heading
        herr = (want_h - heading + 180.0) % 360.0 - 180.0
        if dist_goal <= self.tolerance and abs(herr) <= self.heading_tolerance:
            return (0.0, 0.0, 0.0, True)
        dx, dy = tx - x, ty - y
        d = math.hypot(dx, dy)
        speed = min(self.max_speed, 1.5 * self.remaining(pose) + 0.02) if d > 1e-9 else 0.0
        if dist_goal <= self.tolerance:
            speed = 0.0
        vx, vy = (dx / d * speed, dy / d * speed) if d > 1e-9 else (0.0, 0.0)
        # Keep clear of people: slow down and push away inside the comfort zone.
        from .bodies import PERSON_RADIUS

        keep = PERSON_RADIUS + self.robot_radius + self.clearance
        for px, py in people:
            ex, ey = x - px, y - py
            dp = math.hypot(ex, ey)
            if dp < keep and dp > 1e-9:
                toward = -(vx * ex + vy * ey) / dp  # speed component toward the person
                if toward > 0:
                    vx += toward * ex / dp
                    vy += toward * ey / dp
                push = 0.5 * (keep - dp) / keep
                vx += push * ex / dp
                vy += push * ey / dp
        omega = max(-self.max_omega, min(self.max_omega, math.radians(herr) * 3.0))
        return (vx, vy, omega, False)
