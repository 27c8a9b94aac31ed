"""Stages 2-4: key poses along the root path and acyclic contact changes.

At each key pose the planner moves one limb (a foot that has fallen behind, or a free
hand that can reach a surface): first a "lift" state (the limb leaves its surface by
``lift_height`` while the CoM is moved over the support section of the remaining
contacts), then a "place" state (the limb's new contact). Candidates for the new contact
come from the limb's database placed at the key pose, nearest supporting surfaces; each
is projected on its surface, made exact by IK (the other contacts fixed, the root free
to move, the trunk upright), checked for collisions (excluding each effector against its
own surface) and filtered by the equilibrium test; the first that passes is taken, else
the most robust nominally stable one. Every state is tested, so the whole sequence is in
(robust) static equilibrium when every state says ``robust``.
"""

from __future__ import annotations

import sys
import time
from collections import defaultdict

import numpy as np
import pinocchio as pin

import equilibrium as eq
from robots import CollisionChecker, Humanoid, IKOptions, Target, solve_ik
from scenarios import Scenario

from .contacts import contact_of, on_surface, project
from .goal import HEIGHT_TOLERANCE, goal_miss
from .limb_db import LimbDatabase
from .options import PlannerOptions
from .plan import Contact, Plan, State
from .root_path import RootValidity, plan_root_path
from .stability import Stability

#: preferred position of a new contact ahead of the key pose, m
_AHEAD = 0.10
#: projected targets closer than this (m) count as the same candidate
_DISTINCT = 0.03
#: alternatives yielded for backtracking differ by at least this (m): a branch that failed
#: would fail again a centimetre away
_ALTERNATIVE = 0.08
_NOMINAL_LATERAL = {"left_leg": 0.085, "right_leg": -0.085, "left_arm": 0.25, "right_arm": -0.25}


class _Timers(defaultdict):
    def __init__(self):
        super().__init__(float)

    def add(self, key, t0):
        self[key] += time.perf_counter() - t0


def _yaw_rotation(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Planner:
    """One planning run (state of the search, timers, counters)."""

    def __init__(
        self,
        scenario: Scenario,
        robot: Humanoid,
        method: str,
        e_max: float,
        seed: int,
        options: PlannerOptions,
        progress: bool,
    ) -> None:
        self.scenario, self.robot, self.options, self.progress = scenario, robot, options, progress
        self.rng = np.random.default_rng(seed)
        self.generators = int(scenario.parameters.get("generators", 4))
        self.stability = Stability(method, e_max, self.generators, robot.mass)
        self.collisions = CollisionChecker(robot, scenario.obstacles())
        self.supports = scenario.contact_surfaces(options.min_normal_z)
        self.timers = _Timers()
        self.counts = defaultdict(int)
        self.settings = {"method": method, "e_max": float(e_max), "generators": self.generators, "seed": int(seed)}
        self.ik = IKOptions(move_root=True, max_iterations=60)

    # -- helpers ---------------------------------------------------------------------------------
    def _log(self, msg: str) -> None:
        if self.progress:
            print(msg, file=sys.stderr, flush=True)

    def _collision_free(self, q, contacts) -> bool:
        t0 = time.perf_counter()
        ok = self.collisions.is_collision_free(q, [(limb, c.surface) for limb, c in contacts.items()])
        self.timers.add("collision", t0)
        return ok

    def _solve(self, q, targets, fixed, com_xy):
        t0 = time.perf_counter()
        r = solve_ik(self.robot, q, targets, fixed=fixed, options=self.ik, com_xy=com_xy)
        self.timers.add("ik", t0)
        self.counts["ik"] += 1
        return r

    def _stable(self, contacts, com) -> bool:
        t0 = time.perf_counter()
        ok = self.stability.is_stable(contacts, com)
        self.timers.add("equilibrium", t0)
        return ok

    def _state(self, kind, moving, q, contacts, robust) -> State:
        com = self.robot.com(q)
        t0 = time.perf_counter()
        rob = self.stability.robustness(contacts, com)
        border = self.stability.border_distance(contacts, com)
        self.timers.add("measures", t0)
        return State(kind, moving, q.copy(), com, dict(contacts), rob, border, robust)

    # -- one contact change ------------------------------------------------------------------------
    def _lift(self, limb: str, q: np.ndarray, contacts: dict[str, Contact]):
        remaining = {k: c for k, c in contacts.items() if k != limb}
        if not remaining:
            return None
        t0 = time.perf_counter()
        poly = self.stability.support_polygon(remaining)
        self.timers.add("equilibrium", t0)
        if len(poly) == 0:
            return None
        centre = eq.polygon.centroid(poly)
        old = contacts[limb]
        h = self.options.lift_height
        feet = [c.position for k, c in remaining.items() if self.robot.limbs[k].kind == "foot"]
        spots = [old.position + h * old.normal]  # straight up, then tucked towards the stance
        if feet and self.robot.limbs[limb].kind == "foot":
            stance = np.mean(feet, axis=0)
            mid = 0.5 * (old.position + stance)
            mid[2] = max(old.position[2], stance[2]) + h
            spots.append(mid)
        r, reason = None, "lift_ik_failed"
        for up in spots:
            target = (
                Target(position=up, rotation=old.rotation)
                if self.robot.limbs[limb].kind == "foot"
                else Target(position=up, normal=old.normal)
            )
            r = self._solve(q, {limb: target}, list(remaining), centre)
            if not r.success:
                reason = "lift_ik_failed"
                continue
            if not self._collision_free(r.q, remaining):
                reason = "lift_collision"
                continue
            if not self._stable(remaining, self.robot.com(r.q)):
                reason = "lift_unstable"
                continue
            break
        else:
            self.counts[reason] += 1
            return None
        return r.q, remaining

    @staticmethod
    def _new_alternative(yielded: list, contact: Contact) -> bool:
        """True (and remembered) unless a placement within ``_ALTERNATIVE`` on the same
        surface was already offered at this key pose."""
        if any(s == contact.surface and np.linalg.norm(p - contact.position) < _ALTERNATIVE for s, p in yielded):
            return False
        yielded.append((contact.surface, contact.position))
        return True

    def _placements(self, limb, q, remaining, pose, yaw, old: Contact | None):
        """New contacts of ``limb`` that pass every check, best candidates first (a generator).

        Candidates whose projected target lies within ``_DISTINCT`` of one already tried are
        skipped, so that the IK budget (``options.candidates``) buys distinct contacts. The
        ones that fail only the robust test are yielded last, most robust first, flagged.
        """
        L = self.robot.limbs[limb]
        t0 = time.perf_counter()
        cands = self.dbs[limb].query(
            _yaw_rotation(yaw), pose, self.supports, self.options.contact_distance, 0.8 if L.kind == "foot" else 0.5
        )
        heading = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        side = np.array([-heading[1], heading[0], 0.0])
        ahead = (cands.position - pose) @ heading
        lateral = (cands.position - pose) @ side
        score = -2.0 * np.abs(ahead - _AHEAD) - 1.0 * np.abs(lateral - _NOMINAL_LATERAL[limb]) - 3.0 * cands.distance
        if old is not None:
            score[(cands.position - old.position) @ heading < 0.05] -= 10.0  # prefer forward steps
        # on narrow treads (shallower than a foot and a half along the heading) prefer the
        # middle: a foot at the riser puts the knee into the next step
        centres = np.array([sf.top_center for sf in cands.surface]).reshape(-1, 3)
        depth = np.array(
            [
                max(abs(sf.rotation[:, 0] @ heading) * sf.size[0], abs(sf.rotation[:, 1] @ heading) * sf.size[1])
                for sf in cands.surface
            ]
        )
        narrow = depth < 0.36
        score[narrow] -= 0.3 * np.abs((cands.position[narrow] - centres[narrow]) @ heading) / (depth[narrow] / 2)
        feet = [c.position for k, c in remaining.items() if self.robot.limbs[k].kind == "foot"]
        if L.kind == "foot" and feet:  # cheap pre-filter on the unprojected positions
            gap = np.max([np.linalg.norm((cands.position - f)[:, :2], axis=1) for f in feet], axis=0)
            score[gap > self.options.max_foot_distance + 0.1] = -np.inf
        order = [j for j in np.argsort(-score, kind="stable") if np.isfinite(score[j])]
        self.timers.add("candidates", t0)
        com_xy = self.robot.com(q)[:2]
        fallback, second, yielded = [], [], []
        tried: list[np.ndarray] = []
        attempts = 0
        for j in order:
            if attempts >= self.options.candidates:
                break
            surface = cands.surface[j]
            target, contact = project(self.robot, limb, surface, cands.position[j], yaw)
            if any(np.linalg.norm(target.position - t) < _DISTINCT for t in tried):
                continue
            if L.kind == "foot" and any(
                np.linalg.norm((target.position - f)[:2]) > self.options.max_foot_distance for f in feet
            ):
                self.counts["place_too_far"] += 1
                continue
            tried.append(target.position)
            attempts += 1
            self.counts["candidates"] += 1
            q0 = q.copy()
            q0[list(L.idx_q)] = self.dbs[limb].joints[cands.index[j]]
            r = self._solve(q0, {limb: target}, list(remaining), com_xy)
            if not r.success:  # the CoM may have to move once the new contact is made
                r = self._solve(q0, {limb: target}, list(remaining), None)
            if not r.success:
                self.counts["place_ik_failed"] += 1
                continue
            contact = contact_of(self.robot, limb, r.q, surface)
            if not on_surface(contact, surface):
                self.counts["place_off_surface"] += 1
                continue
            contacts = dict(remaining)
            contacts[limb] = contact
            if not self._collision_free(r.q, contacts):
                self.counts["place_collision"] += 1
                continue
            com = self.robot.com(r.q)
            q_ok = r.q if self._stable(contacts, com) else self._recentre(r.q, contacts)
            if q_ok is not None:
                if not self._supportable(contacts, limb, pose, yaw):
                    self.counts["place_dead_end"] += 1
                elif self._liftable(q_ok, contacts, limb, pose, yaw):
                    if self._new_alternative(yielded, contacts[limb]):
                        yield q_ok, contacts, True
                else:  # kept for later: the next move may be another limb's
                    second.append((q_ok, contacts))
                continue
            self.counts["place_not_robust"] += 1
            rob = self.stability.robustness(contacts, com)
            if rob >= 0:
                fallback.append((rob, r.q, contacts))
        for q_s, contacts_s in second:
            if self._new_alternative(yielded, contacts_s[limb]):
                yield q_s, contacts_s, True
        for _, q_f, contacts_f in sorted(fallback, key=lambda t: -t[0]):
            if self._supportable(contacts_f, limb, pose, yaw):
                if self._new_alternative(yielded, contacts_f[limb]):
                    yield q_f, contacts_f, False
            else:
                self.counts["place_dead_end"] += 1

    def _recentre(self, q, contacts):
        """Move the CoM to the centre of the (robust) section of ``contacts``, contacts kept;
        the new configuration when it is collision-free and stable, else None."""
        t0 = time.perf_counter()
        poly = self.stability.support_polygon(contacts)
        self.timers.add("equilibrium", t0)
        if len(poly) == 0:
            return None
        r = self._solve(q, {}, list(contacts), eq.polygon.centroid(poly))
        if r.success and self._collision_free(r.q, contacts) and self._stable(contacts, self.robot.com(r.q)):
            self.counts["recentred"] += 1
            return r.q
        return None

    def _next_foot(self, contacts, placed, pose, yaw):
        heading = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        feet = [x for x in contacts if x != placed and self.robot.limbs[x].kind == "foot"]
        return min(feet, key=lambda x: (contacts[x].position - pose) @ heading) if feet else None

    def _liftable(self, q, contacts, placed, pose, yaw) -> bool:
        """Kinematic look-ahead: the foot that moves next (the most behind other than
        ``placed``) can be lifted from ``q`` (IK, collisions, equilibrium)."""
        nxt = self._next_foot(contacts, placed, pose, yaw)
        return nxt is None or self._lift(nxt, q, contacts) is not None

    def _supportable(self, contacts, placed, pose, yaw) -> bool:
        """Static look-ahead: without the next foot, the contacts keep a non-empty (robust)
        support section."""
        nxt = self._next_foot(contacts, placed, pose, yaw)
        if nxt is None:
            return True
        t0 = time.perf_counter()
        poly = self.stability.support_polygon({k: c for k, c in contacts.items() if k != nxt})
        self.timers.add("equilibrium", t0)
        return len(poly) >= 3

    def _steps(self, limb, q, contacts, pose, yaw):
        """Ways to move ``limb`` at this key pose: lists of new states (lift?, place), a generator."""
        head = []
        if limb in contacts:
            lifted = self._lift(limb, q, contacts)
            if lifted is None:
                return
            q, remaining = lifted
            head.append(self._state("lift", limb, q, remaining, True))
        else:
            remaining = dict(contacts)
        for q_new, new_contacts, robust in self._placements(limb, q, remaining, pose, yaw, contacts.get(limb)):
            yield head + [self._state("place", limb, q_new, new_contacts, robust)]

    def _limb_order(self, contacts, pose, yaw, last=None):
        """Limbs to try: held feet that are behind, held hands behind, the other held limbs,
        then free limbs (a hand is added when the feet cannot move: with a hand fixed on the
        rail, lifting a foot is often out of the arm's reach); the limb that moved last goes
        before the free limbs (it rarely needs to move twice)."""
        heading = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        limbs = [x for x in self.options.limbs if x in self.robot.limbs]
        held = sorted((x for x in limbs if x in contacts), key=lambda x: (contacts[x].position - pose) @ heading)
        behind = [x for x in held if (contacts[x].position - pose) @ heading < 0.05]
        feet = [x for x in behind if self.robot.limbs[x].kind == "foot"]
        order = feet + [x for x in behind if x not in feet]
        order += [x for x in held if x not in order]
        if last in order:
            order.remove(last)
            order.append(last)
        return order + [x for x in limbs if x not in contacts]

    # -- the whole plan ------------------------------------------------------------------------------
    def run(self) -> Plan:
        t_start = time.perf_counter()
        scenario_doc = self.scenario.to_dict()
        unreachable = self._unreachable_goal()
        if unreachable:
            return Plan("failure", unreachable, (), scenario_doc, self.settings, self._stats(0, t_start))
        t0 = time.perf_counter()
        path = plan_root_path(self.scenario, self.options, self.rng, log=self._log if self.progress else None)
        self.timers.add("root_path", t0)
        if path is None:
            return Plan(
                "failure", "no root path from start to goal", (), scenario_doc, self.settings, self._stats(0, t_start)
            )
        t0 = time.perf_counter()
        self.dbs = {
            limb: LimbDatabase(self.robot, limb, self.options.db_samples, self.rng)
            for limb in self.options.limbs
            if limb in self.robot.limbs
        }
        self.timers.add("database", t0)
        q = self.robot.q_ref.copy()
        q[:3] = self.scenario.start.position
        q[3:7] = pin.Quaternion(_yaw_rotation(np.deg2rad(self.scenario.start.yaw_deg))).coeffs()
        contacts = {}
        for leg in ("left_leg", "right_leg"):
            centre = self.robot.contact_points_world(leg, q).mean(axis=0)
            surface = self.scenario.surface_at(centre, tol=5e-3)
            if surface is None:
                return Plan(
                    "failure",
                    f"the start pose does not put {leg} on a surface",
                    (),
                    scenario_doc,
                    self.settings,
                    self._stats(0, t_start),
                )
            contacts[leg] = contact_of(self.robot, leg, q, surface)
        ok = self._stable(contacts, self.robot.com(q))
        states = [self._state("start", None, q, contacts, ok)]
        if not ok:
            return Plan(
                "failure",
                "the start state is not in (robust) equilibrium",
                tuple(states),
                scenario_doc,
                self.settings,
                self._stats(1, t_start),
            )
        poses = path.key_poses(self.options.step_length)
        self.schedule = poses + [poses[-1]] * self.options.max_key_pose_attempts
        self.n_poses = len(poses)
        self.budget = self.options.search_budget
        self.t_start = t_start
        rest = self._search(q, contacts, 0, 0)
        if rest is not None:
            states += rest
            return Plan(
                "success", "goal reached", tuple(states), scenario_doc, self.settings, self._stats(len(states), t_start)
            )
        best = self.deepest
        states += best
        why = "search budget exhausted" if self.budget <= 0 else "no limb could move"
        return Plan(
            "failure",
            f"goal not reached: {why} after {len(states)} states (best branch kept)",
            tuple(states),
            scenario_doc,
            self.settings,
            self._stats(len(states), t_start),
        )

    deepest: list = []

    def _unreachable_goal(self) -> str | None:
        """Why no plan can reach the goal whatever the search does (its height), or None."""
        validity = RootValidity(self.scenario, self.options)
        goal = np.asarray(self.scenario.goal.position, float)
        floor = goal[2] - validity.root_height
        h = validity.height(goal[:2])
        if h is None:
            return f"the goal {goal.round(3).tolist()} has no support surface under it"
        if abs(h - floor) > HEIGHT_TOLERANCE:
            return (
                f"the goal {goal.round(3).tolist()} is {goal[2] - h:.2f} m above the surface under it; "
                f"its root height is {validity.root_height:g} m (tolerance {HEIGHT_TOLERANCE:g} m)"
            )
        return None

    def _at_goal(self, contacts) -> bool:
        return goal_miss(contacts, self.scenario, self.options.goal_tolerance) is None

    def _search(self, q, contacts, k: int, skipped: int, prefix: tuple = ()) -> list | None:
        """Depth-first over contact changes from key pose ``k``; the states after ``q``, or None."""
        if k >= self.n_poses - 1 and self._at_goal(contacts):
            return []
        if k >= len(self.schedule) or self.budget <= 0:
            return None
        pose, yaw = self.schedule[k]
        t_pose = time.perf_counter()
        self.counts["key_poses"] += 1
        last = prefix[-1].moving if prefix else None
        for limb in self._limb_order(contacts, pose, yaw, last):
            for new_states in self._steps(limb, q, contacts, pose, yaw):
                self.budget -= 1
                self.key_pose_seconds.append(time.perf_counter() - t_pose)
                branch = prefix + tuple(new_states)
                if len(branch) > len(self.deepest):
                    self.deepest = list(branch)
                last = new_states[-1]
                self._log(
                    f"key pose {k + 1}/{len(self.schedule)}: {limb} -> {last.contacts[limb].surface}"
                    f"{'' if last.robust else ' (not robust)'}  [{len(branch)} states, "
                    f"{time.perf_counter() - self.t_start:.1f} s]"
                )
                rest = self._search(last.q, last.contacts, k + 1, 0, branch)
                if rest is not None:
                    return new_states + rest
                if self.budget <= 0:
                    return None
                self.counts["backtracks"] += 1
                self._log(
                    f"  backtrack: key pose {k + 2} had no way on; trying another move at key pose {k + 1} "
                    f"({len(prefix)} states kept, {self.budget} changes of budget left)"
                )
                t_pose = time.perf_counter()
        self.key_pose_seconds.append(time.perf_counter() - t_pose)
        if skipped < 2:  # no move here: try the next key pose from the same state
            return self._search(q, contacts, k + 1, skipped + 1, prefix)
        return None

    key_pose_seconds: list

    def _stats(self, n_states: int, t_start: float) -> dict:
        return {
            "states": n_states,
            "seconds": time.perf_counter() - t_start,
            "timers": dict(self.timers),
            "counts": dict(self.counts),
            "equilibrium_tests": self.stability.tests,
            "key_pose_seconds": list(getattr(self, "key_pose_seconds", [])),
        }


def plan(
    scenario: Scenario,
    robot: Humanoid,
    *,
    method: str = "sv",
    e_max: float = 0.0,
    seed: int = 0,
    options: PlannerOptions | None = None,
    progress: bool = False,
    tests: list | None = None,
) -> Plan:
    """Plan a contact sequence from the scenario's start to its goal.

    Args:
        scenario: the environment. robot: the humanoid.
        method: a registered equilibrium method. e_max: robust force-error bound, N.
        seed: seeds every random choice (root path, databases): same seed, same plan.
        options: :class:`PlannerOptions`. progress: log a line per key pose to stderr.
        tests: when a list, every equilibrium test of the search is appended to it as
            ``(ContactSet, com, verdict)`` (for replaying them through other methods).

    Returns a :class:`Plan` whose ``status`` is "success" or "failure" (with a reason).
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if not (isinstance(e_max, (int, float)) and np.isfinite(e_max) and e_max >= 0):
        raise ValueError(f"e_max must be a finite number >= 0 (N), got {e_max!r}")
    planner = Planner(scenario, robot, method, float(e_max), int(seed), options or PlannerOptions(), progress)
    planner.key_pose_seconds = []
    planner.deepest = []
    planner.stability.record = tests
    return planner.run()
