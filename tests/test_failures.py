"""Regression tests: every failing input found outside the suite (``tests/data/equilibrium_failures.json``).

Each case is decided again and compared with the independent face-form LP (``reference.py``),
never with the library itself. Root causes, by method:

- ``lp`` false positives / negatives (normals tilted 1e-9..1e-8, tangents turned 1e-6 rad,
  the 12-point stairs state): the phase-1 simplex pivoted on tableau entries of 2.4e-9,
  just above its absolute pivot tolerance of 1e-9: entries that exist only because of
  the tilts, whose inverse then multiplied the round-off of every other entry (verdicts
  wrong by up to 97 N). Fixed by Harris's two-pass ratio test (the largest pivot among
  nearly tied rows) and by certifying every verdict on the original data (the basic
  solution's residual, or a Farkas plane); an uncertified one goes to NNLS.
- ``sv`` false positives (a section running off to the 100 m square), false negatives
  (a backwards edge at 1e-6 rad tangent turns) and the trace failure on opposed walls:
  the same degenerate pivots in the shadow-vertex trace, plus a stale compiled kernel
  (numba's cache did not notice the changed ``_simplex`` helpers). Fixed by the Harris
  test, a cache key that fingerprints a kernel's callees and constants, and by
  certifying the section: trace vertices count only if their basic solution holds on
  the data, every hull edge gets a certified support value (primal point, dual bound),
  and support points beyond an edge are added until every edge holds.
- ``ip`` (no convergence on the 12-point state) and later ``ip`` failures of the
  structured battery: HiGHS optima 1e-7 apart, then an inner hull that dropped a real
  vertex next to its round-off near-duplicate. Fixed by solving LP (10) with the
  certified compiled simplex and one robust hull (``polygon.hull``).
- ``ipr`` on zero-area sections (a point, opposed point walls): its convergence test
  needed three outer vertices. A collapsed outer polygon is now exact once the supports
  along it reach its ends.
- ``qf`` blow-up: a vertical margin of -5.6e-17 passed the quasi-flat tolerance and
  divided e_max into a hugely negative minimum vertical force (a 1e15 m hull). A margin
  that is not positive now gives an empty robust region (an infinite force is needed).
- ``pp`` "support polygon not certified" on plain stances (the second set): a vertex where
  two nearly parallel rows cross is ill-conditioned along them, and rebuilding the polygon
  from every row after each new cut put it back beyond the cut, forever. The cut is now
  applied to the current polygon.
- ``pp.robustness``: the closed form over cdd's face rows is exact only where those
  rows were certified (the test's own e_max); elsewhere a dropped facet over-estimated
  it. The answer is now checked by the exact feasibility test and missing facets added.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from reference import shift_model_robustness, shift_model_stable
from structured import Reference, Stance, Tally, check_polygon

import equilibrium as eq

SLOW = pytest.mark.slow
DATA = json.loads((Path(__file__).parent / "data" / "equilibrium_failures.json").read_text())
#: the second set (``../shared/cases/equilibrium_failures_2.json``): ``pp`` raised on plain
#: stances (flat soles at several heights, coplanar, hand and wall stances)
SECOND = json.loads((Path(__file__).parent / "data" / "equilibrium_failures_2.json").read_text())
CASES = DATA["cases"] + SECOND["cases"]


def contacts(case) -> eq.ContactSet:
    tangents = None if case.get("tangents") is None else np.array(case["tangents"])
    return eq.ContactSet(np.array(case["points"]), np.array(case["normals"]), case["mu"], tangents=tangents)


def reference_args(cs: eq.ContactSet, mass: float):
    return cs.points, cs.normals, cs.t1, cs.t2, cs.mu, mass


def ids(case) -> str:
    return f"{case['method']}-{case['failure'].replace(' ', '_')}-{case['family']}"


@pytest.mark.parametrize("case", CASES, ids=[f"{i}-{ids(c)}" for i, c in enumerate(CASES)])
def test_failure_case_is_now_right(case):
    cs = contacts(case)
    m, e, mass = case["generators"], case["e_max"], case["mass"]
    test = eq.make_test(case["method"], cs, mass=mass, generators=m, e_max=e)  # "trace failed" raised here
    failure = case["failure"]
    if failure in ("false positive", "false negative"):
        com = np.array(case["com"])
        expected = shift_model_stable(*reference_args(cs, mass), m, e, com)
        assert expected == (case["reference_margin_N"] > 0)  # the file's margin, independently
        assert bool(test.are_stable(com[None])[0]) == expected
        assert test.is_stable(com) == expected
    elif failure == "exception":  # it raised; now its verdicts agree with the reference off the border
        rng = np.random.default_rng(0)
        coms = np.column_stack(
            [cs.points[:, :2].mean(0) + rng.uniform(-0.4, 0.4, (60, 2)), np.full(60, cs.points[:, 2].max() + 0.8)]
        )
        got = test.are_stable(coms)
        args = reference_args(cs, mass)
        for c, g in zip(coms, got, strict=True):
            if g != shift_model_stable(*args, m, e, c):
                assert abs(shift_model_robustness(*args, m, c) - e) <= 0.5, (c, g)
    elif failure == "robustness":
        com = np.array(case["com"])
        expected = shift_model_robustness(*reference_args(cs, mass), m, com)
        assert abs(expected - case["reference_robustness_N"]) < 1e-3
        assert abs(test.robustness(com) - expected) < 1e-3 * max(1.0, abs(expected))
    # every case: the polygon (where the method has one) passes the nudged-vertex check
    if case["method"] in eq.available_methods(supports="support_polygon"):
        stance = Stance("case", ids(case), cs.points, cs.normals, cs.t1, cs.mu, ((m, e),))
        tally = Tally()
        check_polygon(stance, case["method"], test, m, e, Reference(stance, mass), tally)
        assert tally.errors == 0 and tally.wrong_vertices == 0, tally.examples
        if failure == "polygon":
            assert tally.vertices > 0 or len(test.support_polygon()) == 0


def stairs_state(points: slice):
    s = DATA["stairs_double_support_hand"]
    tangents = np.array(s["tangents"])[points] if s.get("tangents") is not None else None
    cs = eq.ContactSet(
        np.array(s["points"])[points], np.array(s["normals"])[points], s.get("mu", 0.5), tangents=tangents
    )
    return cs, float(s.get("mass", CASES[0]["mass"]))


@pytest.mark.parametrize(
    "method", ["sv", *(pytest.param(m, marks=pytest.mark.slow) for m in ("lp", "pp", "ip", "ipr"))]
)
def test_stairs_soles_section_is_the_reference_section(method):
    """Points 0-7 (two soles on steps 1 and 2, 8 generators): sv accepted 5292 of 20 000
    CoMs where the LP accepts 321. Now every method agrees with the reference off the border."""
    cs, mass = stairs_state(slice(0, 8))
    rng = np.random.default_rng(0)
    coms = np.column_stack([rng.uniform(-1, 2, 400), rng.uniform(-2, 1, 400), np.full(400, 1.0)])
    # half of them near the soles, where the section is
    coms[200:, :2] = cs.points[:, :2].mean(0) + rng.uniform(-0.4, 0.4, (200, 2))
    test = eq.make_test(method, cs, mass=mass, generators=8)
    got = test.are_stable(coms)
    args = reference_args(cs, mass)
    for c, g in zip(coms, got, strict=True):
        if g != shift_model_stable(*args, 8, 0.0, c):
            assert abs(shift_model_robustness(*args, 8, c)) <= 0.5, (c, g)
    assert 0 < got.sum() < len(coms)
    if method == "sv":
        assert not test.unbounded


def test_stairs_state_with_the_hand_lp_matches_the_reference():
    """The whole 12-point state (soles and the right hand on the 27-degree rail, 4 generators)."""
    cs, mass = stairs_state(slice(0, 12))
    rng = np.random.default_rng(1)
    coms = np.column_stack([cs.points[:8, :2].mean(0) + rng.uniform(-0.5, 0.5, (300, 2)), np.full(300, 0.9)])
    args = reference_args(cs, mass)
    got = eq.make_test("lp", cs, mass=mass, generators=4).are_stable(coms)
    wrong = 0
    for c, g in zip(coms, got, strict=True):
        if g != shift_model_stable(*args, 4, 0.0, c) and abs(shift_model_robustness(*args, 4, c)) > 0.5:
            wrong += 1
    assert wrong == 0
    assert 0 < got.sum() < len(coms)


@pytest.mark.parametrize("method", eq.available_methods())
@pytest.mark.parametrize("mu, e_max", [(1e6, 0.0), (1e6, 1e6), (0.5, 1e6)])
def test_extreme_friction_and_error_bounds_get_the_reference_answer(method, mu, e_max):
    sole = np.array([[0.12, 0.07, 0], [-0.12, 0.07, 0], [-0.12, -0.07, 0], [0.12, -0.07, 0]])
    points = np.vstack([sole + [0, 0.12, 0], sole + [0.1, -0.12, 0.05]])
    cs = eq.ContactSet(points, np.tile([0.0, 0.0, 1.0], (8, 1)), mu)
    coms = np.array([[0.05, 0.0, 0.8], [0.6, 0.0, 0.8], [0.0, 3.0, 0.8]])
    expected = np.array([shift_model_stable(*reference_args(cs, 58.0), 4, e_max, c) for c in coms])
    got = eq.make_test(method, cs, mass=58.0, generators=4, e_max=e_max).are_stable(coms)
    if method == "qf":  # sufficient: never accepts what the reference rejects
        assert not np.any(got & ~expected)
    elif method == "socp":  # exact cones: accepts what the inscribed pyramid accepts
        assert not np.any(expected & ~got)
    else:
        assert got.tolist() == expected.tolist()


def test_friction_beyond_the_limit_is_refused():
    with pytest.raises(ValueError, match="mu must be > 0 and <= 1e"):
        eq.ContactSet([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]], 1e12)


UNCERTIFIED = json.loads((Path(__file__).parent / "data" / "uncertified_section.json").read_text())


@pytest.mark.parametrize("method", ["sv", "pp", "ip", "ipr", "lp"])
def test_two_soles_one_tilted_by_1e_10_never_give_a_wrong_section(method):
    """Found by the planner (slope, seed 6): two soles on flat ground, one tilted by 1e-10 rad
    and 1.5e-9 m high (the IK's residual). ``pp``'s double description returned a 10-gon
    reaching 0.38 m beyond the soles, and neither its certificates nor ``sv``'s could repair
    it (SolverError after 1000 / 64 rounds). Open: the certified repair; meanwhile a method
    either raises SolverError or agrees with the reference LP (the planner snaps contact
    frames to the surface's normal, so it no longer builds such sets, and rejects a stance
    whose section no method certifies)."""
    d = UNCERTIFIED
    cs = eq.ContactSet(
        np.array(d["points"]), np.array(d["normals"]), np.array(d["mu"]), tangents=np.array(d["tangents"])
    )
    rng = np.random.default_rng(1)
    coms = np.column_stack([rng.uniform(-0.5, 0.6, 300), rng.uniform(-0.5, 0.5, 300), np.full(300, 0.8)])
    try:
        test = eq.make_test(method, cs, mass=d["mass"], generators=d["generators"])
        got = test.are_stable(coms)
    except eq.SolverError:
        assert method in ("sv", "pp"), method
        return
    # the reference: on flat contacts (here flat to 1e-9) with friction and no e_max, the
    # CoM is balanced iff its xy lies in the convex hull of the points (HiGHS, the face
    # LP's solver, itself reports a solve error on this set); decided 1 mm off the border
    from scipy.spatial import ConvexHull

    hull = ConvexHull(cs.points[:, :2])
    signed = (hull.equations[:, :2] @ coms[:, :2].T + hull.equations[:, 2:3]).max(axis=0)  # > 0 outside
    clear = np.abs(signed) > 1e-3
    assert np.array_equal(got[clear], signed[clear] < 0), method
    assert 0 < got.sum() < len(coms)


@pytest.mark.parametrize("seed", range(6))
def test_pp_certifies_flat_soles_at_several_heights(seed):
    """The family of the second set, drawn by construction: two or three flat soles (all
    normals +z, tangents along x) at different heights, turned about z; pp's polygon passes
    the nudged-vertex check against the face-form reference."""
    from structured import sole

    rng = np.random.default_rng(seed)
    k = 2 + seed % 2
    centres = np.column_stack([rng.uniform(-0.5, 0.5, (k, 2)), 0.2 * rng.integers(0, 4, k)])
    points, normals, t1 = (np.vstack(x) for x in zip(*(sole(c, int(rng.integers(4))) for c in centres), strict=True))
    m, e = (4, 8, 16)[seed % 3], float(rng.choice([0.0, 2.0, 10.0]))
    stance = Stance("flat", f"heights-{seed}", points, normals, t1, float(rng.choice([0.3, 0.5, 1.0])), ((m, e),))
    test = eq.make_test("pp", stance.contacts(), mass=58.0, generators=m, e_max=e)
    tally = Tally()
    check_polygon(stance, "pp", test, m, e, Reference(stance, 58.0), tally)
    assert tally.errors == 0 and tally.wrong_vertices == 0, tally.examples
