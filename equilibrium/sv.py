"""``sv``: the exact support section by the shadow-vertex (parametric simplex) method.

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
``MERGE_TOLERANCE`` are merged, and ties go to the lowest column index (Bland).
"""

from __future__ import annotations

import functools

import numpy as np

from . import _simplex
from ._simplex import drive_out, maximise, pivot, ratio_row
from ._validate import float_array
from .base import REGION_HALF_WIDTH, REGION_TOLERANCE, BaseTest, outside_region_box
from .errors import SolverError
from .lp import lp_robustness
from .polygon import MERGE_TOLERANCE, signed_distance
from .problem import FEASIBILITY_TOLERANCE, EquilibriumProblem

#: Vertices optimal for a shorter arc of directions (rad) lie inside an edge: dropped.
ANGLE_TOLERANCE = 1e-12
#: Reduced-cost vectors shorter than this never enter the basis (they move no vertex).
GRADIENT_TOLERANCE = 1e-12

_TWO_PI = 2.0 * np.pi
#: Trace outcomes.
TRACE_OK, TRACE_EMPTY, TRACE_FAILED = 0, 1, 2


def _trace(E, e, M, offset, W, max_pivots):
    """Phase 1, phase 2 at ``a = (1, 0)``, then the rotation of ``a`` once around.

    Written with the numpy subset numba compiles: ``_trace`` itself is the pure-numpy
    reference, :func:`compiled_trace` its compiled twin (same source, same pivots).

    Args: ``E`` (4, n), ``e`` (4,), ``M`` (2, n), ``offset`` (2,) of
    ``Y = {M beta + offset : beta >= 0, E beta = e}``; ``W`` the half width of the
    bounding square; ``max_pivots`` the cycling guard.

    Returns ``(status, vertices (v, 2), angles (v,), pivots)``: the vertex after each
    pivot of the rotation and the direction angle at which it became optimal.
    """
    n = E.shape[1]
    R = 8  # constraint rows: 4 equalities, 4 box rows
    N = n + 8  # columns: beta, box slacks, artificials (rhs at index N)
    cols = n + 4  # columns allowed to enter (artificials never re-enter)
    T = np.zeros((R + 3, N + 1))
    basis = np.empty(R, np.int64)
    for i in range(4):
        s = -1.0 if e[i] < 0 else 1.0
        T[i, :n] = s * E[i]
        T[i, N] = s * e[i]
        T[i, n + 4 + i] = 1.0
        basis[i] = n + 4 + i
        T[4 + i, n + i] = 1.0
        basis[4 + i] = n + i
        T[R, :n] += T[i, :n]  # phase-1 reduced costs of max -sum(artificials)
        T[R, N] += T[i, N]
    T[4, :n] = M[0]
    T[5, :n] = -M[0]
    T[6, :n] = M[1]
    T[7, :n] = -M[1]
    T[4, N] = W - offset[0]
    T[5, N] = W + offset[0]
    T[6, N] = W - offset[1]
    T[7, N] = W + offset[1]
    T[R + 1, :n] = M[0]  # reduced costs g_x, g_y of the 2-D objective
    T[R + 2, :n] = M[1]
    verts = np.empty((max_pivots + 1, 2))
    angles = np.empty(max_pivots + 1)
    pivots = maximise(T, basis, R, R, cols, max_pivots)  # phase 1: max -sum(artificials)
    if pivots < 0:
        return TRACE_FAILED, verts[:0], angles[:0], 0
    if T[R, N] > FEASIBILITY_TOLERANCE:
        return TRACE_EMPTY, verts[:0], angles[:0], pivots
    pivots += drive_out(T, basis, 4, cols)
    more = maximise(T, basis, R, R + 1, cols, max_pivots)  # phase 2 for a = (1, 0)
    if more < 0:
        return TRACE_FAILED, verts[:0], angles[:0], pivots
    pivots += more
    is_basic = np.zeros(N, np.bool_)
    for i in range(R):
        is_basic[basis[i]] = True
    verts[0, 0] = offset[0] - T[R + 1, N]
    verts[0, 1] = offset[1] - T[R + 2, N]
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
            return TRACE_FAILED, verts[:nv], angles[:nv], pivots
        is_basic[basis[r]] = False
        is_basic[j] = True
        pivot(T, basis, r, j)
        pivots += 1
        if pivots >= max_pivots:
            return TRACE_FAILED, verts[:nv], angles[:nv], pivots
        verts[nv, 0] = offset[0] - T[R + 1, N]
        verts[nv, 1] = offset[1] - T[R + 2, N]
        angles[nv] = t
        nv += 1
    return TRACE_OK, verts[:nv], angles[:nv], pivots


@functools.lru_cache(maxsize=1)
def compiled_trace():
    """:func:`_trace` compiled by numba (cached on disk; the first call compiles it)."""
    return _simplex.jit(globals(), ("_trace",), vars(_simplex.compiled()))["_trace"]


def trace(problem: EquilibriumProblem, compiled: bool = True) -> tuple[bool, np.ndarray, int]:
    """The exact section of ``problem`` (relative to its contacts' centroid).

    Returns ``(empty, vertices, pivots)``: vertices (v, 2) counter-clockwise, each
    optimal for an arc of directions longer than ``ANGLE_TOLERANCE`` (points inside an
    edge dropped), consecutive ones closer than ``MERGE_TOLERANCE`` merged.
    ``compiled=False`` runs the pure-numpy reference.
    """
    V = problem.V_w
    u = (problem.e_max / problem.weight) * problem.unit_shift_wrench
    E = np.ascontiguousarray(V[[0, 1, 2, 5]])
    e = np.array([-u[0], -u[1], 1.0 - u[2], -u[5]])
    M = np.ascontiguousarray(np.vstack([-V[4], V[3]]))
    offset = np.array([-u[4], u[3]])
    run = compiled_trace() if compiled else _trace
    max_pivots = 20 * (V.shape[1] + 16)
    status, verts, angles, pivots = run(E, e, M, offset, float(REGION_HALF_WIDTH), max_pivots)
    if status == TRACE_FAILED:
        raise SolverError(f"sv: the shadow-vertex trace failed after {pivots} pivots (degenerate section?)")
    if status == TRACE_EMPTY:
        return True, np.zeros((0, 2)), pivots
    width = np.diff(np.r_[angles, _TWO_PI + angles[0]])
    verts = verts[width > ANGLE_TOLERANCE] if np.any(width > ANGLE_TOLERANCE) else verts[:1]
    keep = np.r_[True, np.any(np.abs(np.diff(verts, axis=0)) > MERGE_TOLERANCE, axis=1)]
    verts = verts[keep]
    if len(verts) > 1 and np.all(np.abs(verts[-1] - verts[0]) <= MERGE_TOLERANCE):
        verts = verts[:-1]
    return False, verts, pivots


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

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        _, self._poly, self.pivots = trace(problem)
        self.unbounded, self.rays = _rays(self._poly)
        if len(self._poly) >= 3:
            e = np.roll(self._poly, -1, axis=0) - self._poly
            normals = np.stack([e[:, 1], -e[:, 0]], axis=1)
            normals /= np.linalg.norm(normals, axis=1, keepdims=True)
            self._A, self._b = normals, np.sum(normals * self._poly, axis=1) + REGION_TOLERANCE
        else:
            self._A = None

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
        return lp_robustness(self.problem, float_array("com", com, 1, 3))


def _rays(poly: np.ndarray) -> tuple[bool, np.ndarray]:
    """Whether the clipped polygon touches the bounding square, and its boundary rays."""
    if len(poly) == 0:
        return False, np.zeros((0, 2))
    on_box = np.max(np.abs(poly), axis=1) >= REGION_HALF_WIDTH * (1 - 1e-9)
    if not np.any(on_box):
        return False, np.zeros((0, 2))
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
    return True, rays
