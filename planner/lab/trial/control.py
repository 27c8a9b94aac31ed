"""The posture-holding controller of a trial: planned forces, feed-forward torques, PD.

For a plan state (posture ``q*``, contact points ``p_i`` with frames ``R_i``):

1. **Planned forces.** The state's contact forces ``f_i`` are the ones with the largest
   robustness margin (:func:`equilibrium.most_robust_forces`, the plan's number of
   generators): they balance gravity at the CoM (eq. (3)) and each lies in its
   linearised cone shifted by the margin ``e*`` (section V-B). A robust state has
   ``e* >= e_max``. A plan stores its verdicts, not forces; these are the forces a
   controller that trusts the plan would ask for.
2. **Feed-forward torques** ``tau = g(q*) - sum_i J_i(q*)^T f_i`` (actuated rows), from
   pinocchio (RNEA at zero velocity and acceleration, point Jacobians in the world
   frame). The free-flyer rows ``g_b - sum J_b^T f`` are the Newton-Euler residual of
   the planned forces: zero up to round-off (``base_residual``), which is what makes
   ``q*`` with contact forces ``f`` a rest state of the controlled robot.
3. **PD** about ``q*`` (MuJoCo joint springs, ``TrialOptions.kp`` / ``kd``): it corrects
   the sinking into MuJoCo's soft contacts and the motions the errors cause.
4. **Wrench loop.** With two or more contacts the statics leave the distribution of the
   forces among them free; a robot with joint PD and soft contacts settles into its own
   distribution: 26.5 N per sole away from the planned one standing, up to 28 N on the
   robust rubble plan of seed 0 (measured; 7.9 N and 14 N with the loop).
   Each limb's wrench (force and moment about its contact frame) is measured as a
   force-torque sensor between the limb and its contact would (the environment's contact
   forces plus the external forces applied at the contact points) and integrated:
   ``z += force_gain dt (W_planned - W_measured)``, projected on the internal wrenches
   (those with zero resultant: the resultant is gravity's), and commanded through
   ``tau -= J_l(q*)^T z_l``. It drives the distribution to the planned one; a single
   contact has no internal wrench and no loop.

Errors (``simulate``): an external force ``-e_i`` applied to the robot at each contact
point leaves the joint torques needed at ``q*`` unchanged and makes the ground reaction
``f_i + e_i``. This is the paper's model: the contact force differs from the planned one
by a tracking error bounded by ``|R_i^T e_i| <= e`` componentwise (section V-B).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

import equilibrium as eq

from ...plan import State
from ...stance import contact_set
from .model import SimModel


@dataclass(frozen=True)
class Setpoint:
    """What the controller holds for one state.

    Attributes:
        qpos: MuJoCo configuration of ``q*``.
        torque: (nv,) MuJoCo generalised feed-forward force (zero on the free joint), N m.
        limbs: limb of each contact point (sorted limbs, 4 points each, 1 for a ball foot).
        points: (k, 3) contact points, m (world). rotations: (k, 3, 3) contact frames
            (columns t1, t2, n, world).
        forces: (k, 3) planned contact forces, N (world).
        margin: their robustness margin ``e*``, N (< 0: the CoM is not statically stable).
        base_residual: norm of the free-flyer rows of the torques, N / N m (round-off).
        unloaded: (nv,) the feed-forward without the ball feet's planned forces (N m; the
            ``torque`` itself for a robot with soles): where the trial's load ramp starts.
        com: CoM at ``q*`` (pinocchio), m.
        origins: (n, 3) contact-frame origin of each limb (``dict.fromkeys(limbs)`` order), m.
        wrenches: (n, 6) planned wrench of each limb (force, moment about its origin), N, N m.
        jacobians_T: (n, nv, 6) MuJoCo-dof rows of each limb's frame Jacobian transposed
            (linear, angular; world-aligned), at ``q*``.
        internal: (6n, 6n) projector on the internal wrenches (zero resultant), a ball
            foot's moment rows excepted (zero).
    """

    qpos: np.ndarray
    torque: np.ndarray
    limbs: tuple[str, ...]
    points: np.ndarray
    rotations: np.ndarray
    forces: np.ndarray
    margin: float
    base_residual: float
    unloaded: np.ndarray
    com: np.ndarray
    origins: np.ndarray
    wrenches: np.ndarray
    jacobians_T: np.ndarray
    internal: np.ndarray


def _point_jacobian(model, data, frame_id: int, point: np.ndarray) -> np.ndarray:
    J = pin.getFrameJacobian(model, data, frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return J[:3] - pin.skew(point - data.oMf[frame_id].translation) @ J[3:]


def setpoint(robot, sim: SimModel, state: State, generators: int, forces: np.ndarray | None = None) -> Setpoint:
    """The controller's setpoint for ``state`` (forces from ``generators``-sided cones):
    the most robust forces, or the (k, 3) ``forces`` given (N, world; e.g. a distribution
    within the joints' limits); ``margin`` is the state's best either way."""
    model, data = robot.model, robot.model.createData()
    q = state.q
    limbs = tuple(sorted(state.contacts))
    cs = contact_set(state.contacts)
    com = np.array(pin.centerOfMass(model, data, q))
    problem = eq.EquilibriumProblem(cs, robot.mass, generators)
    solved = eq.most_robust_forces(problem, com)
    if solved is None:  # no shift balances the CoM: the least-squares forces (it will fall)
        margin = -np.inf
        forces = _least_squares_forces(cs.points, com, robot.mass * 9.81)
    else:
        margin, best = solved
        forces = best if forces is None else np.asarray(forces, float)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    tau = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv)).copy()
    balls = np.zeros(model.nv)  # the ball feet's share of the contact forces' torques
    point_limbs = []
    # each limb's rows in the contact set (4 for a patch, 1 for a ball foot)
    ends = np.cumsum([len(state.contacts[limb].points) for limb in limbs])
    rows_of = {limb: range(end - len(state.contacts[limb].points), end) for limb, end in zip(limbs, ends, strict=True)}
    for limb in limbs:
        fid = model.getFrameId(robot.limbs[limb].frame)
        for i in rows_of[limb]:
            share = _point_jacobian(model, data, fid, cs.points[i]).T @ forces[i]
            tau -= share
            if robot.limbs[limb].ball_radius:
                balls -= share
            point_limbs.append(limb)
    torque = np.zeros(sim.model.nv)
    torque[sim.dof_index] = tau[6:]
    unloaded = torque.copy()
    unloaded[sim.dof_index] -= balls[6:]
    rotations = np.stack([cs.t1, cs.t2, cs.normals], axis=2)
    origins, wrenches, jac_T, resultant = [], [], [], []
    for limb in limbs:
        fid = model.getFrameId(robot.limbs[limb].frame)
        own = list(rows_of[limb])
        f = forces[own]
        if robot.limbs[limb].ball_radius:
            # a ball foot: its wrench about its contact point, where every force on it acts
            # (no moment to track), and its force through that point's Jacobian (a 3-DoF
            # leg exerts no moment: angular rows 0)
            o = np.array(cs.points[own[0]])
            J = np.vstack([_point_jacobian(model, data, fid, o), np.zeros((3, model.nv))])
        else:
            o = np.array(data.oMf[fid].translation)
            J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        origins.append(o)
        wrenches.append(np.concatenate([f.sum(axis=0), np.cross(cs.points[own] - o, f).sum(axis=0)]))
        rows = np.zeros((sim.model.nv, 6))
        rows[sim.dof_index] = J[:, 6:].T
        jac_T.append(rows)
        A = np.eye(6)
        A[3:, :3] = pin.skew(o)  # wrench at o -> wrench at the world origin
        resultant.append(A)
    # the loop tracks every wrench row but a ball foot's moment (a point contact has none
    # to give): the projector onto the internal wrenches of the tracked rows
    M = np.diag([0.0 if robot.limbs[limb].ball_radius and k >= 3 else 1.0 for limb in limbs for k in range(6)])
    AM = np.hstack(resultant) @ M
    internal = M @ (np.eye(AM.shape[1]) - np.linalg.pinv(AM) @ AM) @ M
    return Setpoint(
        sim.qpos(q),
        torque,
        tuple(point_limbs),
        np.array(cs.points),
        rotations,
        forces,
        float(margin),
        float(np.linalg.norm(tau[:6])),
        unloaded,
        com,
        np.array(origins),
        np.array(wrenches),
        np.array(jac_T),
        internal,
    )


def _least_squares_forces(points: np.ndarray, com: np.ndarray, weight: float) -> np.ndarray:
    """Minimum-norm forces whose wrench balances the weight at ``com`` (no friction limits)."""
    k = len(points)
    A = np.zeros((6, 3 * k))
    for i, p in enumerate(points):
        A[:3, 3 * i : 3 * i + 3] = np.eye(3)
        A[3:, 3 * i : 3 * i + 3] = pin.skew(p)
    w = np.concatenate([[0.0, 0.0, weight], np.cross(com, [0.0, 0.0, weight])])
    return np.linalg.lstsq(A, w, rcond=None)[0].reshape(k, 3)
