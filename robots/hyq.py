"""HyQ (IIT) from example-robot-data: a quadruped with ball feet.

Why HyQ: it is the quadruped the paper's planner (hpp-rbprm) was shown on, crossing
rubble next to HRP-2; its URDF has real joint limits and efforts (150 N m per joint), which
a torque-aware test needs, where ANYmal B's in example-robot-data has +-9.42 rad on every
joint; and it is big enough for the built-in stairs' 0.15 m steps (legs 2 x 0.35 m, hips
0.58 m above the ground). Solo-12 is too small for them.

87 kg, ``hyq_no_sensors.urdf`` and its SRDF (self-collision pairs, the ``standing``
posture). Four 3-DoF legs (hip abduction, hip flexion, knee), each ending in a ball of
radius 0.02175 m: the contact is that ball's lowest point (:class:`LimbDescription`'s
``ball_radius``). The reference posture is the SRDF's ``standing`` (hips abducted 0.2 rad:
feet at x +-0.371, y +-0.324 m) with the base raised so that the balls touch z = 0.

Frames: world, z up, metres. Legs ``lf``, ``rf``, ``lh``, ``rh``: left/right, front/hind.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .assets import robot_file
from .description import LimbDescription, LimbRole, Reachability, RobotDescription

NAME = "hyq"
#: The foot ball's radius, m (the URDF's collision sphere of ``*_foot``).
FOOT_RADIUS = 0.02175
#: The SRDF's ``standing`` base height puts the balls' centres on z = 0; the root's height
#: above the ground (the balls' lowest points), m.
ROOT_HEIGHT = 0.59925
#: The hips (hip abduction axes) from the root, m (root frame), in limb order.
HIPS = ((0.3735, 0.207, 0.0), (0.3735, -0.207, 0.0), (-0.3735, 0.207, 0.0), (-0.3735, -0.207, 0.0))
LEGS = ("lf", "rf", "lh", "rh")


def _urdf() -> str:
    return robot_file("hyq_description", "robots", "hyq_no_sensors.urdf").read_text()


def _standing(model: pin.Model) -> np.ndarray:
    q = np.array(model.referenceConfigurations["standing"], dtype=float)
    q[2] = ROOT_HEIGHT
    return q


def _leg(leg: str) -> LimbDescription:
    joints = tuple(f"{leg}_{j}_joint" for j in ("haa", "hfe", "kfe"))
    return LimbDescription(f"{leg}_leg", LimbRole.FOOT, joints, f"{leg}_foot", ball_radius=FOOT_RADIUS)


DESCRIPTION = RobotDescription(
    name=NAME,
    summary="HyQ quadruped (IIT, example-robot-data), 87 kg, ball feet",
    urdf=_urdf,
    reference=_standing,
    limbs=tuple(_leg(leg) for leg in LEGS),
    root_height=ROOT_HEIGHT,
    reachability=Reachability(
        trunk_size=(1.29, 0.60, 0.37), trunk_offset=0.083, hip_offset=HIPS[0], leg_reach=0.75, hips=HIPS
    ),
    srdf=lambda: robot_file("hyq_description", "srdf", "hyq.srdf"),
    feet_at_offsets=True,
)
