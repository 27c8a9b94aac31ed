"""Thin wrapper over SciPy's HiGHS LP solver, counting solves and mapping statuses."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from .errors import SolverError

OPTIMAL, INFEASIBLE, UNBOUNDED = "optimal", "infeasible", "unbounded"


def solve_lp(cost, A_ub=None, b_ub=None, A_eq=None, b_eq=None, bounds=None) -> tuple[str, np.ndarray | None, float]:
    """Minimise ``cost . x``; returns (status, x, value) with status optimal/infeasible/unbounded.

    HiGHS's default choice is tried first; on a status it cannot settle (numerical
    trouble on degenerate inputs) the dual simplex, then the interior point, are tried.
    """
    res = None
    for method in ("highs", "highs-ds", "highs-ipm"):
        res = linprog(cost, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method=method)
        if res.status == 0:
            return OPTIMAL, res.x, float(res.fun)
        if res.status == 2:
            return INFEASIBLE, None, float("nan")
        if res.status == 3:
            return UNBOUNDED, None, float("nan")
    raise SolverError(f"LP solver failed: {res.message}")
