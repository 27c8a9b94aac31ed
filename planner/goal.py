"""When a plan has reached its goal: one definition for the planner and for ``planner check``.

The scenario's goal is a root pose ``(x, y, z)``, ``z`` being the root height above the
support there (the scenario's ``root_height`` above the surface). Every foot of the
robot must be in contact within ``tolerance`` (m) of the goal's xy (or of its own place
at the goal pose, for a robot whose feet stand far from its root), and at the height the
goal implies: ``goal z - root_height`` to within ``HEIGHT_TOLERANCE`` (a goal floating
10 m above the floor is never reached).
"""

from __future__ import annotations

import numpy as np

#: Feet must be within this (m) of the height the goal implies.
HEIGHT_TOLERANCE = 0.25


def goal_miss(contacts: dict, scenario, tolerance: float, robot) -> str | None:
    """None when every foot of ``robot`` is at the goal, else why not (one line). A foot is
    measured from the goal's xy, or, for a robot whose description says ``feet_at_offsets``,
    from its own place at the goal pose (its offset from the root at the reference
    posture, turned to the goal's heading)."""
    goal = np.asarray(scenario.goal.position, float)
    floor = goal[2] - scenario.root_height
    per_foot = robot.description.feet_at_offsets
    yaw = np.deg2rad(scenario.goal.yaw_deg)
    turn = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    for foot in robot.feet:
        if foot not in contacts:
            return f"{foot} is not in contact"
        p = np.asarray(contacts[foot].position, float)
        place = goal[:2] + turn @ robot.nominal_offsets[foot][:2] if per_foot else goal[:2]
        off = float(np.linalg.norm(p[:2] - place))
        if off > tolerance:
            where = "its place at the goal" if per_foot else "the goal's xy"
            return f"{foot} is {off:.2f} m from {where} (tolerance {tolerance:g} m)"
        if abs(p[2] - floor) > HEIGHT_TOLERANCE:
            return f"{foot} is at z = {p[2]:.2f} m, the goal implies {floor:.2f} m (tolerance {HEIGHT_TOLERANCE:g} m)"
    return None
