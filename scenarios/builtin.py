"""The built-in scenarios: ``rubble`` (seeded block field) and ``stairs`` (with a handrail).

Rubble design (the paper's own rubble is not public). 5 columns x 2 rows of blocks with
0.50 x 0.50 m top faces (2 cm gaps, 2.6 m to cross; one row under each foot's natural
track, wide enough for both feet), inclined 0 / 15 / 20 degrees (4 green, 3 blue, 3 red),
the order, tilt directions and top heights (4-10 cm) drawn from the seed, redrawn until a
robust crossing exists (:func:`robust_route_exists`: every column keeps a block that is not
red, and no two neighbouring columns are without a green one), flat
ground before and after. (A 3 x 5 field of 0.40 m blocks was tried first: there the
robust planner often found no crossing within a 0.45 m step, because avoiding a red
block meant a diagonal step of 0.59 m.) Friction ``mu = 0.5`` on every surface and the suggested
equilibrium settings ``generators = 8``, ``e_max = 12 N`` make the Test 3 effect possible:
a foot alone on a block, CoM above the sole centre, has a robustness (the largest e_max it
withstands, ``lp`` with 8 generators) of 15.1-16.7 N on 15-degree blocks (robust at 12 N)
and 7.4-9.5 N on 20-degree blocks (in equilibrium, but not robust), whatever the tilt
direction. ``tests/test_scenarios.py`` checks these ranges on the built geometry.

Stairs: the public ``stair_bauzil`` scene, already HRP-2's size: three steps of 0.15 m
rise and 0.30 m tread, 1.77 m wide, a landing at 0.60 m, and a 5 cm square handrail
inclined 27 degrees from (0.40, -1.2, 0.815) to (2.02, -1.2, 1.641) m, on two posts.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .model import Pose, Scenario, Surface, rotation_rpy_deg, rpy_deg_of

GREEN = (0.2, 0.7, 0.3)
BLUE = (0.2, 0.4, 0.9)
RED = (0.85, 0.2, 0.2)
GREY = (0.6, 0.6, 0.6)
STONE = (0.8, 0.75, 0.65)
ORANGE = (0.9, 0.5, 0.1)
INCLINATION_COLORS = {0: GREEN, 15: BLUE, 20: RED}
RUBBLE_MU = 0.5
#: The rubble's hazard (its ``hazard_deg`` parameter): feet on blocks steeper than this, the
#: red 20-degree ones, are counted as on a hazard (Test 3's measure).
RUBBLE_HAZARD_DEG = 17.5
#: Height (m) of the built-ins' start and goal poses above their ground (their
#: ``root_height``). It is the default robot's root height, so that the poses are its own;
#: the planner stands any other robot at that robot's root height above the same ground.
ROOT_HEIGHT = 0.9265


def _tilt(angle_deg: float, direction_rad: float) -> np.ndarray:
    """Rotation tilting +z by ``angle`` towards the horizontal direction ``direction``."""
    axis = np.array([-np.sin(direction_rad), np.cos(direction_rad), 0.0])  # z tilts towards direction
    return Rotation.from_rotvec(np.deg2rad(angle_deg) * axis).as_matrix()


def robust_route_exists(inclinations) -> bool:
    """Whether a rubble field of (columns, rows) inclinations, degrees, admits a robust crossing.

    At the rubble's settings (8 generators, e_max 12 N, mu 0.5) one sole on a 15-degree
    block is robust (15.1-16.7 N) but two soles both on 15-degree blocks are not (below
    12 N, whatever the pair), and a 20-degree block never is; a 15-degree block beside a
    flat one is about e_max (11.8-14.3 N, soles at the blocks' centres). A column is crossed with a
    foot on one of its blocks while the other stays on the previous column (or the ground),
    so two neighbouring columns without a flat block force a double support on two
    15-degree blocks. A route exists when every column has a block that is not 20 degrees
    and no two neighbouring columns lack a flat one.
    """
    inc = np.asarray(inclinations)
    usable = (inc < 17.5).any(axis=1)
    flat = (inc < 7.5).any(axis=1)
    return bool(usable.all() and not np.any(~flat[:-1] & ~flat[1:]))


def rubble(seed: int = 0, *, side: float = 0.50, rows: int = 2, cols: int = 5) -> Scenario:
    """The rubble field drawn from ``seed`` (``side`` m blocks in ``rows`` x ``cols``)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    rng = np.random.default_rng(seed)
    gap, thick = 0.02, 0.30
    x0 = 0.35
    n = rows * cols
    base = ([0, 15, 20] * n)[:n]
    while True:  # a robust route exists (see ``robust_route_exists``)
        inclinations = rng.permutation(base)
        if robust_route_exists(inclinations.reshape(cols, rows)):
            break
    surfaces = [
        Surface("ground_start", "ground", (-0.45, 0.0, -0.05), (1.6, 1.6, 0.1), (0.0, 0.0, 0.0), RUBBLE_MU, GREY),
    ]
    k = 0
    for i in range(cols):
        for j in range(rows):
            inc = int(inclinations[k])
            k += 1
            R = _tilt(inc, rng.uniform(-np.pi, np.pi)) if inc else np.eye(3)
            top = np.array(
                [x0 + side / 2 + i * (side + gap), (j - (rows - 1) / 2) * (side + gap), rng.uniform(0.04, 0.10)]
            )
            centre = top - R @ np.array([0.0, 0.0, thick / 2])
            surfaces.append(
                Surface(
                    f"block_{i}_{j}",
                    "block",
                    tuple(float(v) for v in centre),
                    (side, side, thick),
                    rpy_deg_of(R) if inc else (0.0, 0.0, 0.0),
                    RUBBLE_MU,
                    INCLINATION_COLORS[inc],
                )
            )
    x_end = x0 + cols * (side + gap)
    surfaces.append(
        Surface("ground_goal", "ground", (x_end + 0.8, 0.0, -0.05), (1.6, 1.6, 0.1), (0.0, 0.0, 0.0), RUBBLE_MU, GREY)
    )
    return Scenario(
        name="rubble",
        surfaces=tuple(surfaces),
        start=Pose((-0.4, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((x_end + 0.55, 0.0, ROOT_HEIGHT), 0.0),
        parameters={"generators": 8, "e_max": 12.0, "root_height": ROOT_HEIGHT, "hazard_deg": RUBBLE_HAZARD_DEG},
        description=f"rubble field, seed {seed}: {n} blocks inclined 0/15/20 deg (green/blue/red), mu {RUBBLE_MU}",
    )


def stairs(*, rail_side: str = "right", down: bool = False) -> Scenario:
    """Three steps, a landing at 0.60 m and a handrail (stair_bauzil), climbed or descended.

    ``rail_side``: the handrail on the climber's "right" (y = -1.2 m, the original) or
    "left" (the scene mirrored about y = 0). ``down``: start on the landing, goal on the
    ground (the rail is then on the other hand's side).
    """
    if rail_side not in ("right", "left"):
        raise ValueError(f"rail_side must be 'right' or 'left', got {rail_side!r}")
    mu = 0.5
    width, y_min = 1.77, -1.15
    yc = y_min + width / 2
    surfaces = [Surface("ground", "ground", (-0.5, yc, -0.05), (2.1, width + 0.6, 0.1), (0.0, 0.0, 0.0), mu, GREY)]
    x = 0.55
    for i in range(1, 4):
        h = 0.15 * i
        surfaces.append(
            Surface(f"step_{i}", "step", (x + 0.15, yc, h / 2), (0.30, width, h), (0.0, 0.0, 0.0), mu, STONE)
        )
        x += 0.30
    surfaces.append(Surface("landing", "landing", (x + 0.6, yc, 0.30), (1.2, width, 0.60), (0.0, 0.0, 0.0), mu, STONE))
    a, b = np.array([0.40, -1.2, 0.815]), np.array([2.02, -1.2, 1.641])
    d = b - a
    length = float(np.linalg.norm(d))
    pitch = -np.degrees(np.arctan2(d[2], d[0]))  # Ry(pitch) with pitch < 0 raises local x
    # the rail's top-face centre line runs from a to b
    rail_centre = (a + b) / 2 - rotation_rpy_deg((0.0, pitch, 0.0))[:, 2] * 0.025
    surfaces.append(
        Surface(
            "handrail",
            "handrail",
            tuple(float(v) for v in rail_centre),
            (length, 0.05, 0.05),
            (0.0, float(pitch), 0.0),
            mu,
            ORANGE,
        )
    )
    for name, p, floor in (("post_low", a, 0.0), ("post_high", b, 0.60)):
        h = p[2] - 0.05 - floor
        surfaces.append(
            Surface(name, "post", (float(p[0]), -1.2, floor + h / 2), (0.04, 0.04, h), (0, 0, 0), mu, ORANGE)
        )
    low, high = Pose((0.0, -0.7, ROOT_HEIGHT), 0.0), Pose((1.9, -0.7, 0.60 + ROOT_HEIGHT), 0.0)
    start, goal = (Pose(high.position, 180.0), Pose(low.position, 180.0)) if down else (low, high)
    name = "stairs" + ("_down" if down else "") + ("_left" if rail_side == "left" else "")
    scenario = Scenario(
        name=name,
        surfaces=tuple(surfaces),
        start=start,
        goal=goal,
        parameters={"generators": 4, "e_max": STAIRS_E_MAX, "root_height": ROOT_HEIGHT, "hand_policy": "reachable"},
        description=(
            f"three 0.15 m steps of 0.30 m tread, landing at 0.60 m, handrail inclined 27 deg on the "
            f"{'left' if (rail_side == 'left') != down else 'right'} of the robot, {'down' if down else 'up'}"
        ),
    )
    return mirrored(scenario) if rail_side == "left" else scenario


def mirrored(scenario: Scenario) -> Scenario:
    """The scenario mirrored about the plane y = 0 (boxes with roll = yaw = 0 only)."""
    surfaces = []
    for s in scenario.surfaces:
        if abs(s.rpy_deg[0]) > 1e-12 or abs(s.rpy_deg[2]) > 1e-12:
            raise ValueError(f"mirrored: surface {s.label} has a roll or yaw; only pitched boxes mirror simply")
        c = s.center
        surfaces.append(Surface(s.label, s.kind, (c[0], -c[1], c[2]), s.size, s.rpy_deg, s.mu, s.color))

    def flip(p: Pose) -> Pose:
        return Pose((p.position[0], -p.position[1], p.position[2]), -p.yaw_deg)

    return Scenario(
        scenario.name,
        tuple(surfaces),
        flip(scenario.start),
        flip(scenario.goal),
        dict(scenario.parameters),
        scenario.description,
    )


#: The stairs' e_max (N, 4 generators). Under the paper's per-point error model every
#: contact point must carry e_max kappa, so a hand lowers the robustness of a stance: at
#: their best CoM both soles reach 17.4 N, one sole about 31 N, one sole and the hand on
#: the rail 9-10 N, both soles and the hand 8.4 N. At 10 N (the first choice) no stance
#: with the hand passes and the robust planner climbs without the rail; at 8 N hands are
#: still never kept (the planner's postures are not the best CoMs); at 5 N the robust
#: planner climbs with the rail in most single supports, as in the paper's Fig. 7d.
STAIRS_E_MAX = 5.0
SLOPE_DEG, SLOPE_MU, SLOPE_RUN = 12.0, 0.15, 0.60


def _incline(
    label: str, angle_deg: float, run: float, width: float, incline_mu: float, mu: float, color
) -> tuple[list[Surface], float]:
    """Flat ground (top z = 0, up to x = ``INCLINE_X0``), an inclined box rising at
    ``angle_deg`` over ``run`` (m, horizontally) with friction ``incline_mu``, and a platform
    at its top; the surfaces and the rise (m)."""
    x0, thick = INCLINE_X0, 0.10
    rise = run * np.tan(np.deg2rad(angle_deg))
    R = rotation_rpy_deg((0.0, -angle_deg, 0.0))
    centre = np.array([x0 + run / 2, 0.0, rise / 2]) - R[:, 2] * thick / 2
    surfaces = [
        Surface("ground", "ground", (x0 - 0.8, 0.0, -0.05), (1.6, 1.6, 0.1), (0.0, 0.0, 0.0), mu, GREY),
        Surface(
            label,
            "slope",
            tuple(float(v) for v in centre),
            (float(run / np.cos(np.deg2rad(angle_deg))), width, thick),
            (0.0, -float(angle_deg), 0.0),
            incline_mu,
            color,
        ),
        Surface(
            "platform", "ground", (x0 + run + 0.8, 0.0, rise / 2 - 0.05), (1.6, 1.6, rise + 0.1), (0, 0, 0), mu, STONE
        ),
    ]
    return surfaces, float(rise)


#: Where the inclines of ``slope`` and ``ramp`` begin (m); the start is 0.6 m before.
INCLINE_X0 = 0.30


def slope() -> Scenario:
    """A slippery slope that feet alone cannot climb, with grab rails on both sides.

    Flat ground, then a 12-degree slope with friction 0.15 (tan 12 deg = 0.21 > 0.15:
    every force of a sole on it lies in a cone 8.5 degrees around a normal tilted 12
    degrees, so no force on it can be vertical, and no stance with only feet on the
    slope balances gravity, whatever the CoM), rising 0.128 m over 0.6 m, then a
    platform. The slope is longer than a step (0.6 m against ``max_foot_distance``
    0.45 m): a crossing needs a stance whose feet are all on it (both feet, or one while
    the other swings), and only hands can hold it. Two grab rails (5 cm square, friction
    0.5) run beside it at y = +-0.42 m, their top faces horizontal at z = 0.95 m (not
    parallel to the slope: a hand pressing on one pushes the robot up the slope).
    """
    mu, run, x0 = 0.5, SLOPE_RUN, INCLINE_X0
    surfaces, rise = _incline("slope", SLOPE_DEG, run, 0.80, SLOPE_MU, mu, (0.55, 0.75, 0.9))
    rail_z, rail_x0, rail_x1 = 0.95, x0 - 0.40, x0 + run + 0.50
    for side, y in (("left", 0.42), ("right", -0.42)):
        surfaces.append(
            Surface(
                f"rail_{side}",
                "handrail",
                ((rail_x0 + rail_x1) / 2, y, rail_z - 0.025),
                (rail_x1 - rail_x0, 0.05, 0.05),
                (0.0, 0.0, 0.0),
                mu,
                ORANGE,
            )
        )
        for end, x, floor in (("start", rail_x0, 0.0), ("end", rail_x1, rise)):
            h = rail_z - 0.05 - floor
            surfaces.append(
                Surface(f"post_{side}_{end}", "post", (x, y, floor + h / 2), (0.04, 0.04, h), (0, 0, 0), mu, ORANGE)
            )
    return Scenario(
        name="slope",
        surfaces=tuple(surfaces),
        start=Pose((-0.3, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((x0 + run + 0.55, 0.0, rise + ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": SLOPE_E_MAX, "root_height": ROOT_HEIGHT},
        description=(
            f"a {SLOPE_DEG:g}-degree slope with friction {SLOPE_MU:g} between two platforms, grab rails on both "
            "sides: feet alone cannot cross it"
        ),
    )


SLOPE_E_MAX = 3.0


def ramp(angle_deg: float = 10.0, *, mu: float = 0.5) -> Scenario:
    """A ``angle_deg`` ramp (2 m run, friction ``mu``) between flat ground and a platform."""
    if not 0 < angle_deg < 30:
        raise ValueError(f"angle_deg must be in (0, 30) degrees, got {angle_deg!r}")
    run, x0 = 2.0, INCLINE_X0
    surfaces, rise = _incline("ramp", angle_deg, run, 1.2, mu, mu, BLUE)
    return Scenario(
        name="ramp",
        surfaces=tuple(surfaces),
        start=Pose((-0.3, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((x0 + run + 0.55, 0.0, rise + ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": RAMP_E_MAX, "root_height": ROOT_HEIGHT},
        description=f"a {angle_deg:g}-degree ramp, 2 m long, friction {mu:g}, between flat ground and a platform",
    )


#: On the 10-degree ramp (4 generators) a robust crossing exists at 8 N and none at 14 N
#: (``tests/test_hands_turns.py``).
RAMP_E_MAX = 8.0


def stones(seed: int = 0) -> Scenario:
    """Stepping stones over a gap: two staggered rows of 0.30 x 0.26 m flat stones, their
    heights (0-6 cm) and offsets (+-3 cm) drawn from ``seed``, flat ground at both ends."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    rng = np.random.default_rng(seed)
    mu = 0.6
    surfaces = [Surface("ground_start", "ground", (-0.45, 0.0, -0.05), (1.2, 1.4, 0.1), (0, 0, 0), mu, GREY)]
    x = 0.35
    for i in range(6):
        y = 0.11 if i % 2 == 0 else -0.11
        h = float(rng.uniform(0.0, 0.06))
        dx, dy = rng.uniform(-0.03, 0.03, 2)
        surfaces.append(
            Surface(
                f"stone_{i}",
                "stone",
                (float(x + dx), float(y + dy), h / 2 - 0.15),
                (0.30, 0.26, 0.30 + h),
                (0, 0, 0),
                mu,
                STONE,
            )
        )
        x += 0.27
    x_end = x - 0.27 + 0.15 + 0.06  # the goal ground begins 6 cm past the last stone
    surfaces.append(Surface("ground_goal", "ground", (x_end + 0.6, 0.0, -0.05), (1.2, 1.4, 0.1), (0, 0, 0), mu, GREY))
    return Scenario(
        name="stones",
        surfaces=tuple(surfaces),
        start=Pose((-0.4, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((x_end + 0.45, 0.0, ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": 10.0, "root_height": ROOT_HEIGHT},
        description=f"stepping stones, seed {seed}: six 0.30 x 0.26 m stones in two staggered rows over a gap",
    )


def turn(angle_deg: float = 180.0) -> Scenario:
    """Flat ground; the goal 1 m away at ``angle_deg`` from the start heading (180: behind)."""
    a = np.deg2rad(angle_deg)
    ground = Surface("ground", "ground", (0.0, 0.0, -0.05), (4.0, 4.0, 0.1), (0, 0, 0), 0.6, GREY)
    return Scenario(
        name="turn",
        surfaces=(ground,),
        start=Pose((0.0, 0.0, ROOT_HEIGHT), 0.0),
        goal=Pose((float(np.cos(a)), float(np.sin(a)), ROOT_HEIGHT), float(angle_deg)),
        parameters={"generators": 4, "e_max": 10.0, "root_height": ROOT_HEIGHT},
        description=f"flat ground, the goal 1 m away at {angle_deg:g} degrees from the start heading",
    )


def landing_turn() -> Scenario:
    """The stairs, then a 90-degree turn on the landing to a goal 0.8 m to the left."""
    base = stairs()
    return Scenario(
        name="landing_turn",
        surfaces=base.surfaces,
        start=base.start,
        goal=Pose((2.0, 0.15, 0.60 + ROOT_HEIGHT), 90.0),
        parameters=dict(base.parameters),
        description="the stairs, then a left turn on the landing (goal 0.85 m to the left of the stairs' axis)",
    )


def mesh_scene(name: str) -> Scenario:
    """One of the public hpp-environments scenes (``scenarios.SCENES``), imported from its
    URDF with the start, goal and suggestions of :data:`MESH_SCENES` (the robot at
    ``ROOT_HEIGHT`` above the support under them, as on the built-ins)."""
    from .importer import import_scene

    spec = MESH_SCENES[name]
    urdf = Path(__file__).parent / "data" / "hpp-environments" / "urdf" / "multicontact" / f"{name}.urdf"
    scenario = import_scene(
        urdf,
        start=spec["start"],
        goal=spec["goal"],
        e_max=spec["e_max"],
        root_height=ROOT_HEIGHT,
        name=name,
        reference=f"package://hpp_environments/urdf/multicontact/{name}.urdf",
    )
    params = {**scenario.parameters, **spec.get("parameters", {})}
    return dataclasses.replace(scenario, parameters=params, description=spec["description"])


#: The public scenes of hpp-rbprm (hpp-environments, BSD-2-Clause) as built-ins: start and
#: goal ``x,y[,yaw]`` (m, m, degrees), the suggested e_max (N) and parameters.
MESH_SCENES = {
    "stair_bauzil": {
        "start": "-0.3,-0.75",
        "goal": "2.5,-0.75",
        "e_max": 5.0,
        "parameters": {"hand_policy": "reachable"},
        "description": "the paper's stairs (hpp-environments mesh): four 0.15 m steps to a landing, the 27-degree "
        "handrail on the right",
    },
    "rubbles_stairs_1": {
        "start": "0,0",
        "goal": "8.3,0",
        "e_max": 5.0,
        "description": "hpp-environments mesh: a floor, 5 cm gaps between flat blocks, a floor, eight 0.10 m "
        "steps to a platform at 0.70 m",
    },
    "ground_with_bridge": {
        "start": "-1.5,0",
        "goal": "1.5,0",
        "e_max": 5.0,
        "description": "hpp-environments mesh: two grounds 0.89 m apart, crossed by a 0.45 m strip off the straight "
        "line (y 0.87 to 3.41 m)",
    },
}
