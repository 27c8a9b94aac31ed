"""Support polygons: exact against the reference LP, equal across pp / ip / ipr / sv."""

import numpy as np
import pytest
from cases import MASS, battery, cdd_hard_cases
from reference import reference_stable

import equilibrium as eq

SLOW = pytest.mark.slow


def check_polygon_against_reference(case, m, e, poly, step=1e-5):
    """Each vertex nudged inwards is stable and nudged outwards is unstable (reference LP)."""
    centre = poly.mean(axis=0)
    for v in poly:
        u = (v - centre) / np.linalg.norm(v - centre)
        inside = np.append(v - step * u, 1.0)
        outside = np.append(v + 10 * step * u, 1.0)
        assert reference_stable(*case.arrays(), MASS, m, e, inside), ("vertex not in the section", v)
        assert not reference_stable(*case.arrays(), MASS, m, e, outside), ("section extends past vertex", v)


def hausdorff(P, Q):
    """Symmetric vertex-to-polygon distance between two convex polygons (m)."""
    d1 = np.max(np.abs(eq.polygon.signed_distance(Q, P)))
    d2 = np.max(np.abs(eq.polygon.signed_distance(P, Q)))
    return max(d1, d2)


CASES = [(i, m, e) for i in range(0, 24, 3) for m in (4, 8) for e in (0.0, 8.0)]
#: half of them in the quick suite (every case, every m and e among them), all under -m slow
PARAMS = [pytest.param(*c, marks=() if (c[0] // 3 + c[1] // 4 + int(c[2] > 0)) % 2 == 0 else SLOW) for c in CASES]


@pytest.mark.parametrize("index, m, e", PARAMS)
def test_pp_ip_ipr_sv_polygons_are_the_section(index, m, e):
    _, case = battery(2, 12)[index]
    polys = {
        meth: eq.make_test(meth, case.contacts(), mass=MASS, generators=m, e_max=e).support_polygon()
        for meth in ("pp", "ip", "ipr", "sv")
    }
    if len(polys["pp"]) == 0:
        assert len(polys["ip"]) == 0 and len(polys["ipr"]) == 0 and len(polys["sv"]) == 0
        return
    if len(polys["pp"]) >= 3:
        check_polygon_against_reference(case, m, e, polys["pp"])
        for meth in ("ip", "ipr", "sv"):
            assert hausdorff(polys["pp"], polys[meth]) < 1e-6, meth


def test_some_battery_polygons_are_non_empty():
    sizes = []
    for index, m, e in CASES:
        _, case = battery(2, 12)[index]
        sizes.append(len(eq.make_test("pp", case.contacts(), mass=MASS, generators=m, e_max=e).support_polygon()))
    assert sum(s >= 3 for s in sizes) >= len(CASES) // 3


@pytest.mark.parametrize("m, case", cdd_hard_cases())
def test_pp_is_exact_where_cdd_drops_facets(m, case):
    test = eq.make_test("pp", case.contacts(), mass=MASS, generators=m)
    poly = test.support_polygon()
    assert len(poly) >= 3
    check_polygon_against_reference(case, m, 0.0, poly)
    for meth in ("ipr", "sv"):
        assert hausdorff(poly, eq.make_test(meth, case.contacts(), mass=MASS, generators=m).support_polygon()) < 1e-6


def test_centroid_is_the_area_centroid():
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
    np.testing.assert_allclose(eq.polygon.centroid(square), [1.0, 0.5])
    # densely sampled edge: the vertex mean moves, the area centroid does not
    dense = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
    np.testing.assert_allclose(eq.polygon.centroid(dense), [1.0, 0.5])
    triangle = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    np.testing.assert_allclose(eq.polygon.centroid(triangle), [1.0, 1.0])
    np.testing.assert_allclose(eq.polygon.centroid(np.array([[0.0, 0.0], [2.0, 2.0]])), [1.0, 1.0])
