"""One simulated trial: a state held under bounded contact-force errors, and its outcome.

The robot starts at rest at the state's posture ``q*`` under the controller of
:mod:`planner.lab.trial.control`. For ``TrialOptions.settle`` seconds no error is applied
(the robot sinks into MuJoCo's soft contacts by a fraction of a millimetre); from then on
each contact point ``i`` receives the external force ``-R_i u_i level`` (N), where
``u_i`` is redrawn every ``error_period`` seconds (a corner of the unit box, or uniform
in it, ``TrialOptions.error_draw``): the ground reaction is the planned force plus an
error with ``|R_i^T e_i| <= level`` componentwise, the paper's error model.

Outcome, the most severe event of the trial (contact points measured from where they
are when the errors start, CoM from the start):

- ``fell``: the CoM dropped by more than ``fall`` (the trial stops there);
- ``lifted``: a contact point moved more than ``lift`` away from its surface;
- ``slipped``: a contact point moved more than ``slip`` along its surface;
- ``held``: none of these in ``seconds``.

After the first event the trial goes on for ``follow`` seconds (a slip may end in a
fall), then stops; a recorded trial (replay) always runs its full time.

The draws come from ``numpy.random.default_rng((seed, state, trial))``: the same seed
gives the same outcome, and every error level of one trial uses the same unit draws
scaled (common random numbers), so levels are compared on the same disturbances.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .control import Setpoint
from .model import SimModel, mujoco
from .options import TrialOptions

OUTCOMES = ("held", "slipped", "lifted", "fell")
#: the outcome is checked (and the error forces moved with their points) every this many steps
CHECK_EVERY = 5


@dataclass(frozen=True)
class TrialOutcome:
    """What happened in one trial.

    Attributes:
        outcome: one of ``OUTCOMES``.
        time: when the first event happened, s (None when held).
        limb: the limb of the first slipping or lifting point (None when held or when the
            CoM fell first).
        slip: largest tangential motion of a contact point, m. lift: largest motion away
            from its surface, m. drop: largest CoM drop, m.
        tracking: the controller's own force-tracking error when the errors start: the
            largest, over limbs, norm of measured minus planned contact force, N.
    """

    outcome: str
    time: float | None
    limb: str | None
    slip: float
    lift: float
    drop: float
    tracking: float

    @property
    def held(self) -> bool:
        return self.outcome == "held"

    def to_dict(self) -> dict:
        return {
            "outcome": self.outcome,
            "time": self.time,
            "limb": self.limb,
            "slip": self.slip,
            "lift": self.lift,
            "drop": self.drop,
            "tracking": self.tracking,
        }


def unit_draws(seed: int, state: int, trial: int, n_points: int, options: TrialOptions) -> np.ndarray:
    """(periods, k, 3) unit error draws of one trial in the contact frames."""
    periods = int(np.ceil((options.seconds - options.settle) / options.error_period)) + 1
    rng = np.random.default_rng((seed, state, trial))
    if options.error_draw == "vertex":
        return rng.choice(np.array([-1.0, 1.0]), size=(periods, n_points, 3))
    return rng.uniform(-1.0, 1.0, size=(periods, n_points, 3))


def _prepare(sim: SimModel, sp: Setpoint, options: TrialOptions):
    mj = mujoco()
    model = sim.model
    model.qpos_spring[:] = sp.qpos
    joints = model.jnt_type != mj.mjtJoint.mjJNT_FREE
    motors = model.nu > 0  # (options.torque_limits: the PD and the torques in clamped actuators)
    model.jnt_stiffness[:] = 0.0 if motors else np.where(joints, options.kp, 0.0)
    dof_joint = model.dof_jntid
    model.dof_damping[:] = 0.0 if motors else np.where(joints[dof_joint], options.kd, 0.0)
    data = mj.MjData(model)
    data.qpos[:] = sp.qpos
    data.qvel[:] = 0.0
    command(sim, sp, data, sp.torque, options)
    mj.mj_forward(model, data)
    return mj, model, data


def command(sim: SimModel, sp: Setpoint, data, torque: np.ndarray, options: TrialOptions) -> None:
    """Apply the generalised joint torques ``torque`` (nv,) besides the PD: as applied
    forces, or, with clamped motors (``torque_limits``), folded into the actuators'
    set-points (``ctrl = q* + tau / kp``: the motor's force is then PD plus ``tau``,
    clamped to its limit)."""
    if sim.model.nu > 0:
        data.ctrl[:] = sp.qpos[sim.qpos_index] + torque[sim.dof_index] / options.kp
    else:
        data.qfrc_applied[:] = torque


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (n, 3) arrays (``np.cross`` costs 20 us a call here)."""
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def limb_wrenches(sim: SimModel, sp: Setpoint, data, applied: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n, 6) wrench (force, moment about the limb's contact-frame origin; N, N m; world)
    on each limb of ``sp`` through its contact: the environment's contact forces on its
    contact box plus the forces ``applied`` (k, 3) at the contact ``points`` (k, 3), as
    a force-torque sensor between the limb and its contact would measure it."""
    mj = mujoco()
    order = {limb: j for j, limb in enumerate(dict.fromkeys(sp.limbs))}
    geoms = {sim.contact_geoms[limb]: j for limb, j in order.items()}
    rows, forces, positions = [], [], []
    f6 = np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        j = geoms.get(con.geom2, geoms.get(con.geom1))
        if j is None:
            continue
        mj.mj_contactForce(sim.model, data, i, f6)
        f = con.frame.reshape(3, 3).T @ f6[:3]  # on geom2, world frame
        forces.append(f if con.geom2 in geoms else -f)
        positions.append(con.pos.copy())
        rows.append(j)
    idx = np.array([order[limb] for limb in sp.limbs])
    all_rows = np.concatenate([np.array(rows, dtype=int), idx])
    all_f = np.vstack([np.reshape(forces, (-1, 3)), applied])
    all_p = np.vstack([np.reshape(positions, (-1, 3)), points])
    out = np.zeros((len(order), 6))
    np.add.at(out[:, :3], all_rows, all_f)
    np.add.at(out[:, 3:], all_rows, _cross(all_p - sp.origins[all_rows], all_f))
    return out


def simulate(
    sim: SimModel,
    sp: Setpoint,
    level: float,
    draws: np.ndarray,
    options: TrialOptions,
    record: int = 0,
) -> tuple[TrialOutcome, np.ndarray | None]:
    """Run one trial at error ``level`` (N) with unit ``draws``; with ``record`` > 0 also
    return the MuJoCo qpos every ``record`` steps (for a replay), else None."""
    mj, model, data = _prepare(sim, sp, options)
    bodies = np.array([sim.limb_body[limb] for limb in sp.limbs])
    # contact points in their bodies' frames
    R0 = data.xmat[bodies].reshape(-1, 3, 3)
    local = np.einsum("kji,kj->ki", R0, sp.points - data.xpos[bodies])
    normals = sp.rotations[:, :, 2]
    com0 = data.subtree_com[1].copy()
    settle = int(round(options.settle / options.timestep))
    ramp = int(round(options.load_ramp / options.timestep))
    period = max(1, int(round(options.error_period / options.timestep)))
    loop = options.force_gain > 0 and len(sp.wrenches) > 1
    z = np.zeros(sp.wrenches.size)  # the wrench loop's integral, N and N m per limb
    gain = options.force_gain * CHECK_EVERY * options.timestep
    ref = sp.points.copy()
    first: tuple[float, str | None, str] | None = None
    worst = "held"
    slip_max = lift_max = drop_max = tracking = 0.0
    frames = [data.qpos.copy()] if record else None
    world_err = np.zeros_like(sp.points)
    judging = True  # False once the outcome is settled (a recorded trial runs on for the picture)
    for step in range(options.steps):
        new_draw = step >= settle and (step - settle) % period == 0
        if new_draw:
            u = draws[(step - settle) // period]
            world_err = -level * np.einsum("kij,kj->ki", sp.rotations, u)
        if not (step % CHECK_EVERY == 0 or new_draw):
            mj.mj_step(model, data)
            if record and (step + 1) % record == 0:
                frames.append(data.qpos.copy())
            continue
        R = data.xmat[bodies].reshape(-1, 3, 3)
        p = np.einsum("kij,kj->ki", R, local) + data.xpos[bodies]
        applied = world_err if step >= settle else np.zeros_like(world_err)
        if step == settle:  # before the first error acts: the controller's own tracking
            ref = p.copy()
            settled = limb_wrenches(sim, sp, data, np.zeros_like(applied), p)
            tracking = float(np.linalg.norm(settled[:, :3] - sp.wrenches[:, :3], axis=1).max())
        # (while the contacts load, the ball feet's planned forces enter the feed-forward)
        feed = sp.torque if step >= ramp else sp.unloaded + (step / ramp) * (sp.torque - sp.unloaded)
        if loop:
            measured = limb_wrenches(sim, sp, data, applied, p)
            z = sp.internal @ (z + gain * (sp.wrenches - measured).ravel())
            feed = feed - np.einsum("lvk,lk->v", sp.jacobians_T, z.reshape(-1, 6))
        command(sim, sp, data, feed, options)
        if level > 0:
            data.xfrc_applied[:] = 0.0
            np.add.at(data.xfrc_applied[:, :3], bodies, applied)
            np.add.at(data.xfrc_applied[:, 3:], bodies, _cross(p - data.xipos[bodies], applied))
        if judging:
            d = p - ref
            dn = np.einsum("kj,kj->k", d, normals)
            dt = np.linalg.norm(d - dn[:, None] * normals, axis=1)
            drop = com0[2] - data.subtree_com[1][2]
            slip_max, lift_max, drop_max = max(slip_max, dt.max()), max(lift_max, dn.max()), max(drop_max, drop)
            t = step * options.timestep
            event = None
            if drop > options.fall:
                event = ("fell", None)
            elif dn.max() > options.lift:
                event = ("lifted", sp.limbs[int(dn.argmax())])
            elif dt.max() > options.slip:
                event = ("slipped", sp.limbs[int(dt.argmax())])
            if event is not None:
                if first is None:
                    first = (t, event[1], event[0])
                if OUTCOMES.index(event[0]) > OUTCOMES.index(worst):
                    worst = event[0]
            if worst == "fell" or (first is not None and t - first[0] >= options.follow):
                judging = False
                if not record:
                    break
        mj.mj_step(model, data)
        if record and (step + 1) % record == 0:
            frames.append(data.qpos.copy())
    outcome = TrialOutcome(
        worst,
        None if first is None else round(first[0], 6),
        None if first is None else first[1],
        float(slip_max),
        float(lift_max),
        float(drop_max),
        tracking,
    )
    return outcome, (np.array(frames) if record else None)
