"""An HRP-2-like humanoid: Talos from example-robot-data scaled to HRP-2's size.

HRP-2 is not public. Talos (``talos_reduced.urdf``, 90.3 kg, 1.69 m at half-sitting) is
the closest shipped humanoid in structure (6-DoF legs, 2-DoF torso, 7-DoF arms, grippers).
Scaled uniformly by ``LENGTH_SCALE = 0.909`` in length and ``MASS_SCALE = 0.643`` in mass
(inertias by mass x length^2, meshes by length) it has HRP-2's published 58 kg and 1.54 m.
Romeo (40.5 kg, 1.36 m) was the other candidate; its half-sitting has no base height.

Frames: world, z up, metres. The reference posture is Talos' ``half_sitting`` with the
base height scaled, soles on z = 0 (within a millimetre).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .assets import robot_file, share_dir
from .urdf_scale import scale_urdf

LENGTH_SCALE = 0.909
MASS_SCALE = 0.643
#: HRP-2's sole, m (length along the foot x axis, width along y): the equilibrium contact
#: rectangle, separate from the collision geometry.
SOLE_SIZE = (0.24, 0.14)
#: Side of the square contact patch of a hand, m.
HAND_PATCH = 0.03
#: Hand contact frame: from the gripper base frame, along its -z towards the fingertips.
HAND_OFFSET = 0.08 * LENGTH_SCALE


@dataclass(frozen=True)
class Limb:
    """A limb the planner moves.

    Attributes:
        name: ``left_leg``, ``right_leg``, ``left_arm``, ``right_arm``.
        kind: ``"foot"`` (surface contact, position and orientation constrained) or
            ``"hand"`` (small patch, position and normal constrained).
        joints: joint names from the root outwards.
        frame: name of the end-effector contact frame (z axis = contact normal, pointing
            out of the robot's sole/palm: the environment pushes along +z of this frame).
        contact_points: (4, 3) contact points in ``frame`` (m).
        idx_q, idx_v: indices of the joints in the configuration / velocity vectors.
        lower, upper: joint limits (rad), in ``joints`` order.
        links: names of the collision geometries carried by the last joint and beyond
            (the end effector), excluded from collision against its own support surface.
    """

    name: str
    kind: str
    joints: tuple[str, ...]
    frame: str
    contact_points: np.ndarray
    idx_q: tuple[int, ...]
    idx_v: tuple[int, ...]
    lower: np.ndarray
    upper: np.ndarray
    links: tuple[str, ...]


def _rectangle(length: float, width: float) -> np.ndarray:
    a, b = length / 2, width / 2
    return np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])


def scaled_urdf_text() -> str:
    """The Talos URDF scaled to HRP-2's size (``LENGTH_SCALE``, ``MASS_SCALE``), as text."""
    return scale_urdf(robot_file("talos_data", "robots", "talos_reduced.urdf").read_text(), LENGTH_SCALE, MASS_SCALE)


class Humanoid:
    """Model, data, collision and visual models, limbs and reference posture.

    Attributes:
        model, data: Pinocchio model (free-flyer root) and data.
        collision_model: coal geometry, SRDF-disabled pairs removed; visual_model.
        mass: kg. height: m (head top above the soles at the reference posture).
        q_ref: reference configuration (scaled half-sitting).
        limbs: dict name -> :class:`Limb`.
    """

    def __init__(self) -> None:
        text = scaled_urdf_text()
        srdf = robot_file("talos_data", "srdf", "talos.srdf")
        model = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
        pkg = [str(share_dir())]
        self.collision_model = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.COLLISION, package_dirs=pkg)
        self.visual_model = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL, package_dirs=pkg)
        self.collision_model.addAllCollisionPairs()
        pin.removeCollisionPairs(model, self.collision_model, str(srdf))
        pin.loadReferenceConfigurations(model, str(srdf))
        q = np.array(model.referenceConfigurations["half_sitting"], dtype=float)
        q[2] *= LENGTH_SCALE
        self._add_hand_frames(model)
        self.model = model
        self.data = model.createData()
        self.q_ref = q
        self.mass = float(sum(inertia.mass for inertia in model.inertias))
        self.limbs = {
            "left_leg": self._limb("left_leg", "foot", "leg_left", 6, "left_sole_link", _rectangle(*SOLE_SIZE)),
            "right_leg": self._limb("right_leg", "foot", "leg_right", 6, "right_sole_link", _rectangle(*SOLE_SIZE)),
            "left_arm": self._limb(
                "left_arm", "hand", "arm_left", 7, "left_hand_contact", _rectangle(HAND_PATCH, HAND_PATCH)
            ),
            "right_arm": self._limb(
                "right_arm", "hand", "arm_right", 7, "right_hand_contact", _rectangle(HAND_PATCH, HAND_PATCH)
            ),
        }
        self.height = self._height(q)
        self.name = "hrp2-like-talos"

    @staticmethod
    def _add_hand_frames(model: pin.Model) -> None:
        for side in ("left", "right"):
            base = model.frames[model.getFrameId(f"gripper_{side}_base_link")]
            # contact frame: at the fingers, z axis pointing back towards the wrist (the
            # direction in which a rail pushes a hand that presses on it fingers first)
            offset = pin.SE3(np.eye(3), np.array([0.0, 0.0, -HAND_OFFSET]))
            frame = pin.Frame(
                f"{side}_hand_contact",
                base.parentJoint,
                base.parentFrame,
                base.placement * offset,
                pin.FrameType.OP_FRAME,
            )
            model.addFrame(frame)

    def _limb(self, name: str, kind: str, prefix: str, n_joints: int, frame: str, points: np.ndarray) -> Limb:
        model = self.model
        joints = tuple(f"{prefix}_{i}_joint" for i in range(1, n_joints + 1))
        ids = [model.getJointId(j) for j in joints]
        if any(i >= model.njoints for i in ids) or not model.existFrame(frame):
            raise RuntimeError(f"limb {name}: joints {joints} or frame {frame} missing from the model")
        idx_q = tuple(int(model.joints[i].idx_q) for i in ids)
        idx_v = tuple(int(model.joints[i].idx_v) for i in ids)
        subtree = set(model.subtrees[ids[-1]])
        links = tuple(g.name for g in self.collision_model.geometryObjects if g.parentJoint in subtree)
        return Limb(
            name=name,
            kind=kind,
            joints=joints,
            frame=frame,
            contact_points=points,
            idx_q=idx_q,
            idx_v=idx_v,
            lower=model.lowerPositionLimit[list(idx_q)].copy(),
            upper=model.upperPositionLimit[list(idx_q)].copy(),
            links=links,
        )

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
        soles = [self.contact_points_world(limb, q)[:, 2].min() for limb in ("left_leg", "right_leg")]
        return top - min(soles)

    # -- kinematics helpers ----------------------------------------------------------------
    def frame_placement(self, limb: str, q: np.ndarray) -> pin.SE3:
        """World placement of a limb's contact frame at configuration ``q``."""
        fid = self.model.getFrameId(self.limbs[limb].frame)
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[fid].copy()

    def contact_points_world(self, limb: str, q: np.ndarray) -> np.ndarray:
        """(4, 3) world contact points of a limb at ``q`` (m)."""
        M = self.frame_placement(limb, q)
        return self.limbs[limb].contact_points @ M.rotation.T + M.translation

    def com(self, q: np.ndarray) -> np.ndarray:
        """Centre of mass (m, world) at ``q``."""
        return np.array(pin.centerOfMass(self.model, self.data, q))


@functools.cache
def load_humanoid() -> Humanoid:
    """The HRP-2-like humanoid (loaded once per process; about 0.7 s)."""
    return Humanoid()
