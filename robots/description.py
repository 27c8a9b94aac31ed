"""What the planner needs to know about a legged robot, as data.

A :class:`RobotDescription` names the robot, gives its URDF (and SRDF) and reference
posture, lists its limbs with their roles (:class:`LimbRole`) and contact
patches, and gives the volumes of the reachability condition of the root path
(:class:`Reachability`). :class:`robots.Robot` builds a robot from it; nothing else of
the robot is written anywhere in the planner.

Frames: world, z up, metres, kilograms, radians. A limb's contact frame has its z axis
along the contact normal, pointing out of the sole or palm. A ball foot (a quadruped's) has
no such axis: its frame is the ball's centre, and its contact is the ball's lowest point
along the surface's normal.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import RobotError


class LimbRole(str, enum.Enum):
    """What a limb's contact is: a ``FOOT`` (surface contact: position and orientation of
    the sole constrained) or a ``HAND`` (small patch: position and normal constrained)."""

    FOOT = "foot"
    HAND = "hand"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class LimbDescription:
    """One limb the planner moves.

    Attributes:
        name: the limb's name (``left_leg``, ``right_arm``, ...).
        role: :class:`LimbRole`.
        joints: joint names from the root outwards.
        frame: name of the contact frame (in the model, or added by ``frame_offset``).
        patch: (length, width) of the rectangular contact patch in the frame's x-y
            plane, m, centred on its origin (None for a ball foot).
        ball_radius: when given (m, > 0), the limb touches as a ball of this radius centred
            on the contact frame's origin, instead of a patch: one contact point, the
            ball's lowest point along the surface normal, and the IK places the frame's
            position only (a 3-DoF leg cannot orient its foot). Exactly one of ``patch``
            and ``ball_radius`` is given.
        frame_parent: when given, the contact frame is added to the model at
            ``frame_offset`` (x, y, z, m, in this parent frame), turned by
            ``frame_rotation`` (roll, pitch, yaw about the parent's fixed x, y, z axes,
            degrees; default none: axes parallel to the parent's): for a hand whose frames
            have no palm-normal axis (the G1's).
    """

    name: str
    role: LimbRole
    joints: tuple[str, ...]
    frame: str
    patch: tuple[float, float] | None = None
    frame_parent: str | None = None
    frame_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ball_radius: float | None = None
    frame_rotation: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise RobotError(f"limb name must be a non-empty string, got {self.name!r}")
        object.__setattr__(self, "role", LimbRole(self.role))
        if not self.joints or not all(isinstance(j, str) for j in self.joints):
            raise RobotError(f"limb {self.name}: joints must be a non-empty tuple of names, got {self.joints!r}")
        if len(self.frame_rotation) != 3 or not all(math.isfinite(x) for x in self.frame_rotation):
            raise RobotError(f"limb {self.name}: frame_rotation must be 3 finite angles, deg: {self.frame_rotation!r}")
        if self.frame_parent is None and any(self.frame_rotation):
            raise RobotError(f"limb {self.name}: frame_rotation needs frame_parent (the frame it turns)")
        if (self.patch is None) == (self.ball_radius is None):
            raise RobotError(f"limb {self.name}: give exactly one of patch (length, width) and ball_radius (m)")
        if self.ball_radius is not None:
            if not _positive(self.ball_radius):
                raise RobotError(f"limb {self.name}: ball_radius must be > 0 (m), got {self.ball_radius!r}")
            if self.role is not LimbRole.FOOT:
                raise RobotError(f"limb {self.name}: a ball_radius is for a foot, not a {self.role}")
        elif len(self.patch) != 2 or not all(_positive(x) for x in self.patch):
            raise RobotError(f"limb {self.name}: patch must be (length, width) > 0 m, got {self.patch!r}")

    def contact_points(self) -> np.ndarray:
        """The contact points in the contact frame, m: the patch's (4, 3) corners
        (counter-clockwise about z), or the (1, 3) contact point of a ball foot (its frame's
        axes being the surface's, the point is one radius below the centre)."""
        if self.ball_radius is not None:
            return np.array([[0.0, 0.0, 0.0]])
        a, b = self.patch[0] / 2, self.patch[1] / 2
        return np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])


@dataclass(frozen=True)
class Reachability:
    """The root path's reachability condition (Tonneau et al.): the trunk volume must be
    free of the environment and each leg's reachable volume must meet a support.

    Attributes:
        trunk_size: (x, y, z) full extents of a box around torso and head, m (root frame).
        trunk_offset: height of the box centre above the root, m.
        hip_offset: the left hip from the root, m (root frame; mirrored in y for the right):
            a biped's two hips.
        leg_reach: radius of a leg's reachable volume around its hip, m.
        hips: every leg's hip from the root, m (root frame), one per foot limb in the
            description's order; when given it replaces ``hip_offset``'s mirrored pair
            (a quadruped's four hips).
    """

    trunk_size: tuple[float, float, float]
    trunk_offset: float
    hip_offset: tuple[float, float, float]
    leg_reach: float
    hips: tuple[tuple[float, float, float], ...] | None = None

    def __post_init__(self) -> None:
        if len(self.trunk_size) != 3 or not all(_positive(x) for x in self.trunk_size):
            raise RobotError(f"reachability.trunk_size must be 3 numbers > 0 (m), got {self.trunk_size!r}")
        if len(self.hip_offset) != 3 or not all(math.isfinite(x) for x in self.hip_offset):
            raise RobotError(f"reachability.hip_offset must be 3 finite numbers (m), got {self.hip_offset!r}")
        if not _positive(self.leg_reach):
            raise RobotError(f"reachability.leg_reach must be > 0 (m), got {self.leg_reach!r}")
        if self.hips is not None:
            if not self.hips or not all(len(h) == 3 and all(math.isfinite(x) for x in h) for h in self.hips):
                raise RobotError(f"reachability.hips must be (x, y, z) triples of finite m, got {self.hips!r}")
            object.__setattr__(self, "hips", tuple(tuple(float(x) for x in h) for h in self.hips))

    def hip_offsets(self) -> np.ndarray:
        """(n, 3) the hips from the root, m (root frame): ``hips``, or ``hip_offset`` and its
        mirror in y (left, right)."""
        if self.hips is not None:
            return np.array(self.hips, dtype=float)
        return np.array(self.hip_offset, dtype=float) * np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 1.0]])


@dataclass(frozen=True)
class RobotDescription:
    """A legged robot for the planner.

    Attributes:
        name: registry key, written into plan files.
        summary: one line for people (what the robot is, its source).
        urdf: returns the URDF text (``package://`` paths resolved in example-robot-data's
            share folder); read once per process.
        reference: returns the reference configuration given the built model (contact
            frames added; the SRDF's reference configurations loaded): the posture the
            planner starts from, soles on z = 0.
        limbs: the limbs, feet first (the planner's default limb order).
        root_height: the root's height above the soles at the reference posture, m: the
            planner stands the robot at this height above a scenario's ground.
        reachability: :class:`Reachability` of the root path.
        srdf: returns the SRDF path (self-collision pairs to drop, reference postures), or
            None: then pairs of geometries on the same or adjacent joints, and pairs in
            contact at the reference posture, are dropped.
        collision_from_visual: links whose visual meshes also serve as their collision
            geometry, for a URDF that gives them none (the G1's rubber hands): a hand
            without one would pass through what it should not touch.
        feet_at_offsets: each foot is placed relative to its own offset from the root at
            the reference posture: its preferred landing is that offset ahead of the key
            pose, the foot lagging most behind its offset moves first, and its goal is its
            place at the goal pose (the goal's xy plus the offset turned to the goal's
            heading). For a robot whose feet stand far from its root (a quadruped's, 0.5 m).
            Default False: a biped's feet are placed relative to the root's vertical (their
            lateral offsets aside), and both feet's goal is the goal's xy.
    """

    name: str
    summary: str
    urdf: Callable[[], str]
    reference: Callable[[pin.Model], np.ndarray]
    limbs: tuple[LimbDescription, ...]
    root_height: float
    reachability: Reachability
    srdf: Callable[[], object] | None = None
    feet_at_offsets: bool = False
    collision_from_visual: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise RobotError(f"robot name must be a non-empty string, got {self.name!r}")
        names = [limb.name for limb in self.limbs]
        if len(set(names)) != len(names):
            raise RobotError(f"robot {self.name}: limb names must be unique, got {names}")
        if sum(limb.role is LimbRole.FOOT for limb in self.limbs) < 2:
            raise RobotError(f"robot {self.name}: needs at least two limbs with role FOOT, got {names}")
        if not _positive(self.root_height):
            raise RobotError(f"robot {self.name}: root_height must be > 0 (m), got {self.root_height!r}")
        feet = sum(limb.role is LimbRole.FOOT for limb in self.limbs)
        hips = self.reachability.hips
        if hips is not None and len(hips) != feet:
            raise RobotError(f"robot {self.name}: reachability.hips must give one hip per foot ({feet}): {len(hips)}")
        if hips is None and feet != 2:
            raise RobotError(f"robot {self.name}: with {feet} feet, reachability.hips must give each foot's hip")


def _positive(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0
