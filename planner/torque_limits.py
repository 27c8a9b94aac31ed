"""Joint-torque limits at a planned posture: the option ``PlannerOptions.torque_limits``.

A state's posture ``q`` and contacts pass when some force distribution in the (robust)
cones balances the robot with every actuated joint within its URDF effort limit, for every
admissible force error too (:func:`equilibrium.torques.torque_feasible`): ``tau = g(q) -
sum_i J_i(q)^T f_i``, the contact points' Jacobians from pinocchio. The plan's e_max and
error model (``hand_error_factor``) are the filter's.
"""

from __future__ import annotations

import numpy as np

import equilibrium as eq
from equilibrium.torques import TorqueCheck, torque_feasible, torque_region

from .plan import Contact
from .stance import contact_set, error_scale_of


def stance_torques(
    robot,
    q: np.ndarray,
    contacts: dict[str, Contact],
    e_max: float,
    generators: int,
    limb_scale: dict[str, float] | None = None,
    limits: np.ndarray | None = None,
) -> TorqueCheck:
    """The torque check of ``contacts`` at the posture ``q`` (limbs in sorted order, as
    :func:`~planner.stance.contact_set` orders the points); ``limits`` (nv - 6,) N m,
    default the robot's URDF effort limits."""
    problem, J = _posture(robot, q, contacts, e_max, generators, limb_scale)
    limits = robot.effort_limits if limits is None else limits
    return torque_feasible(problem, robot.com(q), robot.gravity_torques(q), J, limits)


def stance_region(
    robot, q: np.ndarray, contacts: dict[str, Contact], e_max: float, generators: int, limb_scale=None
) -> np.ndarray:
    """(v, 2) the CoMs (world xy) at which the posture ``q`` holds ``contacts`` within the
    URDF limits, its Jacobians and ``g(q)`` held (:func:`equilibrium.torques.torque_region`)."""
    problem, J = _posture(robot, q, contacts, e_max, generators, limb_scale)
    return torque_region(problem, robot.gravity_torques(q), J, robot.effort_limits)


def worst_joint(robot, q: np.ndarray, contacts: dict[str, Contact], generators: int) -> tuple[str, float]:
    """The joint nearest its limit (or beyond) at ``q`` with the most robust forces of
    ``lp`` at e_max 0 (a torque-blind plan's forces): its name and ``|tau| / tau_max``."""
    problem, J = _posture(robot, q, contacts, 0.0, generators)
    found = eq.most_robust_forces(problem, robot.com(q))
    if found is None:
        return "", float("inf")
    _, forces = found
    tau = robot.gravity_torques(q) - np.einsum("kj,kjn->n", forces, J)
    ratio = np.abs(tau) / robot.effort_limits
    j = int(np.argmax(ratio))
    return robot.model.names[_joint_of_v(robot, 6 + j)], float(ratio[j])


def _posture(robot, q, contacts, e_max, generators, limb_scale=None):
    """The problem of ``contacts`` (limbs sorted) and its points' Jacobians at ``q``."""
    scale = error_scale_of(contacts, limb_scale)
    problem = eq.EquilibriumProblem(contact_set(contacts), robot.mass, generators, e_max, error_scale=scale)
    J = np.concatenate([robot.point_jacobians(limb, contacts[limb].points, q) for limb in sorted(contacts)])
    return problem, J


def _joint_of_v(robot, v: int) -> int:
    m = robot.model
    for j in range(1, m.njoints):
        if m.joints[j].idx_v <= v < m.joints[j].idx_v + m.joints[j].nv:
            return j
    raise ValueError(f"no joint has velocity index {v}")  # pragma: no cover
