"""A legged robot built from its :class:`~robots.description.RobotDescription`.

The generic part: Pinocchio model (free-flyer root), coal collision and visual models,
the limbs (joints, contact frame and patch, limits, end-effector geometries), mass,
height and the kinematic queries the planner uses. Which robot it is lives in the
description (one module per robot: :mod:`robots.talos`, :mod:`robots.g1`).

Frames: world, z up, metres, kilograms, radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .assets import share_dir
from .description import LimbDescription, LimbRole, Reachability, RobotDescription
from .errors import RobotError


@dataclass(frozen=True)
class Limb:
    """A limb of a built robot.

    Attributes:
        name: the limb's name. kind: its :class:`LimbRole` (a ``str`` enum: ``"foot"``,
            ``"hand"``).
        joints: joint names from the root outwards.
        frame: name of the end-effector contact frame (z axis = contact normal, pointing
            out of the robot's sole/palm: the environment pushes along +z of this frame).
        contact_points: (k, 3) contact points in ``frame`` (m): a patch's 4 corners, or a
            ball foot's one point (in a frame whose axes are the surface's).
        ball_radius: a ball foot's radius (m; its frame is the ball's centre), or 0 for a
            patch.
        idx_q, idx_v: indices of the joints in the configuration / velocity vectors.
        lower, upper: joint limits (rad), in ``joints`` order.
        links: names of the collision geometries carried by the last joint and beyond
            (the end effector), excluded from collision against its own support surface.
    """

    name: str
    kind: LimbRole
    joints: tuple[str, ...]
    frame: str
    contact_points: np.ndarray
    idx_q: tuple[int, ...]
    idx_v: tuple[int, ...]
    lower: np.ndarray
    upper: np.ndarray
    links: tuple[str, ...]
    ball_radius: float = 0.0


class Robot:
    """Model, data, collision and visual models, limbs and reference posture.

    Attributes:
        description: the :class:`RobotDescription` it was built from; ``name``, its name.
        model, data: Pinocchio model (free-flyer root) and data.
        collision_model: coal geometry, self-collision pairs filtered; visual_model.
        mass: kg. height: m (highest collision vertex above the soles at ``q_ref``).
        q_ref: reference configuration, soles on z = 0.
        limbs: dict name -> :class:`Limb`, in the description's order.
        feet, hands: names of the limbs with role FOOT / HAND.
        root_height: the description's root height above the soles, m.
        reachability: the description's :class:`Reachability`.
        nominal_lateral: limb -> lateral offset (m, root frame, left > 0) of its contact
            frame from the root at ``q_ref``: the limb's nominal stance offset.
        nominal_offsets: limb -> (3,) offset (m, root frame) of its contact points' centre
            from the root at ``q_ref``.
        nominal_ahead: limb -> how far ahead of the key pose the planner places it, m (its
            nominal offset's x with the description's ``feet_at_offsets``, else 0).
    """

    def __init__(self, description: RobotDescription) -> None:
        if not isinstance(description, RobotDescription):
            raise TypeError(f"description must be a robots.RobotDescription, got {type(description).__name__}")
        self.description = description
        self.name = description.name
        text = description.urdf()
        model = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
        pkg = [str(share_dir())]
        self.collision_model = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.COLLISION, package_dirs=pkg)
        self.visual_model = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL, package_dirs=pkg)
        _collide_visuals(self.collision_model, self.visual_model, description)
        self.collision_model.addAllCollisionPairs()
        if description.srdf is not None:
            srdf = str(description.srdf())
            pin.removeCollisionPairs(model, self.collision_model, srdf)
            pin.loadReferenceConfigurations(model, srdf)
        for limb in description.limbs:
            if limb.frame_parent is not None:
                _add_frame(model, limb)
        q = np.array(description.reference(model), dtype=float)
        if q.shape != (model.nq,) or not np.all(np.isfinite(q)):
            raise RobotError(f"robot {self.name}: reference must give {model.nq} finite numbers, got shape {q.shape}")
        self.model = model
        self.data = model.createData()
        self.q_ref = q
        self.mass = float(sum(inertia.mass for inertia in model.inertias))
        self.limbs = {limb.name: self._limb(limb) for limb in description.limbs}
        self.feet = tuple(k for k, x in self.limbs.items() if x.kind is LimbRole.FOOT)
        self.hands = tuple(k for k, x in self.limbs.items() if x.kind is LimbRole.HAND)
        if description.srdf is None:
            self._drop_adjacent_pairs()
        self.root_height = description.root_height
        self.reachability: Reachability = description.reachability
        self.height = self._height(q)
        R0 = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
        self.nominal_offsets = {k: R0.T @ (self.contact_points_world(k, q).mean(axis=0) - q[:3]) for k in self.limbs}
        #: limb -> the offset ahead (m, root frame) the planner places it at: its nominal
        #: offset's x for a robot whose description says ``feet_at_offsets``, else 0
        self.nominal_ahead = {
            k: float(self.nominal_offsets[k][0]) if description.feet_at_offsets else 0.0 for k in self.limbs
        }
        self.nominal_lateral = {
            k: float((R0.T @ (self.frame_placement(k, q).translation - q[:3]))[1]) for k in self.limbs
        }

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, nq={self.model.nq}, limbs={list(self.limbs)})"

    def _limb(self, d: LimbDescription) -> Limb:
        model = self.model
        missing = [j for j in d.joints if not model.existJointName(j)]
        if missing or not model.existFrame(d.frame):
            raise RobotError(f"robot {self.name}, limb {d.name}: joints {missing} or frame {d.frame} not in the model")
        ids = [model.getJointId(j) for j in d.joints]
        idx_q = tuple(int(model.joints[i].idx_q) for i in ids)
        idx_v = tuple(int(model.joints[i].idx_v) for i in ids)
        subtree = set(model.subtrees[ids[-1]])
        links = tuple(g.name for g in self.collision_model.geometryObjects if g.parentJoint in subtree)
        return Limb(
            name=d.name,
            kind=d.role,
            joints=d.joints,
            frame=d.frame,
            contact_points=d.contact_points(),
            idx_q=idx_q,
            idx_v=idx_v,
            lower=model.lowerPositionLimit[list(idx_q)].copy(),
            upper=model.upperPositionLimit[list(idx_q)].copy(),
            links=links,
            ball_radius=float(d.ball_radius or 0.0),
        )

    def _drop_adjacent_pairs(self) -> None:
        """Without an SRDF: drop the pairs on the same or adjacent joints and the pairs in
        contact at the reference posture (they touch by design)."""
        cm, model = self.collision_model, self.model
        objs = cm.geometryObjects
        gdata = cm.createData()
        pin.computeCollisions(model, self.data, cm, gdata, self.q_ref, False)
        keep = []
        for k, pair in enumerate(cm.collisionPairs):
            a, b = objs[pair.first].parentJoint, objs[pair.second].parentJoint
            adjacent = a == b or model.parents[a] == b or model.parents[b] == a
            if not adjacent and not gdata.collisionResults[k].isCollision():
                keep.append((pair.first, pair.second))
        cm.removeAllCollisionPairs()
        for first, second in keep:
            cm.addCollisionPair(pin.CollisionPair(first, second))

    def _height(self, q: np.ndarray) -> float:
        """Highest collision-mesh vertex above the lowest sole point at ``q`` (m)."""
        geom_data = self.collision_model.createData()
        pin.framesForwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.collision_model, geom_data, q)
        top = -np.inf
        for i, obj in enumerate(self.collision_model.geometryObjects):
            if hasattr(obj.geometry, "vertices"):
                v = np.asarray(obj.geometry.vertices())
                top = max(top, float((v @ geom_data.oMg[i].rotation.T + geom_data.oMg[i].translation)[:, 2].max()))
        soles = [self.contact_points_world(limb, q)[:, 2].min() for limb in self.feet]
        return top - min(soles)

    # -- kinematics helpers ----------------------------------------------------------------
    def frame_placement(self, limb: str, q: np.ndarray) -> pin.SE3:
        """World placement of a limb's contact frame at configuration ``q``."""
        fid = self.model.getFrameId(self.limbs[limb].frame)
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[fid].copy()

    def contact_points_world(self, limb: str, q: np.ndarray) -> np.ndarray:
        """(k, 3) world contact points of a limb at ``q`` (m): the patch's corners, or a ball
        foot's lowest point (one radius below its centre along world z)."""
        M = self.frame_placement(limb, q)
        L = self.limbs[limb]
        if L.ball_radius:
            return (M.translation - [0.0, 0.0, L.ball_radius])[None]
        return L.contact_points @ M.rotation.T + M.translation

    def com(self, q: np.ndarray) -> np.ndarray:
        """Centre of mass (m, world) at ``q``."""
        return np.array(pin.centerOfMass(self.model, self.data, q))

    def gravity_torques(self, q: np.ndarray) -> np.ndarray:
        """(nv - 6,) generalised gravity ``g(q)`` of the actuated joints, N m (the torques that
        hold the posture in the air; contact forces subtract ``J^T f``)."""
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, q))[6:]

    def point_jacobians(self, limb: str, points: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(k, 3, nv - 6) translation Jacobians of the world ``points`` (k, 3) moving with
        ``limb``'s contact frame at ``q``, over the actuated joints (world axes, m per rad)."""
        fid = self.model.getFrameId(self.limbs[limb].frame)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.framesForwardKinematics(self.model, self.data, q)
        J = pin.getFrameJacobian(self.model, self.data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, 6:]
        origin = self.data.oMf[fid].translation
        out = np.empty((len(points), 3, J.shape[1]))
        for i, p in enumerate(np.asarray(points, float)):
            r = p - origin  # v_p = v_o + w x r = v_o - r x w
            out[i] = J[:3] - pin.skew(r) @ J[3:]
        return out

    @property
    def effort_limits(self) -> np.ndarray:
        """(nv - 6,) the URDF's effort limits of the actuated joints, N m (inf where none)."""
        lim = np.array(self.model.effortLimit[6:], float)
        return np.where((lim > 0) & (lim < 1e300), lim, np.inf)


def _collide_visuals(collision: pin.GeometryModel, visual: pin.GeometryModel, description: RobotDescription) -> None:
    """Copy into ``collision`` the visual geometries of the links the description names in
    ``collision_from_visual`` (pinocchio names them ``<link>_<k>``)."""
    for link in description.collision_from_visual:
        copies = [g for g in visual.geometryObjects if g.name.rsplit("_", 1)[0] == link]
        if not copies:
            raise RobotError(f"robot {description.name}: collision_from_visual: no visual geometry on link {link!r}")
        for g in copies:
            collision.addGeometryObject(g.copy())


def _add_frame(model: pin.Model, limb: LimbDescription) -> None:
    """Add ``limb.frame`` at ``limb.frame_offset`` in ``limb.frame_parent``, turned by
    ``limb.frame_rotation`` (roll, pitch, yaw, degrees)."""
    if not model.existFrame(limb.frame_parent):
        raise RobotError(f"limb {limb.name}: frame_parent {limb.frame_parent!r} not in the model")
    fid = model.getFrameId(limb.frame_parent)
    parent = model.frames[fid]
    turn = pin.rpy.rpyToMatrix(*np.deg2rad(np.asarray(limb.frame_rotation, float)))
    offset = pin.SE3(turn, np.asarray(limb.frame_offset, float))
    model.addFrame(pin.Frame(limb.frame, parent.parentJoint, fid, parent.placement * offset, pin.FrameType.OP_FRAME))
