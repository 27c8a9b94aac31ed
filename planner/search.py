"""The contact search: depth-first over moves along the key poses, with budgets.

At key pose ``k`` the moves of :func:`~planner.ranking.move_order` are tried in order;
the first that yields new states is followed to key pose ``k + 1`` (a hand's grasp,
regrasp or release keeps the key pose, so that the feet still step there, each hand
moving at most once per key pose). When nothing below a move succeeds, the next
alternative is tried (backtracking). A key pose where no move is found may be skipped
twice in a row. The search stops at the goal, or when a budget is spent: contact
changes (``search_budget``), IK solves (``work_budget``), or the wall-clock guard
(``time_budget``). The decisions count work, never seconds, so that a seed gives the same
plan on every machine; only the guard depends on the machine. The search keeps the deepest
branch and, per key pose, why candidates were rejected, so that a failure is explained.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable

import numpy as np

from robots import LimbRole

from .headings import wrap_angle
from .moves import Deadline, Moves, Rejections
from .options import PlannerOptions
from .plan import State
from .ranking import move_order

log = logging.getLogger("planner")

#: the share of the work budget (IK solves) given to the first pass (the ranking's lead foot)
LEAD_PASS = 0.5

#: a hand move (grasp, regrasp, release) offers this many alternatives for backtracking:
#: a hand elsewhere on the same rail rarely changes what the feet can do
HAND_ALTERNATIVES = 1
#: a planned footstep offers this many realisations for backtracking (1: its planned contact,
#: or the first candidate near it that passes): past that, the staged search bans the step
#: and plans again from the realised contacts
GUIDED_ALTERNATIVES = 1


class Search:
    """One depth-first contact search (its budgets, deepest branch and rejections)."""

    def __init__(
        self,
        moves: Moves,
        schedule: list[tuple[np.ndarray, float]],
        n_poses: int,
        at_goal: Callable[[dict], bool],
        deadline: Deadline,
        options: PlannerOptions,
        guide: dict | None = None,
    ) -> None:
        self.moves, self.schedule, self.n_poses = moves, schedule, n_poses
        #: schedule index -> the planned :class:`~planner.footsteps.Footstep` of that key
        #: pose (the staged search): its limb steps first, onto its contact
        self.guide = dict(guide or {})
        self.at_goal, self.deadline, self.options = at_goal, deadline, options
        self.kinds = {x: moves.kind(x) for x in options.limbs_of(moves.robot) if x in moves.robot.limbs}
        self.limbs = tuple(self.kinds)
        #: the longest branch of states met, and the key pose of its last move
        self.deepest: list[State] = []
        self.deepest_pose = -1
        self._deepest_hand = False
        #: key pose index -> why candidates were rejected there (summed over visits)
        self.rejections: dict[int, Rejections] = {}
        self.key_pose_seconds: list[float] = []
        self.backtracks = 0
        self.key_poses = 0
        self._t0 = time.monotonic()
        self._pass_end = math.inf  # in IK solves (deadline.work_done)
        self._swap_lead = False

    def run(self, q: np.ndarray, contacts: dict) -> list[State] | None:
        """The states after the start state up to the goal, or None.

        Two passes: the first with the ranking's lead foot, for half the work budget (IK
        solves: a count, so that the switch happens at the same point on every machine); then,
        when it failed, one with the other foot first. Which foot reaches a block first
        is fixed at the start of a walk and undone by backtracking only after every
        alternative of every later step: restarting on the other foot is the cheap way to
        try the other parity.
        """
        self.deadline.restart()
        self._pass_end = self.deadline.work_done + LEAD_PASS * (self.deadline.work - self.deadline.work_done)
        rest = self._search(q, contacts, 0, 0, (), frozenset())
        if rest is not None or self.deadline.exhausted or self.guide:
            return rest  # (a guided search's lead foot is the plan's)
        log.info("  no plan with the first lead foot; again with the other one")
        self._pass_end = math.inf
        self._swap_lead = True
        return self._search(q, contacts, 0, 0, (), frozenset())

    def _stop(self) -> bool:
        return self.deadline.exhausted or self.deadline.work_done >= self._pass_end

    def _record(self, k: int) -> Rejections:
        return self.rejections.setdefault(k, Rejections())

    def _search(self, q, contacts, k: int, skipped: int, prefix: tuple, hands_moved: frozenset) -> list | None:
        if k >= self.n_poses and self.at_goal(contacts):
            return []
        if k >= len(self.schedule) or self._stop():
            return None
        pose, yaw = self.schedule[k]
        t_pose = time.perf_counter()
        self.key_poses += 1
        sink = self._record(k)
        held = {x: c.position for x, c in contacts.items()}
        feet_yaw = self.moves.feet_heading(contacts)
        turn = None if feet_yaw is None else wrap_angle(yaw - feet_yaw)
        last = prefix[-1].moving if prefix else None
        order = move_order(
            self.limbs,
            self.kinds,
            held,
            pose,
            yaw,
            last=last,
            hand_policy=self.options.hand_policy,
            weights=self.options.weights,
            feet_yaw=turn,
            nominal_ahead=self.moves.robot.nominal_ahead,
        )
        planned = self.guide.get(k)
        if planned is not None:
            order = self._guided_order(order, planned, held)
        if self._swap_lead and not prefix:  # the other foot leads
            feet_first = [m for m in order if m.kind == "step" and self.kinds[m.limb] == LimbRole.FOOT]
            if len(feet_first) >= 2:
                i, j = order.index(feet_first[0]), order.index(feet_first[1])
                order[i], order[j] = order[j], order[i]
        for move in order:
            hand = self.kinds[move.limb] == LimbRole.HAND
            if hand and move.limb in hands_moved:
                continue
            alternatives = 0
            again = move.limb == last
            target, then = self._planned_targets(k, planned, move, hand)
            extra = () if target is None else (target, then)  # (a Moves without a plan takes no target)
            at = pose
            if planned is not None and planned.hand and hand and move.kind == "grasp":
                at = self._over_staying_foot(pose, planned, contacts)
            for new_states in self.moves.steps(move.limb, move.kind, q, contacts, at, yaw, sink, again, *extra):
                self.deadline.spend()
                alternatives += 1
                self.key_pose_seconds.append(time.perf_counter() - t_pose)
                branch = prefix + tuple(new_states)
                if len(branch) > len(self.deepest):
                    self.deepest, self.deepest_pose, self._deepest_hand = list(branch), k, hand
                end = new_states[-1]
                where = end.contacts[move.limb].surface if move.limb in end.contacts else "(free)"
                log.info(
                    "key pose %d of %d%s: %s %s -> %s%s  [%d states, %.1f s]",
                    self.pose_index(k),
                    self.n_poses,
                    f" (goal attempt {k - self.n_poses + 2})" if k >= self.n_poses else "",
                    move.kind,
                    move.limb,
                    where,
                    "" if end.robust else " (not robust)",
                    len(branch),
                    time.monotonic() - self._t0,
                )
                if hand:
                    rest = self._search(end.q, end.contacts, k, skipped, branch, hands_moved | {move.limb})
                else:
                    rest = self._search(end.q, end.contacts, k + 1, 0, branch, frozenset())
                if rest is not None:
                    return new_states + rest
                if self._stop():
                    return None
                self.backtracks += 1
                log.info(
                    "  backtrack: no way on after this move at key pose %d (%d states kept, %d changes and "
                    "%d IK solves of budget left)",
                    k + 1,
                    len(prefix),
                    self.deadline.changes,
                    self.deadline.work - self.deadline.work_done,
                )
                t_pose = time.perf_counter()
                if hand and alternatives >= HAND_ALTERNATIVES:
                    break
                if planned is not None and alternatives >= GUIDED_ALTERNATIVES:
                    break  # a planned step that dead-ends: the footsteps are planned again
        self.key_pose_seconds.append(time.perf_counter() - t_pose)
        if skipped < 2 and planned is None:  # no move here (or none after a hand move): the next key pose
            return self._search(q, contacts, k + 1, skipped + 1, prefix, frozenset())
        return None

    def _guided_order(self, order: list, planned, held: dict) -> list:
        """The moves at a planned key pose: the planned foot's step, then a held hand's
        regrasp or release (they may free the step). A free hand grasps first where the plan
        says the stance needs a hand and none holds, or under the "reachable" policy; else
        never (a grasp after a failed step only multiplies the branches)."""
        hand_moves = [m for m in order if self.kinds[m.limb] == LimbRole.HAND]
        grasps = [m for m in hand_moves if m.kind == "grasp"]
        held_moves = [m for m in hand_moves if m.kind != "grasp"]  # a held hand's regrasp or release
        step = [m for m in order if m.limb == planned.limb and m.kind == "step"]
        holding = any(self.kinds[x] == LimbRole.HAND for x in held)
        if (planned.hand and not holding) or self.options.hand_policy == "reachable":
            return grasps + step + held_moves
        return step + held_moves + (grasps if planned.hand else [])

    def _planned_targets(self, k: int, planned, move, hand: bool) -> tuple:
        """(target, then) of ``move`` at planned key pose ``k``: the planned foot's step is
        its footstep, followed by the next one; a grasp the plan placed (``planned.grasp``)
        aims at that place, followed by the planned step (whose foot the look-ahead lifts:
        the hand must hold without it); else (None, None)."""
        if planned is None:
            return None, None
        if not hand and move.limb == planned.limb:
            return planned, self.guide.get(k + 1)
        if hand and move.kind == "grasp" and planned.grasp is not None and planned.grasp[0] == move.limb:
            aim = dataclasses.replace(planned, limb=move.limb, contact=planned.grasp[1], grasp=None)
            return aim, dataclasses.replace(planned, grasp=None)
        return None, None

    def _over_staying_foot(self, pose: np.ndarray, planned, contacts: dict) -> np.ndarray:
        """Where a grasp before the planned step looks for its hand: the root over the foot
        that stays while the planned one swings (the hand must hold that single support)."""
        stay = [c.position for x, c in contacts.items() if x != planned.limb and self.kinds[x] == LimbRole.FOOT]
        if not stay:
            return pose
        out = np.array(pose, float)
        out[:2] = stay[0][:2]
        return out

    def blocking_step(self) -> int | None:
        """The planned key pose the deepest branch could not pass (guided search), or None."""
        k = self.blocking_pose()
        return k if k in self.guide else None

    def pose_index(self, k: int) -> int:
        """The key pose of schedule entry ``k`` (from 0): the attempts at the goal, after the
        last key pose, are that key pose's."""
        return min(k, self.n_poses - 1)

    def blocking_pose(self) -> int:
        """Where the search stalled: the key pose after the deepest branch's last move, or
        that move's own key pose when it was a hand's (a hand move keeps the key pose)."""
        return min(self.deepest_pose + (0 if self._deepest_hand else 1), len(self.schedule) - 1)
