"""Inverse kinematics: place chosen end effectors, keep others fixed, respect joint limits.

Each iteration solves the QP (proxsuite, box constraints; :mod:`robots.box_qp` makes its
answer reproducible to the bit)

    min_dq  1/2 ||J dq + e||^2 + 1/2 damping ||dq||^2
    s.t.    q_lower - q <= dq_joints <= q_upper - q,   |dq| <= max_step

over the selected velocity coordinates (the moved limbs, the fixed limbs when the root
moves, and the root when ``move_root``). Tasks, all in the world frame:

- ``"pose"`` (feet): position and orientation of the contact frame, error
  ``(p - p*, log3(R*^T R))``, 6 rows;
- ``"normal"`` (hands): position and the frame's z axis aligned with the target normal,
  error ``(p - p*, z - n*)``, 6 rows of rank 5 (rotation about the normal is free);
- ``"point"`` (ball feet): the position alone, error ``p - p*``, 3 rows;
- every limb listed in ``fixed`` keeps its current placement (pose task; its position
  alone for a ball foot);
- optionally the CoM's horizontal position (``com_xy``, 2 rows), and, when the root
  moves, the root's orientation is kept (3 rows) so that the trunk stays upright.

The result says ``success`` only when every task is within ``IKOptions`` tolerances;
otherwise it carries the best configuration found and the reason, never a silent wrong
posture.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .box_qp import BoxQP
from .robot import Robot

#: IK gives up when the error fell by less than this fraction over the last window
_STALL_RATE = 0.02
_STALL_WINDOW = 6


@dataclass(frozen=True)
class IKOptions:
    """IK settings.

    Attributes:
        max_iterations: QP iterations before giving up (default 100).
        position_tolerance: success threshold on every position error, m (default 1e-5).
        orientation_tolerance: success threshold on every orientation error, rad
            (default 1e-4; for hands, the angle between z axis and target normal).
        damping: Levenberg-Marquardt damping of the step (default 1e-6).
        max_step: bound on each velocity coordinate per iteration, rad or m (default 0.3).
        move_root: whether the free-flyer root may move (default False: the planner's
            root comes from the root path).
    """

    max_iterations: int = 100
    position_tolerance: float = 1e-5
    orientation_tolerance: float = 1e-4
    damping: float = 1e-6
    max_step: float = 0.3
    move_root: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.max_iterations, int) or self.max_iterations < 1:
            raise ValueError(f"max_iterations must be an integer >= 1, got {self.max_iterations!r}")
        for name in ("position_tolerance", "orientation_tolerance", "damping", "max_step"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")


def _is_rotation(R: np.ndarray) -> bool:
    """A finite (3, 3) matrix with R^T R = I (to 1e-6) and det > 0."""
    return bool(np.all(np.isfinite(R)) and np.abs(R.T @ R - np.eye(3)).max() <= 1e-6 and np.linalg.det(R) > 0)


@dataclass(frozen=True)
class Target:
    """Where a limb's contact frame must go: a pose (feet), a position and normal (hands),
    or a position alone (ball feet: neither ``rotation`` nor ``normal``).

    Attributes:
        position: (3,) m, world.
        rotation: (3, 3) world orientation for a ``"pose"`` target, else None.
        normal: (3,) unit world normal the frame's z axis must align with, for a
            ``"normal"`` target, else None.
    """

    position: np.ndarray
    rotation: np.ndarray | None = None
    normal: np.ndarray | None = None

    def __post_init__(self) -> None:
        p = np.asarray(self.position, float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"position must be a finite (3,) array, got {self.position!r}")
        if self.rotation is not None and self.normal is not None:
            raise ValueError("a Target takes at most one of rotation (pose) and normal (position + normal)")
        if self.rotation is not None:
            R = np.asarray(self.rotation, float)
            if R.shape != (3, 3) or not _is_rotation(R):
                raise ValueError("rotation must be a (3, 3) rotation matrix")
            object.__setattr__(self, "rotation", R)
        if self.normal is not None:
            n = np.asarray(self.normal, float)
            if n.shape != (3,) or not np.all(np.isfinite(n)) or abs(np.linalg.norm(n) - 1) > 1e-6:
                raise ValueError(f"normal must be a unit (3,) vector, got {self.normal!r}")
            object.__setattr__(self, "normal", n)
        object.__setattr__(self, "position", p)

    @staticmethod
    def from_placement(M: pin.SE3) -> Target:
        return Target(position=np.array(M.translation), rotation=np.array(M.rotation))


@dataclass(frozen=True)
class IKResult:
    """Outcome of :func:`solve_ik`.

    Attributes:
        success: every task within tolerance and every joint within its limits.
        q: the final configuration (the best one found when not successful).
        position_error: largest position error over the tasks, m.
        orientation_error: largest orientation error over the tasks, rad.
        iterations: QP iterations used.
        reason: "converged", or why not.
    """

    success: bool
    q: np.ndarray
    position_error: float
    orientation_error: float
    iterations: int
    reason: str


def holding_target(robot: Robot, limb: str, q: np.ndarray) -> Target:
    """The target that keeps ``limb`` where it is at ``q``: its pose, or a ball foot's centre."""
    M = robot.frame_placement(limb, q)
    if robot.limbs[limb].ball_radius:
        return Target(position=np.array(M.translation))
    return Target.from_placement(M)


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _norm(v: np.ndarray) -> float:
    """``np.linalg.norm`` of a real vector (the same float: the root of its dot product),
    without its checks (the IK asks it some 10^6 times a plan)."""
    return math.sqrt(v.dot(v))


def _tasks_error(robot: Robot, q: np.ndarray, tasks, with_jacobian: bool, com_xy=None, root_rotation=None):
    """The stacked task error at ``q`` (CoM xy, root orientation, each task's position and
    orientation or normal), its Jacobian when ``with_jacobian``, and the largest position
    and orientation errors. Kinematics once: only the tasks' frames are placed, the CoM
    and its Jacobian read from the joints already placed (the same numbers as pinocchio's
    ``q`` overloads, which recompute them)."""
    model, data = robot.model, robot.data
    pin.forwardKinematics(model, data, q)
    for fid, _ in tasks:
        pin.updateFramePlacement(model, data, fid)
    if with_jacobian:
        pin.computeJointJacobians(model, data, q)
    errs, jacs, pos_err, rot_err = [], [], 0.0, 0.0
    if com_xy is not None:
        c = pin.centerOfMass(model, data, pin.KinematicLevel.POSITION, False)
        ec = c[:2] - com_xy
        pos_err = max(pos_err, _norm(ec))
        errs.append(ec)
        if with_jacobian:
            jacs.append(pin.jacobianCenterOfMass(model, data, False)[:2])
    if root_rotation is not None:
        R = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
        E = root_rotation.T @ R
        er = pin.log3(E)
        rot_err = max(rot_err, _norm(er))
        errs.append(er)
        if with_jacobian:
            Jr = np.zeros((3, model.nv))
            Jr[:, 3:6] = pin.Jlog3(E)  # free-flyer angular velocity is in the root frame
            jacs.append(Jr)
    for fid, target in tasks:
        M = data.oMf[fid]
        ep = M.translation - target.position
        pos_err = max(pos_err, _norm(ep))
        if target.rotation is None and target.normal is None:  # a point: the position alone
            errs.append(ep)
            if with_jacobian:
                jacs.append(pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3])
            continue
        if target.rotation is not None:
            E = target.rotation.T @ M.rotation
            er = pin.log3(E)
            rot_err = max(rot_err, _norm(er))
        else:
            z = M.rotation[:, 2]
            er = z - target.normal
            rot_err = max(rot_err, float(np.arccos(np.clip(z @ target.normal, -1.0, 1.0))))
        errs.append(np.concatenate([ep, er]))
        if with_jacobian:
            J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            Jr = pin.Jlog3(E) @ M.rotation.T @ J[3:] if target.rotation is not None else -_skew(z) @ J[3:]
            jacs.append(np.vstack([J[:3], Jr]))
    e = np.concatenate(errs)
    return e, (np.vstack(jacs) if with_jacobian else None), pos_err, rot_err


def solve_ik(
    robot: Robot,
    q0: np.ndarray,
    targets: Mapping[str, Target],
    fixed: Sequence[str] = (),
    options: IKOptions | None = None,
    com_xy: np.ndarray | None = None,
    root_rotation: np.ndarray | None = None,
) -> IKResult:
    """Move the limbs in ``targets`` to their targets from ``q0``, keeping ``fixed`` limbs' placements.

    Args:
        robot: the humanoid.
        q0: start configuration (model.nq,).
        targets: limb name -> :class:`Target`.
        fixed: limb names whose contact frames keep their placement at ``q0``.
        options: :class:`IKOptions` (defaults when None).
        com_xy: optional (2,) target of the CoM's horizontal position, m (world); it needs
            ``options.move_root`` or enough moving joints.
        root_rotation: (3, 3) world orientation the root must reach when
            ``options.move_root`` (default: its orientation at ``q0``: the trunk keeps its
            attitude); the planner turns the trunk with it.
    """
    opts = options or IKOptions()
    model = robot.model
    q0 = np.asarray(q0, float)
    if q0.shape != (model.nq,) or not np.all(np.isfinite(q0)):
        raise ValueError(f"q0 must be a finite ({model.nq},) configuration, got shape {q0.shape}")
    for name in list(targets) + list(fixed):
        if name not in robot.limbs:
            raise ValueError(f"unknown limb {name!r}; limbs: {', '.join(robot.limbs)}")
    if not targets and com_xy is None:
        raise ValueError("targets must name at least one limb (or give com_xy)")
    if com_xy is not None:
        com_xy = np.asarray(com_xy, float)
        if com_xy.shape != (2,) or not np.all(np.isfinite(com_xy)):
            raise ValueError(f"com_xy must be a finite (2,) array, got {com_xy!r}")
    if root_rotation is not None:
        if not opts.move_root:
            raise ValueError("root_rotation needs options.move_root")
        R = np.asarray(root_rotation, float)
        if R.shape != (3, 3) or not _is_rotation(R):
            raise ValueError("root_rotation must be a (3, 3) rotation matrix")
        root_rotation = R
    elif opts.move_root:
        root_rotation = pin.Quaternion(q0[3:7]).normalized().toRotationMatrix()
    if set(targets) & set(fixed):
        raise ValueError(f"limbs both targeted and fixed: {sorted(set(targets) & set(fixed))}")
    tasks = [(model.getFrameId(robot.limbs[n].frame), t) for n, t in targets.items()]
    tasks += [(model.getFrameId(robot.limbs[n].frame), holding_target(robot, n, q0)) for n in fixed]
    cols = [v for n in targets for v in robot.limbs[n].idx_v]
    if opts.move_root:
        cols = list(range(6)) + cols + [v for n in fixed for v in robot.limbs[n].idx_v]
    cols = np.array(sorted(set(cols)))
    # joint limits for the selected columns (root columns are unbounded)
    lower = np.full(len(cols), -np.inf)
    upper = np.full(len(cols), np.inf)
    joint_cols = cols >= 6
    qi = cols[joint_cols] + 1  # revolute joints: idx_q = idx_v + 1 (free flyer: nq = nv + 1)
    q = q0.copy()
    n = len(cols)
    qp = BoxQP(n)  # proxsuite, answers polished to the same bits in every process
    extra = {"com_xy": com_xy, "root_rotation": root_rotation}
    e, J, pos_err, rot_err = _tasks_error(robot, q, tasks, True, **extra)
    e_norm = _norm(e)
    best = (e_norm, q.copy(), pos_err, rot_err)
    history = [e_norm]
    it = 0
    for it in range(1, opts.max_iterations + 1):  # noqa: B007 (read after the loop)
        if pos_err <= opts.position_tolerance and rot_err <= opts.orientation_tolerance:
            break
        Js = J[:, cols]
        H = Js.T @ Js + opts.damping * np.eye(n)
        g = Js.T @ e
        lower[:] = -opts.max_step
        upper[:] = opts.max_step
        lower[joint_cols] = np.maximum(-opts.max_step, model.lowerPositionLimit[qi] - q[qi])
        upper[joint_cols] = np.minimum(opts.max_step, model.upperPositionLimit[qi] - q[qi])
        upper = np.maximum(upper, lower)
        dq = np.zeros(model.nv)
        dq[cols] = qp.solve(H, g, lower, upper)
        step = 1.0
        for _ in range(8):  # backtracking on the task error
            cand = pin.integrate(model, q, step * dq)
            cand[qi] = np.clip(cand[qi], model.lowerPositionLimit[qi], model.upperPositionLimit[qi])
            e_c, _, p_c, r_c = _tasks_error(robot, cand, tasks, False, **extra)
            if _norm(e_c) < e_norm:
                break
            step *= 0.5
        else:
            break  # no descent: a local minimum or an unreachable target
        q = cand
        e, J, pos_err, rot_err = _tasks_error(robot, q, tasks, True, **extra)
        e_norm = _norm(e)
        if e_norm < best[0]:
            best = (e_norm, q.copy(), pos_err, rot_err)
        history.append(e_norm)
        if (
            len(history) > _STALL_WINDOW
            and history[-1] > (1 - _STALL_RATE) * history[-1 - _STALL_WINDOW]
            and (pos_err > 100 * opts.position_tolerance)
        ):
            break  # stalled far from the target: unreachable (or a local minimum)
    _, q_best, pos_err, rot_err = best
    within = np.all(q_best[7:] >= model.lowerPositionLimit[7:] - 1e-9) and np.all(
        q_best[7:] <= model.upperPositionLimit[7:] + 1e-9
    )
    ok = pos_err <= opts.position_tolerance and rot_err <= opts.orientation_tolerance and bool(within)
    if ok:
        reason = "converged"
    elif not within:
        reason = "joint limits violated"
    else:
        reason = (
            f"not reached: position error {pos_err:.3g} m, orientation error {rot_err:.3g} rad after {it} iterations"
        )
    return IKResult(ok, q_best, pos_err, rot_err, it, reason)
