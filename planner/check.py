"""``planner check``: re-validate a plan independently of the planner that made it.

For every state: joint limits, contact frames (forward kinematics against the stored
contacts: the IK residual), contact points on their surfaces within 1 mm and normals
within 1 degree of the surface normal, no collision (each effector excused only against
its own surface), the stored CoM, and static equilibrium re-tested with ``lp`` at the
plan's e_max (states flagged non-robust: at e_max = 0). Between consecutive states at
most the ``moving`` limb changes its contact (acyclic sequence).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import equilibrium as eq
from robots import CollisionChecker, Humanoid
from scenarios import from_dict

from .plan import Plan
from .stability import Stability

POSITION_TOLERANCE = 1e-3  # m
ANGLE_TOLERANCE_DEG = 1.0
IK_TOLERANCE = 1e-4  # m, stored contact frame vs forward kinematics


@dataclass(frozen=True)
class CheckReport:
    """Problems found (empty: the plan is valid) and how many states were checked."""

    problems: tuple[str, ...]
    states: int

    @property
    def ok(self) -> bool:
        return not self.problems


def check_plan(plan: Plan, robot: Humanoid) -> CheckReport:
    """Validate every state of ``plan`` for ``robot``."""
    scenario = from_dict(plan.scenario, source="plan scenario")
    cc = CollisionChecker(robot, scenario.obstacles())
    model = robot.model
    e_max = float(plan.settings["e_max"])
    m = int(plan.settings["generators"])
    problems = []
    prev = None
    for i, s in enumerate(plan.states):
        tag = f"state {i} ({s.kind}{' ' + s.moving if s.moving else ''})"
        q = s.q
        if np.any(q[7:] < model.lowerPositionLimit[7:] - 1e-9) or np.any(q[7:] > model.upperPositionLimit[7:] + 1e-9):
            problems.append(f"{tag}: joint limits violated")
        if abs(np.linalg.norm(q[3:7]) - 1.0) > 1e-6:
            problems.append(f"{tag}: root quaternion not normalised")
        for limb, c in s.contacts.items():
            M = robot.frame_placement(limb, q)
            if np.linalg.norm(M.translation - c.position) > IK_TOLERANCE:
                problems.append(
                    f"{tag}: {limb} frame is {np.linalg.norm(M.translation - c.position):.2e} m from its contact"
                )
            pts = robot.limbs[limb].contact_points @ np.asarray(M.rotation).T + M.translation
            surface = scenario.surface(c.surface)
            for p in pts:
                local = surface.rotation.T @ (p - surface.top_center)
                half = np.asarray(surface.size[:2]) / 2
                if abs(local[2]) > POSITION_TOLERANCE or np.any(np.abs(local[:2]) > half + POSITION_TOLERANCE):
                    problems.append(f"{tag}: {limb} contact point off {c.surface} by {abs(local[2]):.2e} m (normal)")
                    break
            angle = np.degrees(np.arccos(np.clip(np.asarray(M.rotation)[:, 2] @ surface.normal, -1.0, 1.0)))
            if angle > ANGLE_TOLERANCE_DEG:
                problems.append(f"{tag}: {limb} normal {angle:.2f} deg from {c.surface}'s")
        hits = cc.colliding_pairs(q, [(limb, c.surface) for limb, c in s.contacts.items()])
        if hits:
            problems.append(f"{tag}: collisions {hits[:3]}")
        com = robot.com(q)
        if np.linalg.norm(com - s.com) > 1e-6:
            problems.append(
                f"{tag}: stored CoM differs from the configuration's by {np.linalg.norm(com - s.com):.2e} m"
            )
        if not s.contacts:
            problems.append(f"{tag}: no contact")
        else:
            cs = Stability.contact_set(s.contacts)
            test = eq.make_test("lp", cs, mass=robot.mass, generators=m, e_max=e_max if s.robust else 0.0)
            if not test.is_stable(com):
                problems.append(f"{tag}: not in {'robust ' if s.robust else ''}static equilibrium (lp)")
        if prev is not None:
            changed = {
                k
                for k in set(prev.contacts) | set(s.contacts)
                if k not in prev.contacts
                or k not in s.contacts
                or np.linalg.norm(prev.contacts[k].position - s.contacts[k].position) > 1e-9
            }
            if changed - ({s.moving} if s.moving else set()):
                problems.append(f"{tag}: contacts {sorted(changed)} changed, only {s.moving!r} may")
        prev = s
    return CheckReport(tuple(problems), len(plan.states))
