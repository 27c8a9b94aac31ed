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
``VERTEX_TOLERANCE`` are merged (the trace splits some corners into vertices a few
1e-10 m apart), and ties go to the lowest column index (Bland). The CoM test uses only
edges longer than ``EDGE_TOLERANCE`` (their normals are reliable).
"""

from __future__ import annotations

import functools

import numpy as np

from . import _simplex
from ._jit import jit
from ._simplex import drive_out, maximise, pivot, ratio_row
from ._validate import float_array
from .base import REGION_HALF_WIDTH, REGION_TOLERANCE, BaseTest, outside_region_box
from .errors import SolverError
from .lp import lp_robustness
from .polygon import EDGE_TOLERANCE, edge_halfplanes, signed_distance
from .problem import FEASIBILITY_TOLERANCE, EquilibriumProblem

#: Vertices optimal for a shorter arc of directions (rad) lie inside an edge: dropped.
ANGLE_TOLERANCE = 1e-12
#: Consecutive vertices closer than this (m, per coordinate) are one vertex.
VERTEX_TOLERANCE = 1e-9
#: Reduced-cost vectors shorter than this never enter the basis (they move no vertex).
GRADIENT_TOLERANCE = 1e-12

_TWO_PI = 2.0 * np.pi
#: Trace outcomes.
TRACE_OK, TRACE_EMPTY, TRACE_FAILED = 0, 1, 2
#: Vertices this far (m) from the centroid lie on the bounding square.
_ON_BOX = REGION_HALF_WIDTH * (1 - 1e-9)


def _trace(V, u, W, max_pivots):
    """Phase 1, phase 2 at ``a = (1, 0)``, then the rotation of ``a`` once around.

    Written with the numpy subset numba compiles: ``_trace`` itself is the pure-numpy
    reference, :func:`compiled_trace` its compiled twin (same source, same pivots).

    Args: the scaled wrench matrix ``V`` (6, n) and apex-shift wrench ``u`` (6,) of
    ``V beta = (0, 0, 1, c_y, -c_x, 0) - u``, so that ``E = V[[0, 1, 2, 5]]``,
    ``e = (0, 0, 1, 0) - u[[0, 1, 2, 5]]``, ``M = (-V[4], V[3])`` and
    ``offset = (-u[4], u[3])``; ``W`` the half width of the bounding square;
    ``max_pivots`` the cycling guard.

    Returns ``(status, vertices (v, 2), angles (v,), pivots)``: the vertex after each
    pivot of the rotation and the direction angle at which it became optimal.
    """
    n = V.shape[1]
    R = 8  # constraint rows: 4 equalities, 4 box rows
    N = n + 8  # columns: beta, box slacks, artificials (rhs at index N)
    cols = n + 4  # columns allowed to enter (artificials never re-enter)
    T = np.zeros((R + 3, N + 1))
    basis = np.empty(R, np.int64)
    offset = np.array([-u[4], u[3]])
    for i in range(4):
        row = i if i < 3 else 5
        rhs = (1.0 if i == 2 else 0.0) - u[row]
        s = -1.0 if rhs < 0 else 1.0
        for c in range(n):
            T[i, c] = s * V[row, c]
            T[R, c] += T[i, c]  # phase-1 reduced costs of max -sum(artificials)
        T[i, N] = s * rhs
        T[R, N] += s * rhs
        T[i, n + 4 + i] = 1.0
        basis[i] = n + 4 + i
        T[4 + i, n + i] = 1.0
        basis[4 + i] = n + i
    for c in range(n):
        T[4, c] = -V[4, c]
        T[5, c] = V[4, c]
        T[6, c] = V[3, c]
        T[7, c] = -V[3, c]
        T[R + 1, c] = -V[4, c]  # reduced costs g_x, g_y of the 2-D objective
        T[R + 2, c] = V[3, c]
    T[4, N] = W - offset[0]
    T[5, N] = W + offset[0]
    T[6, N] = W - offset[1]
    T[7, N] = W + offset[1]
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
    return jit(globals(), ("_trace",), vars(_simplex.compiled()))._trace


def trace(problem: EquilibriumProblem, compiled: bool = True) -> tuple[bool, np.ndarray, int]:
    """The exact section of ``problem`` (relative to its contacts' centroid).

    Returns ``(empty, vertices, pivots)``: vertices (v, 2) counter-clockwise, each
    optimal for an arc of directions longer than ``ANGLE_TOLERANCE`` (points inside an
    edge dropped), consecutive ones closer than ``VERTEX_TOLERANCE`` merged.
    ``compiled=False`` runs the pure-numpy reference.
    """
    run = compiled_trace() if compiled else _trace
    max_pivots = 20 * (problem.V_w.shape[1] + 16)
    status, verts, angles, pivots = run(problem.V_w, problem.shift_wrench, float(REGION_HALF_WIDTH), max_pivots)
    if status == TRACE_FAILED:
        raise SolverError(f"sv: the shadow-vertex trace failed after {pivots} pivots (degenerate section?)")
    if status == TRACE_EMPTY:
        return True, np.zeros((0, 2)), pivots
    # a vertex optimal for a zero-length arc of directions lies inside an edge
    width = np.diff(angles, append=_TWO_PI + angles[0])
    wide = width > ANGLE_TOLERANCE
    verts = verts[wide] if wide.any() else verts[:1]
    return False, _merge_close(verts, VERTEX_TOLERANCE), pivots


def _merge_close(verts: np.ndarray, tol: float) -> np.ndarray:
    """Drop each vertex whose (cyclic) successor is within ``tol`` per coordinate."""
    step = np.abs(np.roll(verts, -1, axis=0) - verts)
    keep = (step > tol).any(axis=1)
    return verts[keep] if keep.any() else verts[:1]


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
        # edges shorter than EDGE_TOLERANCE have unreliable normals: skipped
        poly = _merge_close(self._poly, EDGE_TOLERANCE) if len(self._poly) >= 3 else self._poly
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
        return lp_robustness(self.problem, float_array("com", com, 1, 3))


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
