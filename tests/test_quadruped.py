"""A quadruped through the same planner (issue 31): HyQ's description, ball feet (a point
contact, a position-only IK target), the per-robot foot rules, and plans that
``planner check`` accepts, recomputing everything from the configurations."""

import numpy as np
import pinocchio as pin
import pytest

import planner
import robots
import scenarios as sc
from planner.check import check_plan
from planner.contacts import contact_of, project, target_of
from planner.goal import goal_miss
from planner.moves import foot_distance_limits
from planner.ranking import RankingWeights, candidate_scores
from robots import IKOptions, Target, solve_ik


@pytest.fixture(scope="module")
def hyq():
    return robots.load_robot("hyq")


def _flat(goal=(0.6, 0.0), yaw=0.0):
    ground = sc.Surface("ground", "ground", (0.5, 0.0, -0.05), (4.0, 3.0, 0.1), (0.0, 0.0, 0.0), 0.6, (0.6,) * 3)
    pose = sc.Pose((goal[0], goal[1], 0.9265), yaw)
    return sc.Scenario("flat", (ground,), sc.Pose((0.0, 0.0, 0.9265)), pose, {"root_height": 0.9265})


def test_hyq_is_built_from_its_description(hyq):
    assert hyq.name == "hyq" and hyq.model.nq == 19 and len(hyq.feet) == 4 and hyq.hands == ()
    assert 80 < hyq.mass < 95  # IIT: about 85 kg
    for foot in hyq.feet:
        limb = hyq.limbs[foot]
        assert limb.ball_radius == robots.hyq.FOOT_RADIUS and limb.contact_points.shape == (1, 3)
        # the ball's lowest point on z = 0, its centre one radius above
        assert hyq.contact_points_world(foot, hyq.q_ref)[0, 2] == pytest.approx(0.0, abs=1e-4)
        assert hyq.frame_placement(foot, hyq.q_ref).translation[2] == pytest.approx(limb.ball_radius, abs=1e-4)
    assert robots.CollisionChecker(hyq).colliding_pairs(hyq.q_ref) == []
    offsets = np.array([hyq.nominal_offsets[f][:2] for f in hyq.feet])
    assert np.allclose(np.abs(offsets), np.abs(offsets[0]), atol=1e-3)  # a rectangle about the root
    assert hyq.nominal_ahead["lf_leg"] > 0.3 and hyq.nominal_ahead["lh_leg"] < -0.3
    assert len(hyq.reachability.hip_offsets()) == 4


def test_a_ball_foot_is_placed_by_its_position_alone(hyq):
    # a 3-DoF leg cannot hold an orientation: the other feet keep their centres while the
    # root moves (a pose task on them would ask 6 constraints of 3 joints)
    q = hyq.q_ref.copy()
    goal = hyq.frame_placement("lf_leg", q).translation + [0.12, 0.03, 0.08]
    r = solve_ik(
        hyq, q, {"lf_leg": Target(position=goal)}, [f for f in hyq.feet if f != "lf_leg"], IKOptions(move_root=True)
    )
    assert r.success, r.reason
    assert np.linalg.norm(hyq.frame_placement("lf_leg", r.q).translation - goal) < 1e-5
    for f in hyq.feet[1:]:
        assert np.linalg.norm(hyq.frame_placement(f, r.q).translation - hyq.frame_placement(f, q).translation) < 1e-5
    with pytest.raises(ValueError, match="at most one of rotation"):
        Target(position=goal, rotation=np.eye(3), normal=np.array([0.0, 0.0, 1.0]))


def test_a_ball_contact_is_its_lowest_point_on_an_inclined_face(hyq):
    # a 20-degree face: the ball's centre one radius along the normal from the contact
    # point, the contact back from the IK's configuration to the same point and frame
    block = sc.Surface("b", "block", (0.45, 0.3, 0.02), (0.4, 0.4, 0.04), (20.0, 0.0, 0.0), 0.5, (0.5,) * 3)
    target, contact = project(hyq, "lf_leg", block, np.array([0.45, 0.3, 0.1]), 0.0)
    assert target.rotation is None and target.normal is None
    assert np.allclose(target.position, contact.position + robots.hyq.FOOT_RADIUS * block.normal)
    assert contact.points.shape == (1, 3) and np.allclose(contact.points[0], contact.position)
    assert block.distance(contact.position) < 1e-9
    assert np.allclose(contact.normal, block.normal)
    others = [f for f in hyq.feet if f != "lf_leg"]
    r = solve_ik(hyq, hyq.q_ref, {"lf_leg": target}, others, IKOptions(move_root=True))
    assert r.success, r.reason
    back = contact_of(hyq, "lf_leg", r.q, block, contact)
    assert np.linalg.norm(back.position - contact.position) < 1e-5 and np.array_equal(back.rotation, contact.rotation)
    assert target_of(hyq, "lf_leg", back, lift=0.05).position == pytest.approx(
        contact.position + (0.05 + robots.hyq.FOOT_RADIUS) * block.normal, abs=1e-5
    )


def test_foot_distance_limits_are_per_pair(hyq):
    talos = robots.load_humanoid()
    assert foot_distance_limits(talos, 0.45) == {("left_leg", "right_leg"): 0.45, ("right_leg", "left_leg"): 0.45}
    limits = foot_distance_limits(hyq, 0.45)
    diagonal = np.linalg.norm((hyq.nominal_offsets["lf_leg"] - hyq.nominal_offsets["rh_leg"])[:2])
    assert diagonal > 0.9 and limits["lf_leg", "rh_leg"] == pytest.approx(diagonal + 0.225)
    assert limits["lf_leg", "rf_leg"] < limits["lf_leg", "rh_leg"]


def _landing_scores(positions, feet, lateral, **extra):
    """candidate_scores of landings ``positions`` on flat ground at the key pose (0, 0, 0),
    heading x, the other feet ``feet`` in reach."""
    surface = sc.Surface("g", "ground", (0.0, 0.0, -0.05), (4.0, 4.0, 0.1), (0.0, 0.0, 0.0), 0.6, (0.6,) * 3)
    return candidate_scores(
        positions,
        distances=np.zeros(len(positions)),
        surfaces=[surface] * len(positions),
        pose=np.zeros(3),
        yaw=0.0,
        foot=True,
        lateral=lateral,
        old_position=None,
        feet=feet,
        max_foot_distance=np.full(len(feet), 2.0),
        weights=RankingWeights(narrow_depth=0.0, min_foot_gap=0.05),
        **extra,
    )


def test_the_crossing_rule_holds_against_the_other_side_only():
    # a left front foot landing beside the left hind foot's line is not "crossed"; landing
    # beyond the right feet is
    pos = np.array([[0.5, 0.05, 0.0], [0.5, -0.5, 0.0]])
    feet = [np.array([-0.4, 0.3, 0.0]), np.array([-0.4, -0.3, 0.0])]
    by_side = _landing_scores(pos, feet, 0.3, feet_lateral=[0.3, -0.3])
    assert np.isfinite(by_side[0]) and by_side[1] == -np.inf  # beyond the right hind foot: crossed
    # against every other foot (feet_lateral None) the first is refused: it lands right of
    # the left hind foot
    every = _landing_scores(pos, feet, 0.3)
    assert every[0] == -np.inf


def test_each_foot_of_a_quadruped_has_its_own_goal(hyq):
    scenario = _flat((1.0, 0.0), 90.0)
    R = np.array([[0.0, -1.0], [1.0, 0.0]])
    at = {}
    for f in hyq.feet:
        p = np.zeros(3)
        p[:2] = np.array([1.0, 0.0]) + R @ hyq.nominal_offsets[f][:2]
        at[f] = planner.Contact("ground", p, np.eye(3), 0.6, p[None])
    assert goal_miss(at, scenario, 0.1, hyq) is None
    # the same feet, unturned: the front feet are 0.5 m off their places at the goal
    moved = {
        f: planner.Contact("ground", c.position + [0.4, 0.0, 0.0], np.eye(3), 0.6, c.points) for f, c in at.items()
    }
    assert "from its place at the goal" in goal_miss(moved, scenario, 0.1, hyq)


def test_description_rules_for_ball_feet_and_hips_are_checked():
    with pytest.raises(robots.RobotError, match="exactly one of patch"):
        robots.LimbDescription("leg", robots.LimbRole.FOOT, ("j",), "f", (0.1, 0.1), ball_radius=0.02)
    with pytest.raises(robots.RobotError, match="exactly one of patch"):
        robots.LimbDescription("leg", robots.LimbRole.FOOT, ("j",), "f")
    with pytest.raises(robots.RobotError, match="ball_radius must be > 0"):
        robots.LimbDescription("leg", robots.LimbRole.FOOT, ("j",), "f", ball_radius=-0.02)
    with pytest.raises(robots.RobotError, match="for a foot, not a hand"):
        robots.LimbDescription("arm", robots.LimbRole.HAND, ("j",), "f", ball_radius=0.02)
    hyq = robots.describe("hyq")
    reach = hyq.reachability
    with pytest.raises(robots.RobotError, match="one hip per foot"):
        three = robots.Reachability(
            reach.trunk_size, reach.trunk_offset, reach.hip_offset, reach.leg_reach, reach.hips[:3]
        )
        robots.RobotDescription("q3", "", hyq.urdf, hyq.reference, hyq.limbs, 0.6, three)
    with pytest.raises(robots.RobotError, match="must give each foot's hip"):
        robots.RobotDescription(
            "q4",
            "",
            hyq.urdf,
            hyq.reference,
            hyq.limbs,
            0.6,
            robots.Reachability(reach.trunk_size, reach.trunk_offset, reach.hip_offset, reach.leg_reach),
        )
    with pytest.raises(robots.RobotError, match="triples"):
        robots.Reachability((1.0, 1.0, 1.0), 0.1, (0.0, 0.1, 0.0), 0.7, hips=((0.0, 0.1),))


def test_hyq_turns_on_flat_ground_and_the_plan_checks(hyq):
    # the staged search plans a biped's footsteps: a quadruped runs the depth-first search
    p = planner.plan(_flat((-1.0, 0.0), 180.0), hyq, method="lp", e_max=0.0, seed=0)
    assert p.success, p.reason
    assert p.stats["search"] == "dfs"
    report = check_plan(p, hyq)
    assert report.ok, report.problems
    moved = [s.moving for s in p.states if s.kind == "place"]
    assert set(moved) == set(hyq.feet)  # every foot stepped
    assert all(len(s.contacts) >= 3 for s in p.states)  # one foot at a time
    last = p.states[-1]
    R = pin.Quaternion(last.q[3:7]).normalized().toRotationMatrix()
    yaw = np.arctan2(R[1, 0], R[0, 0])
    assert abs(abs(yaw) - np.pi) < 0.35  # turned about to face the goal's heading


def _anymal() -> robots.RobotDescription:
    """ANYmal B (example-robot-data), described here and nowhere in the planner: a third
    robot is data. Its ball (radius 0.031 m) is centred 0.02325 m up the foot link."""
    from robots.assets import robot_file

    legs = ("LF", "RF", "LH", "RH")

    def reference(model):
        q = np.array(model.referenceConfigurations["standing"], dtype=float)
        q[2] = 0.48810  # the SRDF's 0.4792 m put the balls 8.9 mm into the ground
        return q

    limbs = tuple(
        robots.LimbDescription(
            f"{leg.lower()}_leg",
            robots.LimbRole.FOOT,
            tuple(f"{leg}_{j}" for j in ("HAA", "HFE", "KFE")),
            f"{leg}_ball",
            frame_parent=f"{leg}_FOOT",
            frame_offset=(0.0, 0.0, 0.02325),
            ball_radius=0.031,
        )
        for leg in legs
    )
    hips = tuple((0.277 * sx, 0.116 * sy, 0.0) for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)))
    return robots.RobotDescription(
        name="anymal-b-in-a-test",
        summary="ANYmal B, described by a test",
        urdf=lambda: robot_file("anymal_b_simple_description", "robots", "anymal.urdf").read_text(),
        reference=reference,
        limbs=limbs,
        root_height=0.48810,
        reachability=robots.Reachability((0.6, 0.3, 0.3), 0.08, hips[0], 0.55, hips),
        srdf=lambda: robot_file("anymal_b_simple_description", "srdf", "anymal.srdf"),
        feet_at_offsets=True,
    )


def test_a_third_robot_needs_no_planner_edit():
    robots.register_robot(_anymal())
    anymal = robots.load_robot("anymal-b-in-a-test")
    assert len(anymal.feet) == 4 and 25 < anymal.mass < 35
    for foot in anymal.feet:
        assert anymal.contact_points_world(foot, anymal.q_ref)[0, 2] == pytest.approx(0.0, abs=1e-3)
    p = planner.plan(_flat((0.6, 0.0)), anymal, method="lp", e_max=0.0, seed=0)
    assert p.success, p.reason
    assert p.robot == "anymal-b-in-a-test"
    report = check_plan(p, anymal)
    assert report.ok, report.problems
    assert all(p.states[-1].contacts[f].position[0] > p.states[0].contacts[f].position[0] + 0.3 for f in anymal.feet)


@pytest.fixture(scope="module")
def hyq_rubble(hyq):
    return planner.plan("rubble", hyq, seed=0)


def test_hyq_s_mujoco_model_is_pinocchio_s(hyq, hyq_rubble):
    # the Collada meshes MuJoCo cannot read reach it as pinocchio's vertices; the balls are
    # spheres on the planned contact points
    mujoco = pytest.importorskip("mujoco")
    from planner.lab.trial.model import build_model
    from planner.lab.trial.options import TrialOptions

    assert hyq_rubble.success, hyq_rubble.reason
    sim = build_model(hyq, hyq_rubble.scenario, TrialOptions())
    names = {mujoco.mj_id2name(sim.model, mujoco.mjtObj.mjOBJ_GEOM, i) for i in range(sim.model.ngeom)}
    assert {"trunk_0", "lf_upperleg_0", "rh_hipassembly_0"} <= names
    data = mujoco.MjData(sim.model)
    state = hyq_rubble.states[13]
    data.qpos[:] = sim.qpos(state.q)
    mujoco.mj_forward(sim.model, data)
    assert abs(float(sim.model.body_mass.sum()) - hyq.mass) < 1e-3
    assert np.linalg.norm(data.subtree_com[1] - hyq.com(state.q)) < 1e-3
    for limb, contact in state.contacts.items():
        g = sim.contact_geoms[limb]
        assert sim.model.geom_size[g][0] == pytest.approx(robots.hyq.FOOT_RADIUS)
        bottom = data.geom_xpos[g] - robots.hyq.FOOT_RADIUS * contact.normal
        assert np.linalg.norm(bottom - contact.points[0]) < 1e-5


def test_hyq_s_stances_hold_in_simulation_at_zero_error(hyq, hyq_rubble):
    # three-ball and four-ball stances of the rubble plan at zero error: held, once the
    # ball feet's planned forces enter the feed-forward as the contacts load (applied at
    # once, their tangential parts slid the balls 6-7 mm in the first 40 ms)
    pytest.importorskip("mujoco")
    from planner.lab.trial.control import setpoint
    from planner.lab.trial.model import build_model
    from planner.lab.trial.options import TrialOptions
    from planner.lab.trial.simulate import simulate, unit_draws

    opts = TrialOptions(seconds=1.0)
    sim = build_model(hyq, hyq_rubble.scenario, opts)
    outcomes = {}
    for ramp in (opts.load_ramp, 0.0):
        o = TrialOptions(seconds=1.0, load_ramp=ramp)
        for k in (9, 13):
            sp = setpoint(hyq, sim, hyq_rubble.states[k], int(hyq_rubble.settings["generators"]))
            assert len(sp.points) == len(hyq_rubble.states[k].contacts)  # a point per ball
            outcomes[ramp, k] = simulate(sim, sp, 0.0, unit_draws(0, k, 0, len(sp.points), o), o)[0].outcome
    assert outcomes[opts.load_ramp, 9] == outcomes[opts.load_ramp, 13] == "held"
    assert "slipped" in (outcomes[0.0, 9], outcomes[0.0, 13])


TURN_90 = str(__import__("pathlib").Path(__file__).parent / "data" / "turn_90.json")


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["rubble", "stairs", TURN_90])
@pytest.mark.parametrize("e_max", [None, 0.0])
def test_hyq_crosses_the_built_ins(hyq, scene, e_max):
    # seeds 0-2 here; the closing figures are over seeds 0-9 (python -m planner test3
    # --robot hyq --scenarios rubble,stairs,tests/data/turn_90.json --seeds 0-9)
    for seed in range(3):
        p = planner.plan(scene, hyq, seed=seed, e_max=e_max)
        assert p.success, (seed, p.reason)
        report = check_plan(p, hyq)
        assert report.ok, (seed, report.problems)
        if e_max is None:
            assert not any(s.robustness < float(p.settings["e_max"]) - 1e-9 for s in p.states[1:])


@pytest.mark.slow
def test_hyq_plans_are_deterministic_in_fresh_processes(tmp_path):
    import subprocess
    import sys

    code = (
        "import hashlib, numpy as np, planner, robots;"
        "p = planner.plan('rubble', robots.load_robot('hyq'), seed=4);"
        "print(hashlib.sha1(b''.join(np.round(s.q, 9).tobytes() for s in p.states)).hexdigest())"
    )
    runs = {
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout for _ in "ab"
    }
    assert len(runs) == 1


@pytest.mark.slow
def test_the_g1_holds_the_slope_s_rails(tmp_path):
    # its hands (turned contact frames, visual meshes as collision) on the rails: the slope
    # at friction 0.15 is not crossed by feet alone
    g1 = robots.load_robot("unitree-g1")
    p = planner.plan("slope", g1, seed=2, e_max=0.0)
    assert p.success, p.reason
    assert check_plan(p, g1).ok
    assert sum(any(k in g1.hands for k in s.contacts) for s in p.states) > len(p.states) / 3


def test_a_knife_edge_tripod_is_checked_on_its_own_contacts(hyq):
    # HyQ's rubble plan, seed 7, e_max 0 (tests/data/hyq_knife_edge_tripod.json, a file: a
    # planner change may plan that seed otherwise): at state 49 three balls stand
    # almost in line, the CoM 0.2 mm inside their triangle; a micrometre of IK moves lp's
    # robustness by 0.05 N. The stored number is the stored contacts' (which forward
    # kinematics realises to the IK's tolerance); an edited number is still caught
    import dataclasses
    from pathlib import Path

    from planner.measures import differences, recompute

    p = planner.Plan.load(Path(__file__).parent / "data" / "hyq_knife_edge_tripod.json", nq=hyq.model.nq, robot="hyq")
    assert p.success, p.reason
    measures = recompute(p, hyq)
    knife = [
        i for i, (s, m) in enumerate(zip(p.states, measures, strict=True)) if abs(s.robustness - m.robustness) > 0.02
    ]
    assert knife, "no state where a micrometre matters: the test no longer exercises the excuse"
    assert differences(p, measures) != [] and differences(p, measures, hyq) == []
    assert check_plan(p, hyq).ok
    i = knife[0]
    edited = list(p.states)
    edited[i] = dataclasses.replace(p.states[i], robustness=p.states[i].robustness + 1.0)
    problems = check_plan(dataclasses.replace(p, states=tuple(edited)), hyq).problems
    assert any(f"state {i}: stored robustness" in x for x in problems), problems


def test_hyq_s_plan_is_reviewed_and_reported(hyq, hyq_rubble, tmp_path):
    # the static review page (meshes, contacts, cones; glyphs scaled to HyQ's 0.87 m) and
    # the report, drawn from the numbers recomputed for HyQ
    from planner import view
    from planner.view.report import write_report

    assert view.ViewOptions().scale(hyq) == pytest.approx(hyq.height / 1.54)
    page = view.write_page([hyq_rubble], hyq, tmp_path / "hyq.html")
    html = page.read_text()
    assert html.count("window.__handle(new Uint8Array(buffer))") > 100 and page.stat().st_size > 500_000
    png, report = write_report([hyq_rubble], ["hyq"], tmp_path, hyq)
    assert png.stat().st_size > 10_000 and png.name in report.read_text()


def test_a_hind_foot_landing_ahead_of_its_front_foot_comes_last():
    # the left hind foot (nominal 0.37 m behind the root) landing ahead of the left front
    # foot (0.37 m ahead) loses the backward penalty: tried after every landing in order
    pos = np.array([[0.50, 0.30, 0.0], [0.10, 0.30, 0.0]])
    feet = [np.array([0.40, 0.30, 0.0]), np.array([0.40, -0.30, 0.0])]  # left front, right front
    free = _landing_scores(pos, feet, 0.3, feet_lateral=[0.3, -0.3], nominal_ahead=-0.37)  # (a biped's: no order)
    ordered = _landing_scores(pos, feet, 0.3, feet_lateral=[0.3, -0.3], nominal_ahead=-0.37, feet_ahead=[0.37, 0.37])
    assert ordered[0] == pytest.approx(free[0] - RankingWeights().backward_penalty)
    assert ordered[1] == free[1]  # behind the front foot: in order, unchanged
