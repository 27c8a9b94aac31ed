"""Joint-torque limits beside static equilibrium (beyond the paper): one LP at a posture.

At rest a robot's joint torques are ``tau = g(q) - sum_i J_i(q)^T f_i`` over the actuated
joints (``g`` the generalised gravity, ``J_i`` the (3, n) translation Jacobian of contact
point ``i``, world frame); the free-flyer rows of the same equation are the static
equilibrium of the problem (eqs. 3-5). A posture is *torque feasible* when some
distribution of contact forces in the (robust) cones balances the robot and keeps every
``|tau_j| <= tau_max_j``.

Robust (``e_max`` > 0, the paper's box per point, scaled by the problem's
``error_scale``): the torques must hold for every admissible error too. With the error
``e_i = R_i^T eps_i``, ``|eps_i| <= e_i^max`` componentwise, joint ``j``'s torque moves by
``-sum_i (R_i J_i)[:, j] . eps_i``, whose largest value is
``sum_i e_i^max ||(R_i J_i)[:, j]||_1``: the limits tighten by that margin (exact, like
the cones' apex shift of section V-B). The forces are those of the problem's span form,
``f = m g V_f beta + l`` (the robust apex shifts ``l``), so one LP decides both.

Units: newtons, newton metres, metres; world frame, z up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import polygon
from ._lp import OPTIMAL, solve_lp
from ._validate import float_array
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH


@dataclass(frozen=True)
class TorqueCheck:
    """The answer of :func:`torque_feasible`.

    Attributes:
        feasible: some force distribution balances the robot in the (robust) cones with every
            joint torque within its (tightened) limit.
        forces: (k, 3) nominal contact forces, N (world), when feasible, else None.
        torques: (n,) the joint torques of ``forces``, N m, when feasible, else None.
        margins: (n,) the limits' robust tightening ``sum_i e_i^max ||(R_i J_i)[:, j]||_1``, N m.
    """

    feasible: bool
    forces: np.ndarray | None
    torques: np.ndarray | None
    margins: np.ndarray


def torque_margins(problem: EquilibriumProblem, jacobians: np.ndarray) -> np.ndarray:
    """(n,) how much the errors of ``problem`` (its ``e_max`` and ``error_scale``) can move
    each joint torque, N m: ``sum_i e_i^max ||(R_i J_i)[:, j]||_1``."""
    c = problem.contacts
    J = _jacobians(jacobians, len(c))
    scale = np.ones(len(c)) if problem.error_scale is None else problem.error_scale
    local = np.einsum("kab,kbn->kan", c.rotations, J)  # (k, 3, n): rows t1, t2, n
    return problem.e_max * np.einsum("k,kn->n", scale, np.abs(local).sum(axis=1))


def torque_feasible(problem: EquilibriumProblem, com, gravity_torques, jacobians, limits) -> TorqueCheck:
    """Whether the posture holds with its joint torques within ``limits`` (module docstring).

    Args:
        problem: the contacts, mass, cones and robustness (``e_max``, ``error_scale``).
        com: (3,) the posture's CoM, m (world).
        gravity_torques: (n,) ``g(q)`` of the actuated joints, N m.
        jacobians: (k, 3, n) translation Jacobian of each contact point over the actuated
            joints (world frame), m per rad.
        limits: (n,) effort limits ``tau_max >= 0``, N m (``inf`` for an unlimited joint).
    """
    c = float_array("com", com, 1, 3)
    g, J, margins = _inputs(problem, gravity_torques, jacobians, limits)
    rows = _torque_rows(problem, g, J, limits, margins)
    if rows is None:  # the errors alone can exceed a limit
        return TorqueCheck(False, None, None, margins)
    A_ub, b_ub = rows
    k, m = len(problem.contacts), problem.generators
    w = problem.wrench(problem.relative_xy(c[None]))[0]
    status, beta, _ = solve_lp(
        np.zeros(k * m),
        A_ub=A_ub if len(A_ub) else None,
        b_ub=b_ub if len(A_ub) else None,
        A_eq=problem.V_w,
        b_eq=w,
        bounds=[(0.0, None)] * (k * m),
    )
    if status != OPTIMAL:
        return TorqueCheck(False, None, None, margins)
    forces = problem.forces(beta)
    torques = g - np.einsum("kj,kjn->n", forces, J)
    return TorqueCheck(True, forces, torques, margins)


def torque_region(
    problem: EquilibriumProblem, gravity_torques, jacobians, limits, tolerance: float = 1e-3, max_lps: int = 200
) -> np.ndarray:
    """(v, 2) counter-clockwise vertices (world xy, m) of the CoMs at which the posture holds
    within the torque limits: the support region "with torques" of Orsolino et al. (TRO
    2020), robust here as :func:`torque_feasible` is.

    As theirs, it holds the posture's Jacobians and ``g(q)`` fixed while the CoM moves (the
    weight at a CoM anywhere, the legs where they are). Incremental projection (Bretl and
    Lall): one LP per direction, ``max d . c`` over the forces and the CoM, each new support
    point added to the inner polygon until every edge of it is within ``tolerance`` (m) of
    the outer one (at most ``max_lps`` LPs), inside the library's square of half width
    ``REGION_HALF_WIDTH`` about the contacts. Empty (0, 2) when no CoM holds.
    """
    g, J, margins = _inputs(problem, gravity_torques, jacobians, limits)
    rows = _torque_rows(problem, g, J, limits, margins)
    if rows is None:
        return np.zeros((0, 2))
    A_ub, b_ub = rows
    A_ub = np.hstack([A_ub, np.zeros((len(A_ub), 2))])  # (the CoM's two columns)
    k, m = len(problem.contacts), problem.generators
    # V_w beta - (0, 0, 0, y, -x, 0) = (0, 0, 1, 0, 0, 0) - shift: the CoM (x, y) relative to origin
    A_eq = np.hstack([problem.V_w, np.zeros((6, 2))])
    A_eq[3, -1], A_eq[4, -2] = -1.0, 1.0
    b_eq = problem.wrench(np.zeros((1, 2)))[0]
    bounds = [(0.0, None)] * (k * m) + [(-REGION_HALF_WIDTH, REGION_HALF_WIDTH)] * 2
    lps = 0

    def support(d: np.ndarray) -> np.ndarray | None:
        nonlocal lps
        lps += 1
        cost = np.zeros(k * m + 2)
        cost[-2:] = -d
        status, x, _ = solve_lp(cost, A_ub=A_ub if len(A_ub) else None, b_ub=b_ub if len(A_ub) else None,
                                A_eq=A_eq, b_eq=b_eq, bounds=bounds)  # fmt: skip
        return x[-2:] if status == OPTIMAL else None

    first = support(np.array([1.0, 0.0]))
    if first is None:
        return np.zeros((0, 2))
    points = [first] + [
        p for p in (support(np.array(d)) for d in ((0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))) if p is not None
    ]
    settled: set[tuple] = set()
    while lps < max_lps:
        hull = polygon.convex_hull(np.array(points))
        if len(hull) < 3:
            break
        grew = False
        for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
            key = (round(a[0], 9), round(a[1], 9), round(b[0], 9), round(b[1], 9))
            if key in settled:
                continue
            e = b - a
            d = np.array([e[1], -e[0]]) / np.hypot(*e)  # outward for a ccw polygon
            p = support(d)
            if p is not None and d @ (p - a) > tolerance:
                points.append(p)
                grew = True
            else:
                settled.add(key)
            if lps >= max_lps:
                break
        if not grew:
            break
    hull = polygon.convex_hull(np.array(points))
    return hull + problem.origin[:2]


def _inputs(problem, gravity_torques, jacobians, limits) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The checked ``g`` (n,), ``J`` (k, 3, n) and the limits' robust margins (n,)."""
    if not isinstance(problem, EquilibriumProblem):
        raise TypeError(f"problem must be an EquilibriumProblem, got {type(problem).__name__}")
    g = float_array("gravity_torques", gravity_torques, 1)
    J = _jacobians(jacobians, len(problem.contacts), g.shape[0])
    tau_max = float_array("limits", limits, 1, finite=False)
    if tau_max.shape != g.shape or np.any(np.isnan(tau_max)) or np.any(tau_max < 0):
        raise ValueError(f"limits must be ({g.shape[0]},) values >= 0 (inf: no limit), got shape {tau_max.shape}")
    return g, J, torque_margins(problem, J)


def _torque_rows(problem, g, J, limits, margins) -> tuple[np.ndarray, np.ndarray] | None:
    """``A beta <= b``: every limited joint's ``|tau0 - T beta| <= tau_max - margin`` with
    ``tau = g - sum_i J_i^T (m g V_f beta + l)_i = tau0 - T beta``; None when the errors
    alone exceed a limit."""
    room = np.asarray(limits, float) - margins
    if np.any(room < 0):
        return None
    k, m, n = len(problem.contacts), problem.generators, g.shape[0]
    T = problem.weight * np.einsum("kmj,kjn->nkm", problem.generator_dirs, J).reshape(n, k * m)
    tau0 = g - np.einsum("kj,kjn->n", problem.robust_shift(), J)
    b = np.isfinite(room)
    return np.vstack([-T[b], T[b]]), np.concatenate([room[b] - tau0[b], room[b] + tau0[b]])


def _jacobians(value, k: int, n: int | None = None) -> np.ndarray:
    J = float_array("jacobians", value, 3)
    if J.shape[0] != k or J.shape[1] != 3 or (n is not None and J.shape[2] != n):
        want = f"({k}, 3, {n if n is not None else 'n'})"
        raise ValueError(f"jacobians must have shape {want}, one (3, n) per contact point, got {J.shape}")
    return J
