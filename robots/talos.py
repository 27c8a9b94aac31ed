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

import numpy as np
import pinocchio as pin

from .assets import robot_file
from .description import LimbDescription, LimbRole, Reachability, RobotDescription
from .urdf_scale import scale_urdf

NAME = "hrp2-like-talos"
LENGTH_SCALE = 0.909
MASS_SCALE = 0.643
#: HRP-2's sole, m (length along the foot x axis, width along y): the equilibrium contact
#: rectangle, separate from the collision geometry.
SOLE_SIZE = (0.24, 0.14)
#: Side of the square contact patch of a hand, m.
HAND_PATCH = 0.03
#: Hand contact frame: from the gripper base frame, along its -z towards the fingertips.
HAND_OFFSET = 0.08 * LENGTH_SCALE
#: The root's height above the soles at the scaled half-sitting, m (0.1 mm).
ROOT_HEIGHT = 0.9265


def scaled_urdf_text() -> str:
    """The Talos URDF scaled to HRP-2's size (``LENGTH_SCALE``, ``MASS_SCALE``), as text."""
    return scale_urdf(robot_file("talos_data", "robots", "talos_reduced.urdf").read_text(), LENGTH_SCALE, MASS_SCALE)


def _half_sitting(model: pin.Model) -> np.ndarray:
    q = np.array(model.referenceConfigurations["half_sitting"], dtype=float)
    q[2] *= LENGTH_SCALE
    return q


def _leg(side: str) -> LimbDescription:
    joints = tuple(f"leg_{side}_{i}_joint" for i in range(1, 7))
    return LimbDescription(f"{side}_leg", LimbRole.FOOT, joints, f"{side}_sole_link", SOLE_SIZE)


def _arm(side: str) -> LimbDescription:
    # contact frame: at the fingers, z axis pointing back towards the wrist (the direction
    # in which a rail pushes a hand that presses on it fingers first)
    joints = tuple(f"arm_{side}_{i}_joint" for i in range(1, 8))
    return LimbDescription(
        f"{side}_arm",
        LimbRole.HAND,
        joints,
        f"{side}_hand_contact",
        (HAND_PATCH, HAND_PATCH),
        frame_parent=f"gripper_{side}_base_link",
        frame_offset=(0.0, 0.0, -HAND_OFFSET),
    )


DESCRIPTION = RobotDescription(
    name=NAME,
    summary=f"HRP-2-like humanoid: Talos (example-robot-data) scaled x{LENGTH_SCALE} in length, x{MASS_SCALE} in mass",
    urdf=scaled_urdf_text,
    reference=_half_sitting,
    limbs=(_leg("left"), _leg("right"), _arm("left"), _arm("right")),
    root_height=ROOT_HEIGHT,
    reachability=Reachability(
        trunk_size=(0.30, 0.40, 0.65), trunk_offset=0.33, hip_offset=(0.0, 0.085, -0.08), leg_reach=0.90
    ),
    srdf=lambda: robot_file("talos_data", "srdf", "talos.srdf"),
)
