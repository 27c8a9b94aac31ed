"""Joint-torque limits with static equilibrium (``equilibrium.torques``).

Against an independent LP in the point forces (the appendix's robust faces of
``tests/reference.py``, the equilibrium written in the world frame, the torque rows with
their robust margins found by enumerating every vertex of every error box), on random
postures (random Jacobians and gravity torques over the battery's contacts) and by
construction (a foot whose ankle holds a known moment).
"""

import functools

import numpy as np
import pytest
from cases import MASS, battery
from reference import G, _cross_matrix, robust_face_bounds
from scipy.optimize import linprog

import equilibrium as eq
from equilibrium.torques import torque_feasible, torque_margins

VERTICES = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


def reference(case, m, e_point, com, g, J, limits) -> bool:
    """Feasibility of the robust torque-limited equilibrium, written independently."""
    points, normals, t1, t2, mu = case.arrays()
    k, n = len(points), len(g)
    A_ub, b_ub = [], []
    for i in range(k):
        B, b = robust_face_bounds(normals[i], t1[i], t2[i], mu, m, e_point[i])
        row = np.zeros((len(B), 3 * k))
        row[:, 3 * i : 3 * i + 3] = B
        A_ub.append(row)
        b_ub.append(b)
    # robust torque rows: tau_j = g_j - sum_i J_i[:, j] . (f_i + e_i) for every vertex error
    margin = np.zeros(n)
    for i in range(k):
        R = np.array([t1[i], t2[i], normals[i]])
        errors = e_point[i] * VERTICES @ R  # world errors at the box's vertices
        margin += np.max(np.abs(errors @ J[i]), axis=0)  # the worst vertex, per joint
    T = np.hstack([J[i].T for i in range(k)])  # (n, 3k): sum_i J_i^T f_i
    for j in range(n):
        if np.isfinite(limits[j]):
            A_ub += [-T[j : j + 1], T[j : j + 1]]
            b_ub += [[limits[j] - margin[j] - g[j]], [limits[j] - margin[j] + g[j]]]
    A_eq = np.zeros((6, 3 * k))
    for i in range(k):
        A_eq[:3, 3 * i : 3 * i + 3] = np.eye(3)
        A_eq[3:, 3 * i : 3 * i + 3] = _cross_matrix(points[i])
    grav = np.array([0.0, 0.0, -G])
    w0 = np.concatenate([-MASS * grav, -MASS * np.cross(com, grav)])
    res = linprog(np.zeros(3 * k), A_ub=np.vstack(A_ub), b_ub=np.concatenate(b_ub), A_eq=A_eq, b_eq=w0,
                  bounds=[(None, None)] * (3 * k), method="highs")  # fmt: skip
    assert res.status in (0, 2), res.message
    return res.status == 0


@functools.cache
def _draws():
    rng = np.random.default_rng(21)
    out = []
    for _, case in battery(seed=8, per_group=5):
        k, n = len(case.points), 6
        J = rng.normal(scale=0.4, size=(k, 3, n))
        g = rng.normal(scale=20.0, size=n)
        out.append((case, J, g, rng))
    return out


@pytest.mark.parametrize("e_max", [0.0, 4.0])
def test_verdicts_agree_with_an_independent_lp(e_max):
    feasible = infeasible = 0
    rng = np.random.default_rng(5)
    for case, J, g, _ in _draws():
        scale = rng.choice([0.5, 1.0], size=len(case.points))
        problem = eq.EquilibriumProblem(case.contacts(), MASS, 4, e_max, error_scale=scale)
        stable = eq.make_test("lp", case.contacts(), mass=MASS, e_max=e_max, error_scale=scale)
        for com in case.coms[:6]:
            if not stable.is_stable(com):
                continue
            for limit in (30.0, 80.0, 200.0):
                limits = np.full(len(g), limit)
                got = torque_feasible(problem, com, g, J, limits)
                want = reference(case, 4, e_max * scale, com, g, J, limits)
                assert got.feasible == want, (com, limit)
                if got.feasible:
                    feasible += 1
                    assert np.all(np.abs(got.torques) <= limits - got.margins + 1e-6)
                    assert stable.is_stable(com)  # (the forces balance: checked by the LP's rows)
                else:
                    infeasible += 1
    assert feasible >= 5 and infeasible >= 5  # both answers occur


def test_unlimited_joints_are_plain_equilibrium():
    for case, J, g, _ in _draws()[:4]:
        problem = eq.EquilibriumProblem(case.contacts(), MASS, 4, 3.0)
        test = eq.make_test("lp", case.contacts(), mass=MASS, e_max=3.0)
        for com in case.coms:
            got = torque_feasible(problem, com, g, J, np.full(len(g), np.inf)).feasible
            assert got == test.is_stable(com)


def test_a_foot_whose_ankle_holds_a_known_moment():
    """One flat sole, one 'ankle' joint about y at the sole's centre: its torque is the moment
    of the contact forces about y, m g (c_x - x_ankle) at rest. A CoM 5 cm ahead needs
    0.05 m g (28.4 N m): feasible with 30 N m, not with 25."""
    foot = np.array([[0.1, 0.05, 0.0], [0.1, -0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]])
    cs = eq.ContactSet(foot, np.tile([0.0, 0.0, 1.0], (4, 1)), 0.8)
    problem = eq.EquilibriumProblem(cs, MASS, 4, 0.0)
    # a point force f at p = (x, y, 0) has moment about the ankle's y axis: z f_x - x f_z
    # (the ankle at the origin); the joint's torque balancing it is tau = -(moment)
    J = np.zeros((4, 3, 1))
    J[:, 0, 0] = 0.0  # z = 0
    J[:, 2, 0] = -foot[:, 0]
    com = np.array([0.05, 0.0, 0.9])
    g = np.array([0.0])  # the ankle's own gravity torque is not in this model (the CoM gives it)
    need = 0.05 * MASS * G
    ok = torque_feasible(problem, com, g, J, [need + 2.0])
    assert ok.feasible and abs(abs(ok.torques[0]) - need) < 1e-6
    assert not torque_feasible(problem, com, g, J, [need - 2.0]).feasible


def test_the_margins_are_the_worst_vertex():
    case, J, _, _ = _draws()[0]
    problem = eq.EquilibriumProblem(case.contacts(), MASS, 4, 5.0)
    points, normals, t1, t2, _ = case.arrays()
    want = np.zeros(J.shape[2])
    for i in range(len(points)):
        R = np.array([t1[i], t2[i], normals[i]])
        want += np.max(np.abs(5.0 * VERTICES @ R @ J[i]), axis=0)
    np.testing.assert_allclose(torque_margins(problem, J), want, rtol=1e-12)


def test_bad_input():
    case, J, g, _ = _draws()[0]
    problem = eq.EquilibriumProblem(case.contacts(), MASS)
    com = case.coms[0]
    with pytest.raises(ValueError, match=r"jacobians must have shape"):
        torque_feasible(problem, com, g, J[:, :2], np.full(len(g), 10.0))
    with pytest.raises(ValueError, match="limits must be"):
        torque_feasible(problem, com, g, J, np.full(len(g), -1.0))
    with pytest.raises(TypeError, match="problem must be an EquilibriumProblem"):
        torque_feasible("lp", com, g, J, np.full(len(g), 10.0))


@pytest.fixture(scope="module")
def robot():
    from robots import load_humanoid

    return load_humanoid()


def _standing(robot):
    """The reference posture's two soles as contacts (flat ground, mu 0.6)."""
    from planner.plan import Contact

    q = robot.q_ref.copy()
    contacts = {}
    for limb in robot.feet:
        M = robot.frame_placement(limb, q)
        pts = robot.contact_points_world(limb, q)
        contacts[limb] = Contact("ground", np.array(M.translation), np.array(M.rotation), 0.6, pts)
    return q, contacts


def test_a_posture_s_torques_are_pinocchio_s_inverse_dynamics(robot):
    """The torques of the returned forces against pinocchio's RNEA at rest with those forces
    applied at the contact points (external forces on the joints: an independent path)."""
    import pinocchio as pin

    from planner.torque_limits import stance_torques

    q, contacts = _standing(robot)
    check = stance_torques(robot, q, contacts, 5.0, 4)
    assert check.feasible
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, q)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    k = 0
    for limb in sorted(contacts):
        frame = model.frames[model.getFrameId(robot.limbs[limb].frame)]
        oMi = data.oMi[frame.parentJoint]
        for p in contacts[limb].points:
            f = check.forces[k]
            k += 1
            # the force f at the world point p, as a spatial force in the joint's frame
            local = oMi.actInv(pin.SE3(np.eye(3), p)).act(pin.Force(f, np.zeros(3)))
            fext[frame.parentJoint] += local
    tau = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv), fext)
    np.testing.assert_allclose(tau[6:], check.torques, atol=1e-6)
    assert np.abs(tau[:6]).max() < 1e-6  # the forces balance the free flyer: static equilibrium


def test_a_posture_beyond_its_limits_is_refused(robot):
    from planner.torque_limits import stance_torques

    q, contacts = _standing(robot)
    assert stance_torques(robot, q, contacts, 0.0, 4).feasible
    weak = robot.effort_limits * 0.02  # every motor at 2 % of its rating
    assert not stance_torques(robot, q, contacts, 0.0, 4, limits=weak).feasible
    check = stance_torques(robot, q, contacts, 0.0, 4)
    at = np.abs(check.torques) / robot.effort_limits  # the torques of some feasible distribution
    assert at.max() <= 1.0


def test_the_region_with_torques():
    """Unlimited: sv's section. Limited: every vertex holds, 5 mm beyond each edge does not,
    and an ankle's limit cuts the sole's region at c_x = limit / (m g) ahead of the ankle."""
    from equilibrium.torques import torque_region

    regions = 0
    for case, J, g, _ in _draws()[:5]:
        problem = eq.EquilibriumProblem(case.contacts(), MASS, 4, 2.0)
        free = torque_region(problem, g, J, np.full(len(g), np.inf))
        section = eq.make_test("sv", case.contacts(), mass=MASS, e_max=2.0).support_polygon()
        if len(section) == 0:
            assert len(free) == 0
            continue
        assert np.abs(eq.polygon.signed_distance(section, free)).max() < 2e-3  # vertices on its border
        limited = torque_region(problem, g, J, np.full(len(g), 120.0))
        if len(limited) == 0:  # no CoM within these limits
            assert not any(torque_feasible(problem, np.r_[v, 0.9], g, J, np.full(len(g), 120.0)).feasible for v in free)
            continue
        regions += 1
        centre = eq.polygon.centroid(limited)
        for v in limited:  # (1 mm inside: a vertex itself is on the border, where the LP is a tie)
            inside = v + 0.001 * (centre - v) / np.linalg.norm(centre - v)
            assert torque_feasible(problem, np.r_[inside, 0.9], g, J, np.full(len(g), 120.0)).feasible
        for a, b in zip(limited, np.roll(limited, -1, axis=0), strict=True):
            if np.hypot(*(b - a)) > 0.01:
                out = (a + b) / 2 + 0.005 * np.array([b[1] - a[1], a[0] - b[0]]) / np.hypot(*(b - a))
                assert not torque_feasible(problem, np.r_[out, 0.9], g, J, np.full(len(g), 120.0)).feasible
    assert regions >= 1
    foot = np.array([[0.1, 0.05, 0.0], [0.1, -0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]])
    problem = eq.EquilibriumProblem(eq.ContactSet(foot, np.tile([0.0, 0.0, 1.0], (4, 1)), 0.8), MASS, 4, 0.0)
    J = np.zeros((4, 3, 1))
    J[:, 2, 0] = -foot[:, 0]
    region = torque_region(problem, [0.0], J, [0.03 * MASS * G], tolerance=1e-5)
    assert region[:, 0].max() == pytest.approx(0.03, abs=1e-4) and region[:, 0].min() == pytest.approx(-0.03, abs=1e-4)
    assert region[:, 1].max() == pytest.approx(0.05, abs=1e-4)  # the sole's own edge across
