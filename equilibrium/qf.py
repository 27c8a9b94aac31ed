"""``qf``: the quasi-flat test of section IV, the 2-D hull of the contact points.

Valid only when the vertical (the direction opposing gravity) lies in every linearised
cone: then vertical forces ``f_i = lambda_i z`` with ``sum lambda_i = m g`` balance the
robot whenever ``c_xy`` is a convex combination of the ``p_i^xy`` (eqs. 14-16), so the
hull is a sufficient (inner) approximation of the support section.

Robust form (section V, generalised here): a vertical force ``lambda_i z`` lies in the
shifted cone ``C_i + l_i`` iff ``lambda_i >= lambda_min_i = e_max kappa_i mu_i
cos(pi/m) / min_j(-b_ij . z)``. Writing ``lambda = lambda_min + nu`` with ``nu >= 0``,
``sum nu = m g - Lambda`` (``Lambda = sum lambda_min``), the robust region is the hull
scaled by ``s = 1 - Lambda / (m g)`` about ``q = sum lambda_min p_i^xy / (m g)``:
``q + s Hull``; empty when ``Lambda > m g``, and when some margin ``min_j(-b_ij . z)``
is not positive (the vertical on a face or generator of a cone: ``lambda_min`` is
infinite; taking a round-off negative margin at face value made it hugely negative and
the hull 1e15 m wide).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import nnls

from ._validate import float_array
from .base import BaseTest
from .errors import NotQuasiFlatError
from .polygon import contains, convex_hull
from .problem import EquilibriumProblem
from .region import REGION_TOLERANCE

#: The vertical must satisfy every face with margin >= -this to count as inside a cone.
QUASI_FLAT_TOLERANCE = 1e-12


def vertical_margins(problem: EquilibriumProblem) -> np.ndarray:
    """(k,) ``min_j -b_ij . z`` per contact: >= 0 iff z is in contact i's linearised cone."""
    return (-problem.faces[:, :, 2]).min(axis=1)


def is_quasi_flat(problem: EquilibriumProblem) -> bool:
    """True when the vertical lies in every linearised friction cone (section IV-B)."""
    return bool(np.all(vertical_margins(problem) >= -QUASI_FLAT_TOLERANCE))


class QFTest(BaseTest):
    """Convex hull of the contact points (robustly shrunk for e_max > 0)."""

    name = "qf"
    supports = frozenset({"support_polygon"})

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        margins = vertical_margins(problem)
        if np.any(margins < -QUASI_FLAT_TOLERANCE):
            bad = np.flatnonzero(margins < -QUASI_FLAT_TOLERANCE).tolist()
            raise NotQuasiFlatError(
                f"contacts are not quasi-flat: the vertical is outside the linearised cone of "
                f"point(s) {bad}; use a general method (lp, pp, ip, ipr, socp)"
            )
        p = problem
        rel = p.contacts.points[:, :2] - p.origin[:2]
        mu = p.contacts.mu
        cos_m = np.cos(np.pi / p.generators)
        if p.e_max > 0:
            # a vertical force reaches the shifted cone only when the vertical is strictly
            # inside the cone: a margin of zero, or a round-off negative one accepted by
            # the quasi-flat tolerance, needs an infinite force (empty robust region),
            # never a negative one
            with np.errstate(divide="ignore"):
                need = p.e_max * p.kappa * mu * cos_m / np.maximum(margins, 0.0)
        else:
            need = np.zeros(len(mu))
        self._lambda_min = need  # newtons
        total = float(need.sum())
        scale = 1.0 - total / p.weight
        if not np.isfinite(total) or scale < 0:
            self._poly = np.zeros((0, 2))
        else:
            q = (need[:, None] * rel).sum(0) / p.weight
            self._poly = q + scale * convex_hull(rel)
        self._rel = rel

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        return contains(self._poly, rel_xy, REGION_TOLERANCE)

    def support_polygon(self) -> np.ndarray:
        """Counter-clockwise vertices (world xy, m) of the (robust) hull; (0, 2) if empty."""
        return self._poly + self.problem.origin[:2]

    def forces(self, com) -> np.ndarray | None:
        """Vertical forces ``lambda_i z`` (N) of the quasi-flat proof, or None."""
        c = float_array("com", com, 1, 3)
        if not self.is_stable(c):
            return None
        p = self.problem
        free = p.weight - self._lambda_min.sum()
        target = p.relative_xy(c[None])[0] * p.weight - (self._lambda_min[:, None] * self._rel).sum(0)
        M = np.vstack([self._rel.T, np.ones(len(self._rel))])
        nu, _ = nnls(M, np.append(target, free) / p.weight)
        lam = self._lambda_min + nu * p.weight
        out = np.zeros((len(lam), 3))
        out[:, 2] = lam
        return out
