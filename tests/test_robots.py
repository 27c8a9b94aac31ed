"""The HRP-2-like humanoid: size, reference posture, IK and collisions (offline)."""

import coal
import numpy as np
import pinocchio as pin
import pytest

from robots import CollisionChecker, IKOptions, Obstacle, Target, load_humanoid, solve_ik
from robots.urdf_scale import scale_urdf


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def ground():
    return Obstacle("ground", coal.Box(6.0, 6.0, 0.2), pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.1])))


def test_mass_and_height_are_hrp2s(robot):
    assert robot.mass == pytest.approx(58.0, rel=0.01)
    assert robot.height == pytest.approx(1.54, rel=0.01)


def test_reference_posture_soles_flat_on_ground(robot):
    for leg in ("left_leg", "right_leg"):
        z = robot.contact_points_world(leg, robot.q_ref)[:, 2]
        assert np.all(np.abs(z) < 5e-3)
        M = robot.frame_placement(leg, robot.q_ref)
        assert M.rotation[:, 2] @ [0, 0, 1] > np.cos(np.deg2rad(1.0))


def test_no_self_collision_at_reference(robot):
    cc = CollisionChecker(robot)
    assert cc.colliding_pairs(robot.q_ref) == []


def test_soles_touch_ground_unless_ignored(robot):
    cc = CollisionChecker(robot, [ground()])
    q = robot.q_ref.copy()
    q[2] -= 0.01  # sink 1 cm
    hits = cc.colliding_pairs(q)
    assert {a for a, _ in hits} >= {"leg_left_6_link_0", "leg_right_6_link_0"}
    assert cc.is_collision_free(q, ignore=[("left_leg", "ground"), ("right_leg", "ground")])
    q[2] -= 0.5  # knees and more into the ground: not excused by the sole exclusions
    assert not cc.is_collision_free(q, ignore=[("left_leg", "ground"), ("right_leg", "ground")])


def test_self_collision_is_detected(robot):
    """Random left-arm postures within limits: some hit the body, and those hits involve the arm."""
    cc = CollisionChecker(robot)
    arm = robot.limbs["left_arm"]
    rng = np.random.default_rng(4)
    hits = 0
    for _ in range(60):
        q = robot.q_ref.copy()
        q[list(arm.idx_q)] = rng.uniform(arm.lower, arm.upper)
        pairs = cc.colliding_pairs(q)
        if pairs:
            hits += 1
            assert any("left" in a or "left" in b for a, b in pairs)
    assert 0 < hits < 60


def sample_target(robot, rng, limb):
    L = robot.limbs[limb]
    q = robot.q_ref.copy()
    idx = list(L.idx_q)
    q[idx] = 0.5 * rng.uniform(L.lower, L.upper) + 0.5 * q[idx]
    M = robot.frame_placement(limb, q)
    if L.kind == "foot":
        return Target.from_placement(M)
    return Target(position=np.array(M.translation), normal=np.array(M.rotation[:, 2]))


def test_ik_reaches_sampled_reachable_targets(robot):
    rng = np.random.default_rng(0)
    successes = 0
    trials = 40
    for i in range(trials):
        limb = ("left_leg", "right_leg", "left_arm", "right_arm")[i % 4]
        fixed = [n for n in ("left_leg", "right_leg") if n != limb]
        target = sample_target(robot, rng, limb)
        before = {n: robot.frame_placement(n, robot.q_ref) for n in fixed}
        r = solve_ik(robot, robot.q_ref, {limb: target}, fixed=fixed)
        if not r.success:
            continue
        successes += 1
        M = robot.frame_placement(limb, r.q)
        assert np.linalg.norm(M.translation - target.position) < 1e-4
        if target.rotation is not None:
            assert np.linalg.norm(pin.log3(target.rotation.T @ M.rotation)) < 1e-3
        else:
            assert np.arccos(np.clip(M.rotation[:, 2] @ target.normal, -1, 1)) < 1e-3
        for n in fixed:
            assert np.linalg.norm(pin.log6(before[n].actInv(robot.frame_placement(n, r.q))).vector) < 1e-6
        assert np.all(r.q[7:] >= robot.model.lowerPositionLimit[7:] - 1e-9)
        assert np.all(r.q[7:] <= robot.model.upperPositionLimit[7:] + 1e-9)
    assert successes >= 0.9 * trials


def test_ik_moving_root_keeps_both_feet(robot):
    target = Target(position=np.array([0.35, 0.3, 0.9]), normal=np.array([0.0, 0.0, 1.0]))
    r = solve_ik(
        robot, robot.q_ref, {"left_arm": target}, fixed=["left_leg", "right_leg"], options=IKOptions(move_root=True)
    )
    assert r.success, r.reason
    assert not np.allclose(r.q[:3], robot.q_ref[:3])


@pytest.mark.parametrize(
    "limb, position",
    [("left_leg", [2.0, 0.0, 0.0]), ("right_arm", [0.0, -3.0, 1.0]), ("left_arm", [0.0, 0.0, 3.0])],
)
def test_ik_refuses_unreachable_targets(robot, limb, position):
    kind = robot.limbs[limb].kind
    target = (
        Target(position=np.array(position), rotation=np.eye(3))
        if kind == "foot"
        else Target(position=np.array(position), normal=np.array([0.0, 0.0, 1.0]))
    )
    r = solve_ik(robot, robot.q_ref, {limb: target}, fixed=["right_leg"] if limb != "right_leg" else [])
    assert not r.success
    assert "not reached" in r.reason
    assert r.position_error > 0.1


def test_ik_rejects_bad_arguments(robot):
    t = Target(position=np.zeros(3), rotation=np.eye(3))
    with pytest.raises(ValueError, match="unknown limb"):
        solve_ik(robot, robot.q_ref, {"tail": t})
    with pytest.raises(ValueError, match="q0"):
        solve_ik(robot, robot.q_ref[:-1], {"left_leg": t})
    with pytest.raises(ValueError, match="both targeted and fixed"):
        solve_ik(robot, robot.q_ref, {"left_leg": t}, fixed=["left_leg"])
    with pytest.raises(ValueError, match="at most one"):  # (neither: a point, a ball foot's target)
        Target(position=np.zeros(3), rotation=np.eye(3), normal=np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="unit"):
        Target(position=np.zeros(3), normal=np.array([0.0, 0.0, 2.0]))
    with pytest.raises(ValueError, match="max_iterations"):
        IKOptions(max_iterations=0)


def test_urdf_scaling():
    text = (
        '<robot name="r"><link name="a"><inertial><origin xyz="1 2 3"/><mass value="2"/>'
        '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
        '<collision><geometry><box size="1 1 2"/></geometry></collision></link></robot>'
    )
    out = scale_urdf(text, 0.5, 3.0)
    assert 'xyz="0.5 1.0 1.5"' in out and 'value="6.0"' in out and 'ixx="0.75"' in out and 'size="0.5 0.5 1.0"' in out
    with pytest.raises(ValueError):
        scale_urdf(text, 0.0, 1.0)
