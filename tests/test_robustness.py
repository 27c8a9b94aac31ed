"""Robustness to contact-force errors (section V): nesting, the robustness value, Monte Carlo."""

import numpy as np
import pytest
from cases import MASS, random_case
from reference import faces as reference_faces
from reference import reference_stable

import equilibrium as eq

ROBUSTNESS = eq.available_methods(supports="robustness")


def cases(n=8, seed=5):
    rng = np.random.default_rng(seed)
    return [random_case(rng, 2 if i % 2 else 4, max_tilt_deg=30.0, n_coms=10) for i in range(n)]


def test_m4_shift_is_the_papers():
    c = cases(1)[0]
    p = eq.EquilibriumProblem(c.contacts(), mass=MASS, generators=4, e_max=7.0)
    expected = 7.0 * (np.sqrt(2) + c.mu) / c.mu * c.normals
    np.testing.assert_allclose(p.robust_shift(), expected, rtol=1e-12)
    assert p.exact_shift


@pytest.mark.parametrize("m,exact", [(4, True), (8, True), (3, False), (6, False), (12, False)])
def test_shift_exactness_flag(m, exact):
    p = eq.EquilibriumProblem(cases(1)[0].contacts(), mass=MASS, generators=m, e_max=1.0)
    assert p.exact_shift is exact


@pytest.mark.parametrize("method", eq.available_methods())
def test_stable_at_e_implies_stable_at_smaller_e(method):
    for c in cases():
        verdicts = []
        for e in (0.0, 2.0, 6.0, 15.0, 40.0):
            try:
                verdicts.append(eq.make_test(method, c.contacts(), mass=MASS, e_max=e).are_stable(c.coms))
            except eq.NotQuasiFlatError:
                break
        for bigger, smaller in zip(verdicts[1:], verdicts[:-1], strict=False):
            assert np.all(smaller[bigger])


#: ``pp`` at 8 generators (cdd, about 6 s here) under -m slow, the others quick
CASES = [
    pytest.param(m, x, marks=pytest.mark.slow) if (x, m) == ("pp", 8) else (m, x) for m in (4, 8) for x in ROBUSTNESS
]


@pytest.mark.parametrize("m, method", CASES)
def test_robustness_matches_robust_tests(method, m):
    rng = np.random.default_rng(11)
    checked = 0
    for c in cases(6):
        test = eq.make_test(method, c.contacts(), mass=MASS, generators=m)
        for com in c.coms:
            r = test.robustness(com)
            assert (r >= 0) == test.is_stable(com) or abs(r) < 1e-6
            if not np.isfinite(r):
                continue
            for e in (r * rng.uniform(0.2, 0.95), r * rng.uniform(1.05, 3.0) + 0.5):
                if e < 0:
                    continue
                robust = eq.make_test(method, c.contacts(), mass=MASS, generators=m, e_max=e)
                assert robust.is_stable(com) == (r >= e), (method, r, e)
                checked += 1
    assert checked > 20


@pytest.mark.parametrize("method", ROBUSTNESS)
@pytest.mark.parametrize("m", [4, 8])
@pytest.mark.parametrize("x", [0.0, 0.05, 0.099, 0.101, 0.13, 0.3])
def test_one_robustness_definition_on_a_square_sole(method, m, x):
    """Every method gives the same signed margin, built by hand: a flat 0.2 m square of
    four points, CoM at (x, 0). Statics put ``mg (1 - x / a) / 4`` (a = 0.1 m) on each
    back point; the apex shift per newton of error is ``kappa = 1 + sqrt(2) / mu`` (for
    4 and 8 generators as for the exact cone), so the margin is ``mg (1 - x / a) / (4 kappa)``,
    positive inside (errors tolerated), negative outside (the outward apex move needed),
    never -inf."""
    a, mu = 0.1, 0.5
    pts = np.array([[a, a, 0], [-a, a, 0], [-a, -a, 0], [a, -a, 0]], float)
    cs = eq.ContactSet(pts, np.tile([0.0, 0.0, 1.0], (4, 1)), mu)
    mg = MASS * 9.81
    expected = mg * (1 - x / a) / (4 * (1 + np.sqrt(2) / mu))
    r = eq.make_test(method, cs, mass=MASS, generators=m).robustness(np.array([x, 0.0, 0.9]))
    assert r == pytest.approx(expected, rel=1e-5, abs=1e-5), (method, r, expected)


def test_socp_margin_of_unstable_coms_is_finite_and_signed_like_lp():
    """Random tilted contacts: where lp says unstable, socp's margin is a finite negative
    number too (no -inf), unless the exact cone holds what the pyramid cannot."""
    seen = 0
    for c in cases(6):
        lp = eq.make_test("lp", c.contacts(), mass=MASS, generators=8)
        socp = eq.make_test("socp", c.contacts(), mass=MASS, generators=8)
        for com in c.coms:
            a, b = lp.robustness(com), socp.robustness(com)
            if np.isfinite(a) and a < -1e-3:
                assert np.isfinite(b), (a, b)
                seen += b < 0
            if a >= 0:
                assert b >= a - 1e-5  # the exact cone contains the pyramid: never less robust
    assert seen > 5


def test_lp_and_pp_robustness_agree():
    for c in cases(6):
        lp = eq.make_test("lp", c.contacts(), mass=MASS, generators=8)
        pp = eq.make_test("pp", c.contacts(), mass=MASS, generators=8)
        for com in c.coms:
            a, b = lp.robustness(com), pp.robustness(com)
            assert a == pytest.approx(b, rel=1e-6, abs=1e-6) or (np.isinf(a) and a == b)


@pytest.mark.parametrize("m", [4, 8, 6])
def test_robust_forces_survive_random_errors_in_the_box(m):
    """Forces returned at e_max stay in the linearised cones for errors |R e| <= e_max."""
    rng = np.random.default_rng(2)
    e_max = 5.0
    tried = 0
    for c in cases(24):
        test = eq.make_test("lp", c.contacts(), mass=MASS, generators=m, e_max=e_max)
        p = test.problem
        t2 = np.cross(c.normals, c.t1)
        faces = np.array([reference_faces(n, a, b, c.mu, m) for n, a, b in zip(c.normals, c.t1, t2, strict=True)])
        R = p.contacts.rotations
        for com in c.coms:
            f = test.forces(com)
            if f is None:
                continue
            tried += 1
            errors_local = rng.uniform(-e_max, e_max, size=(500, len(f), 3))
            errors_local[:8] = (
                e_max * np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])[:, None, :]
            )
            errors = np.einsum("kij,nki->nkj", R, errors_local)  # R^T e_local
            perturbed = f[None] + errors
            assert np.all(np.einsum("kmj,nkj->nkm", faces, perturbed) <= 1e-9 * np.abs(f).max())
            # and the forces balance gravity (eq. 3)
            np.testing.assert_allclose(f.sum(0), [0, 0, MASS * 9.81], atol=1e-6)
            torque = np.cross(p.contacts.points, f).sum(0)
            np.testing.assert_allclose(torque, np.cross(com, [0, 0, MASS * 9.81]), atol=1e-5)
    assert tried > 10


@pytest.mark.parametrize("m", [3, 5, 6, 12])
def test_other_generator_counts_are_sound(m):
    """For m not in {4, 8} the shifted cone is sufficient: robust-stable implies the exact
    appendix condition holds (reference LP with the box-robust faces)."""
    accepted = 0
    for c in cases(12):
        test = eq.make_test("lp", c.contacts(), mass=MASS, generators=m, e_max=3.0)
        for com, ok in zip(c.coms, test.are_stable(c.coms), strict=True):
            if ok:
                accepted += 1
                assert reference_stable(*c.arrays(), MASS, m, 3.0, com)
    assert accepted > 0
