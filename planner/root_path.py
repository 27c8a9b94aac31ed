"""Stage 1: a collision-free root path under the reachability condition (seeded RRT, and
a grid search where the RRT's samples run out).

A root configuration is ``(x, y)``; its height is the highest supporting surface under
it plus the robot's root height and its heading points towards the goal. It is
valid when (i) the trunk volume (a box around torso and head) does not collide with the
environment and (ii) the reachable volume of each leg (a sphere around its hip) meets a
surface that can support it (normal z >= ``min_normal_z``), as in Tonneau et al. The
path from an RRT, or where it finds none from an A* over a lattice of roots (which then
shows that no lattice path exists), is shortened by random shortcuts.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable
from dataclasses import dataclass

import coal
import numpy as np

from robots import Reachability
from scenarios import Scenario

from .headings import wrap_angle, yaw_rotation
from .options import PlannerOptions
from .world import World


@dataclass(frozen=True)
class RootPath:
    """Waypoints (n, 3) of the root, m, and the yaw (n,) along the path, rad."""

    points: np.ndarray
    yaw: np.ndarray

    def key_poses(self, step: float) -> list[tuple[np.ndarray, float]]:
        """Poses every ``step`` m along the path (the last one is the goal)."""
        seg = np.diff(self.points[:, :2], axis=0)
        lengths = np.linalg.norm(seg, axis=1)
        total = float(lengths.sum())
        out = []
        for s in np.append(np.arange(step, total, step), total):
            i = min(int(np.searchsorted(np.cumsum(lengths), s)), len(lengths) - 1)
            t = (s - lengths[:i].sum()) / max(lengths[i], 1e-12)
            p = self.points[i] + t * (self.points[i + 1] - self.points[i])
            out.append((p, float(np.arctan2(seg[i, 1], seg[i, 0]))))
        return out


def with_turns(
    poses: list[tuple[np.ndarray, float]], start: np.ndarray, start_yaw: float, max_turn: float
) -> list[tuple[np.ndarray, float]]:
    """Key poses whose heading changes by at most ``max_turn`` (rad) from one to the next.

    Where the heading of ``poses`` (starting from ``start_yaw`` at ``start``) turns by more,
    key poses are inserted at the previous position, turning in place by equal steps (a
    goal behind the start: the robot turns round first, then walks).
    """
    out: list[tuple[np.ndarray, float]] = []
    prev_p, prev_yaw = np.asarray(start, float), float(start_yaw)
    for p, yaw in poses:
        d = wrap_angle(yaw - prev_yaw)
        n = int(np.ceil(abs(d) / max_turn - 1e-9))
        for i in range(1, n):
            out.append((prev_p.copy(), wrap_angle(prev_yaw + d * i / n)))
        out.append((p, yaw))
        prev_p, prev_yaw = p, yaw
    return out


class RootValidity:
    """The reachability condition for root positions in one scenario, for a robot's
    volumes (``reach``, its :class:`robots.Reachability`) and ``root_height`` (m, above
    the support). ``world``: the scenario's coal boxes, built here when not given."""

    def __init__(
        self,
        scenario: Scenario,
        options: PlannerOptions,
        reach: Reachability,
        root_height: float,
        world: World | None = None,
    ) -> None:
        self.scenario = scenario
        self.options = options
        self.reach = reach
        self._hips = reach.hip_offsets()
        self.supports = scenario.contact_surfaces(options.min_normal_z)
        self.root_height = float(root_height)
        # world boxes of the support faces and of the obstacles: broad phases of the queries
        faces = [s.face_bounds() for s in self.supports]
        self._face_lo = np.array([f[0] for f in faces]).reshape(-1, 3)
        self._face_hi = np.array([f[1] for f in faces]).reshape(-1, 3)
        world = world or World.of(scenario)
        self._env_lo, self._env_hi = world.lo, world.hi
        self._trunk = coal.CollisionObject(coal.Box(*reach.trunk_size))
        self._env = world.collision_objects()
        self._heights: dict[tuple[float, float], float | None] = {}  # memo of height(): a search asks again
        self._valid: dict[tuple[float, float, float], bool] = {}  # and of valid()

    def height(self, xy: np.ndarray) -> float | None:
        """Support height under ``xy``, or None: the highest top face within 0.25 m
        horizontally (a gap between stones or blocks is stepped over), but not more than
        ``_MAX_RISE`` above the highest face right under ``xy`` when there is one (the top
        of a wall beside a corridor is not the corridor's floor)."""
        key = (float(xy[0]), float(xy[1]))
        if key not in self._heights:
            self._heights[key] = self._height(np.array(key))
        return self._heights[key]

    def _height(self, xy: np.ndarray) -> float | None:
        near = np.flatnonzero(
            np.all((self._face_lo[:, :2] - _NEAR <= xy) & (xy <= self._face_hi[:, :2] + _NEAR), axis=1)
        )
        heights, under = [], []
        for s in (self.supports[k] for k in near):
            p, _ = s.closest_point(np.array([xy[0], xy[1], s.top_center[2]]))
            off = np.linalg.norm(p[:2] - xy)
            if off <= _NEAR:
                heights.append(p[2])
                if off <= _UNDER:
                    under.append(p[2])
        if not heights:
            return None
        if under:
            cap = max(under) + _MAX_RISE
            return max(h for h in heights if h <= cap)
        return max(heights)

    def root(self, xy: np.ndarray) -> np.ndarray | None:
        """The root (3,) standing over ``xy`` at the root height above the support there, or
        None when no support is under it."""
        h = self.height(xy)
        return None if h is None else np.array([xy[0], xy[1], h + self.root_height])

    def root_or(self, xy: np.ndarray, z: float) -> np.ndarray:
        """:meth:`root` over ``xy``, else the root at height ``z`` (m, world) there."""
        root = self.root(xy)
        return np.array([xy[0], xy[1], z], float) if root is None else root

    def valid(self, xy: np.ndarray, yaw: float, hips: bool = True) -> bool:
        """True when the root over ``xy`` (m, world) heading ``yaw`` (rad) meets the
        reachability condition (the module's (i) and (ii); ``hips`` False: (i) alone, for a
        stance whose footholds are known)."""
        key = (float(xy[0]), float(xy[1]), float(yaw), hips)
        if key not in self._valid:
            self._valid[key] = self._valid_root(np.array(key[:2]), key[2], hips)
        return self._valid[key]

    def _valid_root(self, xy: np.ndarray, yaw: float, hips: bool = True) -> bool:
        root = self.root(xy)
        if root is None:
            return False
        R = yaw_rotation(yaw)
        reach = self.reach
        centre = root + [0.0, 0.0, reach.trunk_offset]
        self._trunk.setTransform(coal.Transform3s(R, centre))
        half = np.abs(R) @ (np.array(reach.trunk_size) / 2) + 1e-6
        req = coal.CollisionRequest()
        touching = np.all((self._env_lo <= centre + half) & (self._env_hi >= centre - half), axis=1)
        for k in np.flatnonzero(touching).tolist():
            res = coal.CollisionResult()
            if coal.collide(self._trunk, self._env[k], req, res):
                return False
        if not hips:
            return True
        for offset in self._hips:
            hip = root + R @ offset
            r = reach.leg_reach
            near = np.all((self._face_lo - r <= hip) & (hip <= self._face_hi + r), axis=1)
            if not any(self.supports[k].distance(hip) <= r for k in np.flatnonzero(near).tolist()):
                return False
        return True


def _edge_ok(validity: RootValidity, a: np.ndarray, b: np.ndarray, resolution: float = 0.05) -> bool:
    """Every root on the segment ``a``-``b`` (xy, every ``resolution`` m) is valid, and the
    support height never jumps by more than ``_MAX_CLIMB`` from one to the next (the root
    path climbs steps, not a wall or a platform's side)."""
    d = b - a
    yaw = float(np.arctan2(d[1], d[0]))
    n = max(int(np.ceil(np.linalg.norm(d) / resolution)), 1)
    previous = None
    for t in np.linspace(0.0, 1.0, n + 1):
        p = a + t * d
        if not validity.valid(p, yaw):
            return False
        h = validity.height(p)
        if previous is not None and abs(h - previous) > _MAX_CLIMB:
            return False
        previous = h
    return True


#: A surface supports a root position within this horizontal distance (m) ...
_NEAR = 0.25
#: ... a face within this of it is right under it (m) ...
_UNDER = 1e-3
#: ... and a neighbour higher than the face under it by more than this is not its support
#: (m: a step is lower, a wall's top higher)
_MAX_RISE = 0.35
#: The support under a root path rises or falls by at most this between samples 5 cm apart
#: (m: a step of stairs, not the 0.3 m side of a bridge above them)
_MAX_CLIMB = 0.22
#: The RRT logs a progress line this often (s) when given a log.
_LOG_EVERY = 5.0


def plan_root_path(
    scenario: Scenario,
    options: PlannerOptions,
    rng: np.random.Generator,
    validity: RootValidity,
    log: Callable[[str], None] | None = None,
) -> RootPath | None:
    """A root path from start to goal: the seeded RRT of :func:`rrt_path`, else (when its
    samples run out) the grid search of :func:`grid_path`; shortcut either way. None when
    neither finds one (the grid search has then visited every root its cells reach).

    ``validity``: the scenario's reachability condition for the robot. ``log``, when
    given, receives a line every ``_LOG_EVERY`` s of search.
    """
    path = rrt_path(scenario, options, rng, validity, log)
    if path is None:
        if log is not None:
            log(f"  root path: no RRT path in {options.rrt_iterations} samples; a grid search at {GRID_CELL:g} m")
        path = grid_path(scenario, validity, log=log)
    if path is None:
        return None
    for _ in range(options.shortcut_tries):
        if len(path) <= 2:
            break
        i, j = sorted(rng.choice(len(path), size=2, replace=False))
        if j - i >= 2 and _edge_ok(validity, path[i], path[j]):
            path = path[: i + 1] + path[j:]
    pts = np.array([validity.root(p) for p in path])
    seg = np.diff(pts[:, :2], axis=0)
    yaw = np.append(np.arctan2(seg[:, 1], seg[:, 0]), np.arctan2(seg[-1, 1], seg[-1, 0]))
    return RootPath(pts, yaw)


def _ends(scenario: Scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Start and goal xy, and the lower and upper corners of the scenario's footprint (m)."""
    start = np.array(scenario.start.position[:2], float)
    goal = np.array(scenario.goal.position[:2], float)
    lo = np.min([s.footprint_xy()[0] for s in scenario.surfaces], axis=0)
    hi = np.max([s.footprint_xy()[1] for s in scenario.surfaces], axis=0)
    return start, goal, lo, hi


def rrt_path(
    scenario: Scenario,
    options: PlannerOptions,
    rng: np.random.Generator,
    validity: RootValidity,
    log: Callable[[str], None] | None = None,
) -> list[np.ndarray] | None:
    """RRT from start to goal xy (goal bias 0.2, ``options.rrt_iterations`` samples, steps of
    ``options.rrt_step`` m): the xy waypoints (m, world), or None when not found."""
    start, goal, lo, hi = _ends(scenario)
    nodes, parent = [start], [-1]
    found = None
    t0 = last = time.monotonic()
    for it in range(options.rrt_iterations):
        if log is not None and time.monotonic() - last >= _LOG_EVERY:
            last = time.monotonic()
            log(f"  root path: {len(nodes)} nodes after {it} of {options.rrt_iterations} samples, {last - t0:.0f} s")
        sample = goal if rng.random() < 0.2 else rng.uniform(lo, hi)
        i = int(np.argmin([np.linalg.norm(n - sample) for n in nodes]))
        d = sample - nodes[i]
        dist = np.linalg.norm(d)
        if dist < 1e-9:
            continue
        new = nodes[i] + d * min(1.0, options.rrt_step / dist)
        if not _edge_ok(validity, nodes[i], new):
            continue
        nodes.append(new)
        parent.append(i)
        if np.linalg.norm(new - goal) <= options.rrt_step and _edge_ok(validity, new, goal):
            nodes.append(goal)
            parent.append(len(nodes) - 2)
            found = len(nodes) - 1
            break
    if found is None:
        return None
    path = []
    k = found
    while k != -1:
        path.append(nodes[k])
        k = parent[k]
    return path[::-1]


#: The grid search's cell, m: roots on a lattice this far apart, joined to their 8 neighbours.
GRID_CELL = 0.10
#: The 8 moves between neighbouring cells (cells along x, along y).
_MOVES = ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))


def grid_path(
    scenario: Scenario,
    validity: RootValidity,
    cell: float = GRID_CELL,
    log: Callable[[str], None] | None = None,
) -> list[np.ndarray] | None:
    """A* over a lattice of roots ``cell`` m apart from the start, within the scenario's
    footprint: each move between neighbours is an :func:`_edge_ok` segment (valid roots
    heading along it, no climb steeper than ``_MAX_CLIMB``), and the goal is joined from a
    cell within ``1.5 cell`` of it by one more such segment. The xy waypoints (m, world),
    or None when no lattice path exists: then every cell the start reaches was visited.

    Deterministic: ties in the A* order are broken by insertion order, never by round-off
    (costs are counted in moves: straight 2, diagonal 3, about ``cell`` and ``1.5 cell``).
    """
    if not (isinstance(cell, (int, float)) and np.isfinite(cell) and cell > 0):
        raise ValueError(f"cell must be a positive length in m, got {cell!r}")
    start, goal, lo, hi = _ends(scenario)
    span = np.floor((hi - lo) / cell).astype(int) + 1
    origin = np.floor((lo - start) / cell).astype(int)  # the lattice holds the start exactly

    def xy(c: tuple[int, int]) -> np.ndarray:
        return start + cell * np.array(c, float)

    def inside(c: tuple[int, int]) -> bool:
        return all(origin[k] <= c[k] <= origin[k] + span[k] + 1 for k in (0, 1))

    def h(c: tuple[int, int]) -> int:  # admissible in the move counts: 2 per cell straight, 3 diagonal
        dx, dy = sorted(np.abs(np.round((goal - xy(c)) / cell)).astype(int).tolist())
        return max(3 * dx + 2 * (dy - dx) - 3, 0)

    root = (0, 0)
    cost = {root: 0}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {root: None}
    heap = [(h(root), 0, root)]
    closed = set()
    order = 0
    t0 = last = time.monotonic()
    reach_goal = 1.5 * cell + 1e-9
    while heap:
        _, _, c = heapq.heappop(heap)
        if c in closed:
            continue
        closed.add(c)
        p = xy(c)
        if log is not None and time.monotonic() - last >= _LOG_EVERY:
            last = time.monotonic()
            log(f"  root path: grid search, {len(closed)} cells visited, {last - t0:.0f} s")
        if np.linalg.norm(goal - p) <= reach_goal and _edge_ok(validity, p, goal):
            path = [goal]
            k: tuple[int, int] | None = c
            while k is not None:
                path.append(xy(k))
                k = parent[k]
            return path[::-1]
        for dx, dy in _MOVES:
            n = (c[0] + dx, c[1] + dy)
            g = cost[c] + (3 if dx and dy else 2)
            if n in closed or not inside(n) or g >= cost.get(n, g + 1):
                continue
            if not _edge_ok(validity, p, xy(n)):
                continue
            cost[n], parent[n] = g, c
            order += 1
            heapq.heappush(heap, (g + h(n), order, n))
    return None
