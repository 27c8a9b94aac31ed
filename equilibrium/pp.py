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

from . import certified
from ._validate import float_array
from .base import BaseTest
from .errors import SolverError
from .face_form import CERTIFY_TOLERANCE, MAX_CERTIFY_ROUNDS, FaceForm
from .polygon import contains
from .problem import EquilibriumProblem
from .region import REGION_TOLERANCE, outside_region_box


class PPTest(BaseTest):
    """Support section from the face form of the wrench cone (certified)."""

    name = "pp"
    supports = frozenset({"robustness", "support_polygon"})
    requires = {"cdd": "pycddlib (pip install pycddlib-standalone)"}

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        #: the certified face form (its rows, cuts and polygon)
        self.form = FaceForm(problem)

    @property
    def H(self) -> np.ndarray:
        """(r, 6) unit rows of the face form, the certification's cuts included."""
        return self.form.H

    @property
    def cdd_failed(self) -> bool:
        """Whether cdd failed (numerical inconsistency): the rows are the cuts alone."""
        return self.form.cdd_failed

    @property
    def invalid_rows(self) -> int:
        """Rows of cdd's face form that failed the validity check (dropped)."""
        return self.form.invalid_rows

    @property
    def cuts_added(self) -> int:
        """Rows added by the certification (of the section and of ``robustness``)."""
        return self.form.cuts_added

    @property
    def _poly(self) -> np.ndarray:
        return self.form.polygon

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
            return certified.robustness(p, c)
        for _ in range(MAX_CERTIFY_ROUNDS):
            e = self.form.closed_form_robustness(rel[0])
            if not np.isfinite(e):
                return certified.robustness(p, c)
            w = p.wrench(rel, e_max=e)[0]
            beta, res = p.solve_span(w)
            if res <= CERTIFY_TOLERANCE:
                return e
            self.form.add_row(w - p.V_w @ beta)
        raise SolverError(f"pp: robustness not certified after {MAX_CERTIFY_ROUNDS} rounds")
