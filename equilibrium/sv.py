"""``sv``: static equilibrium by the exact support section of the shadow-vertex trace.

Beyond the paper. The section ``{c_xy : static equilibrium}`` is a 2-D projection of the
force polytope; :mod:`equilibrium.shadow_vertex` traces it exactly with the parametric
simplex (one pivot per vertex) and certifies every vertex and edge on the data
(:func:`equilibrium.shadow_vertex.section`). This module is the test built on it: CoM
verdicts by point-in-polygon, the LP for CoMs outside the bounding square, the
robustness LP (:func:`equilibrium.certified.robustness`), and the section's unbounded
directions.
"""

from __future__ import annotations

import numpy as np

from . import certified
from ._validate import float_array
from .base import BaseTest
from .polygon import EDGE_TOLERANCE, edge_halfplanes, signed_distance
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH, REGION_TOLERANCE, outside_region_box
from .shadow_vertex import merge_close, section

#: Vertices this far (m) from the centroid lie on the bounding square.
_ON_BOX = REGION_HALF_WIDTH * (1 - 1e-9)


class SVTest(BaseTest):
    """Static equilibrium by the exact section of the shadow-vertex trace.

    ``support_polygon()`` is exact (up to the tolerances of the module docstring), CoM
    tests are a vectorised point-in-polygon test with tolerance ``REGION_TOLERANCE``
    (m); CoMs outside the bounding square go to the exact ``lp`` test.
    ``robustness(com)`` is the robustness LP of ``lp``; ``forces(com)`` the span-form
    NNLS. Attributes: ``pivots`` (simplex pivots of the trace), ``unbounded`` (the
    section reaches the bounding square) and ``rays`` ((r, 2) unit directions of the
    polygon edges that run into the square, empty when bounded).
    """

    name = "sv"
    supports = frozenset({"robustness", "support_polygon"})

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        self._poly, self.pivots = section(problem)
        # edges shorter than EDGE_TOLERANCE have unreliable normals: skipped
        poly = merge_close(self._poly, EDGE_TOLERANCE) if len(self._poly) >= 3 else self._poly
        if len(poly) >= 3:  # outward edge normals A and offsets b (A x <= b)
            self._A, b = edge_halfplanes(poly)
            self._b = b + REGION_TOLERANCE
        else:
            self._A = None

    @property
    def unbounded(self) -> bool:
        """True when the section reaches the bounding square (it is then clipped)."""
        return bool(len(self._poly)) and bool(np.any(np.max(np.abs(self._poly), axis=1) >= _ON_BOX))

    @property
    def rays(self) -> np.ndarray:
        """(r, 2) unit directions of the section's edges that run into the bounding square."""
        return _rays(self._poly)

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        if self._A is not None:
            out = np.all(rel_xy @ self._A.T <= self._b, axis=1)
        else:
            out = signed_distance(self._poly, rel_xy) <= REGION_TOLERANCE
        far = outside_region_box(rel_xy)
        if np.any(far):
            out[far] = self._lp_decide(rel_xy[far])
        return out

    def support_polygon(self) -> np.ndarray:
        """Counter-clockwise vertices (world xy, m) of the exact (robust) section.

        Empty: (0, 2). Unbounded: clipped to the square of half width
        ``REGION_HALF_WIDTH`` (m) around the contacts' centroid (see ``rays``).
        """
        return self._poly + self.problem.origin[:2]

    def robustness(self, com) -> float:
        """Largest ``e_max`` (N) for which ``com`` is robustly stable (the ``lp`` LP)."""
        return certified.robustness(self.problem, float_array("com", com, 1, 3))


def _rays(poly: np.ndarray) -> np.ndarray:
    """Unit directions of the clipped polygon's edges that run into (or out of) the square."""
    if len(poly) == 0:
        return np.zeros((0, 2))
    on_box = np.max(np.abs(poly), axis=1) >= _ON_BOX
    rays = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if on_box[(i + 1) % n] and not on_box[i]:  # edge running into the square
            rays.append(b - a)
        elif on_box[i] and not on_box[(i + 1) % n]:  # edge coming out of it
            rays.append(a - b)
    rays = np.array(rays).reshape(-1, 2)
    if len(rays):
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    return rays
