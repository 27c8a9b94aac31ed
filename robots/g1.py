"""The Unitree G1 (29 DoF) from example-robot-data: a second, smaller humanoid.

33 kg, about 1.3 m, 6-DoF legs, 3-DoF waist, 7-DoF arms (``g1_29dof_rev_1_0.urdf``, no
SRDF: self-collision pairs on adjacent joints or touching at the reference posture are
dropped by :class:`robots.Robot`). The reference posture bends the knees (hip pitch
-0.25, knee 0.5, ankle pitch -0.25 rad: the soles stay flat) with the elbows at 0.6 rad.

The hands (``*_rubber_hand``, fixed to the wrist yaw link): the URDF's hand frames have
no palm-normal axis, the forearm running along their x. The contact frame is at the
fingertips' pad, ``HAND_REACH`` along that x, turned so that its z axis points back
towards the wrist (``frame_rotation`` pitch -90 degrees: z = -x), as the Talos hand's does:
a rail pushes a hand that presses on it fingers first along that z. The URDF gives the
rubber hands no collision geometry; their visual meshes serve (``collision_from_visual``).

Frames: world, z up, metres. Sole: the four contact spheres of the URDF's ankle-roll
link span x in [-0.05, 0.12] m and y in [-0.03, 0.03] m, 0.035 m below the link origin.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .assets import robot_file
from .description import LimbDescription, LimbRole, Reachability, RobotDescription

NAME = "unitree-g1"
#: The sole rectangle (length along x, width along y), m, and its centre in the
#: ankle-roll link frame (m).
SOLE_SIZE = (0.17, 0.06)
SOLE_CENTRE = (0.035, 0.0, -0.035)
#: The root's height above the soles at the reference posture, m (0.1 mm).
ROOT_HEIGHT = 0.7721
_POSTURE = {"hip_pitch": -0.25, "knee": 0.5, "ankle_pitch": -0.25, "elbow": 0.6}
#: The hand contact frame from ``*_rubber_hand``, along its x (the fingers: the rubber
#: hand's mesh ends 0.131 m out), m.
HAND_REACH = 0.12
#: Side of the square contact patch of a hand, m (as the Talos').
HAND_PATCH = 0.03


def _urdf() -> str:
    return robot_file("g1_description", "urdf", "g1_29dof_rev_1_0.urdf").read_text()


def _standing(model: pin.Model) -> np.ndarray:
    q = pin.neutral(model)
    q[2] = ROOT_HEIGHT
    for side in ("left", "right"):
        for joint, value in _POSTURE.items():
            q[model.joints[model.getJointId(f"{side}_{joint}_joint")].idx_q] = value
    return q


def _leg(side: str) -> LimbDescription:
    joints = tuple(
        f"{side}_{j}_joint" for j in ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
    )
    return LimbDescription(
        f"{side}_leg",
        LimbRole.FOOT,
        joints,
        f"{side}_sole_contact",
        SOLE_SIZE,
        frame_parent=f"{side}_ankle_roll_link",
        frame_offset=SOLE_CENTRE,
    )


def _arm(side: str) -> LimbDescription:
    joints = tuple(
        f"{side}_{j}_joint"
        for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_roll", "wrist_pitch", "wrist_yaw")
    )
    return LimbDescription(
        f"{side}_arm",
        LimbRole.HAND,
        joints,
        f"{side}_hand_contact",
        (HAND_PATCH, HAND_PATCH),
        frame_parent=f"{side}_rubber_hand",
        frame_offset=(HAND_REACH, 0.0, 0.0),
        frame_rotation=(0.0, -90.0, 0.0),
    )


DESCRIPTION = RobotDescription(
    name=NAME,
    summary="Unitree G1 (29 DoF, example-robot-data)",
    urdf=_urdf,
    reference=_standing,
    limbs=(_leg("left"), _leg("right"), _arm("left"), _arm("right")),
    root_height=ROOT_HEIGHT,
    reachability=Reachability(
        trunk_size=(0.22, 0.36, 0.45), trunk_offset=0.33, hip_offset=(0.0, 0.065, -0.10), leg_reach=0.75
    ),
    collision_from_visual=("left_rubber_hand", "right_rubber_hand"),
)
