"""Failures an LP can explain (``planner.explain``): no stance of feet alone balances."""

import dataclasses

import numpy as np
import pytest
from reference import shift_model_stable

import planner
import scenarios as sc
from planner import explain
from robots import load_humanoid
from scenarios.builtin import INCLINE_X0, ROOT_HEIGHT, _incline

RUN = 3.0  # m: longer than a stride, so both feet stand on the incline somewhere


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def long_incline(mu: float) -> sc.Scenario:
    surfaces, rise = _incline("incline", 12.0, RUN, 0.8, mu, 0.5, (0.55, 0.75, 0.9))
    start = sc.Pose((-0.3, 0.0, ROOT_HEIGHT))
    goal = sc.Pose((INCLINE_X0 + RUN + 0.55, 0.0, rise + ROOT_HEIGHT))
    return sc.Scenario("long incline", tuple(surfaces), start, goal, {"generators": 4, "root_height": ROOT_HEIGHT})


def validity(scenario, robot):
    from planner.root_path import RootValidity

    return RootValidity(scenario, planner.PlannerOptions(), robot.reachability, robot.root_height)


def key_poses(scenario, n=25):
    a, b = np.array(scenario.start.position), np.array(scenario.goal.position)
    return [(a + t * (b - a), 0.0) for t in np.linspace(0.0, 1.0, n)]


def test_feet_alone_on_a_slippery_incline_cannot_balance_and_the_reference_agrees(robot):
    """12 degrees at friction 0.15 (8.5-degree cones): in mid-incline only the incline is in
    reach, and no CoM balances on it. At friction 0.5 the same place balances."""
    s = long_incline(0.15)
    found = explain.feet_alone_cannot_balance(robot, key_poses(s), 0, validity(s, robot), 4)
    assert found is not None
    j, labels, best = found
    assert labels == ["incline"] and best < 0 and 0 < j < 24
    # independently: the face-form reference LP rejects CoMs over the whole incline face
    incline = s.surface("incline")
    corners = incline.top_corners
    normals = np.tile(incline.normal, (4, 1))
    t1 = np.tile(incline.rotation[:, 0], (4, 1))
    t2 = np.cross(normals, t1)
    for x in np.linspace(corners[:, 0].min(), corners[:, 0].max(), 7):
        com = np.array([x, 0.0, 2.0])
        assert not shift_model_stable(corners, normals, t1, t2, np.full(4, 0.15), robot.mass, 4, 0.0, com)
    grippy = long_incline(0.5)
    assert explain.feet_alone_cannot_balance(robot, key_poses(grippy), 0, validity(grippy, robot), 4) is None


@pytest.mark.slow
def test_a_failed_plan_says_what_the_lp_shows(robot):
    s = long_incline(0.15)
    options = planner.PlannerOptions(hand_policy="never", work_budget=200)
    p = planner.plan(s, robot, seed=0, options=options)
    assert not p.success
    # said before any search: the cut bound over the incline's face (no equilibrium at all)
    assert p.reason.startswith("no stance across the root path balances: ")
    assert "every stance of two feet on incline has no equilibrium (an LP over every placement" in p.reason
    assert p.stats["counts"].get("ik", 0) == 0
    # the search's own explanation, where it runs (dfs, the bound aside): the same fact
    dfs = planner.plan(s, robot, seed=0, options=dataclasses.replace(options, search="dfs", bounds=False))
    assert dfs.reason.startswith("goal not reached: no stance of feet alone balances within reach of key pose ")
    assert "on incline (an LP over those faces, at any CoM: best -" in dfs.reason


def test_a_foot_alone_on_the_slope_cannot_balance_on_the_ramp_it_can(robot):
    """The built-in slope (12 degrees, friction 0.15): over its middle a foot alone on the
    slope never balances (so no step ends there), while the ground and platform are in
    reach; the ramp (10 degrees, friction 0.5) holds a foot alone."""
    slope = sc.load("slope")
    middle = (np.array([0.6, 0.0, 1.0]), 0.0)
    lone = explain.lone_foot_cannot_balance(robot, middle, validity(slope, robot), 4)
    assert [label for label, _ in lone] == ["slope"] and lone[0][1] < 0
    ramp = sc.load("ramp")
    assert explain.lone_foot_cannot_balance(robot, (np.array([1.2, 0.0, 1.0]), 0.0), validity(ramp, robot), 4) == []
    # independently: the face-form reference rejects a sole anywhere on the slope's face
    face = slope.surface("slope")
    sole = np.array([[0.1, 0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0], [0.1, -0.05, 0.0]])
    for x in (-0.2, 0.0, 0.2):
        centre = face.top_center + face.rotation @ np.array([x, 0.0, 0.0])
        points = centre + sole @ face.rotation.T
        normals, t1 = np.tile(face.normal, (4, 1)), np.tile(face.rotation[:, 0], (4, 1))
        for dx in (-0.05, 0.0, 0.05):
            com = np.array([centre[0] + dx, centre[1], centre[2] + 0.8])
            t2 = np.cross(normals, t1)
            assert not shift_model_stable(points, normals, t1, t2, np.full(4, face.mu), robot.mass, 4, 0.0, com)


def test_an_uncertified_section_makes_no_claim(robot, monkeypatch):
    """An explanation must be certain: when the section cannot be certified, nothing is said."""
    import equilibrium as eq

    s = long_incline(0.15)

    def refuse(*args, **kwargs):
        raise eq.SolverError("sv: not certified")

    monkeypatch.setattr(explain.eq, "make_test", refuse)
    assert explain.feet_alone_cannot_balance(robot, key_poses(s), 0, validity(s, robot), 4) is None
    assert explain.lone_foot_cannot_balance(robot, key_poses(s)[12], validity(s, robot), 4) == []
