"""The face form of the gravito-inertial wrench cone and the certified section it gives.

The polytope projection of section II-E: double description (cdd, floating point) turns
the span form ``V_w`` of the cone into its face form ``H`` (``H w <= 0``); each row gives
a half-plane of the (robust) support section, ``H D c_xy <= -H (d - A l)`` (eq. 9 and
its robust form of section V-C). Floating-point double description can drop facets,
so every vertex of the polygon is checked with the exact LP (8); a vertex the LP rejects
yields a separating supporting plane of the cone (the NNLS residual), added as a new
row, until every vertex passes. The polygon is then exact to ``CERTIFY_TOLERANCE``
inside the bounding square (:mod:`equilibrium.region`). Rows of ``H`` that some
generator violates are dropped (they would reject stable CoMs). When cdd itself fails
("numerical inconsistency"), the section is built by the cuts alone, from the square.

:class:`FaceForm` is ``pp``'s section (:mod:`equilibrium.pp`) and the last fallback of
``sv``'s certification (:mod:`equilibrium.shadow_vertex`). Scaled units of
:class:`~equilibrium.problem.EquilibriumProblem`; polygons relative to its origin (m).
"""

from __future__ import annotations

import numpy as np

from .errors import SolverError
from .polygon import box, clip, from_halfplanes
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH

#: A polygon vertex passes certification when its LP residual is at most this (m).
CERTIFY_TOLERANCE = 1e-7
MAX_CERTIFY_ROUNDS = 1000


def face_form(V: np.ndarray) -> np.ndarray:
    """Rows ``h`` with ``h . w <= 0`` describing the cone spanned by the columns of ``V``.

    Equalities of a lower-dimensional cone appear as two opposite rows.
    """
    import cdd  # pp's optional dependency (``PPTest.requires``)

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


class FaceForm:
    """The certified face form of one problem's (robust) section.

    Attributes: ``H`` (r, 6) unit rows (``H w <= 0`` on the cone, the cuts included),
    ``polygon`` (v, 2) counter-clockwise vertices of the certified section at the
    problem's ``e_max`` (relative to its origin, m; clipped to the bounding square),
    ``cdd_failed`` (cdd raised: the rows are the cuts alone), ``invalid_rows`` (rows of
    cdd's answer that a generator violates, dropped), ``cuts_added`` (rows added by the
    certification). Raises :class:`SolverError` when the section is not certified after
    ``MAX_CERTIFY_ROUNDS`` cuts.
    """

    def __init__(self, problem: EquilibriumProblem) -> None:
        self.problem = problem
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

    def add_row(self, h: np.ndarray) -> None:
        """Add the supporting plane ``h`` (6,) of the wrench cone as a row (normalised)."""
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
        for _ in range(MAX_CERTIFY_ROUNDS):
            bad = None
            for v in poly:
                w = p.wrench(v[None])[0]
                beta, res = p.solve_span(w)
                if res > CERTIFY_TOLERANCE:
                    bad = w - p.V_w @ beta
                    break
            if bad is None:
                self.polygon = poly
                return
            self.add_row(bad)
            a, b = self._A[-1], self._b0[-1] + p.e_max * self._bU[-1]
            poly = clip(poly, a, b) if np.linalg.norm(a) >= 1e-12 else (poly if b >= -1e-12 else poly[:0])
        raise SolverError(f"pp: support polygon not certified after {MAX_CERTIFY_ROUNDS} rounds")

    def closed_form_robustness(self, rel: np.ndarray) -> float:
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
