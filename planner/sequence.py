"""Stages 2-4 put together: from a scenario to a :class:`~planner.plan.Plan`.

The root path (:mod:`planner.root_path`) gives key poses every ``step_length`` m, each
with a heading (turns sharper than ``max_turn_deg`` get key poses that turn in place);
the limb databases (:mod:`planner.limb_db`) give contact candidates; the moves
(:mod:`planner.moves`) make them exact and test them; the search (:mod:`planner.search`)
strings moves together to the goal within its budgets. Every state is tested, so the
whole sequence is in (robust) static equilibrium when every state says ``robust``;
in strict robust mode (the default) every state does. Progress goes to the ``planner``
logger (INFO), one line per contact change.
"""

from __future__ import annotations

import dataclasses
import logging
import time

import numpy as np
import pinocchio as pin

import equilibrium as eq
from robots import CollisionChecker, LimbRole, Robot
from scenarios import Scenario

from .explain import StanceBounds, feet_alone_cannot_balance, lone_foot_cannot_balance, no_robust_stance
from .footsteps import Footstep, FootstepPlanner, Guide, NoFootsteps
from .goal import HEIGHT_TOLERANCE, goal_miss
from .headings import frame_yaw, mean_yaw, yaw_rotation
from .limb_db import LimbDatabase
from .moves import Deadline, MoveContext, Moves
from .options import PlannerOptions
from .plan import Plan
from .root_path import GRID_CELL, RootValidity, plan_root_path, with_turns
from .search import Search
from .settings import Settings, resolve, scenario_of
from .stability import Stability, limb_error_scale
from .start import start_contacts
from .timing import Timers
from .witness import Witnesses
from .world import World

log = logging.getLogger("planner")

#: The staged search plans the footsteps at most this many times again (whatever its progress).
MAX_REPLANS = 20


def unreachable_goal(scenario: Scenario, validity: RootValidity) -> str | None:
    """Why no plan can reach the goal whatever the search does (its height), or None."""
    goal = np.asarray(scenario.goal.position, float)
    floor = goal[2] - scenario.root_height
    h = validity.height(goal[:2])
    if h is None:
        return f"the goal {goal.round(3).tolist()} has no support surface under it"
    if abs(h - floor) > HEIGHT_TOLERANCE:
        gap = floor - h  # > 0: the goal floats, < 0: it sinks
        return (
            f"the goal {goal.round(3).tolist()} {'floats' if gap > 0 else 'sinks'} {abs(gap):.2f} m "
            f"{'above' if gap > 0 else 'below'} its root height over the surface under it (the scenario's "
            f"root_height parameter, {scenario.root_height:g} m; tolerance {HEIGHT_TOLERANCE:g} m): "
            f"set root_height to {goal[2] - h:.4g} m, or move the goal by {-gap:+.2f} m in z"
        )
    return None


def _failure_reason(search: Search, stability: Stability, why: str, n_states: int, validity: RootValidity) -> str:
    """One line: what stopped the search, where, and why candidates were rejected there."""
    k = search.blocking_pose()
    rej = search.rejections.get(k)
    k = search.pose_index(k)
    parts = [f"{why}; deepest branch {n_states} states, blocked at key pose {k} of {search.n_poses} (from 0)"]
    robot = search.moves.robot
    feet = feet_alone_cannot_balance(robot, search.schedule[: search.n_poses], k, validity, stability.generators)
    if feet is not None:  # a fact an LP shows, whatever the search did: said first
        j, labels, best = feet
        parts.insert(
            0,
            f"no stance of feet alone balances within reach of key pose {j} on {', '.join(labels)} "
            f"(an LP over those faces, at any CoM: best {best:.1f} N)",
        )
    elif len(robot.feet) == 2:  # (a biped's step leaves one foot alone)
        lone = lone_foot_cannot_balance(robot, search.schedule[k], validity, stability.generators)
        if lone:
            parts.append(
                "a foot alone cannot balance on "
                + ", ".join(
                    f"{label} (an LP over its face in reach, at any CoM: best {best:.1f} N)" for label, best in lone
                )
            )
    if stability.e_max > 0 and rej is not None and rej.failed:
        value = rej.best(stability)
        best = f"best {value:.1f} N" if value is not None else "none nominally stable"
        parts.append(f"no stance at key pose {k} reaches e_max {stability.e_max:g} N: {best}")
    if rej:
        parts.append("rejected there: " + ", ".join(f"{r} {n}" for r, n in sorted(rej.items(), key=lambda t: -t[1])))
    return "goal not reached: " + "; ".join(parts)


#: The staged search's footstep stage turns to witness postures (:mod:`planner.witness`)
#: after this many failed attempts whose failing step or one before it was planned with a
#: hand's place (the posts' ramp crosses after one or two such replans with the database's
#: reach test, in 12 contact changes; with witnesses from the first, in 29).
WITNESS_AFTER = 2


def _staged(
    robot, scenario, stability, validity, dbs, options, supports, path, q, contacts, moves, deadline, at_goal, staged
):
    """The staged search: footsteps first (:class:`~planner.footsteps.FootstepPlanner`), then
    the whole-body moves along them. Where a planned step cannot be made, it is banned, the
    states made up to the last whole stance before it are kept, and the footsteps are planned
    again from there (the realised contacts, not the planned ones); when no footsteps are
    found from there, again from the start (a restart: an early foothold may be what dead-
    ends later). Until ``options.restarts`` replans in a row keep no more states than the
    best attempt (a replan that gets farther starts the count again), at most
    ``MAX_REPLANS`` in all. Accepting non-robust states, the footsteps are planned at
    e_max 0 (the moves still prefer robust states). Returns (states after the start or None,
    the last guided search or None, its key pose count)."""
    banned: set = set()
    search, n = None, len(path.points)
    prefix: list = []
    steps_made: list = []  # the footsteps the kept states realise, in order
    q_at, contacts_at = q, contacts
    if options.accept_non_robust and stability.e_max > 0:  # footsteps need stances that balance (e_max 0)
        stability = Stability(stability.method, 0.0, stability.generators, stability.mass, stability.limb_scale)
    with moves.timers("footsteps"):
        footsteps = FootstepPlanner(robot, scenario, stability, validity, dbs, options, supports, path.points)
    witnesses = Witnesses(robot, stability, scenario, options.lift_height, moves.collision_free)
    moves.witnesses = witnesses
    best, stalls, hand_failures = 0, 0, 0
    for attempt in range(MAX_REPLANS + 1):
        if stalls > options.restarts:
            break
        with moves.timers("footsteps"):
            steps = footsteps.plan(contacts_at, at_goal, banned)
        staged["footstep_expansions"] += steps.expansions
        if isinstance(steps, NoFootsteps):
            log.info(
                "  footsteps: none found (%s after %d stances; %.2f of %.2f m along the root path; refused: %s)",
                "every stance expanded" if steps.exhausted else "expansion budget spent",
                steps.expansions,
                steps.progress,
                steps.length,
                steps.blocked,
            )
            staged["footsteps_exhausted"] = int(steps.exhausted)
            if not prefix:
                return None, search, n
            prefix, steps_made, q_at, contacts_at = [], [], q, contacts  # from the start again
            staged["restarts"] += 1
            stalls += 1
            continue
        staged["footstep_sections"] += steps.sections
        log.info(
            "  footsteps: %d steps (%d stances expanded)%s",
            len(steps.steps),
            steps.expansions,
            f", attempt {attempt + 1}" if attempt else "",
        )
        schedule, guide = footstep_schedule(steps.steps, validity, robot, options, contacts_at)
        deadline.changes = options.search_budget  # each attempt its own contact changes; work and time are shared
        search = Search(moves, schedule, len(steps.steps), at_goal, deadline, options, guide=guide)
        n = len(steps.steps)
        with moves.timers("search"):
            rest = search.run(q_at, contacts_at)
        if rest is not None:
            return prefix + rest, search, n
        if deadline.spent:
            return None, search, n
        k = search.blocking_step()
        if k is None:
            return None, search, n
        step = guide[k]
        banned.add(step.ban)
        hand_failures += any(x.grasp is not None for x in steps.steps[: k + 1])
        if footsteps.witnesses is None and hand_failures >= WITNESS_AFTER:
            # steps the hand's place was planned for failed: from now on the footstep stage
            # keeps only hand places with witness postures (slower, and exact where the
            # database's reach test is not: a walkway that only a wall can hold)
            footsteps.use_witnesses(witnesses)
            staged["witnesses"] = 1
        if search.rejections.get(k, {}).get("place_legs_collide"):  # the stance's legs collided
            stay = _feet_before(guide, k, contacts_at, robot)[next(f for f in robot.feet if f != step.limb)]
            footsteps.learn_clash(step.limb, step.contact, step.yaw, stay.contact, stay.yaw)
            staged["leg_clashes"] += 1
        staged["restarts"] += 1
        kept = _whole_stances(search.deepest, robot)
        made = [guide[i] for i in range(sum(s.kind == "place" and s.moving in robot.feet for s in kept))]
        rejected = search.rejections.get(k, {})
        if rejected.get("lift_failed") and not any(r.startswith("place") for r in rejected):
            # the foot could not even be lifted: the stance before is what fails; ban the step
            # that made it and go back one stance (into the states kept before, if need be)
            if made:
                before = made.pop()
                kept = _whole_stances(_without_last_step(kept, robot), robot)
            elif steps_made:  # back into the states kept before: this attempt's are dropped
                before = steps_made.pop()
                prefix = _whole_stances(_without_last_step(prefix, robot), robot)
                q_at, contacts_at = (prefix[-1].q, prefix[-1].contacts) if prefix else (q, contacts)
                kept, made = [], []
            else:
                before = None
            if before is not None:
                banned.add(before.ban)
        log.info(
            "  footstep %d (%s onto %s) could not be made: banned; %d states kept, footsteps planned again",
            k,
            step.limb,
            step.contact.surface,
            len(prefix) + len(kept),
        )
        if kept:
            prefix += kept
            steps_made += made
            q_at, contacts_at = kept[-1].q, kept[-1].contacts
        reached = len(prefix) + len(search.deepest) - len(kept)  # the states this attempt got to
        stalls = 0 if reached > best else stalls + 1
        best = max(best, reached)
    return None, search, n


def _without_last_step(states: list, robot) -> list:
    """``states`` without their last foot step (from its lift on)."""
    for i in range(len(states) - 1, -1, -1):
        if states[i].kind == "lift" and states[i].moving in robot.feet:
            return list(states[:i])
    return []


def _whole_stances(states: list, robot) -> list:
    """``states`` up to the last one where every foot is in contact (a whole stance)."""
    for i in range(len(states) - 1, -1, -1):
        if all(f in states[i].contacts for f in robot.feet) and states[i].kind == "place":
            return list(states[: i + 1])
    return []


def _start_footsteps(start: dict, robot) -> dict:
    """The feet of the ``start`` contacts as footsteps (limb -> :class:`Footstep`)."""
    return {x: Footstep(x, c, frame_yaw(c.rotation), None, None) for x, c in start.items() if x in robot.feet}


def _feet_before(guide: dict, k: int, start: dict, robot) -> dict:
    """Each foot's planned footstep before footstep ``k`` of ``guide`` (the ``start`` contacts
    as footsteps where none moved yet)."""
    feet = _start_footsteps(start, robot)
    for i in range(k):
        feet[guide[i].limb] = guide[i]
    return feet


def footstep_schedule(steps, validity, robot, options, start: dict) -> tuple[list, dict]:
    """Key poses of planned footsteps (from the ``start`` contacts): each at the midpoint of
    the stance the step makes (the root at the robot's root height above the support there,
    else above the feet's mean height), headed as the feet's mean; then the goal attempts;
    and the guide (schedule index -> footstep)."""
    feet = _start_footsteps(start, robot)
    schedule, guide = [], {}
    for k, step in enumerate(steps):
        feet[step.limb] = step
        held = list(feet.values())
        xy = np.mean([f.contact.position[:2] for f in held], axis=0)
        root = validity.root_or(xy, np.mean([f.contact.position[2] for f in held]) + robot.root_height)
        yaw = mean_yaw([f.yaw for f in held])
        schedule.append((root, yaw))
        guide[k] = step
    schedule += [schedule[-1]] * options.max_key_pose_attempts
    return schedule, guide


def plan(
    scenario: Scenario | str,
    robot: Robot,
    *,
    method: str | None = None,
    e_max: float | None = None,
    seed: int = 0,
    options: PlannerOptions | None = None,
    progress: bool = False,
    tests: list | None = None,
) -> Plan:
    """Plan a contact sequence from the scenario's start to its goal.

    Args:
        scenario: the environment, or a built-in's name (its layout drawn with ``seed``, as
            the command line does) or a scenario file's path. robot: the robot.
        method: a registered equilibrium method (None: ``planner.settings.DEFAULT_METHOD``).
        e_max: robust force-error bound, N (None: the scenario's ``e_max``, else 0).
        seed: seeds every random choice (root path, databases): same seed, same plan.
        options: :class:`PlannerOptions` (None: the defaults with the scenario's suggested
            hand policy and hand faces). The settings are resolved as the command line
            resolves them (:func:`planner.settings.resolve`), so ``plan(scenario, robot)``
            is ``python -m planner plan`` on the same scenario and seed.
        progress: log the search at INFO on the ``planner`` logger (to stderr when no
            handler is configured).
        tests: when a list, every equilibrium test of the search is appended to it as
            ``(ContactSet, com, verdict)`` (for replaying them through other methods).

    Returns a :class:`Plan` whose ``status`` is "success" or "failure" (with a reason that
    names the blocking key pose, the best robustness found there and the rejections).
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if e_max is not None and (
        isinstance(e_max, bool) or not (isinstance(e_max, (int, float)) and np.isfinite(e_max) and e_max >= 0)
    ):
        raise ValueError(f"e_max must be a finite number >= 0 (N) or None (the scenario's), got {e_max!r}")
    scenario = scenario_of(scenario, int(seed))
    settings, options = resolve(scenario, method=method, e_max=e_max, seed=int(seed), options=options)
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a robots.Robot, got {type(robot).__name__}")
    limbs = options.limbs_of(robot)
    unknown = [x for x in limbs if x not in robot.limbs]
    if unknown:
        raise ValueError(f"options.limbs: unknown limb(s) {unknown}; the robot has {', '.join(robot.limbs)}")
    if not all(f in limbs for f in robot.feet):
        raise ValueError(f"options.limbs must include every foot {robot.feet}, got {limbs}")
    options = dataclasses.replace(options, limbs=limbs)
    if progress and not log.handlers and not logging.getLogger().handlers:
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("%(message)s"))
        log.addHandler(handler)
    previous = log.level
    if progress:
        log.setLevel(logging.INFO)
    try:
        return _plan(scenario, robot, settings, options, tests)
    finally:
        log.setLevel(previous)


def _plan(scenario, robot, settings: Settings, options: PlannerOptions, tests) -> Plan:
    t_start = time.perf_counter()
    timers = Timers()
    rng = np.random.default_rng(settings.seed)
    e_max = settings.e_max
    limb_scale = limb_error_scale(robot, settings.hand_error_factor)
    stability = Stability(settings.method, e_max, settings.generators, robot.mass, limb_scale)
    stability.record = tests
    extra: dict = {}

    def finish(status: str, reason: str, states) -> Plan:
        stats = {
            "states": len(states),
            "seconds": time.perf_counter() - t_start,
            "timers": dict(timers.seconds),
            "counts": dict(extra.get("counts", {})),
            "equilibrium_tests": stability.tests,
            "contact_sets": stability.stances,
            "uncertified_sections": stability.uncertified,
            "key_pose_seconds": list(extra.get("key_pose_seconds", [])),
            "non_robust_states": sum(not s.robust for s in states),
            "search": options.search,
        }
        return Plan(status, reason, tuple(states), scenario, settings.as_dict(), stats, robot=robot.name)

    world = World.of(scenario)  # coal boxes, once: the root path's and the collision checker's
    q = robot.q_ref.copy()
    # the scenario's poses stand scenario.root_height above its ground; the robot stands
    # at its own root height above that ground
    q[:3] = np.asarray(scenario.start.position) + [0.0, 0.0, robot.root_height - scenario.root_height]
    start_yaw = np.deg2rad(scenario.start.yaw_deg)
    q[3:7] = pin.Quaternion(yaw_rotation(start_yaw)).coeffs()
    collisions = CollisionChecker(robot, world.obstacles)
    contacts = start_contacts(scenario, robot, q, collisions)  # raises StartError: bad input, no plan
    with timers("kernels"):  # load (or, once per machine, compile) the equilibrium kernels
        eq.warm_up()
    validity = RootValidity(scenario, options, robot.reachability, robot.root_height, world)
    why = unreachable_goal(scenario, validity)
    if why:
        return finish("failure", why, ())
    with timers("root_path"):
        path = plan_root_path(scenario, options, rng, validity, log=log.info)
    if path is None:
        return finish(
            "failure",
            f"no root path from start to goal: none in the RRT's {options.rrt_iterations} samples, and none "
            f"on a lattice of roots {GRID_CELL:g} m apart (every root the start reaches on it visited)",
            (),
        )
    with timers("database"):
        dbs = {limb: LimbDatabase(robot, limb, options.db_samples, rng) for limb in options.limbs}
    deadline = Deadline(options.search_budget, options.time_budget, options.work_budget)
    supports = {
        LimbRole.FOOT: scenario.contact_surfaces(options.min_normal_z),
        LimbRole.HAND: scenario.contact_surfaces(options.hand_min_normal_z),
    }
    moves = Moves(MoveContext(robot, stability, collisions, supports, dbs, options, timers, deadline, scenario))
    ok = moves.stable(contacts, q)
    states = [moves.state("start", None, q, contacts, ok)]
    if not ok:
        return finish("failure", "the start state is not in (robust) equilibrium", states)
    poses = path.key_poses(options.step_length)
    poses.append((poses[-1][0], np.deg2rad(scenario.goal.yaw_deg)))  # end facing the goal's heading
    poses = with_turns(poses, path.points[0], start_yaw, np.deg2rad(options.max_turn_deg))
    schedule = poses + [poses[-1]] * options.max_key_pose_attempts

    def at_goal(c) -> bool:
        return goal_miss(c, scenario, options.goal_tolerance, robot) is None

    with timers("bounds"):  # a fact of the faces along the root path, before any search
        hands = options.hand_policy != "never" and any(robot.limbs[x].kind == LimbRole.HAND for x in options.limbs)
        bounds = StanceBounds(
            robot,
            supports[LimbRole.FOOT],
            supports[LimbRole.HAND],
            stability.generators,
            hands,
            options.max_foot_distance,
            options.footsteps.corridor,
            settings.hand_error_factor,
        )
        # (accepting non-robust states, a plan needs stances that balance: e_max 0)
        needed = 0.0 if options.accept_non_robust else e_max
        guide = Guide(path.points, options.footsteps.turn_window)
        # (the bounds are over stances of two feet: a biped's; more feet, no bound)
        biped = len(robot.feet) == 2
        proof = no_robust_stance(bounds, guide, needed, options.step_length) if options.bounds and biped else None
    if proof is not None:
        extra["counts"] = {"bound_lps": bounds.lps}
        s, best, labels = proof
        what = f"reaches e_max {e_max:g} N" if needed > 0 else "balances"
        value = f"at most {best:.1f} N" if np.isfinite(best) else "no equilibrium"
        return finish(
            "failure",
            f"no stance across the root path {what}: {s:.2f} m along it, every stance of two feet on "
            f"{', '.join(labels)}{' (with or without a hand on a face in reach)' if hands else ''} has {value} "
            "(an LP over every placement on those faces and every CoM: an upper bound)",
            states,
        )
    staged = {"restarts": 0, "leg_clashes": 0, "footstep_expansions": 0, "footstep_sections": 0}
    rest, search, poses_n = None, None, len(poses)
    if options.search == "staged" and not biped:
        log.info(f"  the staged search plans a biped's footsteps; {robot.name} has {len(robot.feet)} feet: dfs")
        options = dataclasses.replace(options, search="dfs")
    if options.search == "staged":
        deadline.work = options.staged_work_budget
        rest, search, poses_n = _staged(
            robot,
            scenario,
            stability,
            validity,
            dbs,
            options,
            supports,
            path,
            q,
            contacts,
            moves,
            deadline,
            at_goal,
            staged,
        )
        if moves.witnesses is not None and moves.witnesses.solves:
            staged["witness_solves"] = moves.witnesses.solves
    if rest is None and not deadline.out_of_time:
        if options.search == "staged":  # (also when no footsteps were found: no guided search ran)
            log.info("  the staged search did not reach the goal: the depth-first search along the root path")
            staged["dfs_fallback"] = 1
            deadline.changes = options.search_budget
            deadline.work = deadline.work_done + options.work_budget  # its own work budget
        search = Search(moves, schedule, len(poses), at_goal, deadline, options)
        poses_n = len(poses)
        with timers("search"):
            rest = search.run(q, contacts)
    if search is None:  # the time guard ran out in the footstep stage, before any move was searched
        search = Search(moves, schedule, len(poses), at_goal, deadline, options)
    extra["counts"] = dict(
        moves.counts,
        key_poses=poses_n,
        key_pose_visits=search.key_poses,
        backtracks=search.backtracks,
        bound_lps=bounds.lps,
        **staged,
    )
    extra["key_pose_seconds"] = search.key_pose_seconds
    if rest is not None:
        states += rest
        fallbacks = sum(not s.robust for s in states)
        reason = "goal reached"
        if fallbacks:
            reason += f" with {fallbacks} state(s) below e_max {e_max:g} N (accept_non_robust)"
        return finish("success", reason, states)
    states += search.deepest
    if deadline.out_of_work:
        why = f"work budget of {options.work_budget} IK solves spent"
    elif deadline.out_of_time:
        why = f"time guard of {options.time_budget:g} s spent (this outcome depends on the machine's speed)"
    elif deadline.changes <= 0:
        why = f"budget of {options.search_budget} contact changes spent"
    else:
        why = "no limb could move"
    return finish("failure", _failure_reason(search, stability, why, len(states), validity), states)
