"""What the planner needs to know about a legged robot, as data.

A :class:`RobotDescription` names the robot, gives its URDF (and SRDF) and reference
posture, lists its limbs with their roles (:class:`LimbRole`) and contact
patches, and gives the volumes of the reachability condition of the root path
(:class:`Reachability`). :class:`robots.Robot` builds a robot from it; nothing else of
the robot is written anywhere in the planner.

Frames: world, z up, metres, kilograms, radians. A limb's contact frame has its z axis
along the contact normal, pointing out of the sole or palm.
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
            plane, m, centred on its origin.
        frame_parent: when given, the contact frame is added to the model at
            ``frame_offset`` (x, y, z, m, in this parent frame, axes parallel to it).
    """

    name: str
    role: LimbRole
    joints: tuple[str, ...]
    frame: str
    patch: tuple[float, float]
    frame_parent: str | None = None
    frame_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise RobotError(f"limb name must be a non-empty string, got {self.name!r}")
        object.__setattr__(self, "role", LimbRole(self.role))
        if not self.joints or not all(isinstance(j, str) for j in self.joints):
            raise RobotError(f"limb {self.name}: joints must be a non-empty tuple of names, got {self.joints!r}")
        if len(self.patch) != 2 or not all(_positive(x) for x in self.patch):
            raise RobotError(f"limb {self.name}: patch must be (length, width) > 0 m, got {self.patch!r}")

    def contact_points(self) -> np.ndarray:
        """(4, 3) corners of the patch in the contact frame, m (counter-clockwise about z)."""
        a, b = self.patch[0] / 2, self.patch[1] / 2
        return np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])


@dataclass(frozen=True)
class Reachability:
    """The root path's reachability condition (Tonneau et al.): the trunk volume must be
    free of the environment and each leg's reachable volume must meet a support.

    Attributes:
        trunk_size: (x, y, z) full extents of a box around torso and head, m (root frame).
        trunk_offset: height of the box centre above the root, m.
        hip_offset: the left hip from the root, m (root frame; mirrored in y for the right).
        leg_reach: radius of a leg's reachable volume around its hip, m.
    """

    trunk_size: tuple[float, float, float]
    trunk_offset: float
    hip_offset: tuple[float, float, float]
    leg_reach: float

    def __post_init__(self) -> None:
        if len(self.trunk_size) != 3 or not all(_positive(x) for x in self.trunk_size):
            raise RobotError(f"reachability.trunk_size must be 3 numbers > 0 (m), got {self.trunk_size!r}")
        if len(self.hip_offset) != 3 or not all(math.isfinite(x) for x in self.hip_offset):
            raise RobotError(f"reachability.hip_offset must be 3 finite numbers (m), got {self.hip_offset!r}")
        if not _positive(self.leg_reach):
            raise RobotError(f"reachability.leg_reach must be > 0 (m), got {self.leg_reach!r}")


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
    """

    name: str
    summary: str
    urdf: Callable[[], str]
    reference: Callable[[pin.Model], np.ndarray]
    limbs: tuple[LimbDescription, ...]
    root_height: float
    reachability: Reachability
    srdf: Callable[[], object] | None = None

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


def _positive(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0
