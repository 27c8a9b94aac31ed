"""``pp``: polytope projection (section II-E), certified against the LP.

1. Double description (cdd, floating point) turns the span form ``V_w`` of the
   gravito-inertial wrench cone into its face form ``H`` (``H w <= 0``).
2. Each row gives a half-plane of the support section (eq. 9, robust form of V-C):
   ``H D c_xy <= -H (d - A l)``.
3. Certification: floating-point double description can drop facets (the authors' C++
   library then accepts CoMs that no LP accepts). Every vertex of the resulting polygon
   is checked with the exact LP (8); a vertex the LP rejects yields a separating
   supporting hyperplane of the cone (the NNLS residual), which is added as a new row,
   until every vertex passes. The polygon is then exact (to ``CERTIFY_TOLERANCE``)
   inside the square of half width ``REGION_HALF_WIDTH`` around the contacts; CoMs
   outside it are decided by the LP. Rows of ``H`` that some generator violates are
   dropped (they would reject stable CoMs). When cdd itself fails ("numerical
   inconsistency"), the section is built by these cuts alone, starting from the square.

Tests are then one matrix product over the polygon's edges.
"""

from __future__ import annotations

import numpy as np

from ._validate import float_array
from .base import REGION_HALF_WIDTH, REGION_TOLERANCE, BaseTest, outside_region_box
from .errors import SolverError
from .lp import lp_robustness
from .polygon import box, clip, contains, from_halfplanes
from .problem import EquilibriumProblem

#: A polygon vertex passes certification when its LP residual is at most this (m).
CERTIFY_TOLERANCE = 1e-7
_MAX_CERTIFY_ROUNDS = 1000


def face_form(V: np.ndarray) -> np.ndarray:
    """Rows ``h`` with ``h . w <= 0`` describing the cone spanned by the columns of ``V``.

    Equalities of a lower-dimensional cone appear as two opposite rows.
    """
    import cdd  # the method's optional dependency (``PPTest.requires``)

    rows = np.hstack([np.zeros((V.shape[1], 1)), V.T])
    rows = np.vstack([np.eye(1, V.shape[0] + 1), rows])  # the apex (origin) as a vertex
    mat = cdd.matrix_from_array(rows.tolist(), rep_type=cdd.RepType.GENERATOR)
    ineq = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    arr = np.array(ineq.array, dtype=float).reshape(-1, V.shape[0] + 1)
    H = -arr[:, 1:]  # cdd: b + a.x >= 0 with b = 0 for a cone
    lin = sorted(ineq.lin_set)
    if lin:
        H = np.vstack([H, -H[lin]])
    return H


class PPTest(BaseTest):
    """Support section from the face form of the wrench cone (certified)."""

    name = "pp"
    supports = frozenset({"robustness", "support_polygon"})
    requires = {"cdd": "pycddlib (pip install pycddlib-standalone)"}

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        p = problem
        V = p.V_w / np.linalg.norm(p.V_w, axis=0)
        #: whether cdd failed (numerical inconsistency); the section is then built by the
        #: certification cuts alone
        self.cdd_failed = False
        try:
            H = face_form(V)
        except RuntimeError:
            self.cdd_failed = True
            H = np.zeros((0, 6))
        norms = np.linalg.norm(H, axis=1)
        H = H[norms > 0] / norms[norms > 0, None]
        valid = np.all(H @ V <= 1e-9, axis=1)
        #: rows of the face form that failed the validity check (dropped)
        self.invalid_rows = int(np.count_nonzero(~valid))
        self.H = H[valid]
        self.cuts_added = 0
        self._rows_from_H(self.H)
        self._certify()

    # rows a . c <= b0 + e * bU (a, b normalised by ||h||)
    def _rows_from_H(self, H: np.ndarray) -> None:
        U = self.problem.unit_shift_wrench / self.problem.weight
        self._A = np.stack([-H[:, 4], H[:, 3]], axis=1)
        self._b0 = -H[:, 2]
        self._bU = H @ U

    def _add_row(self, h: np.ndarray) -> None:
        h = h / np.linalg.norm(h)
        self.H = np.vstack([self.H, h])
        self._rows_from_H(self.H)
        self.cuts_added += 1

    def _polygon_at(self, e: float) -> np.ndarray:
        A, b = self._A, self._b0 + e * self._bU
        an = np.linalg.norm(A, axis=1)
        flat = an < 1e-12
        if np.any(b[flat] < -1e-12):
            return np.zeros((0, 2))
        A, b = A[~flat] / an[~flat, None], b[~flat] / an[~flat]
        return from_halfplanes(A, b, box(np.zeros(2), REGION_HALF_WIDTH))

    def _certify(self) -> None:
        """Check every vertex with the LP; cut the polygon by the plane of a vertex that fails.

        The cut is applied to the current polygon (``clip``), not by rebuilding the polygon
        from all rows: a vertex where two nearly parallel rows cross is ill-conditioned
        along their lines, and a rebuild can put it back beyond the new row (seen on flat
        soles at several heights, where a rebuild never converged).
        """
        p = self.problem
        poly = self._polygon_at(p.e_max)
        for _ in range(_MAX_CERTIFY_ROUNDS):
            bad = None
            for v in poly:
                w = p.wrench(v[None])[0]
                beta, res = p.solve_span(w)
                if res > CERTIFY_TOLERANCE:
                    bad = w - p.V_w @ beta
                    break
            if bad is None:
                self._poly = poly
                return
            self._add_row(bad)
            a, b = self._A[-1], self._b0[-1] + p.e_max * self._bU[-1]
            poly = clip(poly, a, b) if np.linalg.norm(a) >= 1e-12 else (poly if b >= -1e-12 else poly[:0])
        raise SolverError(f"pp: support polygon not certified after {_MAX_CERTIFY_ROUNDS} rounds")

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        out = contains(self._poly, rel_xy, REGION_TOLERANCE)
        far = outside_region_box(rel_xy)
        if np.any(far):
            out[far] = self._lp_decide(rel_xy[far])
        return out

    def support_polygon(self) -> np.ndarray:
        """Counter-clockwise vertices (world xy, m) of the certified (robust) section.

        Empty region: a (0, 2) array. Unbounded region: the region clipped to the square
        of half width ``REGION_HALF_WIDTH`` (m) around the contacts' centroid.
        A lower-dimensional region gives 1 or 2 vertices.
        """
        return self._poly + self.problem.origin[:2]

    def robustness(self, com) -> float:
        """Largest e (N) with ``H D c <= -H (d - e A l_1)``, closed form over the rows, certified.

        Same definition as :meth:`LPTest.robustness`. The rows of ``H`` are certified
        complete only at the test's own ``e_max`` (where the polygon was checked); at
        another ``e`` a facet that cdd dropped can be missing, and the closed form then
        over-estimates. So the answer ``e*`` is checked by the exact feasibility test at
        ``e*``; where it fails, the separating plane (NNLS residual) joins the rows and
        the closed form is evaluated again. CoMs outside the certified square, and
        answers that are not finite, go to the LP.
        """
        c = float_array("com", com, 1, 3)
        p = self.problem
        rel = p.relative_xy(c[None])
        if outside_region_box(rel)[0]:
            return lp_robustness(p, c)
        for _ in range(_MAX_CERTIFY_ROUNDS):
            e = self._closed_form_robustness(rel[0])
            if not np.isfinite(e):
                return lp_robustness(p, c)
            w = p.wrench(rel, e_max=e)[0]
            beta, res = p.solve_span(w)
            if res <= CERTIFY_TOLERANCE:
                return e
            self._add_row(w - p.V_w @ beta)
        raise SolverError(f"pp: robustness not certified after {_MAX_CERTIFY_ROUNDS} rounds")

    def _closed_form_robustness(self, rel: np.ndarray) -> float:
        """max e with ``a_i . c <= b0_i + e bU_i`` for every row (+-inf when unbounded / none)."""
        slack = self._b0 - self._A @ rel  # >= e * (-bU) must hold
        rate = -self._bU
        pos, neg = rate > 1e-12, rate < -1e-12
        flat = ~pos & ~neg
        if np.any(slack[flat] < -1e-12):
            return float("-inf")
        upper = float(np.min(slack[pos] / rate[pos])) if np.any(pos) else float("inf")
        lower = float(np.max(slack[neg] / rate[neg])) if np.any(neg) else float("-inf")
        return upper if upper >= lower else float("-inf")
