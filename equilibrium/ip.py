"""``ip``: incremental projection of Bretl and Lall (section II-F, LP (10)).

The support section (restricted to the square of half width ``REGION_HALF_WIDTH``
around the contacts, so that every LP is bounded) is approximated from inside by the
hull of the LP optima ``c*`` (points of the section) and from outside by the
half-planes ``a . c <= a . c*``. A query CoM refines both, one LP (10) per iteration,
with ``a`` the outward normal of the inner edge it violates most (or the direction from
the inner set when that set is still degenerate), until it is inside the inner or
outside the outer approximation. Both approximations persist across queries.
"""

from __future__ import annotations

import time

import numpy as np

from .base import IncrementalTest
from .errors import SolverError
from .polygon import box, contains, convex_hull, from_halfplanes, nearest_point
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH, REGION_TOLERANCE
from .shadow_vertex import SupportLP, support_point

#: ``support_polygon`` stops when every outer vertex is this close (m) to the inner set
#: (above the accuracy of the LP optima: 1e-9 m certified, 1e-7 m where HiGHS decides).
POLYGON_TOLERANCE = 1e-6
_INITIAL_ANGLES = np.deg2rad([90.0, 210.0, 330.0])


class IPTest(IncrementalTest):
    """Bretl and Lall's adaptive test; ``lp_count`` counts the LPs (10) solved."""

    name = "ip"
    supports = frozenset({"support_polygon"})

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        self.empty = False
        self._points: list[np.ndarray] = []
        self._A: list[np.ndarray] = []
        self._b: list[float] = []
        self._inner = np.zeros((0, 2))
        try:
            t0 = time.perf_counter()
            self._lp = SupportLP(problem)  # LP (10), phase 1 once, kept warm
            self.lp_seconds += time.perf_counter() - t0
            for t in _INITIAL_ANGLES:
                if not self._cut(np.array([np.cos(t), np.sin(t)])):
                    break
        except SolverError:
            self.solver_failed = True

    def _cut(self, a: np.ndarray) -> bool:
        """One LP (10) in direction ``a``; False when the section is empty.

        The LP is solved by the small compiled simplex of ``sv`` (:class:`SupportLP`,
        warm-started from the previous LP's basis) with its optimum certified on the
        data (primal point and dual bound; HiGHS where they do not close), so the inner
        points are points of the section and the outer half-planes bound it to 1e-9 m:
        with HiGHS's 1e-7 optima the two approximations could stall a few 1e-7 m apart
        on degenerate sections and never meet.
        """
        t0 = time.perf_counter()
        c = support_point(self.problem, a, self._lp)
        self.lp_seconds += time.perf_counter() - t0
        self.lp_count += 1
        if c is None:
            self.empty = True
            return False
        self._points.append(c)
        self._A.append(a)
        self._b.append(float(a @ c))
        self._inner = convex_hull(np.array(self._points))
        return True

    def _outer_violation(self, c: np.ndarray) -> np.ndarray:
        if not self._A:
            return np.zeros(len(c))
        return (c @ np.array(self._A).T - np.array(self._b)).max(axis=1)

    def _refine(self, c: np.ndarray) -> bool:
        # the line through the inner point nearest to c, normal to (c - that point), separates
        # c from the inner approximation (the paper's "line separating c and Y_in"); unlike the
        # most violated inner edge, it cannot stall on an edge collinear with a true edge of Y
        a = c - nearest_point(self._inner, c)
        norm = np.linalg.norm(a)
        if norm <= REGION_TOLERANCE:
            return False
        before = (len(self._A), len(self._inner))
        self._cut(a / norm)
        stalled = np.allclose(self._A[-1], self._A[-2]) if len(self._A) >= 2 else False
        return not (stalled and len(self._inner) == before[1] and abs(self._b[-1] - self._b[-2]) <= REGION_TOLERANCE)

    def _in_inner(self, c: np.ndarray) -> np.ndarray:
        return np.zeros(len(c), dtype=bool) if self.empty else contains(self._inner, c, REGION_TOLERANCE)

    def _in_outer(self, c: np.ndarray) -> np.ndarray:
        return np.zeros(len(c), dtype=bool) if self.empty else self._outer_violation(c) <= REGION_TOLERANCE

    def _outer_polygon(self) -> np.ndarray:
        start = box(np.zeros(2), REGION_HALF_WIDTH)
        return from_halfplanes(np.array(self._A), np.array(self._b), start) if self._A else start

    def _converged_polygon(self) -> np.ndarray | None:
        outer = self._outer_polygon()
        self._far = outer[~contains(self._inner, outer, POLYGON_TOLERANCE)]
        return self._inner if len(self._far) == 0 else None

    def _refine_polygon(self) -> bool:
        before = (len(self._A), len(self._inner))
        self._resolve(self._far[0])
        return (len(self._A), len(self._inner)) != before
