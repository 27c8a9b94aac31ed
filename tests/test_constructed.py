"""Cases whose answer is known by construction, for every backend."""

import numpy as np
import pytest

import equilibrium as eq

MASS = 58.0
ALL = eq.available_methods()


def flat(points, mu=2.0):
    points = np.asarray(points, float)
    return eq.ContactSet(points, np.tile([0.0, 0.0, 1.0], (len(points), 1)), mu)


def test_available_methods_lists_the_paper_methods():
    assert set(ALL) >= {"ip", "ipr", "lp", "pp", "qf", "socp"}


@pytest.mark.parametrize("method", ALL)
@pytest.mark.parametrize("generators", [4, 8])
def test_flat_ground_large_mu_is_the_hull(method, generators):
    rng = np.random.default_rng(3)
    pts = np.column_stack([rng.uniform(-0.3, 0.3, (6, 2)), np.zeros(6)])
    test = eq.make_test(method, flat(pts), mass=MASS, generators=generators)
    coms = np.column_stack([rng.uniform(-0.5, 0.5, (200, 2)), np.full(200, 0.8)])
    hull = eq.polygon.convex_hull(pts[:, :2])
    d = eq.polygon.signed_distance(hull, coms[:, :2])
    decided = np.abs(d) > 1e-6
    got = test.are_stable(coms)
    assert np.array_equal(got[decided], d[decided] < 0)
    assert 10 < np.count_nonzero(got) < 190


@pytest.mark.parametrize("method", ALL)
def test_far_outside_is_unstable(method):
    feet = [[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]]
    test = eq.make_test(method, flat(feet, 0.5), mass=MASS)
    assert test.is_stable([0.0, 0.0, 0.8])
    for com in ([5.0, 0.0, 0.8], [0.0, -3.0, 0.2], [250.0, 250.0, 1.0]):
        assert not test.is_stable(com)


@pytest.mark.parametrize("method", ALL)
def test_single_point_is_stable_only_exactly_above_it(method):
    p = [0.3, -0.2, 0.1]
    test = eq.make_test(method, flat([p], 0.4), mass=MASS)
    assert test.is_stable([0.3, -0.2, 1.0])
    for dx, dy in ((1e-4, 0), (0, -1e-4), (0.05, 0.05)):
        assert not test.is_stable([0.3 + dx, -0.2 + dy, 1.0])


@pytest.mark.parametrize("method", ALL)
def test_collinear_and_coincident_points(method):
    pts = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.4, 0.0, 0.0], [0.4, 0.0, 0.0]]
    test = eq.make_test(method, flat(pts, 1.0), mass=MASS)
    assert test.is_stable([0.1, 0.0, 1.0])
    assert test.is_stable([0.4, 0.0, 1.0])
    assert not test.is_stable([0.1, 0.01, 1.0])
    assert not test.is_stable([0.45, 0.0, 1.0])


def walls(mu):
    """Two opposing vertical walls at x = +-0.5, four points each: normals point inwards."""
    pts, nrm = [], []
    for side in (-1.0, 1.0):
        for y in (-0.1, 0.1):
            for z in (0.8, 1.0):
                pts.append([0.5 * side, y, z])
                nrm.append([-side, 0.0, 0.0])
    return eq.ContactSet(np.array(pts), np.array(nrm), mu)


@pytest.mark.parametrize("method", [m for m in ALL if m != "qf"])
def test_unbounded_region_between_walls(method):
    test = eq.make_test(method, walls(1.0), mass=MASS)
    lp = eq.make_test("lp", walls(1.0), mass=MASS)
    coms = np.array([[0.0, 0.0, 1.0], [3.0, 0.0, 1.0], [-40.0, 0.0, 1.0], [0.0, 7.0, 1.0], [300.0, 0.0, 1.0]])
    expected = lp.are_stable(coms)
    assert expected[:3].all()  # squeezing holds any CoM along x
    assert np.array_equal(test.are_stable(coms), expected)


def test_walls_are_not_quasi_flat():
    with pytest.raises(eq.NotQuasiFlatError, match="quasi-flat"):
        eq.make_test("qf", walls(1.0), mass=MASS)


@pytest.mark.parametrize("method", [m for m in ALL if m != "qf"])
def test_empty_region_single_wall(method):
    cs = eq.ContactSet([[0.5, 0.0, 1.0], [0.5, 0.2, 1.2]], [[-1.0, 0, 0], [-1.0, 0, 0]], 0.3)
    test = eq.make_test(method, cs, mass=MASS)
    coms = np.array([[0.0, 0.0, 1.0], [0.5, 0.1, 1.0], [0.4, 0.1, 0.0]])
    assert not test.are_stable(coms).any()
    if method in eq.available_methods(supports="support_polygon"):
        assert test.support_polygon().shape == (0, 2)


@pytest.mark.parametrize("method", ["pp", "ip", "ipr", "qf"])
def test_support_polygon_is_ccw_and_matches_flat_hull(method):
    feet = np.array([[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]]) + [0.4, 0.3, 0.0]
    poly = eq.make_test(method, flat(feet, 1.0), mass=MASS).support_polygon()
    assert poly.shape == (4, 2)
    area = 0.5 * np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    assert area == pytest.approx(0.2 * 0.1, rel=1e-6)
    for corner in feet[:, :2]:
        assert np.min(np.linalg.norm(poly - corner, axis=1)) < 1e-6


def test_unbounded_support_polygon_is_clipped_to_documented_square():
    poly = eq.make_test("pp", walls(1.0), mass=MASS).support_polygon()
    half = eq.base.REGION_HALF_WIDTH
    assert np.max(np.abs(poly[:, 0])) == pytest.approx(half, rel=1e-9)


# Two flat HRP-2 soles as the planner builds them (8 points, m = 8, e_max = 12 N): IPR's
# outer polygon once held near-coincident vertices whose edge direction was noise, and it
# rejected this CoM that every other method accepts.
PLANNER_FEET = [
    [-0.28804188017826293, 0.14709877277255667, -0.0001378288095114262],
    [-0.5280418801782629, 0.14709877277255667, -0.0001378288095114262],
    [-0.5280418801782629, 0.007098976980987021, 0.00010129107422589614],
    [-0.28804188017826293, 0.007098976980987021, 0.00010129107422589614],
    [-0.28804188017826293, -0.007431227227443354, -0.0001378288095114262],
    [-0.5280418801782629, -0.007431227227443354, -0.0001378288095114262],
    [-0.5280418801782629, -0.147431023019013, 0.00010129107422589614],
    [-0.28804188017826293, -0.147431023019013, 0.00010129107422589614],
]


@pytest.mark.parametrize("method", ALL)
def test_planner_double_support_regression(method):
    normal = [0.0, 0.0017079991695523027, 0.9999985413683546]
    cs = eq.ContactSet(PLANNER_FEET, np.tile(normal, (8, 1)), 0.5, tangents=np.tile([1.0, 0, 0], (8, 1)))
    test = eq.make_test(method, cs, mass=58.045019456000006, generators=8, e_max=12.0)
    com = [-0.4028759851132072, 0.0011247823207041897, 0.7968869534127027]
    assert test.is_stable(com)
    if method in eq.available_methods(supports="support_polygon"):
        poly = test.support_polygon()
        assert eq.polygon.signed_distance(poly, np.array([com[:2]]))[0] < -0.03


@pytest.mark.parametrize("method", ["ip", "ipr"])
def test_lp_solver_failure_falls_back_to_the_exact_lp(method, monkeypatch):
    """The LP (10) / (12) solver can fail on degenerate sets: the verdicts are then the LP's (8)."""
    import equilibrium.ip
    import equilibrium.ipr

    def broken(*args, **kwargs):
        raise eq.SolverError("LP solver failed: (HiGHS Status 4: Solve error)")

    # ip solves LP (10), ipr the dual of LP (12), by sv's certified simplex (HiGHS as fallback)
    monkeypatch.setattr(getattr(equilibrium, method), "SupportLP", broken)
    feet = [[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]]
    test = eq.make_test(method, flat(feet, 0.5), mass=MASS)
    coms = np.array([[0.0, 0.0, 1.0], [0.3, 0.0, 1.0], [0.09, 0.04, 1.0]])
    assert test.solver_failed
    assert test.are_stable(coms).tolist() == [True, False, True]
    assert test.fallbacks == 3


def test_cone_generators_by_construction():
    """A flat contact, t1 = x: generator j is (mu sin(theta_j), mu cos(theta_j), 1) / sqrt(1 + mu^2)."""
    cs = eq.ContactSet([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], np.tile([0.0, 0.0, 1.0], (2, 1)), [0.5, 1.0])
    for m in (3, 4, 8):
        gens = eq.cone_generators(cs, m)
        theta = np.pi / 4 + 2 * np.pi * np.arange(m) / m
        for i, mu in enumerate((0.5, 1.0)):
            want = np.column_stack([mu * np.sin(theta), mu * np.cos(theta), np.ones(m)]) / np.hypot(1.0, mu)
            np.testing.assert_allclose(gens[i], want, atol=1e-15)
        np.testing.assert_array_equal(gens, eq.EquilibriumProblem(cs, mass=1.0, generators=m).generator_dirs)
    with pytest.raises(TypeError, match="contacts"):
        eq.cone_generators(cs.points, 4)
    with pytest.raises(ValueError, match="generators"):
        eq.cone_generators(cs, 2)
