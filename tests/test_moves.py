"""The moves stage on a flat floor, and the stance cache, timers and budgets it uses."""

import json
import time
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest

import equilibrium as eq
import planner
import planner.moves as moves_module
import scenarios as sc
from planner.contacts import contact_of
from planner.headings import frame_yaw, mean_yaw, wrap_angle
from planner.limb_db import LimbDatabase
from planner.moves import Deadline, Fit, MoveContext, Moves, Placement, Rejections
from planner.plan import Contact
from planner.settings import resolve
from planner.stability import Stability
from planner.stance import stance_key
from planner.timing import Timers
from planner.world import World
from robots import CollisionChecker, LimbRole, Obstacle, load_humanoid

FLAT = sc.Surface("ground", "ground", (0.5, 0.0, -0.05), (3.0, 2.0, 0.1), (0, 0, 0), 0.6, (0.6, 0.6, 0.6))
OPTIONS = planner.PlannerOptions(db_samples=3000, candidates=15)


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def make_moves(robot, options=OPTIONS, e_max=0.0, seconds=60.0, work=10**6):
    stability = Stability("lp", e_max, 4, robot.mass)
    rng = np.random.default_rng(0)
    dbs = {limb: LimbDatabase(robot, limb, options.db_samples, rng) for limb in options.limbs_of(robot)}
    obstacles = World.of(sc.Scenario("flat", (FLAT,), sc.Pose((0, 0, 0.9265)), sc.Pose((1, 0, 0.9265)))).obstacles
    context = MoveContext(
        robot,
        stability,
        CollisionChecker(robot, obstacles),
        {LimbRole.FOOT: (FLAT,), LimbRole.HAND: (FLAT,)},
        dbs,
        options,
        Timers(),
        Deadline(100, seconds, work),
    )
    return Moves(context)


def standing(robot):
    q = robot.q_ref.copy()
    return q, {leg: contact_of(robot, leg, q, FLAT) for leg in ("left_leg", "right_leg")}


def test_a_lift_takes_the_foot_up_and_keeps_the_other_stable(robot):
    moves = make_moves(robot)
    q, contacts = standing(robot)
    q_up, remaining = moves.lift("left_leg", q, contacts)
    assert set(remaining) == {"right_leg"}
    up = robot.frame_placement("left_leg", q_up).translation
    assert up[2] == pytest.approx(contacts["left_leg"].position[2] + OPTIONS.lift_height, abs=1e-4)
    assert moves.stability.is_stable(remaining, robot.com(q_up))
    # the same lift asked again is not recomputed
    ik_calls = moves.counts["ik"]
    assert moves.lift("left_leg", q, contacts)[0] is q_up
    assert moves.counts["ik"] == ik_calls and moves.counts["lift_reused"] == 1


def test_a_step_on_the_floor_gives_a_lift_and_a_place_on_the_surface(robot):
    moves = make_moves(robot)
    q, contacts = standing(robot)
    sink = Rejections()
    step = next(moves.steps("left_leg", "step", q, contacts, np.array([0.15, 0.0, 0.9265]), 0.0, sink))
    lift, place = step
    assert (lift.kind, place.kind) == ("lift", "place") and lift.robust and place.robust
    new = place.contacts["left_leg"]
    assert all(FLAT.contains(p, 1e-3) for p in new.points)
    assert (new.position - contacts["left_leg"].position)[0] > 0.05  # forward
    assert np.allclose(place.contacts["right_leg"].points, contacts["right_leg"].points)


def test_no_limb_is_placed_again_where_it_was_lifted(robot):
    """With an absurd minimum re-placement distance every candidate on the floor is a null move."""
    options = planner.PlannerOptions(db_samples=3000, candidates=15, min_replace_distance=5.0)
    moves = make_moves(robot, options)
    q, contacts = standing(robot)
    sink = Rejections()
    assert list(moves.steps("left_leg", "step", q, contacts, np.array([0.15, 0.0, 0.9265]), 0.0, sink)) == []
    assert sink["place_null_move"] > 0 and moves.counts["candidates"] == 0


def test_strict_mode_rejects_and_remembers_the_best_robustness(robot):
    """At 25 N one sole passes (about 37 N at its centre) and two soles do not (the paper's
    per-point model: every point must carry e_max kappa): the lift is made, every placement
    is rejected, before any IK (no robust section), and remembered with its robustness;
    accept_non_robust offers the best placements, flagged."""
    pose = np.array([0.15, 0.0, 0.9265])
    q, contacts = standing(robot)
    moves = make_moves(robot, e_max=25.0)
    sink = Rejections()
    assert list(moves.steps("left_leg", "step", q, contacts, pose, 0.0, sink)) == []
    assert sink["place_no_section"] > 0 and sink["lift_failed"] == 0 and moves.counts["candidates"] == 0
    best = sink.best(moves.stability)
    assert 0.0 < best < 25.0
    lenient = planner.PlannerOptions(db_samples=3000, candidates=15, accept_non_robust=True)
    moves = make_moves(robot, lenient, e_max=25.0)
    lift, place = next(moves.steps("left_leg", "step", q, contacts, pose, 0.0, Rejections()))
    assert lift.robust and lift.robustness >= 25.0
    assert not place.robust and 0.0 <= place.robustness <= best + 1e-9


def test_a_spent_time_budget_stops_the_candidates(robot):
    moves = make_moves(robot, seconds=0.0)
    time.sleep(0.01)
    q, contacts = standing(robot)
    remaining = {"right_leg": contacts["right_leg"]}
    placed = list(moves.placements("left_leg", q, remaining, np.array([0.15, 0, 0.9265]), 0.0, None, Rejections()))
    assert placed == [] and moves.counts["candidates"] == 0
    assert moves.deadline.out_of_time and moves.deadline.exhausted


def test_a_spent_work_budget_stops_the_candidates_and_every_ik_counts(robot):
    q, contacts = standing(robot)
    remaining = {"right_leg": contacts["right_leg"]}
    target = np.array([0.15, 0, 0.9265])
    moves = make_moves(robot, work=0)
    placed = list(moves.placements("left_leg", q, remaining, target, 0.0, None, Rejections()))
    assert placed == [] and moves.counts["ik"] == 0 and moves.deadline.out_of_work
    moves = make_moves(robot, work=10**6)
    list(moves.placements("left_leg", q, remaining, target, 0.0, None, Rejections()))
    assert moves.counts["ik"] > 0 and moves.deadline.work_done == moves.counts["ik"]


def test_a_stance_is_built_once_whatever_the_order_of_its_contacts(robot):
    q, contacts = standing(robot)
    flipped = {k: contacts[k] for k in reversed(list(contacts))}
    assert stance_key(contacts) == stance_key(flipped)
    st = Stability("lp", 0.0, 4, robot.mass)
    com = robot.com(q)
    assert st.is_stable(contacts, com) and st.is_stable(flipped, com)
    assert st.stances == 1 and st.tests == 2
    assert st.stance(contacts) is st.stance(flipped)
    assert st.robustness(contacts, com) == st.robustness(flipped, com)


def test_timers_add_up_and_count_exceptions_too():
    timers = Timers()
    with timers("a"):
        time.sleep(0.01)
    with pytest.raises(RuntimeError), timers("a"):
        raise RuntimeError
    with timers("b"):
        pass
    assert timers.seconds["a"] >= 0.01 and set(timers.seconds) == {"a", "b"}


def test_mean_heading_wraps_round():
    assert abs(abs(mean_yaw([np.pi - 0.1, -np.pi + 0.1])) - np.pi) < 1e-12
    assert mean_yaw([0.2, 0.4]) == pytest.approx(0.3)
    assert mean_yaw((0.1, 0.5, 0.9)) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="yaws is empty"):
        mean_yaw([])


def test_a_move_context_is_checked_when_it_is_made(robot):
    """A context without surfaces for a role its databases need, a wrong robot or wrong
    options are refused by name; Moves takes nothing but a context."""
    good = make_moves(robot).context
    with pytest.raises(ValueError, match=r"supports: no surfaces given for the limb role\(s\) \['hand'\]"):
        MoveContext(**{**vars(good), "supports": {LimbRole.FOOT: (FLAT,)}})
    with pytest.raises(TypeError, match="robot must be a robots.Robot"):
        MoveContext(**{**vars(good), "robot": "talos"})
    with pytest.raises(TypeError, match="options must be a PlannerOptions"):
        MoveContext(**{**vars(good), "options": {}})
    with pytest.raises(TypeError, match="context must be a MoveContext"):
        Moves(robot)


def test_a_placement_is_a_typed_result(robot):
    """Each placement the moves offer passed as Fit.OK or Fit.SECOND (strict mode: never
    NOT_ROBUST), and its posture puts the limb on the contact it reports."""
    moves = make_moves(robot)
    q, contacts = standing(robot)
    q_up, remaining = moves.lift("left_leg", q, contacts)
    seen = []
    original = moves._place_one

    def spy(*args, **kwargs):
        out = original(*args, **kwargs)
        seen.append(out)
        return out

    moves._place_one = spy
    first = next(moves.placements("left_leg", q_up, remaining, np.array([0.15, 0, 0.9265]), 0.0, None, Rejections()))
    placed = [x for x in seen if x is not None]
    assert placed and all(isinstance(x, Placement) and x.fit in (Fit.OK, Fit.SECOND) for x in placed)
    q_new, new_contacts, robust = first
    assert robust and any(x.q is q_new and x.contacts is new_contacts for x in placed)
    foot = robot.frame_placement("left_leg", q_new).translation
    np.testing.assert_allclose(foot, new_contacts["left_leg"].position, atol=1e-4)


def test_the_back_foot_of_a_long_stride_lifts_with_the_shortest_com_shift(robot):
    """Rubble (seed 0): the left foot 0.43 m behind the right and 6 cm higher. With the CoM
    at the centre of the right sole's robust section the back leg cannot reach its lift
    (the IK stalls at full extension, then a collision); the section's point nearest the CoM
    (LIFT_MARGIN in) is the shortest shift, and the lift passes there."""
    from planner.contacts import project
    from planner.settings import scenario_of
    from robots import Target

    scenario = scenario_of("rubble", 0)
    surfaces = {s.label: s for s in scenario.contact_surfaces(OPTIONS.min_normal_z)}
    stability = Stability("sv", 12.0, 4, robot.mass)
    rng = np.random.default_rng(0)
    dbs = {limb: LimbDatabase(robot, limb, OPTIONS.db_samples, rng) for limb in OPTIONS.limbs_of(robot)}
    context = MoveContext(
        robot,
        stability,
        CollisionChecker(robot, World.of(scenario).obstacles),
        {LimbRole.FOOT: tuple(surfaces.values()), LimbRole.HAND: ()},
        dbs,
        OPTIONS,
        Timers(),
        Deadline(100, 60.0, 10**6),
        scenario,
    )
    moves = Moves(context)
    contacts = {
        "left_leg": project(robot, "left_leg", surfaces["block_1_1"], np.array([1.162, 0.081, 0.102]), 0.0)[1],
        "right_leg": project(robot, "right_leg", surfaces["block_2_0"], np.array([1.597, -0.081, 0.042]), 0.0)[1],
    }
    q = robot.q_ref.copy()
    q[0] = 1.38
    targets = {x: Target(position=c.position, rotation=c.rotation) for x, c in contacts.items()}
    standing = moves.solve(q, targets, [], np.array([1.39, 0.0]))
    assert standing.success and moves.stable(contacts, standing.q)
    lifted = moves.lift("left_leg", standing.q, contacts)
    assert lifted is not None
    q_up, remaining = lifted
    assert set(remaining) == {"right_leg"} and moves.stable(remaining, q_up)
    section = moves.section(remaining)
    centre = np.mean(section, axis=0)
    assert np.linalg.norm(robot.com(q_up)[:2] - centre) > 0.03  # not at the centre: nearer the back foot


def test_a_reseeded_placement_keeps_the_other_foot_where_it_stands(robot):
    """A planned contact solved again from the legs' reference joints, the root turned and
    moved (``reseed``): the foot held stays on its contact (it is a target at its realised
    placement, not "fixed" where the reseeded posture put it)."""
    from planner.contacts import project

    moves = make_moves(robot)
    q, contacts = standing(robot)
    q_up, remaining = moves.lift("left_leg", q, contacts)
    q0 = q_up.copy()
    for leg in robot.feet:
        idx = list(robot.limbs[leg].idx_q)
        q0[idx] = robot.q_ref[idx]
    q0[0] += 0.05  # the root over the feet's mean, a few cm from where it was
    q0[3:7] = [0.0, 0.0, np.sin(0.1), np.cos(0.1)]  # turned 0.2 rad
    target, planned = project(robot, "left_leg", FLAT, np.array([0.25, 0.1, 0.0]), 0.0)
    reached = moves._reach("left_leg", q_up, q0, target, remaining, planned, FLAT, held_moved=True)
    assert not isinstance(reached, str), reached
    q_new, new = reached
    held = robot.frame_placement("right_leg", q_new).translation
    assert np.linalg.norm(held - remaining["right_leg"].position) < 1e-4
    assert np.linalg.norm(new["left_leg"].position - planned.position) < 1e-4


def test_a_stand_in_for_a_planned_contact_keeps_the_next_planned_step_in_reach(robot, monkeypatch):
    """The staged search's planned contact, then (when it fails: here a stub refuses it) the
    database's stand-ins within ``GUIDE_RADIUS`` of it. With the next planned step (the other
    foot's) at the edge of reach from the planned contact, a stand-in on its far side would
    leave that step beyond reach (it then fails as too far, and only a replan undoes this
    one): it is refused and counted; one on the near side is offered; and without the next
    step the far one is offered."""
    from planner.contacts import project
    from planner.footsteps import Footstep

    moves = make_moves(robot)
    q, contacts = standing(robot)
    q_up, remaining = moves.lift("left_leg", q, contacts)
    _, planned = project(robot, "left_leg", FLAT, np.array([0.25, 0.1, 0.0]), 0.0)
    reach = OPTIONS.max_foot_distance + OPTIONS.footsteps.reach_slack
    place_one = moves._place_one

    def refuse_planned(limb, q, remaining, candidate, *args, **kwargs):
        if np.linalg.norm(candidate.target.position - planned.position) < 1e-6:
            return None
        return place_one(limb, q, remaining, candidate, *args, **kwargs)

    monkeypatch.setattr(moves, "_place_one", refuse_planned)

    def offered(then):
        sink = Rejections()
        pose = np.array([0.15, 0, 0.9265])
        found = moves.placements("left_leg", q_up, remaining, pose, 0.0, None, sink, target=planned, then=then)
        return [c["left_leg"].position for _, c, _ in found], sink

    free, sink = offered(None)  # the stand-in, a few cm off the planned contact
    assert len(free) == 1 and 0.01 < np.linalg.norm(free[0] - planned.position) <= 0.05 + 1e-6
    off = (free[0] - planned.position)[:2] / np.linalg.norm((free[0] - planned.position)[:2])
    for side, ok in ((-off, False), (off, True)):  # the next step away from the stand-in, then towards it
        _, landing = project(robot, "right_leg", FLAT, planned.position + (reach - 0.005) * np.r_[side, 0.0], 0.0)
        kept, sink = offered(Footstep("right_leg", landing, 0.0, None, None))
        assert (np.linalg.norm((free[0] - landing.position)[:2]) > reach) is not ok
        assert len(kept) == int(ok) and sink["place_breaks_next_step"] == int(not ok)
        assert all(np.linalg.norm((p - landing.position)[:2]) <= reach for p in kept)


def test_a_foot_placed_into_the_other_leg_is_told_from_other_collisions(robot):
    """A foot placed across the other (the left foot 0.15 m ahead, 0.1 m to the right of the
    right foot's line): its leg collides with the other leg, and the placement says so
    ("place_legs_collide", which the staged search hands to the footstep stage); a target
    beside it is made; that posture, against a block at the other knee, collides, but not
    leg against leg."""
    from planner.contacts import project

    moves = make_moves(robot)
    q, contacts = standing(robot)
    q_up, remaining = moves.lift("left_leg", q, contacts)

    def reach(xy):
        target, planned = project(robot, "left_leg", FLAT, np.array([*xy, 0.0]), 0.0)
        return moves._reach("left_leg", q_up, q_up, target, remaining, planned, FLAT, again=True)

    assert reach((0.15, -0.10)) == "place_legs_collide"
    made = reach((0.25, 0.10))
    assert not isinstance(made, str)
    q_made, placed = made
    # the same posture against a block where the right knee is: a collision, not of the legs
    knee = pin.SE3(np.eye(3), robot.frame_placement("right_leg", q_made).translation + np.array([0.05, 0.0, 0.45]))
    block = Obstacle("block", coal.Box(0.1, 0.1, 0.1), knee)
    moves.collisions = CollisionChecker(
        robot,
        [*World.of(sc.Scenario("flat", (FLAT,), sc.Pose((0, 0, 0.9265)), sc.Pose((1, 0, 0.9265)))).obstacles, block],
    )
    assert not moves.collisions.is_collision_free(q_made, [(x, c.surface) for x, c in placed.items()])
    assert not moves._legs_collide(q_made, placed)


def scene_moves(robot, name, seed, e_max=None):
    """The moves of a plan of built-in scene ``name`` (its settings for ``seed``), and the
    settings."""
    s = sc.load(name)
    settings, options = resolve(s, seed=seed, e_max=e_max)
    stability = Stability(settings.method, settings.e_max, settings.generators, robot.mass)
    supports = {
        LimbRole.FOOT: s.contact_surfaces(options.min_normal_z),
        LimbRole.HAND: s.contact_surfaces(options.hand_min_normal_z),
    }
    collisions = CollisionChecker(robot, World.of(s).obstacles)
    context = MoveContext(robot, stability, collisions, supports, {}, options, Timers(), Deadline(100, 60.0, 10**6), s)
    return Moves(context), s, settings


def case_of(robot, s, file):
    """A failing input kept in ``tests/data``: the posture and contacts it was met at."""
    case = json.loads((Path(__file__).parent / "data" / file).read_text())
    contacts = {}
    for limb, c in case["contacts"].items():
        R, p = np.array(c["rotation"]), np.array(c["position"])
        points = robot.limbs[limb].contact_points @ R.T + p
        contacts[limb] = Contact(c["surface"], p, R, s.surface(c["surface"]).mu, points)
    return case, np.array(case["q"]), contacts


def lp_robustness(robot, contacts, com, generators):
    """The library's ``lp`` robustness (N) of ``contacts`` at ``com`` (not the planner's filter)."""
    points = np.vstack([c.points for c in contacts.values()])
    normals = np.vstack([np.tile(c.normal, (len(c.points), 1)) for c in contacts.values()])
    mus = np.concatenate([np.full(len(c.points), c.mu) for c in contacts.values()])
    test = eq.make_test("lp", eq.ContactSet(points, normals, mus), mass=robot.mass, generators=generators)
    return test.robustness(com)


def test_a_grasp_turned_about_its_normal_lets_the_next_foot_lift(robot):
    """A case from the wall walkway (seed 7, robust): the right hand grasps the wall beside
    the rolled walkway, and the back foot, still on the start ground, cannot lift with the
    hand held at the turn the grasp's IK found. The grasp solved again for the lift (its
    turn about the wall's normal free) holds the same place, keeps the feet, balances,
    and the foot lifts from it."""
    moves, s, settings = scene_moves(robot, "wall_walkway", 7)
    case, q, contacts = case_of(robot, s, "walkway_grasp_for_lift.json")
    hand, foot = case["hand"], case["then"]
    assert moves.lift(foot, q, contacts) is None  # as grasped: the foot cannot lift
    turned = moves._grasp_for_lift(hand, q, contacts, s.surface(case["surface"]), np.array(case["pose"]), case["yaw"])
    assert turned is not None
    q_new, new = turned
    old, now = contacts[hand], new[hand]
    assert np.linalg.norm(now.position - old.position) < 1e-4 and np.allclose(now.normal, old.normal, atol=1e-6)
    assert abs(np.arccos(np.clip(now.rotation[:, 0] @ old.rotation[:, 0], -1, 1))) > np.deg2rad(1)  # turned
    for limb in contacts:  # every frame at its contact, by forward kinematics
        M = robot.frame_placement(limb, q_new)
        assert np.linalg.norm(M.translation - new[limb].position) < 1e-4
        assert new[limb] is contacts[limb] or limb == hand
    # balanced at e_max by the library's LP, and the foot lifts
    assert lp_robustness(robot, new, robot.com(q_new), settings.generators) >= settings.e_max - 1e-6
    assert moves.lift(foot, q_new, new) is not None


def test_a_turned_grasp_whose_lift_collides_is_solved_again_from_other_arm_postures(robot):
    """A case from the wall walkway (seed 0, robust): the hand grasped the wall beside the
    walkway and the back foot cannot lift; the lift solved from the grasp's posture with the
    hand's turn free converges with the upper arm in the torso. Started again from arm
    postures of the hand's database (its first ``GRASP_SEEDS`` samples), the lift is free
    of collision, and the grasp it gives holds the same place, balances at e_max (the
    library's LP) and lets the foot lift."""
    moves, s, settings = scene_moves(robot, "wall_walkway", 0)
    case, q, contacts = case_of(robot, s, "walkway_arm_seeds.json")
    hand, foot = case["hand"], case["then"]
    args = (hand, q, contacts, s.surface(case["surface"]), np.array(case["pose"]), case["yaw"])
    assert moves.lift(foot, q, contacts) is None
    assert moves._grasp_for_lift(*args) is None  # no database: from the grasp's posture alone
    moves.dbs[hand] = LimbDatabase(robot, hand, 100, np.random.default_rng(0))
    turned = moves._grasp_for_lift(*args)
    assert turned is not None
    q_new, new = turned
    assert np.linalg.norm(new[hand].position - contacts[hand].position) < 1e-4
    for limb in contacts:  # every frame at its contact, by forward kinematics
        assert np.linalg.norm(robot.frame_placement(limb, q_new).translation - new[limb].position) < 1e-4
    assert moves.collisions.is_collision_free(q_new, [(limb, c.surface) for limb, c in new.items()])
    assert lp_robustness(robot, new, robot.com(q_new), settings.generators) >= settings.e_max - 1e-6
    assert moves.lift(foot, q_new, new) is not None


def test_a_lift_whose_legs_collide_turns_the_trunk(robot, monkeypatch):
    """A case from the corridor (seed 9, e_max 0), at its corner: feet turned 50 and 60
    degrees, the back foot to lift. Every posture with the trunk at its heading has the legs
    (or an arm and the far wall) collide; with the trunk turned 20 degrees the foot lifts,
    collision-free (by a checker of its own) and balanced (the library's LP)."""
    moves, s, settings = scene_moves(robot, "corridor", 9, e_max=0.0)
    _, q, contacts = case_of(robot, s, "corridor_turned_lift.json")
    limb = "left_leg"
    monkeypatch.setattr(moves_module, "TRUNK_TURN", 0.0)
    assert moves._compute_lift(limb, q, contacts) is None  # the trunk not turned: every posture collides
    monkeypatch.undo()
    lifted = moves._compute_lift(limb, q, contacts)
    assert lifted is not None
    q_up, remaining = lifted
    assert set(remaining) == {"right_leg"}
    up = robot.frame_placement(limb, q_up).translation
    assert up[2] - contacts[limb].position[2] == pytest.approx(moves.options.lift_height, abs=1e-4)
    stay = robot.frame_placement("right_leg", q_up).translation
    assert np.linalg.norm(stay - contacts["right_leg"].position) < 1e-4
    own = CollisionChecker(robot, World.of(s).obstacles)
    assert own.is_collision_free(q_up, [("right_leg", contacts["right_leg"].surface)])
    assert lp_robustness(robot, remaining, robot.com(q_up), settings.generators) >= -1e-6
    yaw = [frame_yaw(pin.Quaternion(x[3:7]).normalized().toRotationMatrix()) for x in (q, q_up)]
    assert abs(abs(np.degrees(wrap_angle(yaw[1] - yaw[0]))) - 20.0) < 1.0  # the trunk turned 20 degrees
