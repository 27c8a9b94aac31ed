"""``planner check``: re-validate a plan independently of the planner that made it.

Everything is recomputed from each state's ``q`` and the plan's scenario; what the
plan stores is only compared with it, never trusted:

- the plan's status: a ``failure`` is reported as a problem (exit code 1);
- per state: joint limits; each contact's frame and points by forward kinematics,
  against the stored ones (``IK_TOLERANCE``); those points on their surface within 1 mm
  and the frame's normal within 1 degree of the surface's; the stored ``mu`` and normal
  against the surface's; no collision (each effector excused only against its own
  surface); each contact patch clear of the other surfaces (a 2 cm slab over it,
  :func:`planner.contacts.patch_obstructions`); the stored CoM; static equilibrium
  re-tested with ``lp`` on the points from forward kinematics, the surfaces' normals and
  friction, at the plan's e_max (states flagged non-robust: at e_max = 0);
- the sequence: the first state is the only "start"; every contact change is a "lift"
  of the moving limb (it leaves its contact, nothing else changes) or a "place" of a
  limb that was not in contact in the previous state (it gains a contact, nothing else
  changes): a step or a regrasp is a lift then a place of the same limb, a free hand's
  grasp a place alone, a hand's release a lift alone;
- a ``success`` ends with both feet at the goal (:mod:`planner.goal`: xy and height);
- the numbers the plan stores (CoM, robustness, CoM-border distance) against those
  recomputed from ``q`` and the scenario (:mod:`planner.measures`): a stored number that
  disagrees is a problem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import equilibrium as eq
from robots import CollisionChecker, Robot

from .contacts import patch_obstructions, patch_offsets
from .goal import goal_miss
from .measures import differences, recompute
from .options import PlannerOptions
from .plan import Contact, Plan
from .stability import Stability, limb_error_scale
from .stance import error_scale_of
from .torque_limits import stance_torques
from .world import World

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


def check_plan(plan: Plan, robot: Robot) -> CheckReport:
    """Validate ``plan`` for ``robot`` (module docstring); the report lists every problem."""
    scenario = plan.scenario
    cc = CollisionChecker(robot, World.of(scenario).obstacles)
    e_max = float(plan.settings["e_max"])
    m = int(plan.settings["generators"])
    scale = limb_error_scale(robot, plan.settings.get("hand_error_factor", 1.0))
    torques = bool(plan.settings.get("torque_limits", False))
    problems = []
    if not plan.success:
        problems.append(f"plan status is {plan.status!r}: {plan.reason}")
    if not plan.states:
        problems.append("plan has no states")
    for i, s in enumerate(plan.states):
        tag = f"state {i} ({s.kind}{' ' + s.moving if s.moving else ''})"
        problems += [f"{tag}: {p}" for p in _state_problems(s, robot, scenario, cc, m, e_max, scale)]
        if torques and s.contacts:
            e = e_max if s.robust else 0.0
            if not stance_torques(robot, s.q, s.contacts, e, m, scale).feasible:
                problems.append(f"{tag}: no contact forces keep its joint torques within their limits (torque_limits)")
        if i == 0:
            if s.kind != "start":
                problems.append(f"{tag}: the first state must be the start")
        else:
            problems += [f"{tag}: {p}" for p in _transition_problems(plan.states[i - 1], s)]
    problems += differences(plan, recompute(plan, robot), robot)  # the stored numbers, never trusted
    if plan.success and plan.states:
        miss = goal_miss(plan.states[-1].contacts, scenario, PlannerOptions().goal_tolerance, robot)
        if miss:
            problems.append(f"plan says success but its last state is not at the goal: {miss}")
    return CheckReport(tuple(problems), len(plan.states))


def _state_problems(s, robot: Robot, scenario, cc, m: int, e_max: float, limb_scale=None) -> list[str]:
    model = robot.model
    q = s.q
    out = []
    if np.any(q[7:] < model.lowerPositionLimit[7:] - 1e-9) or np.any(q[7:] > model.upperPositionLimit[7:] + 1e-9):
        out.append("joint limits violated")
    if abs(np.linalg.norm(q[3:7]) - 1.0) > 1e-6:
        out.append("root quaternion not normalised")
    actual = {}  # limb -> Contact recomputed from q and the surface
    for limb, c in s.contacts.items():
        M = robot.frame_placement(limb, q)
        surface = scenario.surface(c.surface)
        radius = robot.limbs[limb].ball_radius
        # a ball foot has no contact frame: its point is one radius below its centre along
        # the surface's normal, its tangents the stored frame's (a modelling choice)
        R = np.asarray(c.rotation if radius else M.rotation)
        position = np.asarray(M.translation) - radius * np.asarray(surface.normal, float)
        pts = robot.limbs[limb].contact_points @ R.T + position
        if np.linalg.norm(position - c.position) > IK_TOLERANCE:
            out.append(f"{limb} frame is {np.linalg.norm(position - c.position):.2e} m from its stored contact")
        if c.points.shape != pts.shape:
            out.append(f"{limb} stores {len(c.points)} contact points, its limb has {len(pts)}")
            continue
        off = float(np.max(np.linalg.norm(pts - c.points, axis=1)))
        if off > IK_TOLERANCE:
            out.append(f"{limb} stored contact points are {off:.2e} m from forward kinematics")
        normal, beyond = patch_offsets(surface, pts)
        if normal > POSITION_TOLERANCE or beyond > POSITION_TOLERANCE:
            out.append(
                f"{limb} contact points off {c.surface}: {normal:.2e} m along its normal, "
                f"{beyond:.2e} m beyond its edges"
            )
        blocked = patch_obstructions(scenario, c)
        if blocked:
            out.append(f"{limb} contact patch on {c.surface} intersects {', '.join(blocked)}")
        angle = 0.0 if radius else np.degrees(np.arccos(np.clip(R[:, 2] @ surface.normal, -1.0, 1.0)))
        if angle > ANGLE_TOLERANCE_DEG:
            out.append(f"{limb} normal {angle:.2f} deg from {c.surface}'s")
        if abs(c.mu - surface.mu) > 1e-9:
            out.append(f"{limb} stored mu {c.mu:g} is not {c.surface}'s {surface.mu:g}")
        stored = np.degrees(np.arccos(np.clip(c.normal @ surface.normal, -1.0, 1.0)))
        if stored > ANGLE_TOLERANCE_DEG:
            out.append(f"{limb} stored normal {stored:.2f} deg from {c.surface}'s")
        # the surface's normal with the frame's x axis as first tangent, the surface's friction
        n = np.asarray(surface.normal, float)
        t1 = R[:, 0] - (R[:, 0] @ n) * n
        rot = np.column_stack([t1 / np.linalg.norm(t1), np.cross(n, t1 / np.linalg.norm(t1)), n])
        actual[limb] = Contact(c.surface, position, rot, float(surface.mu), pts)
    hits = cc.colliding_pairs(q, [(limb, c.surface) for limb, c in s.contacts.items()])
    if hits:
        out.append(f"collisions {hits[:3]}")
    com = robot.com(q)
    if np.linalg.norm(com - s.com) > 1e-6:
        out.append(f"stored CoM differs from the configuration's by {np.linalg.norm(com - s.com):.2e} m")
    if not s.contacts:
        out.append("no contact")
    else:
        cs = Stability.contact_set(actual)
        e = e_max if s.robust else 0.0
        test = eq.make_test(
            "lp", cs, mass=robot.mass, generators=m, e_max=e, error_scale=error_scale_of(actual, limb_scale)
        )
        if not test.is_stable(com):
            out.append(f"not in {'robust ' if s.robust else ''}static equilibrium (lp, recomputed contacts)")
    return out


def _moved(a, b) -> bool:
    return np.linalg.norm(a.position - b.position) > 1e-9 or a.surface != b.surface


def _transition_problems(prev, s) -> list[str]:
    """Lift-then-place: what is wrong with going from ``prev`` to ``s``."""
    limbs = set(prev.contacts) | set(s.contacts)
    changed = {
        k for k in limbs if k not in prev.contacts or k not in s.contacts or _moved(prev.contacts[k], s.contacts[k])
    }
    if s.kind == "start":
        return ["only the first state may be a start"]
    if s.moving is None:
        return [f"a {s.kind} state must name its moving limb"]
    out = []
    if changed - {s.moving}:
        out.append(f"contacts {sorted(changed - {s.moving})} changed, only {s.moving!r} may")
    if s.kind == "lift":
        if s.moving not in prev.contacts:
            out.append(f"{s.moving} is lifted but was not in contact")
        if s.moving in s.contacts:
            out.append(f"{s.moving} is lifted but still in contact")
    elif s.kind == "place":
        if s.moving in prev.contacts:
            out.append(f"{s.moving} is placed but was in contact in the previous state (not lifted)")
        if s.moving not in s.contacts:
            out.append(f"{s.moving} is placed but has no contact")
    return out
