"""``lp``: the feasibility LP (8), one solve per CoM.

The LP ``find f: B f <= B l, A f = D c + d`` is solved in span form, ``f = V_f beta + l``,
``beta >= 0``: the CoM is stable iff ``V_w beta = w0(c) - A l`` has a non-negative
solution. Phase 1 of a small compiled tableau simplex (6 rows, ``_simplex``) decides it
exactly in finitely many pivots (sum of artificials <= ``FEASIBILITY_TOLERANCE``); the
forces come from non-negative least squares (Lawson-Hanson).
"""

from __future__ import annotations

import numpy as np

from . import certified
from ._lp import OPTIMAL
from ._validate import float_array, float_rows
from .base import BaseTest


class LPTest(BaseTest):
    """Static equilibrium by the LP (8); robustness by the LP ``max e`` below."""

    name = "lp"
    supports = frozenset({"robustness"})

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        return self._lp_decide(rel_xy)

    def are_stable(self, coms) -> np.ndarray:
        """(n,) bool verdicts for the (n, 3) CoMs ``coms`` (the kernel takes world CoMs)."""
        c = float_rows("coms", coms)
        return certified.decide_world(self.problem, c) if len(c) else np.zeros(0, dtype=bool)

    def robustness(self, com) -> float:
        """Largest ``e`` (N) with ``V_w beta = w0(c) - e A l_1``, ``beta >= 0`` feasible.

        ``l_1`` is the apex shift of section V-B for ``e_max = 1 N``; the shifted cones
        are nested (larger e, smaller set), so the CoM is robustly stable at every
        ``e_max <= robustness``. Negative values mean the cones would have to be moved
        outwards to make the CoM stable; ``+inf`` when the shift never breaks it
        (e.g. squeezing between opposing walls), ``-inf`` when no shift helps.
        """
        return certified.robustness(self.problem, float_array("com", com, 1, 3))


def most_robust_forces(problem, com, cap: float | None = None) -> tuple[float, np.ndarray] | None:
    """The contact forces with the largest robustness margin at ``com``, and that margin.

    Solves ``max e`` subject to ``V_w beta = w0(c) - e A l_1``, ``beta >= 0``,
    ``e <= cap`` (the LP of :meth:`LPTest.robustness` with a cap), and returns
    ``(e, forces)``: ``forces`` (k, 3) in newtons (world frame) satisfy eq. (3) and each
    lies in its linearised cone shifted by ``e kappa_i n_i`` (section V-B), so every
    error with ``|R_i^T e_i| <= e`` componentwise keeps ``forces_i + e_i`` in the cone
    (for ``m`` = 4 or 8 generators, where the shift is exact). ``cap`` (N, default the
    robot's weight) bounds the margin of states no error can break (opposing walls).
    ``e < 0`` for a CoM that is not statically stable (the forces then leave the cones).
    None when no shift of the cones balances the CoM.
    """
    c = float_array("com", com, 1, 3)
    cap = problem.weight if cap is None else float(cap)
    w = problem.wrench(problem.relative_xy(c[None]), e_max=0.0)[0]
    status, x = certified.highs_max_e(problem, w, cap)
    if status != OPTIMAL:
        return None
    e = float(x[-1])
    return e, problem.forces(x[:-1], e_max=e)
