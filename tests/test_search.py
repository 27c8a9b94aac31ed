"""The search stage on its own: depth-first order, backtracking, budgets, hand moves.

A stub world replaces IK and equilibrium: limbs live on a line, a key pose is a position
x, a foot behind the key pose steps to x + 0.1 (the alternatives the stub offers), and a
branch may be declared a dead end, so that the search's own logic is what is tested.
"""

from dataclasses import dataclass

import numpy as np

import planner
from planner.footsteps import Footstep
from planner.moves import Deadline
from planner.plan import Contact, State
from planner.search import GUIDED_ALTERNATIVES, Search


@dataclass(frozen=True)
class Limb:
    kind: str


class Robot:
    limbs = {"left_leg": Limb("foot"), "right_leg": Limb("foot"), "left_arm": Limb("hand"), "right_arm": Limb("hand")}
    nominal_ahead = dict.fromkeys(limbs, 0.0)


def contact(x, y=0.0):
    p = np.array([x, y, 0.0])
    return Contact("ground", p, np.eye(3), 0.5, np.tile(p, (4, 1)))


class Moves:
    """Steps a limb to the key pose + 0.1 (alternatives: + 0.1, + 0.2); ``dead`` lists
    (key pose x, limb, alternative) whose branch yields nothing afterwards."""

    robot = Robot()

    def __init__(self, dead=(), grasp=False):
        self.dead, self.grasp, self.calls, self.targets, self.thens = set(dead), grasp, [], [], []

    def kind(self, limb):
        return self.robot.limbs[limb].kind

    def feet_heading(self, contacts):
        return 0.0  # every stub contact faces +x

    def steps(self, limb, kind, q, contacts, pose, yaw, sink, again=False, target=None, then=None):
        self.calls.append((round(float(pose[0]), 2), kind, limb))
        if target is not None and q[0] != "dead":  # a planned step: the planned contact, then one 5 cm on
            self.targets.append((limb, float(target.contact.position[0])))
            self.thens.append(then)
            for alt, dx in enumerate((0.0, 0.05)):
                new = dict(contacts)
                new[limb] = contact(target.contact.position[0] + dx, target.contact.position[1])
                dead = (round(float(pose[0]), 2), limb, alt) in self.dead
                q_new = np.array(["dead" if dead else "ok"], dtype=object)
                yield [State("place", limb, q_new, np.zeros(3), new, 10.0, 0.1, True)]
            return
        if any(q[0] == d for d in ("dead",)):
            return
        if kind == "grasp" and not self.grasp:
            sink["no_grasp"] += 1
            return
        if kind == "release":
            return
        for alt, dx in enumerate((0.1, 0.2)):
            new = dict(contacts)
            new[limb] = contact(pose[0] + dx, contacts[limb].position[1] if limb in contacts else 0.3)
            dead = (round(float(pose[0]), 2), limb, alt) in self.dead
            q_new = np.array(["dead" if dead else "ok"], dtype=object)
            yield [State("place", limb, q_new, np.zeros(3), new, 10.0, 0.1, True)]


def run(moves, poses, seconds=60.0, changes=100, policy="never", goal=0.35):
    schedule = [(np.array([x, 0.0, 0.9]), 0.0) for x in poses]
    options = planner.PlannerOptions(hand_policy=policy)

    def at_goal(c):
        return all(c[f].position[0] >= goal for f in ("left_leg", "right_leg"))

    search = Search(moves, schedule, len(poses), at_goal, Deadline(changes, seconds), options)
    start = {"left_leg": contact(0.0, 0.1), "right_leg": contact(0.0, -0.1)}
    return search, search.run(np.array(["ok"], dtype=object), start)


def test_feet_alternate_along_the_key_poses_to_the_goal():
    search, states = run(Moves(), [0.1, 0.2, 0.3], goal=0.3)
    assert [s.moving for s in states] == ["left_leg", "right_leg", "left_leg"]
    assert search.backtracks == 0 and search.key_poses == 3
    # a goal one key pose too far: the search backtracks into the second alternatives
    search, states = run(Moves(), [0.1, 0.2, 0.3], goal=0.35)
    assert states is not None and search.backtracks > 0
    assert min(states[-1].contacts[f].position[0] for f in ("left_leg", "right_leg")) >= 0.35


def test_a_dead_end_backtracks_to_the_next_alternative():
    moves = Moves(dead={(0.2, "right_leg", 0)})
    search, states = run(moves, [0.1, 0.2, 0.3])
    assert states is not None and search.backtracks >= 1
    second = [s for s in states if s.moving == "right_leg"][0]
    assert second.contacts["right_leg"].position[0] == 0.2 + 0.2  # the second alternative


def test_a_spent_budget_stops_the_search_and_keeps_the_deepest_branch():
    search, states = run(Moves(), [0.1, 0.2, 0.3, 0.4, 0.5], changes=2, goal=10.0)
    assert states is None and len(search.deepest) == 2
    search, states = run(Moves(), [0.1, 0.2], seconds=0.0)
    assert states is None and search.deepest == []


def test_a_grasp_keeps_the_key_pose_and_each_hand_moves_once_there():
    moves = Moves(grasp=True)
    search, states = run(moves, [0.1, 0.2, 0.3], policy="reachable")
    assert states is not None
    kinds = [(s.moving, round(float(s.contacts[s.moving].position[0]), 2)) for s in states]
    # at the first key pose both hands grasp, then a foot steps at the same pose
    assert kinds[:3] == [("left_arm", 0.2), ("right_arm", 0.2), ("left_leg", 0.2)]
    first_pose = [c for c in moves.calls if c[0] == 0.1]
    assert sum(1 for c in first_pose if c[1] == "grasp") == 2


def test_the_time_budget_counts_from_the_search_start():
    """What happens before the search (on a fresh install the start state's test compiles
    the kernels, about 35 s) does not spend its time budget."""
    schedule = [(np.array([x, 0.0, 0.9]), 0.0) for x in (0.1, 0.2, 0.3)]
    deadline = Deadline(100, 0.5)
    deadline.start -= 10.0  # ten seconds went by before the search began
    search = Search(
        Moves(), schedule, 3, lambda c: c["left_leg"].position[0] >= 0.3, deadline, planner.PlannerOptions()
    )
    start = {"left_leg": contact(0.0, 0.1), "right_leg": contact(0.0, -0.1)}
    assert search.run(np.array(["ok"], dtype=object), start) is not None


def guided(moves, plan, goal=0.35, grasps=None):
    """A search along planned footsteps ``plan`` ((limb, x, y) per key pose); ``grasps``:
    key pose -> (hand, Contact) where the plan says a hand must hold."""
    grasps = grasps or {}
    schedule = [(np.array([x, 0.0, 0.9]), 0.0) for _, x, _ in plan]
    guide = {k: Footstep(limb, contact(x, y), 0.0, k, -1, grasps.get(k)) for k, (limb, x, y) in enumerate(plan)}

    def at_goal(c):
        return all(c[f].position[0] >= goal for f in ("left_leg", "right_leg"))

    search = Search(moves, schedule, len(plan), at_goal, Deadline(100, 60.0), planner.PlannerOptions(), guide=guide)
    start = {"left_leg": contact(0.0, 0.1), "right_leg": contact(0.0, -0.1)}
    return search, search.run(np.array(["ok"], dtype=object), start)


def test_a_guided_search_makes_the_planned_steps_onto_the_planned_contacts():
    plan = [("right_leg", 0.2, -0.1), ("left_leg", 0.4, 0.1), ("right_leg", 0.45, -0.1)]
    moves = Moves()
    search, states = guided(moves, plan, goal=0.4)
    assert states is not None
    assert [(s.moving, float(s.contacts[s.moving].position[0])) for s in states] == [(a, x) for a, x, _ in plan]
    assert moves.targets == [(a, x) for a, x, _ in plan]  # each planned step got its target


def test_a_planned_step_that_dead_ends_is_named_after_its_alternatives():
    """The second planned step's realisations dead-end: the search gives up there (the
    staged search then bans it and plans again) instead of wandering off the plan."""
    plan = [("right_leg", 0.2, -0.1), ("left_leg", 0.4, 0.1), ("right_leg", 0.6, -0.1)]
    moves = Moves(dead={(0.4, "left_leg", 0), (0.4, "left_leg", 1)})
    search, states = guided(moves, plan, goal=0.6)
    assert states is None
    assert search.blocking_step() == 2  # the step after the dead branch's last state
    # the step is tried once under each realisation of the first step (GUIDED_ALTERNATIVES
    # of them: the staged search replans rather than backtracks), no more
    assert moves.targets.count(("left_leg", 0.4)) == GUIDED_ALTERNATIVES


def test_a_planned_grasp_aims_at_the_plan_s_hand_place_before_the_step():
    """The plan says the second step needs the left hand at x = 0.5: the hand grasps there
    first (its look-ahead lifts the planned foot), then the foot steps."""
    plan = [("right_leg", 0.2, -0.1), ("left_leg", 0.4, 0.1), ("right_leg", 0.45, -0.1)]
    moves = Moves(grasp=True)
    search, states = guided(moves, plan, goal=0.4, grasps={1: ("left_arm", contact(0.5, 0.4))})
    assert states is not None
    assert [s.moving for s in states[:3]] == ["right_leg", "left_arm", "left_leg"]
    assert states[1].contacts["left_arm"].position[0] == 0.5
    assert moves.targets[:3] == [("right_leg", 0.2), ("left_arm", 0.5), ("left_leg", 0.4)]
    then = moves.thens[1]  # the grasp's look-ahead: the planned step, its foot lifted
    assert then.limb == "left_leg" and not then.hand
