"""``ipr``: incremental projection revisited (section III), the paper's 4-D LP.

Outer approximation: for a direction ``a`` the LP (12)
``max d'.h  s.t.  V_w^T h <= 0, D^T h = a`` (``d' = d - A l``) has only four free
variables once the two equalities fix ``h_4 = a_y``, ``h_5 = -a_x`` (scaled units);
it bounds the section by ``a . c <= -d'.h*``. Infeasible means the section is unbounded
in direction ``a``; unbounded means the section is empty.

Inner approximation (section III-B): with every edge of the outer polygon touching
the section, the polygon cut by the chords ``v_{i-1} v_{i+1}`` lies inside it. A chord
normal whose LP value reaches ``v_i`` proves ``v_i`` is in the section ("confirmed"),
and confirmed vertices need no chord; this also makes regions with fewer than five
vertices decidable.

Unbounded sections: the method switches to the section restricted to the square of
half width ``REGION_HALF_WIDTH``, whose support function is the dual
``min -d'.h + R ||a - D^T h||_1  s.t.  V_w^T h <= 0`` (still no force variables), and
rebuilds its approximations.

Solver: the small compiled simplex of ``sv`` (:class:`~equilibrium.shadow_vertex.SupportLP`), on
the dual of LP (12) (four equality rows, one per free variable of (12); its phase 1
once per contact set, then each direction warm-started from the previous optimum) and,
boxed, on LP (10) in the square; its value is the certified upper bound (a dual bound
checked on the data), so every outer half-plane contains the section. HiGHS only where
the certificates do not close.
"""

from __future__ import annotations

import time

import numpy as np

from ._lp import INFEASIBLE, OPTIMAL, UNBOUNDED, solve_lp
from .base import IncrementalTest
from .errors import SolverError
from .polygon import box, contains
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH, REGION_TOLERANCE
from .shadow_vertex import SUPPORT_TOLERANCE, SupportLP

_INITIAL_ANGLES = np.deg2rad([90.0, 210.0, 330.0])
_START_HALF_WIDTH = 1e3 * REGION_HALF_WIDTH
_FREE = [0, 1, 2, 5]
#: Outer vertices closer than this (m) are merged.
_MERGE = 1e-9


class _Unbounded(Exception):
    pass


class IPRTest(IncrementalTest):
    """The paper's IPR; ``lp_count`` counts the 4-D LPs (12) solved."""

    name = "ipr"
    supports = frozenset({"support_polygon"})

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        self.boxed = False
        self._lp_boxed: SupportLP | None = None
        try:
            t0 = time.perf_counter()
            self._lp_free = SupportLP(problem, boxed=False)  # the dual of LP (12), kept warm
            self.lp_seconds += time.perf_counter() - t0
            try:
                self._reset()
            except _Unbounded:
                self.boxed = True
                self._reset()
        except SolverError:
            self.solver_failed = True

    # -- the support function ------------------------------------------------------------
    def _support(self, a: np.ndarray) -> float | None:
        """Max of ``a . c`` over the section (None: empty); raises _Unbounded. Timed."""
        self.lp_count += 1
        t0 = time.perf_counter()
        try:
            return self._support_value(a)
        finally:
            self.lp_seconds += time.perf_counter() - t0

    def _support_value(self, a: np.ndarray) -> float | None:
        V, d = self.problem.V_w, self._d
        if self.boxed and self._lp_boxed is None:
            self._lp_boxed = SupportLP(self.problem, boxed=True)
        status, low, up, _ = (self._lp_boxed if self.boxed else self._lp_free).solve(a)
        if status == 1:  # phase 1 certified the section empty
            return None
        if status == -1:  # phase 2 unbounded (without the square only)
            raise _Unbounded
        if status == 0 and up - low <= SUPPORT_TOLERANCE:
            return up
        # the compiled certificates did not close: HiGHS
        if not self.boxed:
            rhs = -(V[3] * a[1] - V[4] * a[0])
            status, _, val = solve_lp(-d[_FREE], A_ub=V[_FREE].T, b_ub=rhs, bounds=[(None, None)] * 4)
            if status == UNBOUNDED:
                return None
            if status == INFEASIBLE:
                raise _Unbounded
            const = d[3] * a[1] - d[4] * a[0]
            return -(-val + const)
        R = REGION_HALF_WIDTH
        n = V.shape[1]
        A_ub = np.zeros((n + 4, 8))
        A_ub[:n, :6] = V.T
        # |a_x + h5| <= s_x, |a_y - h4| <= s_y
        A_ub[n, [4, 6]], A_ub[n + 1, [4, 6]] = [1, -1], [-1, -1]
        A_ub[n + 2, [3, 7]], A_ub[n + 3, [3, 7]] = [-1, -1], [1, -1]
        b_ub = np.concatenate([np.zeros(n), [-a[0], a[0], -a[1], a[1]]])
        cost = np.concatenate([-d, [R, R]])
        status, _, val = solve_lp(cost, A_ub=A_ub, b_ub=b_ub, bounds=[(None, None)] * 6 + [(0, None)] * 2)
        if status == UNBOUNDED:
            return None
        if status != OPTIMAL:
            raise SolverError("ipr: the boxed support LP failed")
        return val

    # -- outer polygon with edge and vertex labels ----------------------------------------
    def _reset(self) -> None:
        self.empty = False
        self._chord_cache = None
        half = REGION_HALF_WIDTH if self.boxed else _START_HALF_WIDTH
        self._v = box(np.zeros(2), half)
        self._tangent = np.zeros(4, dtype=bool)  # edge i: v[i] -> v[i+1]
        self._confirmed = np.zeros(4, dtype=bool)
        for t in _INITIAL_ANGLES:
            if not self._cut(np.array([np.cos(t), np.sin(t)])):
                return

    def _cut(self, a: np.ndarray, vertex: int | None = None) -> bool:
        """Add the support half-plane in direction ``a``; False when the section is empty."""
        self._chord_cache = None  # the polygon or its confirmed vertices may change
        sigma = self._support(a)
        if sigma is None:
            self.empty = True
            return False
        v = self._v
        s = v @ a - sigma
        tol = REGION_TOLERANCE
        if vertex is not None and s[vertex] <= tol and self._lp_decide(v[vertex][None])[0]:
            # the LP (12) value reaches the vertex; HiGHS's optimum can be off by far more
            # than its tolerance on thin sections, so the exact LP (8) must agree
            self._confirmed[vertex] = True
        if np.all(s <= tol):
            on = np.abs(s) <= tol
            self._tangent |= on & np.roll(on, -1)
            return True
        if np.all(s > tol):
            self.empty = True
            return False
        nv, nt, nc = [], [], []
        n = len(v)
        for i in range(n):
            j = (i + 1) % n
            ini, inj = s[i] <= tol, s[j] <= tol
            if ini:
                nv.append(v[i]), nt.append(self._tangent[i]), nc.append(self._confirmed[i])
            if ini != inj:
                x = v[i] + (s[i] / (s[i] - s[j])) * (v[j] - v[i])
                nv.append(x), nt.append(True if ini else self._tangent[i]), nc.append(False)
        # merge coincident consecutive vertices: first position and flag, last edge label
        keep_v, keep_t, keep_c = [nv[0]], [nt[0]], [nc[0]]
        for x, t, c in zip(nv[1:], nt[1:], nc[1:], strict=True):
            if np.linalg.norm(x - keep_v[-1]) <= _MERGE:
                keep_t[-1], keep_c[-1] = t, keep_c[-1] or c
            else:
                keep_v.append(x), keep_t.append(t), keep_c.append(c)
        if len(keep_v) > 1 and np.linalg.norm(keep_v[-1] - keep_v[0]) <= _MERGE:
            keep_c[0] = keep_c[0] or keep_c[-1]
            keep_v.pop(), keep_t.pop(), keep_c.pop()
        self._v, self._tangent, self._confirmed = np.array(keep_v), np.array(keep_t), np.array(keep_c)
        return True

    # -- inner approximation ------------------------------------------------------------------
    def _chords(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Half-planes of the chords at unconfirmed vertices: (A, b, vertex index).

        Computed once per outer polygon (queries between two cuts share them)."""
        if self._chord_cache is not None:
            return self._chord_cache
        v = self._v
        idx = np.flatnonzero(~self._confirmed)
        d = np.roll(v, -1, axis=0)[idx] - np.roll(v, 1, axis=0)[idx]
        A = np.stack([d[:, 1], -d[:, 0]], axis=1)
        norm = np.linalg.norm(A, axis=1)
        A = A / np.where(norm > 0, norm, 1.0)[:, None]
        b = np.sum(A * np.roll(v, 1, axis=0)[idx], axis=1)
        self._chord_cache = (A, b, idx)
        return self._chord_cache

    def _in_inner(self, c: np.ndarray) -> np.ndarray:
        if self.empty or len(self._v) < 3 or not np.all(self._tangent):
            return np.zeros(len(c), dtype=bool)
        A, b, _ = self._chords()
        inner = contains(self._v, c, REGION_TOLERANCE)
        if len(A):
            inner &= (c @ A.T - b).max(axis=1) <= REGION_TOLERANCE
        return inner

    def _in_outer(self, c: np.ndarray) -> np.ndarray:
        if self.empty:
            return np.zeros(len(c), dtype=bool)
        return contains(self._v, c, REGION_TOLERANCE)

    def _step(self, c: np.ndarray) -> None:
        """One refinement aimed at deciding ``c`` (inside the outer polygon)."""
        open_edges = np.flatnonzero(~self._tangent)
        if len(open_edges):
            i = open_edges[0]
            e = self._v[(i + 1) % len(self._v)] - self._v[i]
            a = np.array([e[1], -e[0]]) / np.linalg.norm(e)
            self._cut(a)
            return
        A, b, idx = self._chords()
        j = int(np.argmax(c @ A.T - b))
        self._cut(A[j], vertex=int(idx[j]))

    def _refine(self, c: np.ndarray) -> bool:
        if len(self._v) < 3:
            return False
        try:
            self._step(c)
        except _Unbounded:
            self.boxed = True
            self._reset()
        return True

    def _converged_polygon(self) -> np.ndarray | None:
        if not self.empty and len(self._v) <= 2:
            return self._degenerate_polygon()
        done = len(self._v) >= 3 and np.all(self._tangent) and np.all(self._confirmed)
        return self._v if done else None

    def _degenerate_polygon(self) -> np.ndarray | None:
        """The section when the outer polygon has collapsed to a point or a segment.

        The outer polygon contains the (non-empty) section, so a point is exact; a
        segment is exact once the support values along it reach both ends (the one
        point of the segment with the largest ``u . c`` is then in the section). An end
        that the support does not reach is cut off, and None asks for another round.
        """
        v = self._v
        if len(v) == 1:
            return v
        u = (v[1] - v[0]) / np.linalg.norm(v[1] - v[0])
        try:
            for a, end in ((u, v[1]), (-u, v[0])):
                sigma = self._support(a)
                if sigma is None:
                    self.empty = True
                    return None
                if a @ end - sigma > REGION_TOLERANCE:
                    self._cut(a)
                    return None
        except _Unbounded:
            self.boxed = True
            self._reset()
            return None
        return v

    def _refine_polygon(self) -> bool:
        todo = np.flatnonzero(~self._confirmed)
        return self._refine(self._v[todo[0]] if len(todo) else self._v.mean(axis=0))
