"""Witness postures: a support with a hand held, solved afresh by whole-body IK.

The footstep stage (:mod:`planner.footsteps`) decides where a hand must hold before any
posture exists. Its cheap reach test (a database sample within ``contact_distance`` of the
place, from a root over the section) accepts places that no posture realises: on a walkway
rolled towards a wall, a robust single support with the hand on the wall needs the CoM
0.04-0.16 m beyond the sole towards the wall, and from most grasp postures the lift's IK
stops 1.5-14 cm short. A *witness* is the proof the test lacked: a configuration, solved
from a crouched reference posture (the root over the CoM target, at a few heights), that
holds every contact of the support at its placement (a held hand at its whole placement:
a hand pressed on a wall does not turn while it must hold), puts a lifted foot
``lift_height`` above its contact, keeps the trunk upright at the feet's heading and brings
the CoM's xy into the support's (robust) section. The footstep stage keeps only hand places
with witnesses for the supports that need them; the realisation starts its IK from the
witness where its own start fails (:meth:`Witnesses.seeds`).

Frames: world, z up, SI. Decisions are deterministic: the IK is (proxsuite, polished), the
seeds and CoM targets are fixed functions of the contacts, and every solve is counted
(``solves``), never timed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

import equilibrium as eq
from robots import IKOptions, LimbRole, Robot, Target, solve_ik

from .contacts import contact_of, on_surface, target_at, target_of
from .headings import frame_yaw, mean_yaw, yaw_rotation
from .plan import Contact

__all__ = ["Witnesses", "turned", "whole_placement"]

#: The root's seed heights above the feet's mean height, as fractions of the robot's root
#: height: crouched first (on the rolled walkway every witness found was at 0.64-0.72 of
#: Talos' 0.86 m; upright seeds stopped 1-8 cm short).
HEIGHTS = (0.64,)
#: IK iterations per seed (the planner's moves take 60 from a nearby posture; a witness
#: starts from the reference posture, farther away).
ITERATIONS = 200
#: The CoM target lies this far inside the section from its point nearest the feet (m).
MARGIN = 0.02
#: Whole-body IK solves a plan's witnesses may spend (counted, never timed: the same
#: answers on every machine); once spent, a support not yet solved has no witness.
BUDGET = 6000
#: A witness serves as a seed for contacts within this distance of its own, per limb (m).
NEAR = 0.05


def turned(robot: Robot, limb: str, contact: Contact, angle: float) -> Contact:
    """``contact`` turned by ``angle`` (rad) about its normal, its points moved with it."""
    R = pin.AngleAxis(float(angle), np.asarray(contact.normal, float)).matrix() @ contact.rotation
    pts = robot.limbs[limb].contact_points @ R.T + contact.position
    return Contact(contact.surface, contact.position.copy(), R, contact.mu, pts)


def whole_placement(robot: Robot, limb: str, contact: Contact) -> Target:
    """The whole placement of ``contact`` (a hand's turn about its normal included)."""
    t = target_of(robot, limb, contact)
    if robot.limbs[limb].ball_radius or t.rotation is not None:
        return t
    return Target(position=t.position, rotation=contact.rotation)


@dataclass(frozen=True)
class _Found:
    held: dict  # limb -> Contact
    lifted: str | None
    q: np.ndarray


class Witnesses:
    """Witness postures of supports, solved once each (cached by their contacts).

    Args:
        robot: the robot.
        stability: the plan's :class:`~planner.stability.Stability` (its sections).
        scenario: the plan's :class:`~scenarios.Scenario` (a hand's surface, by label).
        lift_height: how far a lifted foot rises above its contact, m.
        collision_free: ``(q, contacts) -> bool``, the plan's collision test (None: none).
    """

    def __init__(self, robot: Robot, stability, scenario, lift_height: float, collision_free=None) -> None:
        self.robot = robot
        self.stability = stability
        self.scenario = scenario
        self.lift_height = float(lift_height)
        self.collision_free = collision_free
        self.ik = IKOptions(move_root=True, max_iterations=ITERATIONS)
        self.solves = 0
        self.spent = False  # (whether ``BUDGET`` stopped a solve)
        self._cache: dict = {}
        self._found: list[_Found] = []

    # -- solving ------------------------------------------------------------------------------
    def support(
        self, held: dict[str, Contact], lifted: tuple[str, Contact] | None = None, free_turn: str | None = None
    ) -> np.ndarray | None:
        """A witness of the support ``held`` (limb -> Contact), with ``lifted`` = (limb, its
        contact) raised ``lift_height`` along its normal, or None. ``free_turn``: a hand whose
        turn about its normal is left to the IK (its position and normal held)."""
        key = (
            tuple(sorted((k, _bytes(c)) for k, c in held.items())),
            None if lifted is None else (lifted[0], _bytes(lifted[1])),
            free_turn,
        )
        if key not in self._cache:
            # with a lifted foot, the support without it first (a necessary condition, shared
            # by every foot that leaves the same support: its failure is cached once), and its
            # posture the first start
            start = None
            if lifted is not None:
                pre = (key[0], "kinematic", free_turn)
                if pre not in self._cache:  # (its free leg left where the seed puts it: no collision test)
                    self._cache[pre] = self._solve(held, None, free_turn, collisions=False)
                start = self._cache[pre]
                if start is None:
                    self._cache[key] = None
                    return None
            self._cache[key] = q = self._solve(held, lifted, free_turn, start)
            if q is not None:
                self._found.append(_Found(dict(held), None if lifted is None else lifted[0], q))
        return self._cache[key]

    def _solve(self, held, lifted, free_turn, start=None, collisions: bool = True):
        robot = self.robot
        poly = self.stability.support_polygon(held)
        if not len(poly):
            return None
        feet = [c for k, c in held.items() if robot.limbs[k].kind == LimbRole.FOOT]
        if not feet:
            return None
        centre = eq.polygon.centroid(poly)
        sole = np.mean([c.position[:2] for c in feet], axis=0)
        near = eq.polygon.nearest_point(poly, sole)
        gap = float(np.linalg.norm(centre - near))
        inside = near + (min(MARGIN, gap) / gap) * (centre - near) if gap > 1e-9 else centre
        coms = [inside, 0.5 * (inside + centre)]
        targets = {
            k: (target_of(robot, k, c) if k == free_turn else whole_placement(robot, k, c)) for k, c in held.items()
        }
        if lifted is not None:
            limb, c = lifted
            targets[limb] = target_at(robot, limb, c, c.position + self.lift_height * c.normal)
        R = yaw_rotation(mean_yaw([frame_yaw(c.rotation) for c in feet]))
        z0 = float(np.mean([c.position[2] for c in feet]))
        quat = pin.Quaternion(R).coeffs()
        starts = [] if start is None else [(coms[0], start)]
        for com in coms:
            for f in HEIGHTS:
                q0 = robot.q_ref.copy()
                q0[:3] = (com[0], com[1], z0 + f * robot.root_height)
                q0[3:7] = quat
                starts.append((com, q0))
        for com, q0 in starts:
            if self.solves >= BUDGET:
                self.spent = True
                return None
            self.solves += 1
            r = solve_ik(robot, q0, targets, options=self.ik, com_xy=com, root_rotation=R)
            if not r.success:
                continue
            if collisions and self.collision_free is not None and not self.collision_free(r.q, held):
                continue
            return r.q
        return None

    def hand_contact(self, hand: str, q: np.ndarray, surface_label: str) -> Contact | None:
        """The contact ``hand`` makes at ``q`` on the surface ``surface_label`` (None: off it)."""
        surface = self.scenario.surface(surface_label)
        c = contact_of(self.robot, hand, q, surface)
        return c if on_surface(c, surface) else None

    # -- lookups ------------------------------------------------------------------------------
    def seeds(self, held: dict[str, Contact], lifted: str | None = None) -> list[np.ndarray]:
        """Witnesses found for supports like ``held`` (the same limbs on the same surfaces,
        each contact within ``NEAR``; a hand turned as held, to 0.1 rad) with the same
        ``lifted`` limb: IK starts, nearest first (ties: the order found)."""
        out = []
        for i, w in enumerate(self._found):
            if w.lifted != lifted or set(w.held) != set(held):
                continue
            d, ok = 0.0, True
            for k, c in held.items():
                o = w.held[k]
                gap = float(np.linalg.norm(o.position - c.position))
                turn = float(np.linalg.norm(o.rotation[:, 0] - c.rotation[:, 0]))
                if o.surface != c.surface or gap > NEAR or turn > 0.1:
                    ok = False
                    break
                d += gap
            if ok:
                out.append((round(d, 6), i, w.q))
        return [q for _, _, q in sorted(out, key=lambda t: t[:2])]


def _bytes(c: Contact) -> bytes:
    return c.surface.encode() + np.round(c.position, 6).tobytes() + np.round(c.rotation, 6).tobytes()
