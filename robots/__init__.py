"""The HRP-2-like humanoid: model, limbs, inverse kinematics and collision checks.

World frame, z up, metres, kilograms, radians.
"""

from .collision import CollisionChecker, Obstacle
from .humanoid import HAND_PATCH, LENGTH_SCALE, MASS_SCALE, SOLE_SIZE, Humanoid, Limb, load_humanoid
from .ik import IKOptions, IKResult, Target, solve_ik

__all__ = [
    "HAND_PATCH",
    "LENGTH_SCALE",
    "MASS_SCALE",
    "SOLE_SIZE",
    "CollisionChecker",
    "Humanoid",
    "IKOptions",
    "IKResult",
    "Limb",
    "Obstacle",
    "Target",
    "load_humanoid",
    "solve_ik",
]
