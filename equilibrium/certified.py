"""The certified answers that every backend defers to where its own method cannot decide.

Three exact computations, each checked on the data (never on a solver's claim alone):

- :func:`decide`: the feasibility LP (8) of the paper in span form, per CoM (phase 1 of
  the compiled tableau simplex, NNLS where it hits its pivot limit): ``lp``'s verdicts,
  and the region methods' verdicts for CoMs outside their bounding square
  (:mod:`equilibrium.region`) or after a solver failure;
- :func:`robustness`: the robustness LP ``max e`` (section V-B), compiled with primal and
  dual certificates, HiGHS where they do not close: the ``robustness`` of ``lp``, ``sv``
  and ``pp`` (outside its certified square);
- :func:`section`: the certified support section of the shadow-vertex trace
  (:mod:`equilibrium.shadow_vertex`): ``sv``'s section and the one ``ip`` and ``ipr``
  return when their refinement does not converge.

Scaled units of :class:`~equilibrium.problem.EquilibriumProblem` inside; CoMs relative
to ``problem.origin`` (m) unless said otherwise; newtons out.
"""

from __future__ import annotations

import functools
import types

import numpy as np

from . import _simplex, shadow_vertex
from ._jit import jit
from ._lp import OPTIMAL, UNBOUNDED, solve_lp
from ._simplex import feasible
from ._validate import readonly
from .problem import FEASIBILITY_TOLERANCE, EquilibriumProblem, _cone_constants, span
from .problem import _kernels as _problem_kernels

#: Pivot limit of one phase-1 feasibility solve (a CoM beyond it is decided by NNLS).
MAX_PIVOTS = 500
_NO_SHIFT = readonly(np.zeros(3))


def decide(problem: EquilibriumProblem, rel_xy: np.ndarray, origin: np.ndarray | None = None) -> np.ndarray:
    """(n,) bool: exact span-form feasibility (LP (8)) of each CoM ``rel_xy - origin``.

    ``rel_xy`` (n, 2 or 3) relative to ``problem.origin`` (``origin`` None), or world CoMs
    with ``origin = problem.origin``. Phase 1 of the compiled tableau simplex
    (``_simplex.feasible``), one small tableau per CoM; a CoM on which it hits its pivot
    limit (:data:`MAX_PIVOTS`) is decided by NNLS.
    """
    p = problem
    origin = _NO_SHIFT if origin is None else origin
    verdict, undecided = _simplex.compiled().feasible(
        p.V_w, rel_xy, origin, p.shift_wrench, FEASIBILITY_TOLERANCE, MAX_PIVOTS
    )
    return _certified(p, verdict, undecided, rel_xy, origin)


def decide_world(problem: EquilibriumProblem, coms: np.ndarray) -> np.ndarray:
    """(n,) bool: :func:`decide` on the world CoMs ``coms`` (n, 3), the same verdicts.

    When the problem's matrices are not built yet (a test asked for its first CoMs), one
    compiled call builds the span form (kernel ``span``) and decides the CoMs
    (``feasible``), as the lean path :func:`equilibrium.are_stable` does; the matrices are
    built again only if something asks for them. A CoM that is not finite raises
    ``ValueError``.
    """
    p = problem
    if "span_form" in p.__dict__ or p.error_scale is not None:  # (the kernel shifts every point alike)
        if not np.isfinite(coms).all():
            raise ValueError("coms must be finite (no NaN or inf)")
        return decide(p, coms, p.origin)
    c = p.contacts
    bad, verdict, undecided = _kernels().span_feasible(
        c.points, c.normals, c.t1, c.t2, c.mu, packed_cone(p.generators), coms, p.e_max / p.weight,
        FEASIBILITY_TOLERANCE, MAX_PIVOTS,
    )  # fmt: skip
    if bad >= 0:
        raise ValueError(f"coms must be finite (no NaN or inf); coms[{bad}] is not")
    return _certified(p, verdict, undecided, coms, p.origin)


def _certified(p: EquilibriumProblem, verdict: np.ndarray, undecided: int, rel_xy, origin) -> np.ndarray:
    """The phase-1 verdicts as bools, NNLS for those it left undecided (-1)."""
    if not undecided:
        return verdict.view(np.bool_)  # 0 / 1 bytes
    out = verdict == 1
    for i in np.flatnonzero(verdict < 0):
        rel = rel_xy[i, :2] - origin[:2]
        out[i] = p.solve_span(p.wrench(rel)[0])[1] <= FEASIBILITY_TOLERANCE
    return out


def span_feasible(points, normals, t1, t2, mu, cone, coms, shift_scale, tolerance, max_pivots):
    """Kernel: the span form (kernel ``span``), then phase 1 (``feasible``) on world CoMs.

    ``cone`` packs ``(sin (m), cos (m), cos(pi/m), l1_max)``; ``shift_scale`` is
    ``e_max / (m g)``, and the shift is exactly the problem's ``shift_wrench``. Returns
    ``(bad, verdicts, undecided)``: ``bad`` the first CoM that is not finite (-1: none),
    then ``feasible``'s answer.
    """
    for i in range(coms.shape[0]):
        for d in range(coms.shape[1]):
            if not np.isfinite(coms[i, d]):
                return i, np.zeros(0, np.int8), 0
    m = (cone.shape[0] - 2) // 2
    sin, cos, cos_m, l1_max = cone[:m], cone[m : 2 * m], cone[2 * m], cone[2 * m + 1]
    _, V_w, _, origin, usw = span(points, normals, t1, t2, mu, sin, cos, cos_m, l1_max)
    shift = usw * shift_scale if shift_scale != 0.0 else np.zeros(6)
    verdicts, undecided = feasible(V_w, coms, origin, shift, tolerance, max_pivots)
    return -1, verdicts, undecided


@functools.lru_cache(maxsize=1)
def _kernels() -> types.SimpleNamespace:
    helpers = {"span": _problem_kernels().span, "feasible": _simplex.compiled().feasible}
    return jit(globals(), ("span_feasible",), helpers)


@functools.lru_cache(maxsize=64)
def packed_cone(generators: int) -> np.ndarray:
    """The kernel's packed cone constants for ``generators``."""
    sin, cos, cos_m, l1_max, _ = _cone_constants(generators)
    return readonly(np.concatenate([sin, cos, [cos_m, l1_max]]))


def section(problem: EquilibriumProblem) -> np.ndarray:
    """(v, 2) counter-clockwise vertices of the certified (robust) support section,
    relative to ``problem.origin`` (m), clipped to the bounding square
    (:func:`equilibrium.shadow_vertex.section`)."""
    return shadow_vertex.section(problem)[0]


#: The compiled robustness LP's primal and dual values must agree to this (scaled units:
#: fractions of the weight, i.e. about 6e-7 N for a 58 kg robot).
ROBUSTNESS_GAP = 1e-9


def robustness(problem: EquilibriumProblem, com: np.ndarray) -> float:
    """The robustness LP of :meth:`LPTest.robustness` at the world CoM ``com`` (3,), N:
    ``lp``'s answer, and the one ``pp``, ``sv`` and every backend that defers to it give.

    ``max e`` over ``beta >= 0`` and a free ``e = e+ - e-`` with ``V_w beta + e u = w0(c)``
    (``u`` the unit apex-shift wrench, ``e`` in fractions of the weight), solved by the
    compiled simplex with primal and dual certificates (``_simplex.minimise``, about
    20 us); HiGHS where they do not close, where the LP looks unbounded (+inf, e.g.
    squeezing between walls) and where phase 1 finds it infeasible without a Farkas
    plane.
    """
    w = problem.wrench(problem.relative_xy(com[None]), e_max=0.0)[0]
    u = problem.unit_shift_wrench
    A = np.ascontiguousarray(np.hstack([problem.V_w, u[:, None], -u[:, None]]))
    n = problem.V_w.shape[1]
    c = np.zeros(n + 2)
    c[n], c[n + 1] = -1.0, 1.0  # min -(e+ - e-)
    status, x, low, up = _simplex.compiled().minimise(A, w, c, ROBUSTNESS_GAP, 20 * (n + 8))
    if status == _simplex.LP_OPTIMAL:
        return float(-up * problem.weight)  # the certified feasible point: never above the optimum
    if status == _simplex.LP_INFEASIBLE:
        return float("-inf")
    return highs_robustness(problem, w)


def highs_max_e(problem, w: np.ndarray, cap: float | None) -> tuple[str, np.ndarray | None]:
    """HiGHS on ``max e`` s.t. ``V_w beta + e u / (m g) = w``, ``beta >= 0``, ``e <= cap`` (N);
    returns the status and ``(beta, e)``."""
    n = problem.V_w.shape[1]
    A_eq = np.hstack([problem.V_w, problem.unit_shift_wrench[:, None] / problem.weight])
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    status, x, _ = solve_lp(cost, A_eq=A_eq, b_eq=w, bounds=[(0, None)] * n + [(None, cap)])
    return status, x


def highs_robustness(problem, w: np.ndarray) -> float:
    """The robustness LP by HiGHS (the compiled one could not certify its answer)."""
    status, x = highs_max_e(problem, w, None)
    if status == OPTIMAL:
        return float(x[-1])
    return float("inf") if status == UNBOUNDED else float("-inf")
