"""The crossings built-ins (lanes, corridor, wall walkway, ramp with posts, turned rubble):
their geometry, the equilibrium facts they are built on (checked with the library's ``lp``
and the bound LP), and what the planner does with them."""

from __future__ import annotations

import time

import numpy as np
import pytest

import equilibrium as eq
import planner
import scenarios as sc
from planner.bounds import robustness_bound
from planner.check import check_plan
from planner.contacts import project
from planner.limb_db import LimbDatabase
from planner.moves import tucked_arms
from planner.root_path import RootValidity, _edge_ok
from robots import CollisionChecker, load_humanoid
from scenarios.crossings import CROSSINGS, LANES

KINDS = tuple(CROSSINGS)


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


@pytest.mark.parametrize("name", KINDS)
def test_each_crossing_builds_and_round_trips(name):
    s = sc.load(name)
    again = sc.from_dict(s.to_dict())
    assert [x.label for x in again.surfaces] == [x.label for x in s.surfaces]
    assert again.start == s.start and again.goal == s.goal


def test_lanes_are_the_stepping_scene_described():
    s = sc.load("lanes")
    stones = [x for x in s.surfaces if x.kind == "stone"][:7]  # the seven 0.34 x 0.33 stones
    for x in stones:
        lo, hi = x.face_bounds()
        assert hi[0] - lo[0] == pytest.approx(0.34, abs=1e-9) and hi[1] - lo[1] == pytest.approx(0.33, abs=0.011)
        assert 0.05 <= x.top_center[2] <= 0.20
    centres = sorted({round(float(x.top_center[1]), 3) for x in stones})
    assert centres[-1] - centres[0] == pytest.approx(0.345, abs=0.01)  # two lanes 0.35 m apart
    steps = [x for x in s.surfaces if x.kind == "step"]
    assert [round(float(x.top_center[2]), 2) for x in steps] == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    bridge = s.surface("bridge")
    lo, hi = bridge.face_bounds()
    assert hi[1] - lo[1] == pytest.approx(0.30) and bridge.top_center[2] == pytest.approx(0.6)
    assert len(LANES) == len(s.surfaces)


def test_the_corridor_is_110_cm_between_its_walls():
    s = sc.load("corridor")
    right, left = s.surface("wall_right"), s.surface("wall_left")
    assert left.face_bounds()[0][1] - right.face_bounds()[1][1] == pytest.approx(1.10)
    assert all(w.size[2] == pytest.approx(1.5) for w in (right, left))


def test_a_wall_top_is_not_the_corridor_floor(robot):
    """The root path's support height beside a 1.5 m wall is the floor's, and a root path
    does not climb onto the wall (nor from a step onto a bridge 0.3 m above it)."""
    s = sc.load("corridor")
    validity = RootValidity(s, planner.PlannerOptions(), robot.reachability, robot.root_height)
    beside = np.array([0.5, -0.40])  # 0.15 m from the right wall's face
    assert validity.height(beside) == pytest.approx(0.0, abs=1e-9)
    lanes = sc.load("lanes")
    v = RootValidity(lanes, planner.PlannerOptions(), robot.reachability, robot.root_height)
    assert not _edge_ok(v, np.array([0.40, -0.10]), np.array([0.40, -0.62]))  # steps (0.2-0.3 m) -> bridge (0.6 m)


def _stance(robot, surface, xs, yaw=0.0):
    feet = [
        project(robot, f, surface, surface.top_center + [x, y, 0.0], yaw)[1]
        for f, (x, y) in zip(robot.feet, xs, strict=True)
    ]
    return feet


def _best(points, normals, mus, mass, lo, hi, z):
    test = eq.make_test("lp", eq.ContactSet(points, normals, mus), mass=mass, generators=4)
    xs, ys = np.linspace(lo[0], hi[0], 25), np.linspace(lo[1], hi[1], 25)
    return max(test.robustness([x, y, z]) for x in xs for y in ys)


def test_on_the_walkway_feet_alone_cannot_balance_but_a_hand_on_the_wall_can(robot):
    s = sc.load("wall_walkway")
    walk, wall = s.surface("walkway"), s.surface("wall")
    n = len(robot.limbs[robot.feet[0]].contact_points)
    # the bound over every placement and CoM: no stance of two soles balances
    assert robustness_bound([(walk.top_corners, walk.normal, walk.mu, n)] * 2, robot.mass, 4) < 0
    # a real stance: both soles and the right hand's patch on the wall beside them
    soles = _stance(robot, walk, [(0.0, 0.1), (0.1, -0.1)])
    hand = project(robot, "right_arm", wall, np.array([0.75, wall.top_center[1], 1.0]), 0.0)[1]
    pts = np.vstack([c.points for c in soles] + [hand.points])
    nrm = np.vstack([np.tile(c.normal, (len(c.points), 1)) for c in [*soles, hand]])
    mus = np.concatenate([np.full(len(c.points), c.mu) for c in [*soles, hand]])
    feet_only = _best(pts[: 2 * n], nrm[: 2 * n], mus[: 2 * n], robot.mass, pts.min(0) - 0.2, pts.max(0) + 0.2, 0.9)
    with_hand = _best(pts, nrm, mus, robot.mass, pts.min(0) - 0.2, pts.max(0) + 0.2, 0.9)
    assert feet_only < 0 < with_hand


def test_on_the_posts_ramp_feet_alone_cannot_balance(robot):
    s = sc.load("ramp_posts")
    ramp = s.surface("ramp")
    n = len(robot.limbs[robot.feet[0]].contact_points)
    assert robustness_bound([(ramp.top_corners, ramp.normal, ramp.mu, n)], robot.mass, 4) < 0
    assert robustness_bound([(ramp.top_corners, ramp.normal, ramp.mu, n)] * 2, robot.mass, 4) < 0
    post = next(x for x in s.surfaces if x.label.startswith("post_2"))
    both = [(ramp.top_corners, ramp.normal, ramp.mu, n)] * 2 + [(post.top_corners, post.normal, post.mu, 4)]
    assert robustness_bound(both, robot.mass, 4) > 0  # a hand on a post top may hold them


def test_the_turned_rubble_is_the_rubble_turned():
    a, b = sc.load("rubble", 3), sc.load("turned_rubble", 3)
    ca = np.array([x.top_center for x in a.surfaces])
    cb = np.array([x.top_center for x in b.surfaces])
    da = np.linalg.norm(ca[:, None] - ca[None], axis=-1)
    db = np.linalg.norm(cb[:, None] - cb[None], axis=-1)
    assert np.allclose(da, db, atol=1e-9)
    assert [round(x.inclination_deg, 6) for x in a.surfaces] == [round(x.inclination_deg, 6) for x in b.surfaces]
    assert b.goal.yaw_deg == pytest.approx(a.goal.yaw_deg + 35.0)


def test_tucked_arms_are_narrower_and_free_of_self_collision(robot):
    rng = np.random.default_rng(0)
    dbs = {x: LimbDatabase(robot, x, 2000, rng) for x in robot.limbs if robot.limbs[x].kind == "hand"}
    arms = tucked_arms(robot, dbs, CollisionChecker(robot, ()))
    assert set(arms) == set(dbs)
    q = robot.q_ref.copy()
    q[:7] = [0, 0, 0, 0, 0, 0, 1]
    for limb, joints in arms.items():
        idx = list(robot.limbs[limb].idx_q)
        ref = abs(robot.frame_placement(limb, q).translation[1])
        tucked = q.copy()
        tucked[idx] = joints
        assert abs(robot.frame_placement(limb, tucked).translation[1]) < ref
    for limb, joints in arms.items():
        q[list(robot.limbs[limb].idx_q)] = joints
    assert not CollisionChecker(robot, ()).colliding_pairs(q, ())


def test_a_ramp_without_a_robust_stance_fails_at_once_quoting_the_bound(robot):
    t0 = time.perf_counter()
    plan = planner.plan(sc.ramp(10.0), robot, e_max=12.0)
    assert time.perf_counter() - t0 < 60  # (a generous guard; the figure is measured by hand)
    assert not plan.success
    assert "no stance across the root path reaches e_max 12 N" in plan.reason and "ramp" in plan.reason
    assert plan.stats["counts"]["bound_lps"] >= 1


@pytest.mark.parametrize("name, e_max", [("ramp", 8.0), ("slope", 0.0), ("slope", 3.0), ("rubble", 12.0)])
def test_the_bound_never_refuses_a_crossing_the_planner_makes(robot, name, e_max):
    """Scenes the survey crosses (the ramp at 8 N; the slope, where only hands hold, robust
    or not; the rubble): no cut of their root path is refused."""
    plan = planner.plan(name, robot, e_max=e_max, options=planner.PlannerOptions(work_budget=20, hand_policy="needed"))
    assert "no stance across" not in plan.reason, plan.reason
    assert plan.stats["counts"]["bound_lps"] >= 1


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, seed",
    [
        ("corridor", 0),
        ("corridor", 9),  # a lift at the corner: the legs clear each other with the trunk turned
        ("turned_rubble", 0),
        ("rubbles_stairs_1", 0),  # hpp-environments' mesh scene: 0/20 along the root path alone, 20/20 staged
        ("lanes", 0),  # SL1M's stepping scene: lanes, steps, the bridge back
        ("wall_walkway", 1),  # only a hand on the wall holds: robust at the scene's e_max
        ("wall_walkway", 4),  # ... and seed 4
        ("ramp_posts", 2),  # the hands on the posts: robust, by the staged search alone
        ("lanes", 1),  # the bridge after the turn: the in-line stance collided, the half turn clears
        ("lanes", 3),  # ... and seed 3
    ],
)
def test_the_planner_crosses_and_the_plan_checks(name, seed, robot):
    plan = planner.plan(name, robot, seed=seed)
    assert plan.success, plan.reason
    report = check_plan(plan, robot)
    assert report.ok, report.problems


@pytest.mark.slow
def test_the_walkway_crosses_robustly_with_hand_places_that_have_witnesses(robot):
    """The wall walkway of seed 0, robust: the first footsteps' hand place cannot be held
    through the next single support; with witness postures the footstep stage plans a
    place that holds both, and the plan crosses and checks (it failed before witnesses)."""
    plan = planner.plan("wall_walkway", robot, seed=0)
    assert plan.success, plan.reason
    counts = plan.stats["counts"]
    assert counts.get("witnesses") == 1 and counts["witness_solves"] > 0
    assert counts.get("dfs_fallback") is None
    report = check_plan(plan, robot)
    assert report.ok, report.problems


@pytest.mark.slow
def test_a_held_lift_that_fails_from_the_grasp_is_made_from_its_witness(robot):
    """The walkway of seed 8 at e_max 0: one lift with the hand held fails from the grasp's
    posture and is solved from the single support's witness (without that start the plan
    fails); the plan crosses and checks."""
    plan = planner.plan("wall_walkway", robot, seed=8, e_max=0.0)
    assert plan.success, plan.reason
    assert plan.stats["counts"].get("lift_from_witness", 0) >= 1
    report = check_plan(plan, robot)
    assert report.ok, report.problems


@pytest.mark.slow
def test_lanes_whose_first_footstep_search_finds_nothing_cross_with_half_turns(robot):
    """The lanes of seed 12, non-robust: the footstep search without half turns spends its
    4000 stances and finds no footsteps (the depth-first fallback then fails); run again
    with half turns it finds them, and the plan crosses and checks."""
    plan = planner.plan("lanes", robot, seed=12, e_max=0.0)
    assert plan.success, plan.reason
    assert plan.stats["counts"].get("dfs_fallback") is None
    report = check_plan(plan, robot)
    assert report.ok, report.problems
