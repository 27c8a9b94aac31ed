"""Compiled kernels (numba) give the same results as their plain-Python source."""

import numpy as np
from cases import MASS, battery

from equilibrium import _simplex, contacts, problem
from equilibrium.problem import EquilibriumProblem, _cone_constants


def test_frames_and_span_kernels_match_their_python_source():
    for _, case in battery(5, 4):
        c = case.contacts()
        args = (np.asarray(case.points), np.asarray(case.normals), np.asarray(case.t1), True, c.mu)
        fast = contacts._kernels().frames(*args)
        slow = contacts.frames(*args)
        for a, b in zip(fast[3:], slow[3:], strict=True):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)
        args = (c.points, c.normals, c.t1, c.t2, c.mu, *_cone_constants(8)[:4])
        for a, b in zip(problem._kernels().span(*args), problem.span(*args), strict=True):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


def test_feasibility_kernel_matches_its_python_source_and_nnls():
    for _, case in battery(6, 6):
        p = EquilibriumProblem(case.contacts(), mass=MASS, generators=4, e_max=3.0)
        rel = p.relative_xy(case.coms)
        fast = _simplex.compiled().feasible(p.V_w, rel, np.zeros(3), p.shift_wrench, 1e-9, 500)
        slow = _simplex.feasible(p.V_w, rel, np.zeros(3), p.shift_wrench, 1e-9, 500)
        world = _simplex.compiled().feasible(p.V_w, case.coms, p.origin, p.shift_wrench, 1e-9, 500)
        np.testing.assert_array_equal(fast[0], world[0])
        np.testing.assert_array_equal(fast[0], slow[0])
        assert fast[1] == slow[1] == 0
        nnls = np.array([p.solve_span(w)[1] <= 1e-9 for w in p.wrench(rel)])
        np.testing.assert_array_equal(fast[0] == 1, nnls)


def _highs(A, b, c):
    from scipy.optimize import linprog

    res = linprog(c, A_eq=A, b_eq=b, bounds=[(0, None)] * A.shape[1], method="highs")
    return res.status, (res.fun if res.status == 0 else None)


def test_certified_lp_kernel_matches_highs_and_its_python_source():
    """``_simplex.minimise`` on random small LPs (feasible, infeasible) against HiGHS."""
    rng = np.random.default_rng(11)
    seen = {_simplex.LP_OPTIMAL: 0, _simplex.LP_INFEASIBLE: 0}
    for trial in range(120):
        rows, n = int(rng.integers(2, 7)), int(rng.integers(4, 40))
        A = rng.normal(size=(rows, n))
        x0 = rng.uniform(0, 1, n) * (rng.uniform(size=n) < 0.5)
        b = A @ x0  # feasible by construction
        if trial % 3 == 0:  # infeasible by construction: a plane y with y . A_j <= 0 < y . b
            y = rng.normal(size=rows)
            A[:, A.T @ y > 0] *= -1.0
            b = y * rng.uniform(0.1, 2.0)
        c = rng.uniform(0.1, 1.0, n)  # positive costs: bounded below
        fast = _simplex.compiled().minimise(A, b, c, 1e-9, 500)
        slow = _simplex.minimise(A, b, c, 1e-9, 500)
        assert fast[0] == slow[0]
        status, value = _highs(A, b, c)
        if fast[0] == _simplex.LP_OPTIMAL:
            assert status == 0 and abs(fast[3] - value) <= 1e-7 * max(1.0, abs(value))
            assert -1e-12 <= fast[3] - fast[2] <= 1e-9  # the certified interval (to round-off)
            np.testing.assert_allclose(A @ fast[1], b, atol=1e-9)
            assert fast[1].min() >= 0.0
        elif fast[0] == _simplex.LP_INFEASIBLE:
            assert status == 2
        seen[fast[0]] = seen.get(fast[0], 0) + 1
    assert seen[_simplex.LP_OPTIMAL] > 50 and seen[_simplex.LP_INFEASIBLE] > 10
    assert seen.get(_simplex.LP_UNDECIDED, 0) <= 3


def test_robustness_lp_matches_highs_and_a_constructed_value():
    """``lp`` robustness by the compiled LP against HiGHS, and a flat foot by construction.

    On one flat 0.2 x 0.1 m foot (mu 0.5, 4 generators, CoM above the centre) the forces
    are vertical, ``mg / 4`` per point: the margin of a face is ``mu cos(pi/4) f_z`` and the
    apex shift ``e kappa`` with ``kappa = (sqrt(2) + mu) / mu``: ``e* = mu f_z / (sqrt(2) + mu)``
    in the paper's units (faces eq. (6) divided by sqrt(2)).
    """
    from equilibrium.certified import highs_robustness as _highs_robustness
    from equilibrium.certified import robustness as lp_robustness

    for _, case in battery(8, 5):
        for m in (4, 8):
            p = EquilibriumProblem(case.contacts(), mass=MASS, generators=m)
            for com in case.coms:
                ours = lp_robustness(p, com)
                theirs = _highs_robustness(p, p.wrench(p.relative_xy(com[None]), e_max=0.0)[0])
                assert (ours == theirs) if not np.isfinite(theirs) else abs(ours - theirs) < 1e-5
    import equilibrium as eq

    pts = np.array([[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]])
    p = EquilibriumProblem(eq.ContactSet(pts, np.tile([0.0, 0.0, 1.0], (4, 1)), 0.5), mass=MASS, generators=4)
    fz = MASS * 9.81 / 4
    np.testing.assert_allclose(lp_robustness(p, np.array([0.0, 0.0, 0.9])), 0.5 * fz / (np.sqrt(2) + 0.5), rtol=1e-9)
