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
``BLAND_AFTER`` consecutive degenerate pivots. The ratio test is Harris's two-pass one
(:func:`ratio_row`: the largest pivot among rows tied within ``HARRIS_SLACK``, then the
lowest basic index), so that entries made only by round-off of the input are not
pivoted on. A tableau's answer is never trusted as such: :func:`certify` checks each
phase-1 verdict on the original data (a feasible point or a Farkas plane).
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
#: Pivot entries within this (relative) of each other are ties, broken by Bland's rule.
RATIO_TIE = 1e-12
#: Harris's ratio test lets a basic variable go this far below zero (scaled units) to
#: pick a larger pivot among nearly tied rows.
HARRIS_SLACK = 1e-11
#: A basic solution is feasible when its residual on the original equations is at most
#: this (scaled units: fractions of the weight, metres); a Farkas plane must keep every
#: column on its side to this.
CERTIFICATE_TOLERANCE = 1e-9
#: A Farkas plane (normalised to a largest coefficient of 1) certifies infeasibility
#: when the wrench lies beyond it by more than this.
FARKAS_MARGIN = 1e-9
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
    """Leaving row of the ratio test for entering column ``j`` (-1: unbounded column).

    Harris's two-pass test: pass 1 finds the smallest step allowed when every basic
    variable may go ``HARRIS_SLACK`` below zero; pass 2 takes, among the rows whose
    exact ratio is within that step, the one with the largest pivot entry (ties: the
    lowest basic index). On degenerate vertices, where many rows tie at ratio 0, this
    never pivots on an entry that is small only by round-off of the input (a normal
    tilted by 1e-9 makes tableau entries of that size, and pivoting on them multiplies
    the round-off of every other entry by their inverse).
    """
    rhs = T.shape[1] - 1
    bound = np.inf
    for i in range(rows):
        if T[i, j] > PIVOT_TOLERANCE:
            q = (max(T[i, rhs], 0.0) + HARRIS_SLACK) / T[i, j]
            if q < bound:
                bound = q
    r = -1
    size = 0.0
    for i in range(rows):
        a = T[i, j]
        if a > PIVOT_TOLERANCE and max(T[i, rhs], 0.0) / a <= bound:
            if r < 0 or a > size * (1.0 + RATIO_TIE) or (a >= size * (1.0 - RATIO_TIE) and basis[i] < basis[r]):
                r, size = i, a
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


def certify(V, T, basis, w, signs, tolerance):
    """Check the phase-1 verdict of one tableau on the original data ``V x = w, x >= 0``.

    Feasible (returns 1) when the basic solution ``x`` (negative entries clipped to 0)
    satisfies ``max |V x - w| <= CERTIFICATE_TOLERANCE``. Infeasible (returns 0) when
    the phase-1 duals give a Farkas certificate ``y`` (``y_i = s_i (1 + T[rows, n+i])``,
    normalised to ``max |y_i| = 1``): ``V^T y <= CERTIFICATE_TOLERANCE`` and
    ``y . w > FARKAS_MARGIN``, i.e. a plane that separates ``w`` from the cone. Neither:
    -1 (the tableau lost precision; the caller decides another way). ``tolerance`` is
    the phase-1 threshold on the sum of artificials.
    """
    rows, n = V.shape
    rhs = T.shape[1] - 1
    if T[rows, rhs] <= tolerance:
        x = np.zeros(n)
        for i in range(rows):
            if basis[i] < n:
                x[basis[i]] = max(T[i, rhs], 0.0)
        worst = 0.0
        for i in range(rows):
            r = -w[i]
            for c in range(n):
                r += V[i, c] * x[c]
            worst = max(worst, abs(r))
        return 1 if worst <= CERTIFICATE_TOLERANCE else -1
    return 0 if farkas(V, T, rows, w, signs) else -1


def farkas(A, T, cost_row, b, signs):
    """Does the phase-1 tableau ``T`` prove ``A x = b, x >= 0`` infeasible, on the data?

    The duals of the phase-1 cost row ``cost_row`` give ``y_i = s_i (1 + T[cost_row, n+i])``
    (``s_i`` the row signs that made ``b >= 0``), normalised to ``max |y_i| = 1``; they
    certify infeasibility when ``A^T y <= CERTIFICATE_TOLERANCE`` and
    ``y . b > FARKAS_MARGIN`` (a plane separating ``b`` from the cone of ``A``'s columns).
    """
    rows, n = A.shape
    y = np.empty(rows)
    size = 0.0
    for i in range(rows):
        y[i] = signs[i] * (1.0 + T[cost_row, n + i])
        size = max(size, abs(y[i]))
    if size == 0.0:
        return False
    gap = 0.0
    for i in range(rows):
        y[i] /= size
        gap += y[i] * b[i]
    if gap <= FARKAS_MARGIN:
        return False
    for c in range(n):
        d = 0.0
        for i in range(rows):
            d += y[i] * A[i, c]
        if d > CERTIFICATE_TOLERANCE:
            return False
    return True


def feasible(V, coms, origin, shift, tolerance, max_pivots):
    """For each CoM: does LP (8) in span form, ``V x = w(c), x >= 0``, have a solution?

    ``w(c) = (0, 0, 1, c_y, -c_x, 0) - shift`` (scaled units) for the relative CoMs
    ``rel_xy = coms[:, :2] - origin[:2]`` (``coms`` (n, 2) or (n, 3)). Phase 1 of the
    simplex method, one tableau per CoM, feasible when the sum of artificials is at most
    ``tolerance``; every verdict is then checked on the original data by
    :func:`certify` (a feasible point or a separating plane). Returns an int8 array
    (1 feasible, 0 infeasible, -1 when the pivot limit was reached or the verdict could
    not be certified: decide those otherwise) and the number of -1 entries.
    """
    rows, n = V.shape
    out = np.zeros(coms.shape[0], np.int8)
    T = np.empty((rows + 1, n + rows + 1))
    basis = np.empty(rows, np.int64)
    w = np.empty(rows)
    signs = np.empty(rows)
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
            signs[i] = s
            for c in range(n):
                T[i, c] = s * V[i, c]
                T[rows, c] += T[i, c]
            T[i, n + i] = 1.0
            T[i, n + rows] = s * w[i]
            T[rows, n + rows] += s * w[i]
            basis[i] = n + i
        status = maximise(T, basis, rows, rows, n, max_pivots)
        verdict = -1 if status == -2 else certify(V, T, basis, w, signs, tolerance)
        out[k] = verdict
        if verdict < 0:
            undecided += 1
    return out, undecided


#: Statuses of :func:`minimise`.
LP_OPTIMAL, LP_INFEASIBLE, LP_UNDECIDED = 0, 1, 2


def minimise(A, b, c, tolerance, max_pivots):
    """``min c . x`` s.t. ``A x = b``, ``x >= 0`` for a few rows, every answer certified on the data.

    Phase 1 (artificials, rows signed so that ``b >= 0``), artificials driven out, then
    phase 2 from that basis (Dantzig, Bland after degenerate runs, Harris's ratio test).
    The answer is not read off the tableau: the basis is refactorised from the original
    columns, ``x_B = B^-1 b`` must be non-negative and satisfy ``A x = b`` to
    ``CERTIFICATE_TOLERANCE`` (a feasible point: ``up = c . x``), the duals
    ``y = B^-T c_B`` must satisfy ``c - A^T y >= -CERTIFICATE_TOLERANCE`` (a bound
    ``low = y . b``, exact when the reduced costs are, and below the optimum by at most
    the tolerance times the size of ``x`` otherwise), and ``up - low`` must be at most
    ``tolerance``. Infeasibility needs a Farkas plane (:func:`farkas`).

    Returns ``(status, x, low, up)``: ``LP_OPTIMAL``; ``LP_INFEASIBLE``;
    ``LP_UNDECIDED`` when the LP looks unbounded (a ray is not certified here), the
    pivot limit is reached, the basis is singular or a certificate does not close: the
    caller then asks another solver.
    """
    rows, n = A.shape
    rhs = n + rows
    T = np.zeros((rows + 2, n + rows + 1))
    basis = np.empty(rows, np.int64)
    signs = np.empty(rows)
    x = np.zeros(n)
    for i in range(rows):
        s = -1.0 if b[i] < 0 else 1.0
        signs[i] = s
        for j in range(n):
            T[i, j] = s * A[i, j]
            T[rows + 1, j] += T[i, j]  # phase 1: max -sum(artificials)
        T[i, n + i] = 1.0
        T[i, rhs] = s * b[i]
        T[rows + 1, rhs] += s * b[i]
        basis[i] = n + i
    for j in range(n):
        T[rows, j] = -c[j]  # phase 2: max -c . x, reduced costs at the artificial basis
    if maximise(T, basis, rows, rows + 1, n, max_pivots) < 0:
        return LP_UNDECIDED, x, -np.inf, np.inf
    if T[rows + 1, rhs] > FARKAS_MARGIN:
        if farkas(A, T, rows + 1, b, signs):
            return LP_INFEASIBLE, x, np.inf, np.inf
        return LP_UNDECIDED, x, -np.inf, np.inf
    drive_out(T, basis, rows, n)
    if maximise(T, basis, rows, rows, n, max_pivots) < 0:  # unbounded or the pivot limit
        return LP_UNDECIDED, x, -np.inf, np.inf
    B = np.zeros((rows, rows))
    cB = np.zeros(rows)
    for r in range(rows):
        j = basis[r]
        if j < n:
            for i in range(rows):
                B[i, r] = A[i, j]
            cB[r] = c[j]
        else:  # an artificial kept basic at zero on a redundant row
            B[j - n, r] = 1.0
    if abs(np.linalg.det(B)) < 1e-300:
        return LP_UNDECIDED, x, -np.inf, np.inf
    xB = np.linalg.solve(B, b)
    y = np.linalg.solve(np.ascontiguousarray(B.T), cB)
    for r in range(rows):
        if xB[r] < -CERTIFICATE_TOLERANCE:
            return LP_UNDECIDED, x, -np.inf, np.inf
        if basis[r] < n:
            x[basis[r]] = max(xB[r], 0.0)
    up = 0.0
    for j in range(n):
        up += c[j] * x[j]
    for i in range(rows):
        r = -b[i]
        for j in range(n):
            r += A[i, j] * x[j]
        if abs(r) > CERTIFICATE_TOLERANCE:
            return LP_UNDECIDED, x, -np.inf, np.inf
    low = 0.0
    for i in range(rows):
        low += y[i] * b[i]
    for j in range(n):
        d = c[j]
        for i in range(rows):
            d -= y[i] * A[i, j]
        if d < -CERTIFICATE_TOLERANCE:
            return LP_UNDECIDED, x, low, up
    if up - low > tolerance:
        return LP_UNDECIDED, x, low, up
    return LP_OPTIMAL, x, low, up


KERNELS = ("pivot", "ratio_row", "maximise", "drive_out", "farkas", "certify", "feasible", "minimise")


@functools.lru_cache(maxsize=1)
def compiled() -> types.SimpleNamespace:
    """The compiled kernels of this module (the first call compiles or loads them)."""
    return jit(globals(), KERNELS)
