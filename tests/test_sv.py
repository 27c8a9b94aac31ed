"""The shadow-vertex backend ``sv``: its compiled kernel, support function and edge cases."""

import numpy as np
import pytest
from cases import MASS, battery, cdd_hard_cases, rotation
from scipy.optimize import linprog
from test_polygons import hausdorff

import equilibrium as eq
from equilibrium.problem import EquilibriumProblem
from equilibrium.shadow_vertex import trace

CASES = [(i, m, e) for i in range(0, 24, 2) for m in (4, 8) for e in (0.0, 8.0)]


def problem(case, m, e):
    return EquilibriumProblem(case.contacts(), mass=MASS, generators=m, e_max=e)


def lp_support(prob, a):
    """max a . c_xy over the section by HiGHS on the full 6-row LP (8), independent of sv."""
    V = prob.V_w
    w0 = prob.wrench(np.zeros((1, 2)))[0]  # CoM at the origin; c enters rows 3, 4
    n = V.shape[1]
    # unknowns beta (n), c_x, c_y: V beta - (0,0,0, c_y, -c_x, 0) = w0
    A = np.zeros((6, n + 2))
    A[:, :n] = V
    A[4, n] = 1.0
    A[3, n + 1] = -1.0
    res = linprog(np.r_[np.zeros(n), -a], A_eq=A, b_eq=w0, bounds=[(0, None)] * n + [(-100, 100)] * 2, method="highs")
    assert res.status == 0
    return -res.fun


@pytest.mark.parametrize("index, m, e", CASES[::3])
def test_compiled_kernel_equals_the_pure_numpy_reference(index, m, e):
    prob = problem(battery(3, 12)[index][1], m, e)
    fast, slow = trace(prob), trace(prob, compiled=False)
    assert fast[0] == slow[0] and fast[2] == slow[2]
    np.testing.assert_array_equal(fast[1], slow[1])


@pytest.mark.parametrize("index, m, e", CASES)
def test_support_function_equals_the_lp_optimum(index, m, e):
    prob = problem(battery(3, 12)[index][1], m, e)
    empty, poly, _ = trace(prob)
    angles = np.linspace(0.0, 2 * np.pi, 13)[:-1] + 0.1
    if empty:
        A = np.zeros((6, prob.V_w.shape[1] + 2))
        A[:, :-2] = prob.V_w
        A[4, -2], A[3, -1] = 1.0, -1.0
        res = linprog(
            np.zeros(A.shape[1]),
            A_eq=A,
            b_eq=prob.wrench(np.zeros((1, 2)))[0],
            bounds=[(0, None)] * (A.shape[1] - 2) + [(-100, 100)] * 2,
            method="highs",
        )
        assert res.status == 2  # infeasible: the section is empty for the LP too
        return
    for t in angles:
        a = np.array([np.cos(t), np.sin(t)])
        h_sv = np.max(poly @ a)
        h_lp = lp_support(prob, a)
        assert abs(h_sv - h_lp) <= 1e-9 * max(1.0, abs(h_lp)), (t, h_sv, h_lp)


def test_some_sections_are_non_empty_and_counter_clockwise():
    sizes = 0
    for index, m, e in CASES:
        empty, poly, _ = trace(problem(battery(3, 12)[index][1], m, e))
        if len(poly) >= 3:
            sizes += 1
            edges = np.roll(poly, -1, axis=0) - poly
            turn = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
            assert np.all(turn > 0), "not strictly convex counter-clockwise"
    assert sizes >= len(CASES) // 3


def flat(points, mu=0.5):
    points = np.asarray(points, float)
    return eq.ContactSet(points, np.tile([0.0, 0.0, 1.0], (len(points), 1)), mu)


def sv(contacts, m=4, e=0.0):
    return eq.make_test("sv", contacts, mass=MASS, generators=m, e_max=e)


@pytest.mark.parametrize("m", [4, 8])
def test_flat_ground_section_is_the_hull_of_the_points(m):
    square = [[0, 0, 0], [0.3, 0, 0], [0.3, 0.2, 0], [0, 0.2, 0], [0.15, 0.1, 0]]  # plus an interior point
    poly = sv(flat(square), m).support_polygon()
    expected = np.array(square)[[0, 1, 2, 3], :2]
    assert len(poly) == 4
    assert hausdorff(poly, expected) < 1e-9


def test_coincident_points_and_a_single_point():
    doubled = [[0, 0, 0], [0, 0, 0], [0.3, 0, 0], [0.3, 0, 0], [0.3, 0.2, 0], [0, 0.2, 0], [0, 0.2, 0]]
    poly = sv(flat(doubled), 8).support_polygon()
    assert len(poly) == 4 and hausdorff(poly, np.array([[0, 0], [0.3, 0], [0.3, 0.2], [0, 0.2]])) < 1e-9
    point = sv(flat([[0.1, 0.2, 0.0]]))
    assert np.allclose(point.support_polygon(), [[0.1, 0.2]], atol=1e-9)
    assert point.is_stable([0.1, 0.2, 0.8]) and not point.is_stable([0.1, 0.2 + 1e-4, 0.8])


def test_collinear_points_give_a_segment():
    poly = sv(flat([[0, 0, 0], [0.2, 0.1, 0], [0.4, 0.2, 0]])).support_polygon()
    assert len(poly) == 2
    assert hausdorff(poly, np.array([[0.0, 0.0], [0.4, 0.2]])) < 1e-9


def test_empty_section():
    wall = eq.ContactSet([[0, 0, 1.0], [0, 0.2, 1.0]], [[1.0, 0, 0], [1.0, 0, 0]], 0.3)  # a vertical wall only
    test = sv(wall)
    assert test.support_polygon().shape == (0, 2)
    assert not test.is_stable([0.0, 0.0, 0.8]) and not test.unbounded


def test_unbounded_section_is_clipped():
    # two opposing walls squeezed with enough friction hold the robot anywhere: the plane
    walls = eq.ContactSet(
        [[-0.3, -0.1, 1.0], [-0.3, 0.1, 1.0], [0.3, -0.1, 1.0], [0.3, 0.1, 1.0]],
        [[1.0, 0, 0], [1.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0]],
        1.0,
    )
    test = sv(walls)
    lp = eq.make_test("lp", walls, mass=MASS)
    assert test.unbounded and test.rays.shape == (0, 2)  # the whole plane has no boundary ray
    poly = test.support_polygon()
    assert np.max(np.abs(poly - test.problem.origin[:2])) == pytest.approx(eq.base.REGION_HALF_WIDTH)
    coms = np.array([[0.0, 5.0, 0.8], [0.0, -50.0, 0.8], [0.1, 0.0, 0.8], [0.0, 500.0, 0.8]])
    np.testing.assert_array_equal(test.are_stable(coms), lp.are_stable(coms))


@pytest.mark.parametrize("m, case", cdd_hard_cases())
def test_sv_matches_pp_where_cdd_drops_facets(m, case):
    poly = eq.make_test("sv", case.contacts(), mass=MASS, generators=m).support_polygon()
    assert hausdorff(poly, eq.make_test("pp", case.contacts(), mass=MASS, generators=m).support_polygon()) < 1e-7


def test_tilted_feet_robust_sections_are_nested():
    R = rotation(np.array([1.0, 0.3, 0.0]), 0.25)
    foot = np.array([[0.12, 0.07, 0], [-0.12, 0.07, 0], [-0.12, -0.07, 0], [0.12, -0.07, 0]])
    pts = np.vstack([foot @ R.T + [0, 0.1, 0], foot + [0.05, -0.15, 0.05]])
    nrm = np.vstack([np.tile(R[:, 2], (4, 1)), np.tile([0, 0, 1.0], (4, 1))])
    c = eq.ContactSet(pts, nrm, 0.5)
    polys = [sv(c, 8, e).support_polygon() for e in (0.0, 3.0, 6.0)]
    areas = [0.5 * abs(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - p[:, 1] * np.roll(p[:, 0], -1))) for p in polys]
    assert areas[0] > areas[1] > areas[2] > 0
    for inner, outer in zip(polys[1:], polys[:-1], strict=True):
        assert np.all(eq.polygon.signed_distance(outer, inner) <= 1e-9)


SOLE = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])


def structured_cases():
    """Axis-aligned flat soles (the planner's states): symmetric cones, corners split by round-off."""
    out = []
    for yaw in (0.0, np.pi / 4, np.pi / 2):
        R = rotation(np.array([0.0, 0.0, 1.0]), yaw)
        one = SOLE @ R.T + [2.031, 0.089, 0.0557]  # a planner state: one foot on a block
        two = np.vstack([one, SOLE + [2.2, -0.25, 0.1]])
        for pts in (one, two):
            for m in (4, 8):
                for e in (0.0, 12.0):
                    out.append((pts, m, e))
    return out


@pytest.mark.parametrize("points, m, e", structured_cases())
def test_structured_flat_soles_agree_with_lp(points, m, e):
    contacts = eq.ContactSet(points, np.tile([0.0, 0.0, 1.0], (len(points), 1)), 0.5)
    test = sv(contacts, m, e)
    lp = eq.make_test("lp", contacts, mass=MASS, generators=m, e_max=e)
    rng = np.random.default_rng(0)
    centre = points[:, :2].mean(axis=0)
    coms = np.column_stack([centre + rng.uniform(-0.3, 0.3, size=(300, 2)), np.full(300, 0.8)])
    poly = test.support_polygon()
    clear = np.abs(eq.polygon.signed_distance(poly, coms[:, :2])) > 1e-6
    assert clear.sum() > 250
    np.testing.assert_array_equal(test.are_stable(coms)[clear], lp.are_stable(coms)[clear])
    assert test.are_stable(coms).any()


def test_planner_state_whose_corners_the_trace_splits():
    """Regression: a Test 3 state (one sole, 8 generators, e_max 12 N) where the trace gave
    each corner twice, 2e-10 m apart; the zero-length edges' normals rejected every CoM."""
    points = [
        [2.1509990753752715, 0.15910342530422167, 0.05573980825307405],
        [1.9109990753752715, 0.1591034253412258, 0.055739806588618615],
        [1.9109990753536858, 0.01910342534122579, 0.05573980636952135],
        [2.1509990753536856, 0.019103425304221697, 0.05573980803397678],
    ]
    normal = [-6.935230931981461e-09, -1.5649804785411452e-09, 1.0]
    t1 = [1.0, -1.5418372134590176e-10, 6.935230931740166e-09]
    contacts = eq.ContactSet(points, np.tile(normal, (4, 1)), 0.5, tangents=np.tile(t1, (4, 1)))
    test = eq.make_test("sv", contacts, mass=58.05, generators=8, e_max=12.0)
    assert len(test.support_polygon()) == 4
    com = [2.0309990435858922, 0.08910342072036911, 0.719146605854494]
    assert test.is_stable(com)
    assert eq.make_test("lp", contacts, mass=58.05, generators=8, e_max=12.0).is_stable(com)
