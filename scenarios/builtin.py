"""The built-in scenarios: ``rubble`` (seeded block field) and ``stairs`` (with a handrail).

Rubble design (the paper's own rubble is not public). 5 columns x 2 rows of blocks with
0.50 x 0.50 m top faces (2 cm gaps, 2.6 m to cross; one row under each foot's natural
track, wide enough for both feet), inclined 0 / 15 / 20 degrees (4 green, 3 blue, 3 red),
the order, tilt directions and top heights (4-10 cm) drawn from the seed, every column
keeping at least one block that is not red (so that a robust crossing can exist), flat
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

import numpy as np

from .errors import UnknownScenarioError
from .model import Pose, Scenario, Surface, rotation_rpy_deg

GREEN = (0.2, 0.7, 0.3)
BLUE = (0.2, 0.4, 0.9)
RED = (0.85, 0.2, 0.2)
GREY = (0.6, 0.6, 0.6)
STONE = (0.8, 0.75, 0.65)
ORANGE = (0.9, 0.5, 0.1)
INCLINATION_COLORS = {0: GREEN, 15: BLUE, 20: RED}
RUBBLE_MU = 0.5
ROOT_HEIGHT = 0.9265  # the humanoid's reference root height above its soles, m


def _rpy_deg(R: np.ndarray) -> tuple[float, float, float]:
    yaw = np.arctan2(R[1, 0], R[0, 0])
    pitch = np.arcsin(-np.clip(R[2, 0], -1.0, 1.0))
    roll = np.arctan2(R[2, 1], R[2, 2])
    return tuple(float(v) for v in np.degrees([roll, pitch, yaw]))


def _tilt(angle_deg: float, direction_rad: float) -> np.ndarray:
    """Rotation tilting +z by ``angle`` towards the horizontal direction ``direction``."""
    a = np.deg2rad(angle_deg)
    axis = np.array([-np.sin(direction_rad), np.cos(direction_rad), 0.0])  # z tilts towards direction
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def rubble(seed: int = 0, *, side: float = 0.50, rows: int = 2, cols: int = 5) -> Scenario:
    """The rubble field drawn from ``seed`` (``side`` m blocks in ``rows`` x ``cols``)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    rng = np.random.default_rng(seed)
    gap, thick = 0.02, 0.30
    x0 = 0.35
    n = rows * cols
    base = ([0, 15, 20] * n)[:n]
    while True:  # every column keeps a block that is not 20 degrees (a robust route can exist)
        inclinations = rng.permutation(base)
        if all(min(inclinations[i * rows : (i + 1) * rows]) < 20 for i in range(cols)):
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
                    _rpy_deg(R) if inc else (0.0, 0.0, 0.0),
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
        parameters={"generators": 8, "e_max": 12.0, "root_height": ROOT_HEIGHT},
        description=f"rubble field, seed {seed}: {n} blocks inclined 0/15/20 deg (green/blue/red), mu {RUBBLE_MU}",
    )


def stairs() -> Scenario:
    """Three steps, a landing at 0.60 m and a handrail at y = -1.2 m (stair_bauzil)."""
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
    return Scenario(
        name="stairs",
        surfaces=tuple(surfaces),
        start=Pose((0.0, -0.7, ROOT_HEIGHT), 0.0),
        goal=Pose((1.9, -0.7, 0.60 + ROOT_HEIGHT), 0.0),
        parameters={"generators": 4, "e_max": 10.0, "root_height": ROOT_HEIGHT},
        description="three 0.15 m steps of 0.30 m tread, landing at 0.60 m, handrail inclined 27 deg at y = -1.2 m",
    )


BUILTINS = {"rubble": rubble, "stairs": stairs}


def load(name_or_path: str, seed: int | None = None) -> Scenario:
    """A built-in scenario by name (``seed`` for rubble), or a scenario file by path."""
    from pathlib import Path

    if name_or_path in BUILTINS:
        if name_or_path == "rubble":
            return rubble(0 if seed is None else seed)
        return BUILTINS[name_or_path]()
    path = Path(name_or_path)
    if path.suffix == ".json" or path.exists():
        return Scenario.load(path)
    raise UnknownScenarioError(
        f"unknown scenario {name_or_path!r}: not a built-in ({', '.join(BUILTINS)}) nor an existing file"
    )
