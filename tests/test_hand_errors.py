"""The planner with a hand's errors bounded apart (``PlannerOptions.hand_error_factor``).

Under the paper's per-point model a hand adds four error boxes of e_max; a factor below 1
shrinks the hand points' boxes (its resultant error, shared by its points: the split
per-contact model of ``equilibrium.error_bounds``). Checked here: the stance's problem
(independently, against ``lp`` with the scale built by hand), the identity at 1, the
robustness bound, the plan file and the checker (which must use the plan's factor).
"""

import copy
import dataclasses
import json

import numpy as np
import pytest

import equilibrium as eq
import planner
from planner.bounds import robustness_bound
from planner.check import check_plan
from planner.plan import Contact, from_dict
from planner.stability import Stability, limb_error_scale
from robots import load_humanoid

SOLE = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])
PALM = 0.015 * np.array([[1.0, 1.0, 0.0], [-1.0, 1.0, 0.0], [-1.0, -1.0, 0.0], [1.0, -1.0, 0.0]])


def _contact(surface, centre, R, patch, mu=0.5):
    R = np.asarray(R, float)
    return Contact(surface, np.asarray(centre, float), R, mu, patch @ R.T + centre)


def _stance():
    """One sole on the ground, the right hand pushing down on a rail top ahead of it."""
    return {
        "left_leg": _contact("ground", [0.0, 0.1, 0.0], np.eye(3), SOLE),
        "right_arm": _contact("rail", [0.35, -0.3, 0.9], np.eye(3), PALM),
    }


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def test_the_stance_scales_only_the_hand_points(robot):
    contacts, com = _stance(), np.array([0.12, -0.05, 0.9])
    assert limb_error_scale(robot, 1.0) is None  # the paper's model: nothing scaled
    paper = Stability("lp", 5.0, 4, robot.mass)
    scaled = Stability("lp", 5.0, 4, robot.mass, limb_error_scale(robot, 0.25))
    cs = Stability.contact_set(contacts)  # limbs sorted: left_leg (4 points), then right_arm (4)
    by_hand = eq.make_test("lp", cs, mass=robot.mass, error_scale=[1.0] * 4 + [0.25] * 4)
    assert scaled.robustness(contacts, com) == pytest.approx(by_hand.robustness(com), abs=1e-9)
    assert paper.robustness(contacts, com) == pytest.approx(eq.make_test("lp", cs, mass=robot.mass).robustness(com))
    assert scaled.robustness(contacts, com) > paper.robustness(contacts, com) + 1.0  # the hand costs less
    feet_only = {"left_leg": contacts["left_leg"]}
    assert scaled.robustness(feet_only, com) == paper.robustness(feet_only, com)  # no hand: the same problem


def test_the_bound_with_lighter_hand_boxes_is_at_least_the_papers():
    floor = (np.array([[-0.5, -0.5, 0.0], [0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]]), [0, 0, 1.0], 0.3, 4)
    wall = np.array([[0.0, -0.6, 0.5], [1.0, -0.6, 0.5], [1.0, -0.6, 1.2], [0.0, -0.6, 1.2]])
    paper = robustness_bound([floor, (wall, [0, 1.0, 0], 0.8, 4)], 58.0, 4)
    light = robustness_bound([floor, (wall, [0, 1.0, 0], 0.8, 4, 0.25)], 58.0, 4)
    assert light >= paper - 1e-9
    assert robustness_bound([floor, (wall, [0, 1.0, 0], 0.8, 4, 1.0)], 58.0, 4) == paper
    with pytest.raises(ValueError, match="error_factor must be >= 0"):
        robustness_bound([floor, (wall, [0, 1.0, 0], 0.8, 4, -1.0)], 58.0, 4)


def test_options_refuse_a_bad_factor():
    for bad in (-0.5, float("nan"), True, "0.5"):
        with pytest.raises(ValueError, match="hand_error_factor"):
            planner.PlannerOptions(hand_error_factor=bad)


@pytest.fixture(scope="module")
def stairs_plan(robot):
    options = planner.PlannerOptions(hand_policy="reachable", hand_error_factor=0.25)
    plan = planner.plan("stairs", robot, e_max=5.0, seed=0, options=options)
    assert plan.success, plan.reason
    return plan


@pytest.mark.slow  # (plans the stairs; the quick suite tests the stance, the bound and the settings)
def test_a_plan_stores_its_factor_and_the_checker_uses_it(stairs_plan, robot):
    assert stairs_plan.settings["hand_error_factor"] == 0.25
    hand_states = [i for i, s in enumerate(stairs_plan.states) if "right_arm" in s.contacts or "left_arm" in s.contacts]
    assert hand_states  # the plan holds the rail
    assert check_plan(stairs_plan, robot).ok
    doc = copy.deepcopy(stairs_plan.to_dict())
    doc["settings"]["hand_error_factor"] = 1.0  # as if planned under the paper's model
    report = check_plan(from_dict(json.loads(json.dumps(doc))), robot)
    assert not report.ok
    assert any("stored robustness" in p for p in report.problems)
    bad = copy.deepcopy(stairs_plan.to_dict())
    bad["settings"]["hand_error_factor"] = -1.0
    with pytest.raises(planner.PlanFileError, match="hand_error_factor"):
        from_dict(json.loads(json.dumps(bad)))


def test_the_papers_model_keeps_plan_files_as_they_were(robot):
    from planner.settings import resolve, scenario_of

    settings, _ = resolve(scenario_of("stairs", 0))
    assert "hand_error_factor" not in settings.as_dict()
    settings, _ = resolve(scenario_of("stairs", 0), hand_error_factor=0.5)
    assert settings.as_dict()["hand_error_factor"] == 0.5


def test_the_lab_tables_best_com_is_the_best_of_a_grid(robot):
    """``planner.lab.hand_errors.best_split`` (the CoM free) against ``lp`` over a CoM grid."""
    from planner.lab.hand_errors import best_split

    cs = Stability.contact_set(_stance())
    scale = np.array([1.0] * 4 + [0.25] * 4)
    test = eq.make_test("lp", cs, mass=robot.mass, error_scale=scale)
    xs, ys = np.linspace(-0.1, 0.4, 26), np.linspace(-0.3, 0.2, 26)
    grid = {(x, y): test.robustness(np.array([x, y, 0.9])) for x in xs for y in ys}
    x0, y0 = max(grid, key=grid.get)  # then 2 mm steps around the best of the 2 cm grid
    fine = [
        test.robustness(np.array([x0 + dx, y0 + dy, 0.9]))
        for dx in np.linspace(-0.02, 0.02, 21)
        for dy in np.linspace(-0.02, 0.02, 21)
    ]
    best = best_split(cs, robot.mass, scale)
    assert max(fine) - 1e-6 <= best <= max(fine) + 0.5


@pytest.mark.slow  # (a stairs plan of its own: the quick suite keeps the factor's plan)
def test_the_checker_tests_joint_torques_when_the_plan_says_so(robot):
    """The stairs plan of seed 0 (the paper's model, blind to the motors) loads the arm on
    the rail beyond its limits in some states: declared torque-aware, it fails the check on
    exactly those."""
    from planner.torque_limits import stance_torques

    plan = planner.plan("stairs", robot, seed=0)
    assert plan.success, plan.reason
    m, e = int(plan.settings["generators"]), float(plan.settings["e_max"])
    over = [
        i
        for i, s in enumerate(plan.states)
        if not stance_torques(robot, s.q, s.contacts, e if s.robust else 0.0, m).feasible
    ]
    assert over
    assert check_plan(plan, robot).ok  # blind: nothing to report
    doc = copy.deepcopy(plan.to_dict())
    doc["settings"]["torque_limits"] = True
    report = check_plan(from_dict(json.loads(json.dumps(doc))), robot)
    flagged = [p for p in report.problems if "joint torques" in p]
    assert [int(p.split()[1]) for p in flagged] == over


@pytest.mark.slow
def test_a_torque_aware_plan_stores_the_setting_and_checks(robot):
    from test_planner import SMALL, flat_walk

    options = dataclasses.replace(SMALL, torque_limits=True)
    plan = planner.plan(flat_walk(), robot, method="lp", e_max=5.0, seed=3, options=options)
    assert plan.success, plan.reason
    assert plan.settings["torque_limits"] is True
    assert check_plan(plan, robot).ok
