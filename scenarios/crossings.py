"""Built-in crossings that need more than a depth-first walk along the root path.

Each is one kind of scene the issue "a search that finds the crossings that exist" names:

- ``lanes``: stepping stones in two staggered lanes off the straight line, at alternating
  heights, then steps up and a narrow bridge back the other way (after the stepping scene
  of SL1M, Tonneau et al. RA-L 2021: 0.34 x 0.33 m stones in two lanes 0.35 m apart, 5-20
  cm high, 0.10 m steps to 0.60 m, a 0.30 m wide bridge).
- ``corridor``: an L-shaped corridor 1.10 m wide between 1.5 m walls, a 90-degree corner.
- ``wall_walkway``: a 0.9 m walkway rolled 14 degrees towards a wall at friction 0.2:
  no stance of feet alone balances on it; a hand on the wall does (the scenario opens
  vertical faces to hands).
- ``ramp_posts``: a 15-degree ramp at friction 0.2 with posts on both sides whose tops a
  hand reaches: feet alone cannot stand on it.
- ``turned_rubble``: the rubble field turned about z (35 degrees by default), start and
  goal with it.

Frames: world, z up, SI. The robot stands ``ROOT_HEIGHT`` above its ground at start and
goal, as on the other built-ins.
"""

from __future__ import annotations

import numpy as np

from .builtin import BLUE, GREY, ORANGE, ROOT_HEIGHT, STONE, rubble
from .model import PolygonSurface, Pose, Scenario, Surface, rotation_rpy_deg, rpy_deg_of

WALL = (0.75, 0.75, 0.8)


def _ground(label: str, x0: float, x1: float, y0: float, y1: float, top: float = 0.0, mu: float = 0.6) -> Surface:
    """A flat slab whose top face is the rectangle [x0, x1] x [y0, y1] at height ``top``."""
    thick = 0.10 + max(top, 0.0)
    centre = ((x0 + x1) / 2, (y0 + y1) / 2, top - thick / 2)
    return Surface(label, "ground", centre, (x1 - x0, y1 - y0, thick), (0.0, 0.0, 0.0), mu, GREY)


def _seeded(seed) -> np.random.Generator:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    return np.random.default_rng(seed)


#: The stepping scene's faces: (label, kind, x range, y range, height), m. Stones of
#: 0.34 x 0.33 m in two lanes (y -0.15..0.18 and 0.19..0.53), staggered by 0.20-0.22 m
#: along x and 5-20 cm high, a floor, six 0.10 m steps to 0.60 m, a 0.30 m wide bridge
#: back the other way, a platform at its end.
LANES = (
    ("start", "ground", (-3.40, -2.50), (-0.20, 0.60), 0.0),
    ("stone_1", "stone", (-2.45, -2.11), (0.19, 0.53), 0.05),
    ("stone_2", "stone", (-2.25, -1.91), (-0.15, 0.18), 0.10),
    ("stone_3", "stone", (-2.03, -1.69), (0.19, 0.53), 0.15),
    ("stone_4", "stone", (-1.83, -1.49), (-0.15, 0.18), 0.20),
    ("stone_5", "stone", (-1.63, -1.29), (0.19, 0.53), 0.20),
    ("stone_6", "stone", (-1.43, -1.09), (-0.15, 0.18), 0.15),
    ("stone_7", "stone", (-1.23, -0.89), (0.19, 0.53), 0.10),
    ("stone_8", "stone", (-1.02, -0.89), (-0.15, 0.18), 0.025),
    ("stone_9", "stone", (-0.86, -0.35), (-0.15, 0.52), 0.025),
    ("floor", "ground", (-0.30, 0.01), (-0.46, 0.54), 0.0),
    *(
        (f"step_{i}", "step", (0.01 + 0.30 * (i - 1), 0.31 + 0.30 * (i - 1)), (-0.46, 0.54), 0.10 * i)
        for i in range(1, 7)
    ),
    ("corner", "landing", (1.51, 1.81), (-0.76, -0.46), 0.60),
    ("bridge", "ground", (-1.49, 1.51), (-0.76, -0.46), 0.60),
    ("platform", "landing", (-2.49, -1.49), (-1.06, -0.35), 0.60),
)


def lanes() -> Scenario:
    """Stepping stones in two lanes off the straight line, steps up and a bridge back (after
    the stepping scene of SL1M: :data:`LANES`); the goal on the platform at the bridge's
    end, facing back along it."""
    mu = 0.6
    polygons = []
    for label, kind, (x0, x1), (y0, y1), z in LANES:
        corners = ((x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z))
        color = {"stone": STONE, "step": STONE, "ground": GREY}.get(kind, BLUE)
        polygons.append(PolygonSurface(label, kind, corners, mu, color, thickness=max(z, 0.10)))
    return Scenario(
        name="lanes",
        surfaces=tuple(polygons),
        start=Pose((-2.95, 0.20, ROOT_HEIGHT), 0.0),
        goal=Pose((-2.0, -0.70, 0.60 + ROOT_HEIGHT), 180.0),
        parameters={"generators": 4, "e_max": 5.0, "root_height": ROOT_HEIGHT},
        description="stepping stones in two lanes 0.35 m apart at 5-20 cm, six 0.10 m steps to 0.60 m, a 0.30 m "
        "bridge back the other way (after SL1M's stepping scene)",
    )


def corridor() -> Scenario:
    """Flat ground between 1.5 m walls: 2.2 m along +x, a 90-degree left corner, 2.0 m
    along +y; the corridor is 1.10 m wide (wall faces at +-0.55 m of its axis)."""
    mu, half, h, t = 0.6, 0.55, 1.5, 0.10
    surfaces = [_ground("ground", -1.0, 3.2, -1.0, 3.6, mu=mu)]
    xc = 2.2  # the corner's axis point: leg 1 along y = 0, leg 2 along x = xc

    def wall(label, x0, x1, y0, y1):
        c = ((x0 + x1) / 2, (y0 + y1) / 2, h / 2)
        surfaces.append(Surface(label, "wall", c, (x1 - x0, y1 - y0, h), (0, 0, 0), 0.5, WALL))

    wall("wall_right", -1.0, xc + half + t, -half - t, -half)  # outer wall of leg 1 (right)
    wall("wall_far", xc + half, xc + half + t, -half, 3.6)  # outer wall of leg 2 (right after the turn)
    wall("wall_left", -1.0, xc - half, half, half + t)  # inner wall of leg 1 (left)
    wall("wall_inner", xc - half - t, xc - half, half + t, 3.6)  # inner wall of leg 2
    return Scenario(
        name="corridor",
        surfaces=tuple(surfaces),
        start=Pose((-0.4, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((xc, 2.6, ROOT_HEIGHT), 90.0),
        parameters={"generators": 4, "e_max": 10.0, "root_height": ROOT_HEIGHT},
        description="an L-shaped corridor 1.10 m wide between 1.5 m walls, a 90-degree left corner",
    )


def wall_walkway(roll_deg: float = 14.0, mu: float = 0.2) -> Scenario:
    """A 0.9 m walkway (0.5 m wide, friction ``mu``) rolled ``roll_deg`` towards a wall on
    its right, over a pit between two grounds; the wall (friction 0.8) is open to hands
    (``hand_min_normal_z`` -0.1)."""
    x0, x1, width = 0.30, 1.20, 0.50
    R = rotation_rpy_deg((roll_deg, 0.0, 0.0))  # the face descends towards the wall (-y)
    top = np.array([(x0 + x1) / 2, 0.0, 0.0])
    thick = 0.10
    centre = top - R[:, 2] * thick / 2
    walk = Surface(
        "walkway", "slope", tuple(float(v) for v in centre), (x1 - x0, width, thick), rpy_deg_of(R), mu, BLUE
    )
    wall_y = -width / 2 - 0.30
    surfaces = [
        _ground("ground_start", -1.0, x0 - 0.02, -0.6, 0.8),
        walk,
        _ground("ground_goal", x1 + 0.02, 2.4, -0.6, 0.8),
        # the wall's contact face (its box's top face, local z) looks at the walkway (+y)
        Surface("wall", "wall", (0.75, wall_y - 0.05, 0.55), (2.4, 1.7, 0.10), (-90.0, 0.0, 0.0), 0.8, WALL),
    ]
    return Scenario(
        name="wall_walkway",
        surfaces=tuple(surfaces),
        start=Pose((-0.35, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((1.75, 0.0, ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": 3.0, "root_height": ROOT_HEIGHT, "hand_min_normal_z": -0.1},
        description=f"a 0.9 m walkway rolled {roll_deg:g} degrees towards a wall, friction {mu:g}, over a pit: "
        "a hand on the wall holds the feet",
    )


def ramp_posts(angle_deg: float = 15.0, mu: float = 0.2) -> Scenario:
    """A ``angle_deg`` ramp (1.2 m run, friction ``mu``) between flat grounds, posts every
    0.30 m on both sides (0.45 m off the axis) whose 8 cm tops stand 0.95 m above the
    ramp beside them (friction 0.8)."""
    x0, run, width = 0.30, 1.2, 0.70
    rise = run * np.tan(np.deg2rad(angle_deg))
    R = rotation_rpy_deg((0.0, -angle_deg, 0.0))
    centre = np.array([x0 + run / 2, 0.0, rise / 2]) - R[:, 2] * 0.05
    surfaces = [
        _ground("ground", -1.0, x0, -0.8, 0.8),
        Surface(
            "ramp",
            "slope",
            tuple(float(v) for v in centre),
            (float(run / np.cos(np.deg2rad(angle_deg))), width, 0.10),
            (0.0, -float(angle_deg), 0.0),
            mu,
            BLUE,
        ),
        _ground("platform", x0 + run, x0 + run + 1.6, -0.8, 0.8, top=float(rise)),
    ]
    for i, x in enumerate(np.arange(x0 - 0.15, x0 + run + 0.31, 0.30)):
        floor = float(np.clip((x - x0) * np.tan(np.deg2rad(angle_deg)), 0.0, rise))
        h = floor + 0.95
        for side, y in (("l", 0.45), ("r", -0.45)):
            surfaces.append(
                Surface(f"post_{i}_{side}", "block", (float(x), y, h / 2), (0.08, 0.08, h), (0, 0, 0), 0.8, ORANGE)
            )
    return Scenario(
        name="ramp_posts",
        surfaces=tuple(surfaces),
        start=Pose((-0.35, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((x0 + run + 0.55, 0.0, float(rise) + ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": 3.0, "root_height": ROOT_HEIGHT, "hand_policy": "needed"},
        description=f"a {angle_deg:g}-degree ramp at friction {mu:g}, posts on both sides whose tops a hand reaches",
    )


def turned_rubble(seed: int = 0, yaw_deg: float = 35.0) -> Scenario:
    """The rubble field of ``seed`` turned ``yaw_deg`` about the vertical through its start."""
    base = rubble(seed)
    Rz = rotation_rpy_deg((0.0, 0.0, yaw_deg))
    o = np.array(base.start.position)

    def turn(p):
        return tuple(float(v) for v in o + Rz @ (np.asarray(p, float) - o))

    surfaces = tuple(
        Surface(s.label, s.kind, turn(s.center), s.size, rpy_deg_of(Rz @ s.rotation), s.mu, s.color)
        for s in base.surfaces
    )
    return Scenario(
        name="turned_rubble",
        surfaces=surfaces,
        start=Pose(turn(base.start.position), base.start.yaw_deg + yaw_deg),
        goal=Pose(turn(base.goal.position), base.goal.yaw_deg + yaw_deg),
        parameters=dict(base.parameters),
        description=f"{base.description}, turned {yaw_deg:g} degrees about z",
    )


#: name -> (builder, whether it takes a layout seed)
CROSSINGS = {
    "lanes": (lanes, False),
    "corridor": (corridor, False),
    "wall_walkway": (wall_walkway, False),
    "ramp_posts": (ramp_posts, False),
    "turned_rubble": (turned_rubble, True),
}
