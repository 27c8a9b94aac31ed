"""The moves of the contact search, each returning states: lift, place, grasp, release, recentre.

A move changes one limb's contact at a key pose. A held limb is first *lifted* (a "lift"
state: the limb ``lift_height`` off its surface, the CoM moved over the support section
of the other contacts), then *placed* (a "place" state: its new contact). A free hand
*grasps* (a "place" state only); a held hand is *released* (a "lift" state only).
Candidates for a new contact come from the limb's database placed at the key pose,
nearest supporting surfaces; each is projected on its surface, made exact by IK (the
other contacts fixed, the root free, the trunk upright and turned to the feet's mean
heading), checked for collisions (each effector excluded against its own surface) and
tested for (robust) equilibrium, with a static and a kinematic look-ahead (the next
foot can still be lifted). Failures are counted by reason in ``counts``.

Strict robust mode: a placement whose stance fails the test at e_max is rejected (it is
remembered in the key pose's :class:`Rejections`: a failure names the best robustness
among them); with
``PlannerOptions.accept_non_robust`` the most robust nominally stable ones are offered
last, flagged ``robust = False``.
"""

from __future__ import annotations

import enum
import time
from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

import equilibrium as eq
from robots import CollisionChecker, IKOptions, LimbRole, Robot, Target, holding_target, solve_ik
from scenarios import Scenario, Surface

from .contacts import contact_of, on_surface, patch_obstructions, project, project_positions, target_at, target_of
from .headings import frame_yaw, heading, mean_yaw, yaw_rotation
from .limb_db import Candidates, LimbDatabase
from .options import PlannerOptions
from .plan import Contact, State
from .ranking import candidate_order, candidate_scores
from .stability import Stability
from .stance import stance_key
from .timing import Timers
from .torque_limits import stance_torques
from .witness import whole_placement

#: projected targets closer than this (m) count as the same candidate
DISTINCT = 0.03
#: alternatives offered for backtracking differ by at least this (m): a branch that failed
#: would fail again a centimetre away
ALTERNATIVE = 0.08
#: a planned contact's alternatives lie within this of it (m)
GUIDE_RADIUS = 0.05
#: a lift's second CoM target must be this far inside the section (m)
LIFT_MARGIN = 0.02
#: A lift whose posture collides is solved again with the trunk turned this much about z
#: either way (rad: 20 degrees; the legs of a turned stance clear each other).
TRUNK_TURN = np.deg2rad(20.0)


def _near_inside(poly: np.ndarray, com: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, float]:
    """The point of the section ``poly`` nearest ``com`` (xy, m), moved ``LIFT_MARGIN`` towards
    its ``centre`` (the centre when nearer): the shortest CoM shift of a lift; and the
    distance from that nearest point to the centre (m)."""
    edge = eq.polygon.nearest_point(poly, com)
    gap = float(np.linalg.norm(centre - edge))
    return (edge + min(LIFT_MARGIN / gap, 1.0) * (centre - edge) if gap > 0 else centre), gap


#: A turned grasp's lift (:meth:`Moves._grasp_for_lift`) whose IK from the posture fails or
#: collides is solved again from this many arm postures of the hand's database.
GRASP_SEEDS = 6

#: Database samples scanned for an arm's tucked posture (the first ones: seeded).
TUCK_SAMPLES = 3000


def tucked_arms(robot: Robot, dbs: Mapping[str, LimbDatabase], collisions: CollisionChecker) -> dict[str, np.ndarray]:
    """Per hand limb with a database, the joints (from its database) that keep the arm
    narrowest: the smallest largest lateral offset (root frame) of the arm's joints and
    effector, the hand in front of the hips, and the posture with every arm so tucked free
    of self-collision at the reference posture (``collisions``: a checker without a world;
    the arms are chosen in limb order, each beside the ones before). Computed once per set
    of databases (cached on the first)."""
    hands = [x for x in dbs if robot.limbs[x].kind == LimbRole.HAND]
    if not hands:
        return {}
    first = dbs[hands[0]]
    cached = getattr(first, "_tucked", None)
    if cached is None:
        import pinocchio as pin

        model, data = robot.model, robot.data
        q = robot.q_ref.copy()
        q[:7] = [0, 0, 0, 0, 0, 0, 1]
        cached = {}
        for limb in hands:
            db, L = dbs[limb], robot.limbs[limb]
            idx = list(L.idx_q)
            joint_ids = [model.getJointId(j) for j in L.joints]
            n = min(TUCK_SAMPLES, len(db.joints))
            width = np.full(n, np.inf)
            probe = q.copy()
            for i in range(n):
                p = db.position[i]
                if p[0] < -0.05 or p[2] < -0.45:
                    continue  # the hand behind the body or below the hips
                probe[idx] = db.joints[i]
                pin.forwardKinematics(model, data, probe)
                width[i] = max([abs(data.oMi[j].translation[1]) for j in joint_ids] + [abs(p[1])])
            for i in np.lexsort((np.arange(n), width)).tolist():
                if not np.isfinite(width[i]):
                    break
                probe[idx] = db.joints[i]
                if not collisions.colliding_pairs(probe, ()):
                    cached[limb] = db.joints[i].copy()
                    q[idx] = db.joints[i]
                    break
        first._tucked = cached
    return dict(cached)


class Deadline:
    """The search's budgets: contact changes left, IK solves left (the work budget: the
    same decisions on every machine) and a wall-clock guard (s), counted from
    construction or from the last :meth:`restart`."""

    def __init__(self, changes: int, seconds: float, work: int = 10**9) -> None:
        self.changes = changes
        self.seconds = seconds
        self.work = work
        self.work_done = 0
        self.start = time.monotonic()

    def restart(self) -> None:
        """Count the seconds from now (the search's start: what came before it, e.g. the
        kernels compiled by the start state's test on a fresh install, is not the search's)."""
        self.start = time.monotonic()

    def spend(self) -> None:
        self.changes -= 1

    def spend_work(self) -> None:
        """One IK solve."""
        self.work_done += 1

    @property
    def out_of_work(self) -> bool:
        return self.work_done >= self.work

    @property
    def out_of_time(self) -> bool:
        return time.monotonic() - self.start > self.seconds

    @property
    def spent(self) -> bool:
        """No more candidates: the work budget or the time guard is spent."""
        return self.out_of_work or self.out_of_time

    @property
    def exhausted(self) -> bool:
        return self.changes <= 0 or self.spent


class Rejections(Counter):
    """Why candidates were rejected at one key pose (reason -> count), and the stances that
    failed the test at e_max (their robustness is computed only when asked: :meth:`best`)."""

    def __init__(self) -> None:
        super().__init__()
        #: failed stances, one per contact set to 0.1 mm (backtracking revisits a key pose
        #: and meets the same candidates again, a few micrometres apart)
        self.failed: dict[bytes, tuple[dict, np.ndarray]] = {}

    def note_failed(self, contacts: dict, com: np.ndarray) -> None:
        key = b"".join(k.encode() + np.round(contacts[k].points, 4).tobytes() for k in sorted(contacts))
        self.failed.setdefault(key, (contacts, com))

    def best(self, stability: Stability) -> float | None:
        """The largest ``lp`` robustness (N) of a nominally stable stance that failed at
        e_max here, or None when none was nominally stable."""
        values = [stability.robustness(c, com) for c, com in self.failed.values()]
        values = [v for v in values if v >= 0]
        return max(values) if values else None


@dataclass(frozen=True)
class MoveContext:
    """What the moves of one plan share: its robot, its world and its budgets.

    Attributes:
        robot: the robot. stability: the plan's equilibrium filter (method, e_max).
        collisions: the checker of the robot against the world's obstacles.
        supports: per limb role (``robots.LimbRole``), the surfaces it may touch.
        dbs: per limb, its configuration database (:class:`LimbDatabase`).
        options: the planner's options. timers: the stage timers (s).
        deadline: the search's budgets (:class:`Deadline`).
        scenario: when given, a placed patch must be clear of its other surfaces
            (:func:`~planner.contacts.patch_obstructions`); None skips that check.
    """

    robot: Robot
    stability: Stability
    collisions: CollisionChecker
    supports: Mapping[LimbRole, tuple]
    dbs: Mapping[str, LimbDatabase]
    options: PlannerOptions
    timers: Timers
    deadline: Deadline
    scenario: Scenario | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.robot, Robot):
            raise TypeError(f"robot must be a robots.Robot, got {type(self.robot).__name__}")
        if not isinstance(self.options, PlannerOptions):
            raise TypeError(f"options must be a PlannerOptions, got {type(self.options).__name__}")
        missing = sorted({str(self.robot.limbs[x].kind) for x in self.dbs} - {str(k) for k in self.supports})
        if missing:
            raise ValueError(f"supports: no surfaces given for the limb role(s) {missing}")


class Fit(enum.Enum):
    """How a candidate contact passed its checks (:class:`Placement`)."""

    #: every check passed, and the next foot can be lifted from the new posture
    OK = "ok"
    #: every check passed but the kinematic look-ahead: offered after the ``OK`` ones (the
    #: next move may be another limb's)
    SECOND = "second"
    #: made exactly and collision-free, but not in equilibrium at e_max (kept only under
    #: ``accept_non_robust``, ranked by robustness)
    NOT_ROBUST = "not_robust"


@dataclass(frozen=True)
class Placement:
    """One candidate made exact: how it passed (``fit``), the posture ``q`` and the contacts."""

    fit: Fit
    q: np.ndarray
    contacts: dict[str, Contact]


class Candidate(NamedTuple):
    """A contact candidate of a limb: its ``surface``, the IK ``target`` on it, the contact
    it plans (``planned``) and the database ``sample`` (row) it starts from."""

    surface: Surface
    target: Target
    planned: Contact
    sample: int


def foot_distance_limits(robot: Robot, max_foot_distance: float) -> dict[tuple[str, str], float]:
    """(foot, other foot) -> the largest horizontal distance between their contacts, m:
    ``max_foot_distance``, or the feet's distance at the reference posture plus half of it
    when that is larger (a quadruped's diagonal feet stand 0.98 m apart; a biped's two feet,
    0.17 m, keep ``max_foot_distance`` itself)."""
    out = {}
    for a in robot.feet:
        for b in robot.feet:
            if a != b:
                nominal = float(np.linalg.norm((robot.nominal_offsets[a] - robot.nominal_offsets[b])[:2]))
                out[a, b] = max(max_foot_distance, nominal + max_foot_distance / 2)
    return out


class Moves:
    """Lift, place, grasp, release and recentre for one plan (a :class:`MoveContext`)."""

    def __init__(self, context: MoveContext) -> None:
        if not isinstance(context, MoveContext):
            raise TypeError(f"context must be a MoveContext, got {type(context).__name__}")
        self.context = context
        self.robot, self.stability, self.collisions = context.robot, context.stability, context.collisions
        self.scenario = context.scenario
        self.supports, self.dbs, self.options = context.supports, context.dbs, context.options
        self.timers, self.deadline = context.timers, context.deadline
        self.ik = IKOptions(move_root=True, max_iterations=60)
        self.counts: Counter = Counter()
        self._lifts: dict[bytes, tuple | None] = {}
        #: each limb's nominal lateral offset from the root (m, root frame)
        self.lateral = context.robot.nominal_lateral
        #: (foot, foot) -> the largest horizontal distance between their contacts, m
        self.foot_limits = foot_distance_limits(context.robot, context.options.max_foot_distance)
        self._leg_geometries: frozenset | None = None  # (the legs' geometry names, when first asked)
        self._self_collisions: CollisionChecker | None = None  # (the tucked arms' check, built when needed)
        self.torque_refused = False  # the last :meth:`stable` refused on joint torques
        #: the footstep stage's :class:`~planner.witness.Witnesses` (the staged search sets
        #: them): IK starts for a support with a hand held where the posture's own fails
        self.witnesses = None

    def kind(self, limb: str) -> str:
        return self.robot.limbs[limb].kind

    def reject(self, reason: str, sink: Rejections) -> None:
        self.counts[reason] += 1
        sink[reason] += 1

    # -- checks ----------------------------------------------------------------------------------
    def collision_free(self, q: np.ndarray, contacts: dict[str, Contact]) -> bool:
        with self.timers("collision"):
            return self.collisions.is_collision_free(q, [(limb, c.surface) for limb, c in contacts.items()])

    def clear_posture(self, q: np.ndarray, contacts: dict[str, Contact]) -> np.ndarray | None:
        """``q`` when it is collision-free with ``contacts``; else ``q`` with the free arms
        pulled in (:meth:`tucked`: close to a wall), when that is free; else None."""
        if self.collision_free(q, contacts):
            return q
        q_t = self.tucked(q, contacts)
        if q_t is not None and self.collision_free(q_t, contacts):
            self.counts["arms_tucked"] += 1
            return q_t
        return None

    def tucked(self, q: np.ndarray, contacts: dict[str, Contact]) -> np.ndarray | None:
        """``q`` with every free hand's arm at its tucked joints (:func:`tucked_arms`), or
        None when no free arm changes."""
        if self._self_collisions is None:
            self._self_collisions = CollisionChecker(self.robot, ())
        arms = tucked_arms(self.robot, self.dbs, self._self_collisions)
        out = q.copy()
        changed = False
        for limb, joints in arms.items():
            if limb in contacts:
                continue
            idx = list(self.robot.limbs[limb].idx_q)
            if not np.allclose(out[idx], joints):
                out[idx] = joints
                changed = True
        return out if changed else None

    def solve(self, q, targets, fixed, com_xy, root_rotation=None):
        with self.timers("ik"):
            self.counts["ik"] += 1
            self.deadline.spend_work()
            return solve_ik(
                self.robot, q, targets, fixed=fixed, options=self.ik, com_xy=com_xy, root_rotation=root_rotation
            )

    def stable(self, contacts: dict[str, Contact], q: np.ndarray) -> bool:
        """The filter's verdict on the posture ``q`` with ``contacts``: (robust) equilibrium of
        its CoM and, with ``torque_limits``, joint torques within their limits."""
        self.torque_refused = False  # (whether the last refusal was the motors')
        with self.timers("equilibrium"):
            if not self.stability.is_stable(contacts, self.robot.com(q)):
                return False
        if not self.options.torque_limits:
            return True
        with self.timers("torques"):
            s = self.stability
            ok = stance_torques(self.robot, q, contacts, s.e_max, s.generators, s.limb_scale).feasible
        if not ok:
            self.counts["torque_limited"] += 1
            self.torque_refused = True
        return ok

    def section(self, contacts: dict[str, Contact]) -> np.ndarray:
        with self.timers("equilibrium"):
            return self.stability.support_polygon(contacts)

    def state(self, kind: str, moving: str | None, q: np.ndarray, contacts: dict[str, Contact], robust: bool) -> State:
        """A state with its measures (``lp`` robustness, CoM-border distance)."""
        com = self.robot.com(q)
        with self.timers("measures"):
            rob = self.stability.robustness(contacts, com)
            border = self.stability.border_distance(contacts, com)
        return State(kind, moving, q.copy(), com, dict(contacts), rob, border, robust)

    def feet_heading(self, contacts: dict[str, Contact]) -> float | None:
        """The mean heading (rad) of the feet among ``contacts``, or None without feet."""
        yaws = [frame_yaw(c.rotation) for k, c in contacts.items() if self.kind(k) == LimbRole.FOOT]
        return mean_yaw(yaws) if yaws else None

    def root_rotation(self, contacts: dict[str, Contact]) -> np.ndarray | None:
        """The trunk's orientation for ``contacts``: upright, at the feet's mean heading
        (None without feet: the trunk keeps its orientation)."""
        yaw = self.feet_heading(contacts)
        return None if yaw is None else yaw_rotation(yaw)

    # -- lift and release -------------------------------------------------------------------------
    def lift(self, limb: str, q: np.ndarray, contacts: dict[str, Contact]) -> tuple[np.ndarray, dict] | None:
        """``limb`` off its surface: (q, remaining contacts), or None (remembered: the same
        lift asked again, e.g. by the look-ahead and then the move, is computed once)."""
        key = limb.encode() + q.tobytes() + stance_key(contacts)
        if key in self._lifts:
            self.counts["lift_reused"] += 1
            return self._lifts[key]
        out = self._lifts[key] = self._compute_lift(limb, q, contacts)
        return out

    def _compute_lift(self, limb, q, contacts):
        remaining = {k: c for k, c in contacts.items() if k != limb}
        if not remaining:
            return None
        poly = self.section(remaining)
        if len(poly) == 0:
            self.counts["lift_no_section"] += 1
            return None
        centre = eq.polygon.centroid(poly)
        # CoM targets: the section's centre, then halfway there from the CoM (a shorter
        # shift, for when a held hand limits how far the trunk can go), when inside, then
        # the section's point nearest the CoM, ``LIFT_MARGIN`` in (the shortest shift: a
        # long stride's back leg reaches no farther)
        now = self.robot.com(q)[:2]
        half = 0.5 * (now + centre)
        coms = [centre] + ([half] if eq.polygon.signed_distance(poly, half[None])[0] < -LIFT_MARGIN else [])
        near, gap = _near_inside(poly, now, centre)
        if gap > 2 * LIFT_MARGIN and all(np.linalg.norm(near - c) > LIFT_MARGIN for c in coms):
            coms.append(near)
        if self.kind(limb) == LimbRole.HAND and eq.polygon.signed_distance(poly, now[None])[0] < -LIFT_MARGIN:
            coms.append(now)  # a hand can let go without the trunk moving
        old = contacts[limb]
        foot = self.kind(limb) == LimbRole.FOOT
        h = self.options.lift_height if foot else self.options.hand_lift_height
        feet = [c.position for k, c in remaining.items() if self.kind(k) == LimbRole.FOOT]
        spots = [old.position + h * old.normal]  # straight up, then tucked towards the stance
        if feet and foot:
            stance = np.mean(feet, axis=0)
            mid = 0.5 * (old.position + stance)
            mid[2] = max(old.position[2], stance[2]) + h
            spots.append(mid)
        reason = "lift_ik_failed"
        tries = [(u, c, None) for c in coms for u in spots]
        if foot:  # then, for a posture whose legs collide, the trunk turned either way
            R = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
            tries += [(u, c, yaw_rotation(t) @ R) for t in (TRUNK_TURN, -TRUNK_TURN) for c in coms for u in spots]
        collided = False
        for up, com, trunk in tries:
            if trunk is not None and not collided:
                break
            target = target_at(self.robot, limb, old, up)
            r = self.solve(q, {limb: target}, sorted(remaining), com, trunk)
            if not r.success:
                reason = "lift_ik_failed"
                continue
            q_up = self.clear_posture(r.q, remaining)
            if q_up is None:
                reason, collided = "lift_collision", True
                continue
            if not self.stable(remaining, q_up):
                reason = "lift_torque_limited" if self.torque_refused else "lift_unstable"
                continue
            return q_up, remaining
        if foot and self.witnesses is not None and any(self.kind(k) == LimbRole.HAND for k in remaining):
            lifted = self._lift_from_witness(limb, q, remaining, target_at(self.robot, limb, old, spots[0]))
            if lifted is not None:
                return lifted
        self.counts[reason] += 1
        return None

    def _lift_from_witness(self, limb: str, q: np.ndarray, remaining: dict[str, Contact], up) -> tuple | None:
        """``limb`` raised to ``up`` with ``remaining`` held at their placements at ``q``, the
        IK started from each witness posture the footstep stage found for this support (a
        hand held: from the grasp's posture the trunk often cannot lean as far as the single
        support needs; the witness was solved from a crouched reference), its CoM target the
        witness's: (q, remaining) or None."""
        targets = {limb: up, **{k: holding_target(self.robot, k, q) for k in remaining}}
        for q_w in self.witnesses.seeds(remaining, lifted=limb):
            r = self.solve(q_w, targets, [], self.robot.com(q_w)[:2], self.root_rotation(remaining))
            if not r.success:
                continue
            q_up = self.clear_posture(r.q, remaining)
            if q_up is None or not self.stable(remaining, q_up):
                continue
            self.counts["lift_from_witness"] += 1
            return q_up, remaining
        return None

    def release(self, limb: str, q: np.ndarray, contacts: dict[str, Contact]) -> list[State] | None:
        """A held hand lets go: one "lift" state, or None."""
        lifted = self.lift(limb, q, contacts)
        if lifted is None:
            return None
        return [self.state("lift", limb, lifted[0], lifted[1], True)]

    # -- place -----------------------------------------------------------------------------------
    def recentre(self, q: np.ndarray, contacts: dict[str, Contact]) -> np.ndarray | None:
        """The CoM moved to the centre of the (robust) section of ``contacts``, contacts kept;
        the new configuration when it is collision-free and passes the test, else None."""
        poly = self.section(contacts)
        if len(poly) == 0:
            return None
        r = self.solve(q, {}, sorted(contacts), eq.polygon.centroid(poly), self.root_rotation(contacts))
        q_c = self.clear_posture(r.q, contacts) if r.success else None
        if q_c is not None and self.stable(contacts, q_c):
            self.counts["recentred"] += 1
            return q_c
        return None

    def next_foot(self, contacts: dict[str, Contact], placed: str, pose, yaw: float, then=None) -> str | None:
        """The foot that moves after ``placed``: the planned next step's (``then``, a
        :class:`~planner.footsteps.Footstep`, when it is another foot's), else the one most
        behind along the heading."""
        if then is not None and then.limb != placed and then.limb in contacts:
            return then.limb
        h, _ = heading(yaw)
        feet = sorted(x for x in contacts if x != placed and self.kind(x) == LimbRole.FOOT)
        return min(feet, key=lambda x: (contacts[x].position - pose) @ h) if feet else None

    def liftable(self, q, contacts, placed, pose, yaw, then=None) -> bool:
        """Kinematic look-ahead: the next foot (:meth:`next_foot`) can be lifted from ``q``."""
        nxt = self.next_foot(contacts, placed, pose, yaw, then)
        return nxt is None or self.lift(nxt, q, contacts) is not None

    def supportable(self, contacts, placed, pose, yaw, then=None) -> bool:
        """Static look-ahead: without the next foot (:meth:`next_foot`), the contacts keep a
        (robust) section (not asked when the planned next step ``then`` grasps first)."""
        if then is not None and then.hand:
            return True
        nxt = self.next_foot(contacts, placed, pose, yaw, then)
        if nxt is None:
            return True
        return len(self.section({k: c for k, c in contacts.items() if k != nxt})) >= 3

    def placements(
        self,
        limb: str,
        q: np.ndarray,
        remaining: dict[str, Contact],
        pose,
        yaw,
        old: Contact | None,
        sink: Rejections,
        must_advance: bool = False,
        target: Contact | None = None,
        then=None,
    ) -> Iterator[tuple[np.ndarray, dict[str, Contact], bool]]:
        """New contacts of ``limb`` that pass every check, best first: ``(q, contacts, robust)``.

        Candidates whose projected target lies within ``DISTINCT`` of one tried, or within
        ``options.min_replace_distance`` of the contact ``old`` being replaced (a null move),
        are skipped, so that the IK budget (``options.candidates``) buys distinct contacts.
        With ``must_advance`` (the limb moved last), a candidate must also be at least
        ``weights.forward_step`` ahead of ``old`` along the heading: no shuffling in place.
        With a ``target`` (the staged search's planned contact) the candidates are that
        contact first, then the database's on its surface within ``GUIDE_RADIUS`` of it,
        nearest first; ``then``: the planned next footstep (the look-ahead's next foot).
        """
        opts = self.options
        foot = self.kind(limb) == LimbRole.FOOT
        guided = target is not None  # (``target`` is reused below for each candidate's)
        aim = target
        with self.timers("candidates"):
            cands = self.dbs[limb].query(
                yaw_rotation(yaw), pose, self.supports[self.kind(limb)], opts.contact_distance, 0.8 if foot else 0.5
            )
            others = [k for k in remaining if self.kind(k) == LimbRole.FOOT]
            feet = [remaining[k].position for k in others]
            limits = np.array([self.foot_limits[limb, k] for k in others]) if foot else np.zeros(len(others))
        if target is not None:
            with self.timers("candidates"):
                cands, order = self._guided(limb, cands, target, pose, yaw)
        else:
            with self.timers("candidates"):
                scores = candidate_scores(
                    cands.position,
                    cands.distance,
                    cands.surface,
                    pose,
                    yaw,
                    foot=foot,
                    lateral=self.lateral[limb],
                    old_position=None if old is None else old.position,
                    must_advance=must_advance,
                    feet=feet,
                    max_foot_distance=limits,
                    weights=opts.weights,
                    feet_lateral=[self.lateral[k] for k in others],
                    nominal_ahead=self.robot.nominal_ahead[limb],
                    feet_ahead=[self.robot.nominal_ahead[k] for k in others],
                )
                order = candidate_order(scores)
        com = self.robot.com(q)
        ahead, _ = heading(yaw)
        second, fallback, offered = [], [], []
        attempts = 0
        budget = opts.candidates if foot else opts.hand_candidates
        # the projected targets, vectorised, and the checks that need no IK on all of them
        targets = project_positions(self.robot, limb, [cands.surface[j] for j in order], cands.position[order], yaw)
        reject = np.full(len(order), "", dtype=object)
        if old is not None:
            same = np.array([cands.surface[j].label == old.surface for j in order], dtype=bool)
            null = same & (np.linalg.norm(targets - old.position, axis=1) < opts.min_replace_distance)
            reject[null] = "place_null_move"
            if must_advance:
                slow = (targets - old.position) @ ahead < opts.weights.forward_step
                reject[slow & (reject == "")] = "place_no_progress"
        if foot and feet:
            reach = limits + (opts.footsteps.reach_slack if target is not None else 0.0)
            gaps = np.array([np.linalg.norm((targets - f)[:, :2], axis=1) for f in feet])
            far = np.any(gaps > reach[:, None], axis=0)
            reject[far & (reject == "")] = "place_too_far"
        next_foot = None if then is None or then.limb == limb else then.limb
        if foot and target is not None and next_foot is not None and self.kind(next_foot) == LimbRole.FOOT:
            # a stand-in for the planned contact keeps the planned next step (another foot's)
            # in reach: else the next step fails as too far, and only a replan undoes this one
            reach = opts.max_foot_distance + opts.footsteps.reach_slack
            apart = np.linalg.norm((targets - then.contact.position)[:, :2], axis=1) > reach
            reject[apart & (reject == "")] = "place_breaks_next_step"
        tried = np.empty((0, 3))
        strict = not opts.accept_non_robust  # (lenient: a stance without a robust section may serve)
        for i, j in enumerate(order):
            if attempts >= budget or self.deadline.spent:
                break
            if len(tried) and np.min(np.linalg.norm(tried - targets[i], axis=1)) < DISTINCT:
                continue
            if reject[i]:
                self.reject(reject[i], sink)
                continue
            surface = cands.surface[j]
            target, planned = project(self.robot, limb, surface, cands.position[j], yaw)
            witnessed = []  # the stance's witness postures of the footstep stage's hand place
            if guided and i == 0 and not foot and self.witnesses is not None:
                witnessed = self.witnesses.seeds({**remaining, limb: aim})
            if witnessed:  # the footstep stage's place, turned as its witnesses hold it
                target, planned = whole_placement(self.robot, limb, aim), aim
            tried = np.vstack([tried, target.position])
            if self.scenario is not None and patch_obstructions(self.scenario, planned):
                self.reject("place_patch_blocked", sink)
                continue
            stance = {**remaining, limb: planned}
            if foot and strict and not self._feasible_stance(stance, limb, pose, yaw, sink, com, then):
                continue  # no IK for a stance that cannot pass at any CoM
            attempts += 1
            self.counts["candidates"] += 1
            found = self._place_one(
                limb,
                q,
                remaining,
                Candidate(surface, target, planned, cands.index[j]),
                pose,
                yaw,
                sink,
                then,
                reseed=guided and i == 0,
                witnessed=witnessed,
            )
            if found is None:
                continue
            if found.fit is Fit.OK:
                if self._new(offered, found.contacts[limb]):
                    yield found.q, found.contacts, True
            elif found.fit is Fit.SECOND:
                second.append((found.q, found.contacts))
            else:  # Fit.NOT_ROBUST
                rob = self.stability.robustness(found.contacts, self.robot.com(found.q))
                if rob >= 0:  # nominally stable
                    fallback.append((rob, found.q, found.contacts))
        for q_s, contacts_s in second:
            if self._new(offered, contacts_s[limb]):
                yield q_s, contacts_s, True
        if not opts.accept_non_robust:
            return
        for _, q_f, contacts_f in sorted(fallback, key=lambda t: -t[0]):  # stable sort: ties keep the order tried
            if not self.supportable(contacts_f, limb, pose, yaw, then):
                self.reject("place_dead_end", sink)
            elif self._new(offered, contacts_f[limb]):
                yield q_f, contacts_f, False

    def _guided(self, limb: str, cands: Candidates, target: Contact, pose, yaw) -> tuple[Candidates, list[int]]:
        """The candidates of a planned ``target``: the target itself (its IK started from
        the database sample nearest it), then the samples on its surface within
        ``GUIDE_RADIUS`` of it, nearest first (ties: database order)."""
        db = self.dbs[limb]
        if len(cands.index):
            seed = int(cands.index[np.argmin(np.linalg.norm(cands.position - target.position, axis=1))])
        else:
            world = db.position @ yaw_rotation(yaw).T + pose
            seed = int(np.argmin(np.linalg.norm(world - target.position, axis=1)))
        surface = next(s for s in self.supports[self.kind(limb)] if s.label == target.surface)
        d = np.linalg.norm(cands.position - target.position, axis=1)
        near = [j for j in np.lexsort((np.arange(len(d)), d)).tolist() if d[j] <= GUIDE_RADIUS]
        near = [j for j in near if cands.surface[j].label == target.surface]
        guided = Candidates(
            np.concatenate([[seed], cands.index[near]]).astype(int),
            np.vstack([target.position[None], cands.position[near]]),
            np.concatenate([target.rotation[None], cands.rotation[near]]),
            [surface] + [cands.surface[j] for j in near],
            np.concatenate([[0.0], cands.distance[near]]),
        )
        return guided, list(range(len(guided.index)))

    def _feasible_stance(
        self, contacts: dict[str, Contact], limb: str, pose, yaw, sink: Rejections, com, then=None
    ) -> bool:
        """Before any IK, on the planned contact (a foot's target is its whole pose, so the
        IK's contact is this one to 1e-5 m): the stance has a (robust) section, and keeps
        one without the next foot (the static look-ahead). A stance without a section is
        remembered as failed at the current CoM ``com`` (for the failure report)."""
        if len(self.section(contacts)) == 0:
            self.reject("place_no_section", sink)
            sink.note_failed(contacts, com)
            return False
        if not self.supportable(contacts, limb, pose, yaw, then):
            self.reject("place_dead_end", sink)
            return False
        return True

    def _place_one(
        self,
        limb: str,
        q: np.ndarray,
        remaining: dict[str, Contact],
        candidate: Candidate,
        pose,
        yaw,
        sink: Rejections,
        then=None,
        reseed: bool = False,
        witnessed: list | None = None,
    ) -> Placement | None:
        """One ``candidate`` of ``limb`` from posture ``q`` (the other contacts ``remaining``
        held) made exact and checked: its :class:`Placement`, or None (rejected, counted in
        ``sink``). The IK starts from the candidate's database sample and first keeps the
        CoM's xy at ``q``'s, then lets it move; with ``reseed`` (a planned contact: no other
        candidate stands in for it), a failed or colliding result is solved again with the
        CoM free, then from every leg at its reference joints, the root over the feet and
        turned to the stance's heading. ``witnessed``: the witness postures of a hand's planned
        place (:meth:`~planner.witness.Witnesses.seeds`), its IK's next starts."""
        surface, target, planned = candidate.surface, candidate.target, candidate.planned
        L = self.robot.limbs[limb]
        first = q.copy()
        first[list(L.idx_q)] = self.dbs[limb].joints[candidate.sample]
        seeds = [first]
        if reseed:  # every leg at its reference joints and the root turned to the stance's
            # heading, over the feet (the feet held are brought back by the IK)
            legs = q.copy()
            for x in self.robot.feet:
                idx = list(self.robot.limbs[x].idx_q)
                legs[idx] = self.robot.q_ref[idx]
            turn = self.root_rotation({**remaining, limb: planned})
            if turn is not None:
                legs[3:7] = pin.Quaternion(turn).coeffs()
            feet = [c.position for x, c in {**remaining, limb: planned}.items() if self.kind(x) == LimbRole.FOOT]
            legs[:2] = np.mean(feet, axis=0)[:2]
            seeds.append(legs)
        seeds += witnessed or []
        reason = ""
        for q0 in seeds:
            held_moved = q0 is not first  # the legs' seed moved the root and the feet held
            reached = self._reach(limb, q, q0, target, remaining, planned, surface, reseed, held_moved)
            if not isinstance(reached, str):
                break
            reason = reached
        else:
            self.reject(reason, sink)
            return None
        q_new, contacts = reached
        com = self.robot.com(q_new)
        q_ok = q_new if self.stable(contacts, q_new) else self.recentre(q_new, contacts)
        if q_ok is None and self.torque_refused:  # in equilibrium, beyond a motor's limit
            self.reject("place_torque_limited", sink)
            return None
        if q_ok is None:
            self.reject("place_not_robust" if self.stability.e_max > 0 else "place_unstable", sink)
            sink.note_failed(contacts, com)
            return Placement(Fit.NOT_ROBUST, q_new, contacts) if self.options.accept_non_robust else None
        if not self.supportable(contacts, limb, pose, yaw, then):
            self.reject("place_dead_end", sink)
            return None
        if self.liftable(q_ok, contacts, limb, pose, yaw, then):
            return Placement(Fit.OK, q_ok, contacts)
        if self.kind(limb) == LimbRole.HAND:  # the hand turned about its normal as the next lift needs
            turned = self._grasp_for_lift(limb, q_ok, contacts, surface, pose, yaw, then)
            if turned is not None:
                return Placement(Fit.OK, *turned)
        return Placement(Fit.SECOND, q_ok, contacts)

    def _grasp_for_lift(self, hand, q, contacts, surface, pose, yaw, then=None):
        """A grasp of ``hand`` (placed at ``q``: ``contacts[hand]``) from which the next foot
        lifts, when the grasp as made cannot: (q, contacts) or None.

        A hand's target fixes its normal, not its turn about it, and a held hand keeps its
        whole placement: a grasp turned the wrong way locks the arm where the lift needs it
        to reach (the lift's IK then fails: a hand on a wall beside a rolled walkway). So the
        lift is solved with the hand's turn free (its position and normal kept), and the foot
        put back down from that posture with the hand held: the grasp at the turn the lift
        found, checked like any placement (on the surface, collision-free, stable)."""
        nxt = self.next_foot(contacts, hand, pose, yaw, then)
        if nxt is None:
            return None
        remaining = {k: c for k, c in contacts.items() if k != nxt}
        poly = self.section(remaining)
        if len(poly) == 0:
            return None
        centre = eq.polygon.centroid(poly)
        coms = [_near_inside(poly, self.robot.com(q)[:2], centre)[0], centre]
        old, held = contacts[nxt], contacts[hand]
        up = target_of(self.robot, nxt, old, self.options.lift_height)
        grip = target_of(self.robot, hand, held)
        feet = sorted(k for k in remaining if k != hand)
        starts = [(c, q) for c in coms] + [(c, s) for c in coms for s in self._arm_seeds(hand, q)]
        for com, q0 in starts:
            r = self.solve(q0, {nxt: up, hand: grip}, feet, com)
            if not r.success or (q0 is not q and not self.collision_free(r.q, remaining)):
                continue
            down = self.solve(r.q, {nxt: target_of(self.robot, nxt, old)}, sorted(remaining), None)
            if not down.success:
                continue
            contact = contact_of(self.robot, hand, down.q, surface)
            if not on_surface(contact, surface):
                continue
            new = {**contacts, hand: contact}  # the foot back on its place (to the IK's tolerance)
            q_new = self.clear_posture(down.q, new)
            if q_new is None or not self.stable(new, q_new):
                continue
            if self.lift(nxt, q_new, new) is not None:
                return q_new, new
        return None

    def _arm_seeds(self, hand: str, q: np.ndarray) -> Iterator[np.ndarray]:
        """``q`` with ``hand``'s arm at each of its database's first ``GRASP_SEEDS`` samples
        (seeded draws within the joint limits): starts for an IK whose answer from ``q``
        collides (the upper arm against the torso: the arm's local minimum; measured on the
        wall walkway, 10 of 40 such starts gave a free posture where ``q`` gave none), each
        from another branch of the arm's joint space."""
        db = self.dbs.get(hand)
        if db is None:
            return
        idx = list(self.robot.limbs[hand].idx_q)
        for joints in db.joints[:GRASP_SEEDS]:
            out = q.copy()
            out[idx] = joints
            yield out

    def _reach(self, limb, q, q0, target, remaining, planned, surface, again: bool = False, held_moved: bool = False):
        """``limb`` to ``target`` by IK from ``q0`` (``q`` with some joints reseeded; the CoM
        first kept at ``q``'s): (q, contacts) when the contact is made on ``surface`` without
        collision, else why not (``again``: a colliding posture is solved once more with the
        CoM free). ``held_moved``: ``q0`` moved the root or the limbs held, which then keep
        their placements at ``q`` as targets (not "fixed" at ``q0``'s)."""
        targets = {limb: target}
        if held_moved:
            targets.update({x: holding_target(self.robot, x, q) for x in remaining})
        fixed = [] if held_moved else sorted(remaining)
        root = self.root_rotation({**remaining, limb: planned})
        reason = "place_ik_failed"
        # the CoM kept, then free (it may have to move once the new contact is made); with
        # ``reseed`` also when the first posture collides
        for com in (self.robot.com(q)[:2], None):
            r = self.solve(q0, targets, fixed, com, root)
            if not r.success:
                reason = "place_ik_failed"
                continue
            contact = contact_of(self.robot, limb, r.q, surface, planned)
            if not on_surface(contact, surface):
                return "place_off_surface"
            contacts = {**remaining, limb: contact}
            q_new = self.clear_posture(r.q, contacts)
            if q_new is not None:
                return q_new, contacts
            # (a foot's leg against the other leg: the stance's shape, which the footstep stage learns)
            legs = self.kind(limb) == LimbRole.FOOT and self._legs_collide(r.q, contacts)
            reason = "place_legs_collide" if legs else "place_collision"
            if not again:
                break
        return reason

    def _legs_collide(self, q: np.ndarray, contacts: dict[str, Contact]) -> bool:
        """Whether a pair colliding at ``q`` is the robot against itself, a leg against a leg
        (both geometries hang from joints of foot limbs)."""
        if self._leg_geometries is None:
            joints = {self.robot.model.getJointId(j) for x in self.robot.feet for j in self.robot.limbs[x].joints}
            objs = self.robot.collision_model.geometryObjects
            self._leg_geometries = frozenset(o.name for o in objs if o.parentJoint in joints)
        pairs = self.collisions.colliding_pairs(q, [(limb, c.surface) for limb, c in contacts.items()])
        return any(a in self._leg_geometries and b in self._leg_geometries for a, b in pairs)

    @staticmethod
    def _new(offered: list, contact: Contact) -> bool:
        """True (and remembered) unless a placement within ``ALTERNATIVE`` on the same
        surface was already offered at this key pose."""
        if any(s == contact.surface and np.linalg.norm(p - contact.position) < ALTERNATIVE for s, p in offered):
            return False
        offered.append((contact.surface, contact.position))
        return True

    # -- a whole move ------------------------------------------------------------------------------
    def steps(
        self,
        limb: str,
        kind: str,
        q: np.ndarray,
        contacts: dict[str, Contact],
        pose,
        yaw,
        sink: Rejections,
        again: bool = False,
        target=None,
        then=None,
    ):
        """The ways to make move ``kind`` of ``limb`` at this key pose: lists of new states
        (``again``: the limb moved last, its step must advance; ``target``: the staged
        search's planned :class:`~planner.footsteps.Footstep` of this limb, tried first;
        ``then``: the planned footstep after it, whose foot the look-ahead lifts)."""
        if kind == "release":
            states = self.release(limb, q, contacts)
            if states is None:
                sink["release_failed"] += 1
            else:
                yield states
            return
        head: list[State] = []
        if kind == "step":
            lifted = self.lift(limb, q, contacts)
            if lifted is None:
                sink["lift_failed"] += 1
                return
            q, remaining = lifted
            head.append(self.state("lift", limb, q, remaining, True))
        else:
            remaining = dict(contacts)
        old = contacts.get(limb)
        must_advance = again and kind == "step" and old is not None and target is None
        if target is not None:
            yaw = target.yaw
        planned = None if target is None else target.contact
        for q_new, new_contacts, robust in self.placements(
            limb, q, remaining, pose, yaw, old, sink, must_advance, planned, then
        ):
            yield head + [self.state("place", limb, q_new, new_contacts, robust)]
