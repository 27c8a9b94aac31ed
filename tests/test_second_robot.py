"""A second robot needs no edit in the planner: the Unitree G1 plans a flat walk from its
description alone (robots/g1.py), and its plan file names it."""

import coal
import numpy as np
import pinocchio as pin
import pytest

import planner
import robots
import scenarios as sc
from planner.check import check_plan
from planner.plan import load_plans

SMALL = planner.PlannerOptions(db_samples=3000, candidates=15, search_budget=30)


@pytest.fixture(scope="module")
def g1():
    return robots.load_robot("unitree-g1")


@pytest.fixture(scope="module")
def g1_plan(g1):
    # the scenario is written for the default robot's root height (0.9265 m); the planner
    # stands the G1 at its own root height above the same ground
    ground = sc.Surface("ground", "ground", (0.5, 0.0, -0.05), (3.0, 2.0, 0.1), (0.0, 0.0, 0.0), 0.6, (0.6,) * 3)
    s = sc.Scenario(
        "flat", (ground,), sc.Pose((0.0, 0.0, 0.9265)), sc.Pose((0.6, 0.0, 0.9265)), {"root_height": 0.9265}
    )
    return planner.plan(s, g1, method="lp", e_max=2.0, seed=1, options=SMALL)


def test_the_g1_is_built_from_its_description(g1):
    assert g1.name == "unitree-g1" and g1.model.nq == 36 and g1.feet == ("left_leg", "right_leg")
    assert g1.hands == ("left_arm", "right_arm")
    assert 30 < g1.mass < 37 and 1.2 < g1.height < 1.4  # Unitree: 35 kg, 1.32 m
    for foot in g1.feet:  # soles flat on z = 0 at the reference posture
        pts = g1.contact_points_world(foot, g1.q_ref)
        assert np.allclose(pts[:, 2], 0.0, atol=1e-4)
    com = g1.com(g1.q_ref)
    lo = np.min([g1.contact_points_world(f, g1.q_ref)[:, :2].min(axis=0) for f in g1.feet], axis=0)
    hi = np.max([g1.contact_points_world(f, g1.q_ref)[:, :2].max(axis=0) for f in g1.feet], axis=0)
    assert np.all((lo < com[:2]) & (com[:2] < hi))  # the CoM above the feet's bounding box
    assert g1.nominal_lateral["left_leg"] == pytest.approx(-g1.nominal_lateral["right_leg"])
    assert g1.nominal_lateral["left_leg"] > 0.05


def test_the_g1_plans_a_flat_walk(g1, g1_plan, tmp_path):
    assert g1_plan.success, g1_plan.reason
    assert g1_plan.robot == "unitree-g1"
    report = check_plan(g1_plan, g1)  # collisions, contacts on surfaces, equilibrium, goal
    assert report.ok, report.problems
    assert len(g1_plan.states) >= 5 and {k for s in g1_plan.states for k in s.contacts} == set(g1.feet)
    assert g1_plan.states[0].q[2] == pytest.approx(robots.g1.ROOT_HEIGHT)  # its own height, not the scenario's
    assert g1_plan.states[-1].contacts["left_leg"].position[0] > 0.3  # it walked forward
    (back,), robot = load_plans([g1_plan.save(tmp_path / "g1.json")])
    assert robot is g1 and back.to_dict() == g1_plan.to_dict()


def test_a_plan_is_checked_against_its_own_robot(g1_plan, tmp_path):
    talos = robots.load_humanoid()
    path = g1_plan.save(tmp_path / "g1.json")
    with pytest.raises(planner.PlanFileError, match="plan was made for robot 'unitree-g1'"):
        planner.Plan.load(path, nq=talos.model.nq, robot=talos.name)


def test_unknown_robots_and_descriptions_are_refused():
    names = ", ".join(robots.robot_names())  # (the built-ins, and any a test registered)
    assert {"hrp2-like-talos", "hyq", "unitree-g1"} <= set(robots.robot_names())
    with pytest.raises(robots.UnknownRobotError, match=f"unknown robot 'nao'; available: {names}"):
        robots.load_robot("nao")
    with pytest.raises(robots.RobotError, match="already registered"):
        robots.register_robot(robots.describe("unitree-g1"))
    g1 = robots.describe("unitree-g1")
    with pytest.raises(robots.RobotError, match="at least two limbs with role FOOT"):
        robots.RobotDescription(g1.name, g1.summary, g1.urdf, g1.reference, g1.limbs[:1], 0.77, g1.reachability)
    with pytest.raises(robots.RobotError, match="patch"):
        robots.LimbDescription("leg", robots.LimbRole.FOOT, ("j",), "f", (0.1, -0.1))
    with pytest.raises(ValueError, match="'wing' is not a valid LimbRole"):
        robots.LimbDescription("leg", "wing", ("j",), "f", (0.1, 0.1))


def test_the_g1_s_hand_frame_is_turned_onto_its_fingers(g1):
    # the URDF's hand frame has the forearm along x and no palm normal: the contact frame
    # is HAND_REACH out along that x, its z pointing back to the wrist (z = -x)
    for side in ("left", "right"):
        hand = g1.frame_placement(f"{side}_arm", g1.q_ref)
        fid = g1.model.getFrameId(f"{side}_rubber_hand")
        pin.framesForwardKinematics(g1.model, g1.data, g1.q_ref)
        M = g1.data.oMf[fid]
        np.testing.assert_allclose(hand.rotation[:, 2], -M.rotation[:, 0], atol=1e-12)
        np.testing.assert_allclose(
            hand.translation, M.translation + robots.g1.HAND_REACH * M.rotation[:, 0], atol=1e-12
        )
        wrist = g1.data.oMf[g1.model.getFrameId(f"{side}_wrist_yaw_link")].translation
        assert (wrist - hand.translation) @ hand.rotation[:, 2] > 0.1  # z towards the wrist
    # the rubber hands collide (their visual meshes): a box at the fingertips is hit
    links = g1.limbs["left_arm"].links
    assert "left_rubber_hand_0" in links
    tip = g1.frame_placement("left_arm", g1.q_ref).translation
    box = robots.Obstacle("box", coal.Box(0.04, 0.04, 0.04), pin.SE3(np.eye(3), tip + [0.0, 0.0, 0.0]))
    assert any(a == "left_rubber_hand_0" for a, _ in robots.CollisionChecker(g1, [box]).colliding_pairs(g1.q_ref))
    with pytest.raises(robots.RobotError, match="frame_rotation needs frame_parent"):
        robots.LimbDescription("arm", robots.LimbRole.HAND, ("j",), "f", (0.03, 0.03), frame_rotation=(0.0, -90.0, 0.0))
    with pytest.raises(robots.RobotError, match="no visual geometry on link 'wing'"):
        import dataclasses

        robots.Robot(
            dataclasses.replace(robots.describe("unitree-g1"), name="g1-wing", collision_from_visual=("wing",))
        )
