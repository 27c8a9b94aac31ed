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
