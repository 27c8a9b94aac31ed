"""When a plan has reached its goal: one definition for the planner and for ``planner check``.

The scenario's goal is a root pose ``(x, y, z)``, ``z`` being the root height above the
support there (the scenario's ``root_height`` above the surface). Every foot of the
robot must be in contact within ``tolerance`` (m) of the goal's xy, and at the height the
goal implies: ``goal z - root_height`` to within ``HEIGHT_TOLERANCE`` (a goal floating
10 m above the floor is never reached).
"""

from __future__ import annotations

import numpy as np

#: Feet must be within this (m) of the height the goal implies.
HEIGHT_TOLERANCE = 0.25


def goal_miss(contacts: dict, scenario, tolerance: float, feet: tuple[str, ...]) -> str | None:
    """None when every foot (``feet``: the robot's) is at the goal, else why not (one line)."""
    goal = np.asarray(scenario.goal.position, float)
    floor = goal[2] - scenario.root_height
    for foot in feet:
        if foot not in contacts:
            return f"{foot} is not in contact"
        p = np.asarray(contacts[foot].position, float)
        off = float(np.linalg.norm(p[:2] - goal[:2]))
        if off > tolerance:
            return f"{foot} is {off:.2f} m from the goal's xy (tolerance {tolerance:g} m)"
        if abs(p[2] - floor) > HEIGHT_TOLERANCE:
            return f"{foot} is at z = {p[2]:.2f} m, the goal implies {floor:.2f} m (tolerance {HEIGHT_TOLERANCE:g} m)"
    return None
