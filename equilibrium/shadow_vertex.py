"""The exact support section by the shadow-vertex (parametric simplex) method: the kernel of ``sv``.

Beyond the paper. With ``f = V_f beta + l`` and ``beta >= 0``, the force balance and
the vertical torque of eq. (3)-(5) are four linear equalities ``E beta = e`` and the
horizontal torques give the CoM linearly, ``c_xy = M beta + o``, so the support section
is the 2-D projection ``Y = {M beta + o : beta >= 0, E beta = e}``. Its support
function in the direction ``a(t) = (cos t, sin t)`` is an LP with four equality rows.
As ``t`` turns once around the circle the optimal basis changes by single pivots (Gass
and Saaty's parametric objective simplex) and each basis gives one vertex of ``Y``:
the exact polygon in (number of vertices) pivots, without double description, without
iterative refinement and without a generic LP solver.

Everything is in the scaled units of :class:`EquilibriumProblem` (forces as fractions
of the weight, lengths in metres relative to the contacts' centroid). So that every LP
is bounded, the section is intersected with the square of half width
``REGION_HALF_WIDTH`` (four more rows with slack variables): an unbounded section is
returned clipped, like the other region methods, and reported by ``unbounded`` and its
boundary ``rays``.

Tableau layout (rows x columns): the constraint rows ``[E 0 I_a | e; +-M_x, +-M_y, I_s
| W -+ o]``, then the phase-1 cost row and the two reduced-cost rows ``g_x, g_y`` of the
2-D objective. Row operations update the three cost rows with the constraints, so after
any pivot ``-rhs(g_x, g_y)`` is the current vertex and ``a . g_j`` the reduced cost of
column ``j`` for the direction ``a``.

Tolerances (scaled units): pivots need ``|T_rj| > PIVOT_TOLERANCE``; a reduced cost
``a . g_j <= COST_TOLERANCE`` counts as optimal; phase 1 declares the section empty
when the artificial sum exceeds ``FEASIBILITY_TOLERANCE``. Degenerate pivots (ties,
coincident points, zero-length edges) are allowed: vertices closer than
``VERTEX_TOLERANCE`` are merged (the trace splits some corners into vertices a few
1e-10 m apart), and ties go to the lowest column index (Bland). The CoM test uses only
edges longer than ``EDGE_TOLERANCE`` (their normals are reliable).

Certification (:func:`section`). On structured geometry (identical normals at different
heights, tangents along the axes, round-off of 1e-9) the trace's vertices are highly
degenerate and its tableau accumulates round-off; the traced polygon is therefore only a
proposal. The answer is the hull of points whose basic solutions satisfy the original
rows, each edge of which is proven by a weak-duality bound of the support LP in its
normal (points beyond an edge are added until every edge holds), or HiGHS / ``pp`` where
the compiled certificates do not close. Every claim is checked on the data, never on
the tableau.

This module holds the compiled kernel and the certified section (:func:`section`), the
support LP kept warm (:class:`SupportLP`, used by ``ip`` and ``ipr``) and
:func:`support_point`; the test class is :class:`equilibrium.sv.SVTest`.
"""

from __future__ import annotations

import functools

import numpy as np

from . import _simplex, polygon
from ._jit import jit
from ._lp import INFEASIBLE, OPTIMAL, solve_lp
from ._simplex import CERTIFICATE_TOLERANCE, FARKAS_MARGIN, drive_out, feasible, maximise, pivot, ratio_row
from .errors import SolverError
from .face_form import FaceForm
from .polygon import hull
from .problem import FEASIBILITY_TOLERANCE, EquilibriumProblem
from .region import REGION_HALF_WIDTH

#: Vertices optimal for a shorter arc of directions (rad) lie inside an edge: dropped.
ANGLE_TOLERANCE = 1e-12
#: Consecutive vertices closer than this (m, per coordinate) are one vertex.
VERTEX_TOLERANCE = 1e-9
#: A support value is certified when its lower and upper bounds are this close (m).
SUPPORT_TOLERANCE = 1e-9
#: HiGHS's support points are feasible to its own tolerance (1e-7): edges of the slow
#: path are accepted to this (m).
HIGHS_TOLERANCE = 1e-7
#: Reduced-cost vectors shorter than this never enter the basis (they move no vertex).
GRADIENT_TOLERANCE = 1e-12

_TWO_PI = 2.0 * np.pi
#: Trace outcomes.
TRACE_OK, TRACE_EMPTY, TRACE_FAILED = 0, 1, 2


def _tableau(V, u, W):
    """The initial tableau of the support LPs (layout in the module docstring).

    Returns ``(T, basis, offset, A, b)``; the columns are ``beta`` (n), the four box
    slacks, then the four artificials of the equality rows (their right-hand sides made
    non-negative by a sign per row), and the right-hand side; ``A``, ``b`` are the
    original rows (:func:`_rows`), kept for the certificates. Without the square
    (``W = inf``) there are only the four equality rows and the slack columns stay
    zero (they never enter): the layout, hence every helper, is the same.
    """
    n = V.shape[1]
    A, b = _rows(V, u, W)
    R = A.shape[0]  # constraint rows: 4 equalities, then 4 box rows unless W = inf
    N = n + 8  # columns: beta, box slacks, artificials (rhs at index N)
    T = np.zeros((R + 3, N + 1))
    basis = np.empty(R, np.int64)
    offset = np.array([-u[4], u[3]])
    for i in range(R):
        for c in range(n):
            T[i, c] = A[i, c]
        T[i, N] = b[i]
    for i in range(4):
        for c in range(n):
            T[R, c] += T[i, c]  # phase-1 reduced costs of max -sum(artificials)
        T[R, N] += T[i, N]
        T[i, n + 4 + i] = 1.0
        basis[i] = n + 4 + i
        if R == 8:
            T[4 + i, n + i] = 1.0
            basis[4 + i] = n + i
    for c in range(n):
        T[R + 1, c] = -V[4, c]  # reduced costs g_x, g_y of the 2-D objective
        T[R + 2, c] = V[3, c]
    return T, basis, offset, A, b


def _trace(V, u, W, max_pivots):
    """Phase 1, phase 2 at ``a = (1, 0)``, then the rotation of ``a`` once around.

    Written with the numpy subset numba compiles: ``_trace`` itself is the pure-numpy
    reference, :func:`compiled_trace` its compiled twin (same source, same pivots).

    Args: the scaled wrench matrix ``V`` (6, n) and apex-shift wrench ``u`` (6,) of
    ``V beta = (0, 0, 1, c_y, -c_x, 0) - u``, so that ``E = V[[0, 1, 2, 5]]``,
    ``e = (0, 0, 1, 0) - u[[0, 1, 2, 5]]``, ``M = (-V[4], V[3])`` and
    ``offset = (-u[4], u[3])``; ``W`` the half width of the bounding square;
    ``max_pivots`` the cycling guard.

    Returns ``(status, vertices (v, 2), angles (v,), points (v, 2), good (v,), pivots)``:
    the vertex after each pivot of the rotation (read off the tableau), the direction
    angle at which it became optimal, and the same vertex recomputed from its basic
    solution on the original data with ``good`` telling whether that solution satisfies
    the constraints (:func:`_basic_point`).
    """
    n = V.shape[1]
    R, N, cols = 8, n + 8, n + 4
    T, basis, offset, A, b = _tableau(V, u, W)
    verts = np.empty((max_pivots + 1, 2))
    angles = np.empty(max_pivots + 1)
    points = np.empty((max_pivots + 1, 2))
    good = np.zeros(max_pivots + 1, np.bool_)
    beta = np.empty(n)
    pivots = maximise(T, basis, R, R, cols, max_pivots)  # phase 1: max -sum(artificials)
    if pivots < 0:
        return TRACE_FAILED, verts[:0], angles[:0], points[:0], good[:0], 0
    if T[R, N] > FEASIBILITY_TOLERANCE:
        return TRACE_EMPTY, verts[:0], angles[:0], points[:0], good[:0], pivots
    pivots += drive_out(T, basis, 4, cols)
    more = maximise(T, basis, R, R + 1, cols, max_pivots)  # phase 2 for a = (1, 0)
    if more < 0:
        return TRACE_FAILED, verts[:0], angles[:0], points[:0], good[:0], pivots
    pivots += more
    is_basic = np.zeros(N, np.bool_)
    for i in range(R):
        is_basic[basis[i]] = True
    verts[0, 0] = offset[0] - T[R + 1, N]
    verts[0, 1] = offset[1] - T[R + 2, N]
    good[0] = _basic_point(V, offset, A, b, T, basis, beta, points[0])
    angles[0] = 0.0
    nv = 1
    t = 0.0
    while True:
        # the column whose reduced cost a . g_j turns positive first as a turns ccw
        # from a(t): at the direction b_j = (g_y, -g_x); compared by a pseudo-angle
        # of b_j in the frame of a(t), in [-1, 3) (a quarter turn per unit)
        ca, sa = np.cos(t), np.sin(t)
        j = -1
        best = np.inf
        for c in range(cols):
            if is_basic[c]:
                continue
            bx, by = T[R + 2, c], -T[R + 1, c]
            x = bx * ca + by * sa
            y = by * ca - bx * sa
            size = abs(x) + abs(y)
            if size <= GRADIENT_TOLERANCE:
                continue
            if y >= 0.0:
                p = y / size if x >= 0.0 else 1.0 - x / size
            else:
                p = 2.0 - y / size if x < 0.0 else x / size - 1.0  # [3, 4) -> [-1, 0)
            if p < best:
                j, best = c, p
        if j < 0:
            break
        bx, by = T[R + 2, j], -T[R + 1, j]
        step = np.arctan2(by * ca - bx * sa, bx * ca + by * sa)
        if step < -0.5 * np.pi:
            step += _TWO_PI
        step = max(step, 0.0)
        if t + step >= _TWO_PI:
            break
        t += step
        r = ratio_row(T, basis, R, j)
        if r < 0:  # every LP is bounded by the box rows: only numerical trouble gets here
            return TRACE_FAILED, verts[:nv], angles[:nv], points[:nv], good[:nv], pivots
        is_basic[basis[r]] = False
        is_basic[j] = True
        pivot(T, basis, r, j)
        pivots += 1
        if pivots >= max_pivots:
            return TRACE_FAILED, verts[:nv], angles[:nv], points[:nv], good[:nv], pivots
        verts[nv, 0] = offset[0] - T[R + 1, N]
        verts[nv, 1] = offset[1] - T[R + 2, N]
        good[nv] = _basic_point(V, offset, A, b, T, basis, beta, points[nv])
        angles[nv] = t
        nv += 1
    return TRACE_OK, verts[:nv], angles[:nv], points[:nv], good[:nv], pivots


def _rows(V, u, W):
    """The constraint rows on ``beta`` of the support LPs, as the tableau holds them.

    ``A beta = b`` for rows 0-3 (force balance and vertical torque, each signed so that
    ``b >= 0``), ``A beta <= b`` for rows 4-7 (the bounding square; none when ``W`` is
    infinite: the support LP is then the dual of the paper's LP (12)).
    """
    n = V.shape[1]
    R = 4 if W == np.inf else 8
    A = np.empty((R, n))
    b = np.empty(R)
    for i in range(4):
        row = i if i < 3 else 5
        rhs = (1.0 if i == 2 else 0.0) - u[row]
        s = -1.0 if rhs < 0 else 1.0
        for c in range(n):
            A[i, c] = s * V[row, c]
        b[i] = s * rhs
    if R == 4:
        return A, b
    for c in range(n):
        A[4, c], A[5, c], A[6, c], A[7, c] = -V[4, c], V[4, c], V[3, c], -V[3, c]
    b[4], b[5], b[6], b[7] = W + u[4], W - u[4], W - u[3], W + u[3]
    return A, b


def _basic_point(V, offset, A, b, T, basis, beta, out, solve=False):
    """The basic solution of tableau ``T`` checked on the original rows ``A``, ``b``.

    Writes its CoM ``M beta + offset`` into ``out`` (always) and returns True when every
    row holds to ``CERTIFICATE_TOLERANCE`` (then ``out`` is a point of the section). Where
    the tableau's right-hand side fails (its round-off), the basic values are
    recomputed from the original data by solving ``B x_B = b`` and checked again
    (``solve``: always).
    """
    n = beta.shape[0]
    rhs = T.shape[1] - 1
    beta[:] = 0.0
    for i in range(basis.shape[0]):
        if basis[i] < n:
            beta[basis[i]] = max(T[i, rhs], 0.0)
    _com(V, offset, beta, out)
    if solve or not _holds(A, b, beta):
        try:
            x = np.linalg.solve(_basis_matrix(A, basis), b)
        except Exception:  # a singular basis: no certificate
            return False
        beta[:] = 0.0
        for r in range(A.shape[0]):
            if x[r] < -CERTIFICATE_TOLERANCE:
                return False
            if basis[r] < n:
                beta[basis[r]] = max(x[r], 0.0)
        if not _holds(A, b, beta):
            return False
        _com(V, offset, beta, out)
    return True


def _com(V, offset, beta, out):
    """Write the CoM ``M beta + offset`` of generator weights ``beta`` into ``out``."""
    out[0], out[1] = offset[0], offset[1]
    for c in range(beta.shape[0]):
        out[0] -= V[4, c] * beta[c]
        out[1] += V[3, c] * beta[c]


def _basis_matrix(A, basis):
    """(R, R) basic columns of ``[A | I_square | I_equalities]`` (the tableau's columns)."""
    R, n = A.shape
    B = np.zeros((R, R))
    for r in range(R):
        j = basis[r]
        if j < n:
            for i in range(R):
                B[i, r] = A[i, j]
        elif j < n + 4:
            B[4 + j - n, r] = 1.0
        else:
            B[j - n - 4, r] = 1.0
    return B


def _holds(A, b, beta):
    """``A beta = b`` (rows 0-3) and ``A beta <= b`` (rows 4-7) to ``CERTIFICATE_TOLERANCE``."""
    n = beta.shape[0]
    for i in range(A.shape[0]):
        r = -b[i]
        for c in range(n):
            r += A[i, c] * beta[c]
        if (abs(r) if i < 4 else r) > CERTIFICATE_TOLERANCE:
            return False
    return True


def _dual_bound(V, offset, A, b, T, basis, cost_row, a0, a1, solve=False):
    """Weak-duality bound on ``max a . c`` at the optimal basis, or ``+inf``.

    The duals ``pi`` are read off the cost row (minus the reduced costs of each row's
    initial basic column: artificials for rows 0-3, slacks for rows 4-7); where they
    fail the check below (the tableau's round-off), they are recomputed from the
    original data by solving ``B^T pi = c_B`` for the basis ``B``. The bound
    ``pi . b + a . offset`` holds when every reduced cost ``a . M_j - pi . A_j`` on the
    original data is at most ``CERTIFICATE_TOLERANCE`` and the square's duals are
    non-negative. ``solve``: always from the basis (then primal and dual values of the
    same basis agree to round-off).
    """
    R, n = A.shape
    y = np.empty(R)
    if not solve:
        for i in range(R):
            y[i] = -T[cost_row, n + 4 + i if i < 4 else n + i - 4]
        bound = _checked_bound(V, offset, A, b, y, a0, a1)
        if bound < np.inf:
            return bound
    cB = np.zeros(R)  # objective of the basic columns (slacks and artificials: 0)
    for r in range(R):
        if basis[r] < n:
            cB[r] = -a0 * V[4, basis[r]] + a1 * V[3, basis[r]]
    try:
        y = np.linalg.solve(np.ascontiguousarray(_basis_matrix(A, basis).T), cB)
    except Exception:  # a singular basis: no certificate
        return np.inf
    return _checked_bound(V, offset, A, b, y, a0, a1)


def _checked_bound(V, offset, A, b, y, a0, a1):
    """``y . b + a . offset`` when ``y`` is dual feasible on the data (tolerance), else inf."""
    R, n = A.shape
    for i in range(4, R):
        if y[i] < -CERTIFICATE_TOLERANCE:
            return np.inf
    for c in range(n):
        d = -a0 * V[4, c] + a1 * V[3, c]
        for i in range(R):
            d -= y[i] * A[i, c]
        if d > CERTIFICATE_TOLERANCE:
            return np.inf
    bound = a0 * offset[0] + a1 * offset[1]
    for i in range(R):
        bound += y[i] * b[i]
    return bound


def _phase1(V, u, W, max_pivots):
    """Phase 1 of the support LPs, with its verdict certified on the data.

    Returns ``(status, T, basis, A, b, offset)``: status 0 (a feasible basis, artificials
    driven out), 1 (empty, with a Farkas certificate ``y . A_j <= 0``, square duals
    ``<= 0``, ``y . b > 0`` checked on the original rows) or 2 (phase 1 failed, or
    emptiness could not be certified).
    """
    n = V.shape[1]
    N, cols = n + 8, n + 4
    T, basis, offset, A, b = _tableau(V, u, W)
    R = A.shape[0]
    if maximise(T, basis, R, R, cols, max_pivots) < 0:
        return 2, T, basis, A, b, offset
    if T[R, N] <= FEASIBILITY_TOLERANCE:
        drive_out(T, basis, 4, cols)
        return 0, T, basis, A, b, offset
    y = np.empty(R)
    size = 0.0
    for i in range(R):  # y = 1 - pi on the equalities, -pi on the square (pi: phase-1 duals)
        y[i] = (1.0 if i < 4 else 0.0) + T[R, n + 4 + i if i < 4 else n + i - 4]
        size = max(size, abs(y[i]))
    gap = 0.0
    for i in range(R):
        y[i] /= size
        gap += y[i] * b[i]
    if gap <= FARKAS_MARGIN:
        return 2, T, basis, A, b, offset
    for i in range(4, R):
        if y[i] > CERTIFICATE_TOLERANCE:
            return 2, T, basis, A, b, offset
    for c in range(n):
        d = 0.0
        for i in range(R):
            d += y[i] * A[i, c]
        if d > CERTIFICATE_TOLERANCE:
            return 2, T, basis, A, b, offset
    return 1, T, basis, A, b, offset


def _probe(hull):
    """Unit directions whose support values certify ``hull``, and the hull's values there.

    Edges' outward normals (3 vertices or more); both normals and both ends of a
    segment; four axes at a point; eight directions (values ``-inf``) when empty.
    """
    v = hull.shape[0]
    if v >= 3:
        dirs = np.empty((v, 2))
        values = np.empty(v)
        for i in range(v):
            j = (i + 1) % v
            ex, ey = hull[j, 0] - hull[i, 0], hull[j, 1] - hull[i, 1]
            size = np.sqrt(ex * ex + ey * ey)
            dirs[i, 0], dirs[i, 1] = ey / size, -ex / size
            values[i] = max(
                dirs[i, 0] * hull[i, 0] + dirs[i, 1] * hull[i, 1], dirs[i, 0] * hull[j, 0] + dirs[i, 1] * hull[j, 1]
            )
        return dirs, values
    if v == 2:
        ex, ey = hull[1, 0] - hull[0, 0], hull[1, 1] - hull[0, 1]
        size = np.sqrt(ex * ex + ey * ey)
        ex, ey = ex / size, ey / size
        dirs = np.array([[-ey, ex], [ey, -ex], [ex, ey], [-ex, -ey]])
    else:
        dirs = np.array(
            [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [0.6, 0.8], [-0.8, 0.6], [-0.6, -0.8], [0.8, -0.6]]
        )
    values = np.full(dirs.shape[0], -np.inf)
    for i in range(dirs.shape[0]):
        for q in range(v):
            values[i] = max(values[i], dirs[i, 0] * hull[q, 0] + dirs[i, 1] * hull[q, 1])
    return dirs, values


def _supports(V, u, W, dirs, max_pivots):
    """Certified support values of the section (inside the bounding square) in ``dirs``.

    Phase 1 once (:func:`_phase1`), then for each unit direction ``a`` (rows of
    ``dirs``) phase 2 of ``max a . c`` (:func:`_support`), warm-started from the previous
    direction's optimal basis.

    Returns ``(status, low, up, points, certified)``: the status of :func:`_phase1`
    (2 also when a phase 2 failed); per direction the bounds, the point and whether
    ``up - low <= SUPPORT_TOLERANCE``.
    """
    n = V.shape[1]
    k = dirs.shape[0]
    low = np.full(k, -np.inf)
    up = np.full(k, np.inf)
    points = np.zeros((k, 2))
    certified = np.zeros(k, np.bool_)
    status, T, basis, A, b, offset = _phase1(V, u, W, max_pivots)
    if status != 0:
        return status, low, up, points, certified
    beta = np.empty(n)
    T1, basis1 = T.copy(), basis.copy()  # the phase-1 basis, for cold restarts
    for q in range(k):
        st, low[q], up[q] = _support(
            V, u, offset, A, b, T, basis, T1, basis1, beta, points[q], dirs[q, 0], dirs[q, 1], max_pivots
        )
        if st != 0:
            return 2, low, up, points, certified
        certified[q] = up[q] - low[q] <= SUPPORT_TOLERANCE
    return 0, low, up, points, certified


def _support(V, u, offset, A, b, T, basis, T1, basis1, beta, point, a0, a1, max_pivots):
    """Phase 2 of ``max a . c`` from the tableau ``T`` (after :func:`_phase1`), certified.

    Warm start: ``T``, ``basis`` hold the previous direction's optimal basis (the
    directions of a refinement turn around the hull, so that is usually one or two
    pivots away) and are updated in place; row ``R``, the phase-1 cost row, is set to
    ``a . (g_x, g_y)``, which the pivots keep reduced. Both certificates are checked on
    the original data, never on the tableau (whose entries carry the round-off of the
    pivots): the basic solution must satisfy the rows (:func:`_basic_point`: a point
    ``p`` of the section, ``a . p`` a lower bound) and the duals must be feasible
    (:func:`_dual_bound`: an upper bound). When the warm chain's round-off leaves them
    apart, phase 2 is solved again from the phase-1 tableau ``T1``, ``basis1``.

    Returns ``(status, low, up)`` and writes the point into ``point``: status 0, or -1
    when the LP is unbounded (only without the square: the section is unbounded in
    direction ``a``), or 2 when the pivot limit was reached.
    """
    R = A.shape[0]
    cols = V.shape[1] + 4
    T[R, :] = a0 * T[R + 1, :] + a1 * T[R + 2, :]
    status = maximise(T, basis, R, R, cols, max_pivots)
    if status < 0:
        return status if status == -1 else 2, -np.inf, np.inf
    low, up = _bounds(V, u, offset, A, b, T, basis, beta, point, a0, a1, max_pivots)
    if not up - low <= SUPPORT_TOLERANCE:  # the warm chain's round-off: solve cold
        Tc, basis_c = T1.copy(), basis1.copy()
        Tc[R, :] = a0 * Tc[R + 1, :] + a1 * Tc[R + 2, :]
        if maximise(Tc, basis_c, R, R, cols, max_pivots) >= 0:
            keep = point.copy()
            lc, uc = _bounds(V, u, offset, A, b, Tc, basis_c, beta, point, a0, a1, max_pivots)
            if lc < low:  # the warm point was the better one
                point[:] = keep
            low, up = max(low, lc), min(up, uc)
    return 0, low, up


def _bounds(V, u, offset, A, b, T, basis, beta, point, a0, a1, max_pivots):
    """Lower and upper bounds of ``max a . c`` at an optimal tableau, and the point.

    The lower bound is ``a . point`` for a certified point of the section: the basic
    solution read off the tableau, else solved from the basis, else the tableau's point
    accepted by the certified feasibility LP (8) of ``_simplex`` (``-inf`` when none).
    The upper bound is the dual one (:func:`_dual_bound`), from the basis where the
    tableau's is looser than ``SUPPORT_TOLERANCE``.
    """
    low = -np.inf
    if _basic_point(V, offset, A, b, T, basis, beta, point):
        low = a0 * point[0] + a1 * point[1]
    up = _dual_bound(V, offset, A, b, T, basis, A.shape[0], a0, a1)
    if up - low <= SUPPORT_TOLERANCE:
        return low, up
    up = min(up, _dual_bound(V, offset, A, b, T, basis, A.shape[0], a0, a1, True))
    if low == -np.inf:
        tableau_point = point.copy()
        if _basic_point(V, offset, A, b, T, basis, beta, point, True):
            low = a0 * point[0] + a1 * point[1]
        else:
            point[:] = tableau_point
            verdict, _ = feasible(V, point.reshape(1, 2), np.zeros(3), u, FEASIBILITY_TOLERANCE, max_pivots)
            if verdict[0] == 1:
                low = a0 * point[0] + a1 * point[1]
    return low, up


def _certify(V, u, W, seeds, max_pivots, max_rounds):
    """Bretl and Lall's refinement from ``seeds`` (points of the section), certified.

    Each round: the hull of the points and, in each of its edges' outward normals, the
    support LP's bounds (:func:`_supports`). An edge holds when the dual bound is within
    ``SUPPORT_TOLERANCE`` of it; otherwise the primal point must lie beyond it by half
    that, and joins the points. Returns ``(status, hull)``:
    0 when every edge bounds the section, 1 when the section is empty (certified),
    2 when a support value could not be certified or the rounds ran out (the caller
    then decides with another solver).
    """
    pts = seeds.copy()
    for _ in range(max_rounds):
        poly = hull(pts, 0.0)
        dirs, values = _probe(poly)
        status, low, up, points, certified = _supports(V, u, W, dirs, max_pivots)
        if status != 0:
            return status, poly[:0]
        more = 0
        for q in range(dirs.shape[0]):
            if up[q] <= values[q] + SUPPORT_TOLERANCE:
                continue  # the dual bound proves the edge: no point of the section beyond it
            if not low[q] > values[q] + 0.5 * SUPPORT_TOLERANCE:
                return 2, poly  # neither a proof nor a point clearly beyond
            more += 1
        if more == 0:
            return 0, poly
        grown = np.empty((pts.shape[0] + more, 2))
        grown[: pts.shape[0]] = pts
        i = pts.shape[0]
        for q in range(dirs.shape[0]):
            if up[q] > values[q] + SUPPORT_TOLERANCE:
                grown[i] = points[q]
                i += 1
        pts = grown
    return 2, hull(pts, 0.0)


@functools.lru_cache(maxsize=1)
def _compiled():
    """:func:`_trace` and :func:`_supports` compiled by numba (cached on disk)."""
    names = (
        "_tableau",
        "_rows",
        "_holds",
        "_com",
        "_basis_matrix",
        "_basic_point",
        "_checked_bound",
        "_dual_bound",
        "_phase1",
        "_probe",
        "_bounds",
        "_support",
        "_supports",
        "_certify",
        "_trace",
    )
    return jit(globals(), names, {**vars(_simplex.compiled()), **vars(polygon.compiled())})


def compiled_trace():
    """:func:`_trace` compiled by numba (cached on disk; the first call compiles it)."""
    return _compiled()._trace


def trace(problem: EquilibriumProblem, compiled: bool = True) -> tuple[bool, np.ndarray, int]:
    """The exact section of ``problem`` (relative to its contacts' centroid).

    Returns ``(empty, vertices, pivots)``: vertices (v, 2) counter-clockwise, each
    optimal for an arc of directions longer than ``ANGLE_TOLERANCE`` (points inside an
    edge dropped), consecutive ones closer than ``VERTEX_TOLERANCE`` merged.
    ``compiled=False`` runs the pure-numpy reference.
    """
    run = compiled_trace() if compiled else _trace
    max_pivots = 20 * (problem.V_w.shape[1] + 16)
    status, verts, angles, _, _, pivots = run(problem.V_w, problem.shift_wrench, float(REGION_HALF_WIDTH), max_pivots)
    if status == TRACE_FAILED:
        raise SolverError(f"sv: the shadow-vertex trace failed after {pivots} pivots (degenerate section?)")
    if status == TRACE_EMPTY:
        return True, np.zeros((0, 2)), pivots
    # a vertex optimal for a zero-length arc of directions lies inside an edge
    width = np.diff(angles, append=_TWO_PI + angles[0])
    wide = width > ANGLE_TOLERANCE
    verts = verts[wide] if wide.any() else verts[:1]
    return False, merge_close(verts, VERTEX_TOLERANCE), pivots


#: Certification rounds of :func:`section` (each adds the support points beyond an edge).
MAX_ROUNDS = 64


def section(problem: EquilibriumProblem) -> tuple[np.ndarray, int]:
    """The certified section of ``problem`` (relative to its centroid) and the trace's pivots.

    The shadow-vertex trace proposes the vertices; then every claim is checked on the
    original data, so that round-off in the trace's pivots (normals tilted by 1e-9,
    tangents turned by 1e-10 to 1e-6 rad from the axes: degenerate vertices whose
    tableau entries are round-off) can never change the answer:

    - a proposed vertex counts only when its basic solution satisfies the constraints
      (:func:`_basic_point`), and then as the point that solution gives;
    - each edge of their hull must bound the section: its outward normal gets a
      certified support value (:func:`_supports`: a primal point and a dual bound,
      both checked on the data), and support points beyond an edge join the hull,
      which is checked again (:func:`_certify`, Bretl and Lall's refinement seeded
      with the trace);
    - emptiness needs a Farkas certificate.

    Where the compiled certificates do not close (rare), the same refinement runs with
    HiGHS as the support oracle; where HiGHS fails too (one structured case: the
    vertical exactly on a pyramid generator, with round-off), ``pp``'s certified face
    form gives the section. Returns the (v, 2)
    counter-clockwise hull (1 vertex: a point, 2: a segment, 0: empty) and the pivots.
    """
    kernels = _compiled()
    V, u, W = problem.V_w, problem.shift_wrench, float(REGION_HALF_WIDTH)
    max_pivots = 20 * (V.shape[1] + 16)
    status, _, _, points, good, pivots = kernels._trace(V, u, W, max_pivots)
    seeds = np.ascontiguousarray(points[good]) if status != TRACE_FAILED else np.zeros((0, 2))
    status, hull = kernels._certify(V, u, W, seeds, max_pivots, MAX_ROUNDS)
    if status == 1:
        return np.zeros((0, 2)), pivots
    if status == 2:
        try:
            hull = _highs_section(problem, hull)
        except SolverError:  # HiGHS cannot settle it either (forces all on cone edges):
            hull = FaceForm(problem).polygon  # the face form, every vertex certified by NNLS
    # vertices within VERTEX_TOLERANCE of each other or of their neighbours' line merged
    return polygon.compiled().hull(hull, VERTEX_TOLERANCE), pivots


class SupportLP:
    """The support LP of one section: phase 1 once, then one warm phase 2 per direction.

    ``boxed`` (default): ``max a . c`` over the section within the square of half width
    ``REGION_HALF_WIDTH`` (LP (10) of ``ip``, bounded). ``boxed=False``: over the whole
    section, four equality rows: the dual of the paper's LP (12) (its four free
    variables are this LP's four rows), unbounded when the section is.

    ``status`` after phase 1: 0 feasible, 1 empty (Farkas-certified), 2 phase 1 failed.
    The tableau is kept between calls (each direction starts from the previous one's
    optimal basis), as an incremental method that keeps its LP warm would.
    """

    def __init__(self, problem: EquilibriumProblem, boxed: bool = True) -> None:
        V, u = problem.V_w, problem.shift_wrench
        self.boxed = bool(boxed)
        self._max_pivots = 20 * (V.shape[1] + 16)
        W = float(REGION_HALF_WIDTH) if self.boxed else np.inf
        self.status, T, basis, A, b, offset = _compiled()._phase1(V, u, W, self._max_pivots)
        self._args = (V, u, offset, A, b, T, basis, T.copy(), basis.copy(), np.empty(V.shape[1]))

    def solve(self, a: np.ndarray) -> tuple[int, float, float, np.ndarray]:
        """``(status, low, up, point)`` for the unit direction ``a`` (2,), after phase 1.

        ``low = a . point`` for a point of the section checked on the data, ``up`` a
        dual bound checked on the data (scaled units: metres relative to the centroid);
        they are certified when ``up - low <= SUPPORT_TOLERANCE``. Status 0, -1 when the
        section is unbounded in direction ``a`` (``boxed=False`` only), 2 when phase 2
        reached its pivot limit; a phase-1 status other than 0 is returned as it is.
        """
        point = np.zeros(2)
        if self.status != 0:
            return self.status, -np.inf, np.inf, point
        status, low, up = _compiled()._support(*self._args, point, float(a[0]), float(a[1]), self._max_pivots)
        return status, low, up, point


def support_point(problem: EquilibriumProblem, a: np.ndarray, lp: SupportLP | None = None) -> np.ndarray | None:
    """A maximiser of ``a . c`` over the section in the bounding square (LP (10)), or None.

    Relative to the contacts' centroid (m). Solved by the compiled simplex of this
    module (``lp``, a boxed :class:`SupportLP` of ``problem`` kept warm by the caller,
    else a fresh one) with its primal and dual certificates checked on the data; HiGHS
    where they do not close. None: the section is empty.
    """
    lp = SupportLP(problem) if lp is None else lp
    a = np.asarray(a, dtype=float).reshape(2)
    status, low, up, point = lp.solve(a)
    if status == 1:
        return None
    if status == 0 and up - low <= SUPPORT_TOLERANCE:
        return point
    return _highs_support(problem, a)


def _highs_section(problem: EquilibriumProblem, seeds: np.ndarray) -> np.ndarray:
    """The refinement of :func:`_certify` where HiGHS settles the directions the compiled
    certificates do not (the slow path: HiGHS only for those, about 1 ms each)."""
    kernels = _compiled()
    V, u, W = problem.V_w, problem.shift_wrench, float(REGION_HALF_WIDTH)
    max_pivots = 20 * (V.shape[1] + 16)
    pts = seeds
    for _ in range(MAX_ROUNDS):
        hull = polygon.compiled().hull(np.ascontiguousarray(pts, dtype=float).reshape(-1, 2), 0.0)
        dirs, values = kernels._probe(hull)
        status, low, up, points, _ = kernels._supports(V, u, W, dirs, max_pivots)
        if status == 1:
            return np.zeros((0, 2))
        if status == 2:
            low, up = np.full(len(dirs), -np.inf), np.full(len(dirs), np.inf)
        holds = up <= values + SUPPORT_TOLERANCE
        beyond = ~holds & (low > values + 0.5 * SUPPORT_TOLERANCE)
        for q in np.flatnonzero(~holds & ~beyond):  # undecided by the compiled certificates
            found = _highs_support(problem, dirs[q])
            if found is None:
                return np.zeros((0, 2))
            if dirs[q] @ found <= values[q] + HIGHS_TOLERANCE:
                holds[q] = True
            else:
                points[q], beyond[q] = found, True
        if not beyond.any():
            return hull
        pts = np.vstack([pts.reshape(-1, 2), points[beyond]])
    raise SolverError(f"sv: the section was not certified after {MAX_ROUNDS} rounds")


def _highs_support(problem: EquilibriumProblem, a: np.ndarray) -> np.ndarray | None:
    """HiGHS's optimal point of ``max a . c`` over the section in the square, or None if empty."""
    V = problem.V_w
    n = V.shape[1]
    A = np.zeros((6, n + 2))  # unknowns beta, c_x, c_y: V beta - (0, 0, 0, c_y, -c_x, 0) = w(0)
    A[:, :n] = V
    A[4, n] = 1.0
    A[3, n + 1] = -1.0
    bounds = [(0, None)] * n + [(-REGION_HALF_WIDTH, REGION_HALF_WIDTH)] * 2
    status, x, _ = solve_lp(np.r_[np.zeros(n), -a], A_eq=A, b_eq=problem.wrench(np.zeros((1, 2)))[0], bounds=bounds)
    if status == OPTIMAL:
        return x[n:]
    if status == INFEASIBLE:
        return None
    raise SolverError(f"sv: the support LP is {status} inside the bounding square")


def merge_close(verts: np.ndarray, tol: float) -> np.ndarray:
    """Drop each vertex whose (cyclic) successor is within ``tol`` per coordinate."""
    step = np.abs(np.roll(verts, -1, axis=0) - verts)
    keep = (step > tol).any(axis=1)
    return verts[keep] if keep.any() else verts[:1]
