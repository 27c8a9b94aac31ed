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

from ._lp import OPTIMAL, solve_lp
from ._validate import float_array
from .problem import EquilibriumProblem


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
    if not isinstance(problem, EquilibriumProblem):
        raise TypeError(f"problem must be an EquilibriumProblem, got {type(problem).__name__}")
    c = float_array("com", com, 1, 3)
    g = float_array("gravity_torques", gravity_torques, 1)
    n = g.shape[0]
    J = _jacobians(jacobians, len(problem.contacts), n)
    tau_max = float_array("limits", limits, 1, finite=False)
    if tau_max.shape != (n,) or np.any(np.isnan(tau_max)) or np.any(tau_max < 0):
        raise ValueError(f"limits must be ({n},) values >= 0 (inf: no limit), got shape {tau_max.shape}")
    margins = torque_margins(problem, J)
    room = tau_max - margins
    if np.any(room < 0):  # the errors alone can exceed a limit
        return TorqueCheck(False, None, None, margins)
    k, m = len(problem.contacts), problem.generators
    W = problem.weight
    dirs = problem.generator_dirs.reshape(k * m, 3)  # unit generators, point after point
    shift = problem.robust_shift()  # (k, 3) N: the apex shifts l_i
    # tau = g - sum_i J_i^T (W sum_j dirs_ij beta_ij + l_i) = tau0 - T beta
    T = W * np.einsum("kmj,kjn->nkm", dirs.reshape(k, m, 3), J).reshape(n, k * m)
    tau0 = g - np.einsum("kj,kjn->n", shift, J)
    bounded = np.isfinite(room)
    A_ub = np.vstack([-T[bounded], T[bounded]])  # tau0 - T beta <= room and >= -room
    b_ub = np.concatenate([room[bounded] - tau0[bounded], room[bounded] + tau0[bounded]])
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


def _jacobians(value, k: int, n: int | None = None) -> np.ndarray:
    J = float_array("jacobians", value, 3)
    if J.shape[0] != k or J.shape[1] != 3 or (n is not None and J.shape[2] != n):
        want = f"({k}, 3, {n if n is not None else 'n'})"
        raise ValueError(f"jacobians must have shape {want}, one (3, n) per contact point, got {J.shape}")
    return J
