"""A small dense tableau simplex, shared by ``lp`` (feasibility of LP (8)) and ``sv``.

The functions are written with the subset of numpy that numba compiles, so the same
source runs two ways: as plain Python (the reference, used by the tests) and compiled
by :func:`compiled` (what the backends call; see ``_jit``). Problems here have 4 to 8 rows and at
most a few hundred columns, where a generic LP solver spends its time in overhead.

Tableau convention: constraint rows ``0 .. rows-1`` with the right-hand side in the
last column, then cost rows holding reduced costs ``c_j - c_B B^-1 A_j`` (maximisation)
and ``-c_B x_B`` in the last column; a pivot updates every row.

Tolerances (the problems are scaled: forces in fractions of the weight, metres):
``PIVOT_TOLERANCE`` for an entry to be a pivot, ``COST_TOLERANCE`` for a reduced cost
to count as improving. Anti-cycling: Dantzig's rule, switching to Bland's rule after
``BLAND_AFTER`` consecutive degenerate pivots; ratio-test ties go to the lowest basic
index.
"""

from __future__ import annotations

import functools
import types

import numpy as np

from ._jit import jit

#: Smallest tableau entry accepted as a pivot.
PIVOT_TOLERANCE = 1e-9
#: Reduced costs up to this count as non-improving (optimal).
COST_TOLERANCE = 1e-10
#: Ratios within this (relative) of the minimum are ties, broken by Bland's rule.
RATIO_TIE = 1e-12
#: Consecutive degenerate pivots after which Dantzig's rule gives way to Bland's.
BLAND_AFTER = 8


def pivot(T, basis, r, j):
    """Gauss-Jordan pivot of ``T`` on row ``r``, column ``j``; ``basis[r] = j``."""
    columns = T.shape[1]
    inv = 1.0 / T[r, j]
    for c in range(columns):
        T[r, c] *= inv
    for i in range(T.shape[0]):
        f = T[i, j]
        if i != r and f != 0.0:
            for c in range(columns):
                T[i, c] -= f * T[r, c]
    basis[r] = j


def ratio_row(T, basis, rows, j):
    """Leaving row of the ratio test for entering column ``j`` (-1: unbounded column)."""
    rhs = T.shape[1] - 1
    r = -1
    best = np.inf
    for i in range(rows):
        if T[i, j] > PIVOT_TOLERANCE:
            q = T[i, rhs] / T[i, j]
            if r < 0 or q < best - RATIO_TIE * (1.0 + abs(best)):
                r, best = i, q
            elif q <= best + RATIO_TIE * (1.0 + abs(best)) and basis[i] < basis[r]:
                r, best = i, min(q, best)
    return r


def maximise(T, basis, rows, cost_row, cols, max_pivots):
    """Primal simplex on the cost row ``cost_row`` over entering columns ``< cols``.

    Returns the number of pivots, ``-1`` when a column is unbounded, ``-2`` when
    ``max_pivots`` is reached.
    """
    rhs = T.shape[1] - 1
    pivots = 0
    degenerate = 0
    while True:
        j = -1
        if degenerate < BLAND_AFTER:  # Dantzig: most improving column
            best = COST_TOLERANCE
            for c in range(cols):
                if T[cost_row, c] > best:
                    j, best = c, T[cost_row, c]
        else:  # Bland: lowest improving index, no cycling
            for c in range(cols):
                if T[cost_row, c] > COST_TOLERANCE:
                    j = c
                    break
        if j < 0:
            return pivots
        r = ratio_row(T, basis, rows, j)
        if r < 0:
            return -1
        degenerate = degenerate + 1 if T[r, rhs] <= 1e-15 * T[r, j] else 0
        pivot(T, basis, r, j)
        pivots += 1
        if pivots >= max_pivots:
            return -2


def drive_out(T, basis, rows, cols):
    """Pivot artificial variables (columns ``>= cols``) still basic at zero level out.

    A row whose entries in columns ``< cols`` are all zero is redundant; its artificial
    stays basic at zero. Returns the number of pivots.
    """
    pivots = 0
    for i in range(rows):
        if basis[i] >= cols:
            for c in range(cols):
                if abs(T[i, c]) > PIVOT_TOLERANCE:
                    pivot(T, basis, i, c)
                    pivots += 1
                    break
    return pivots


def feasible(V, coms, origin, shift, tolerance, max_pivots):
    """For each CoM: does LP (8) in span form, ``V x = w(c), x >= 0``, have a solution?

    ``w(c) = (0, 0, 1, c_y, -c_x, 0) - shift`` (scaled units) for the relative CoMs
    ``rel_xy = coms[:, :2] - origin[:2]`` (``coms`` (n, 2) or (n, 3)). Phase 1 of the
    simplex method, one tableau per CoM, feasible when the sum of artificials is at most
    ``tolerance``. Returns an int8 array (1 feasible, 0 infeasible, -1 when the pivot
    limit was reached: decide those otherwise) and the number of -1 entries.
    """
    rows, n = V.shape
    out = np.zeros(coms.shape[0], np.int8)
    T = np.empty((rows + 1, n + rows + 1))
    basis = np.empty(rows, np.int64)
    w = np.empty(rows)
    undecided = 0
    for k in range(coms.shape[0]):
        for i in range(rows):
            w[i] = -shift[i]
        w[2] += 1.0
        w[3] += coms[k, 1] - origin[1]
        w[4] -= coms[k, 0] - origin[0]
        T[:, :] = 0.0
        for i in range(rows):
            s = -1.0 if w[i] < 0 else 1.0
            for c in range(n):
                T[i, c] = s * V[i, c]
                T[rows, c] += T[i, c]
            T[i, n + i] = 1.0
            T[i, n + rows] = s * w[i]
            T[rows, n + rows] += s * w[i]
            basis[i] = n + i
        status = maximise(T, basis, rows, rows, n, max_pivots)
        if status == -2:
            out[k] = -1
            undecided += 1
        else:
            out[k] = 1 if T[rows, n + rows] <= tolerance else 0
    return out, undecided


KERNELS = ("pivot", "ratio_row", "maximise", "drive_out", "feasible")


@functools.lru_cache(maxsize=1)
def compiled() -> types.SimpleNamespace:
    """The compiled kernels of this module (the first call compiles or loads them)."""
    return jit(globals(), KERNELS)
