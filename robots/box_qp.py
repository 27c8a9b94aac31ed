"""A box-constrained QP solved by proxsuite, its answer made exactly reproducible.

proxsuite's dense solver returns answers that differ in the last bits between processes
for bitwise-identical inputs (measured: the first QP of a rubble plan, same input hash,
three processes, two distinct outputs; its SIMD kernels run on workspace whose alignment
depends on the heap). The IK iterates on those answers, so two runs of the same plan
drifted apart by 1e-11 and then branched at the planner's ranking and distance tests.

The cure is at the source: proxsuite finds the active set, and the answer is recomputed
from the data by the KKT system of that active set (corrected by active-set steps where
proxsuite's tolerance left a variable on the wrong side),

    H_FF x_F = -(g_F + H_FA x_A),   x_A at its bounds,

with a Cholesky factorisation written as plain loops (compiled by numba, no
reassociation of sums: the same bits for the same inputs in every process). The polished
answer is kept when it satisfies the KKT conditions (bounds and multiplier signs) to
``KKT_TOLERANCE``; otherwise proxsuite's own answer is returned (counted in
``BoxQP.unpolished``).
"""

from __future__ import annotations

import functools
import types

import numpy as np
import proxsuite

#: A variable within this (relative) of a bound is taken as active at that bound.
ACTIVE_TOLERANCE = 1e-8
#: Bounds and multiplier signs of the polished answer must hold to this.
KKT_TOLERANCE = 1e-9


def polish(H, g, lower, upper, x, active_tol, kkt_tol, out):
    """Kernel: the exact answer of ``min 1/2 x'Hx + g'x, lower <= x <= upper`` from ``x``'s active set.

    The active set read off ``x`` (within ``active_tol`` of a bound) is corrected by
    primal-dual active-set steps (the worst bound violation becomes active, or the worst
    wrong-signed multiplier is freed) until the KKT conditions hold to ``kkt_tol``.
    Writes the answer into ``out``; returns False when that does not happen within
    ``2 n + 10`` steps or a factorisation fails.
    """
    n = x.shape[0]
    state = np.zeros(n, np.int64)  # -1 at lower, +1 at upper, 0 free
    for i in range(n):
        scale = 1.0 + max(abs(lower[i]), abs(upper[i]))
        if upper[i] - lower[i] <= active_tol * scale:
            state[i] = -2  # fixed (lower == upper)
        elif x[i] <= lower[i] + active_tol * scale:
            state[i] = -1
        elif x[i] >= upper[i] - active_tol * scale:
            state[i] = 1
    for _ in range(2 * n + 10):
        if not _solve_free(H, g, lower, upper, state, out):
            return False
        worst, which, to = kkt_tol, -1, 0
        for i in range(n):
            if state[i] == 0:
                if lower[i] - out[i] > worst:
                    worst, which, to = lower[i] - out[i], i, -1
                elif out[i] - upper[i] > worst:
                    worst, which, to = out[i] - upper[i], i, 1
            elif state[i] != -2:  # multipliers: gradient >= 0 at a lower bound, <= 0 at an upper one
                r = g[i]
                for j in range(n):
                    r += H[i, j] * out[j]
                if state[i] * r > worst:  # lower (-1): r < 0 is wrong; upper (+1): r > 0
                    worst, which, to = state[i] * r, i, 0
        if which < 0:
            return True
        state[which] = to
    return False


def _solve_free(H, g, lower, upper, state, out):
    """Kernel: ``out`` at the bounds of the active variables, the free ones by Cholesky."""
    n = state.shape[0]
    free = np.empty(n, np.int64)
    nf = 0
    for i in range(n):
        if state[i] == 0:
            free[nf] = i
            nf += 1
        else:
            out[i] = upper[i] if state[i] == 1 else lower[i]
    rhs = np.empty(nf)
    L = np.zeros((nf, nf))
    for a in range(nf):
        i = free[a]
        s = -g[i]
        for j in range(n):
            if state[j] != 0:
                s -= H[i, j] * out[j]
        rhs[a] = s
        for b in range(a + 1):
            s = H[i, free[b]]
            for c in range(b):
                s -= L[a, c] * L[b, c]
            if a == b:
                if s <= 0.0:
                    return False
                L[a, a] = np.sqrt(s)
            else:
                L[a, b] = s / L[b, b]
    for a in range(nf):  # L y = rhs
        s = rhs[a]
        for c in range(a):
            s -= L[a, c] * rhs[c]
        rhs[a] = s / L[a, a]
    for a in range(nf - 1, -1, -1):  # L' x = y
        s = rhs[a]
        for c in range(a + 1, nf):
            s -= L[c, a] * rhs[c]
        rhs[a] = s / L[a, a]
    for a in range(nf):
        out[free[a]] = rhs[a]
    return True


@functools.lru_cache(maxsize=1)
def _compiled_polish():
    import numba

    solve_free = numba.njit(cache=True)(_solve_free)
    return numba.njit(cache=True)(types.FunctionType(polish.__code__, {**globals(), "_solve_free": solve_free}))


class BoxQP:
    """``min 1/2 x'Hx + g'x  s.t.  lower <= x <= upper`` for a fixed size ``n`` (H positive definite).

    One proxsuite dense QP is kept and warm-started across :meth:`solve` calls (the IK's
    iterations); every answer is polished (module docstring).
    """

    def __init__(self, n: int) -> None:
        self.n = n
        self._qp = proxsuite.proxqp.dense.QP(n, 0, 0, True)
        self._qp.settings.eps_abs = 1e-10
        self._qp.settings.verbose = False
        self._initialised = False
        self.unpolished = 0

    def solve(self, H: np.ndarray, g: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
        if self._initialised:
            self._qp.update(H, g, None, None, None, None, None, lower, upper)
        else:
            self._qp.init(H, g, None, None, None, None, None, lower, upper)
            self._initialised = True
        self._qp.solve()
        x = np.array(self._qp.results.x, dtype=float)
        out = np.empty(self.n)
        ok = _compiled_polish()(
            np.ascontiguousarray(H, dtype=float),
            np.ascontiguousarray(g, dtype=float),
            np.ascontiguousarray(lower, dtype=float),
            np.ascontiguousarray(upper, dtype=float),
            x,
            ACTIVE_TOLERANCE,
            KKT_TOLERANCE,
            out,
        )
        if ok:
            return out
        self.unpolished += 1
        return x
