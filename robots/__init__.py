"""Legged robots for the planner: descriptions, models, limbs, inverse kinematics, collisions.

A robot is a :class:`RobotDescription` (one module per robot: :mod:`robots.talos`, the
HRP-2-like default, and :mod:`robots.g1`) built into a :class:`Robot` by
:func:`load_robot`. World frame, z up, metres, kilograms, radians.
"""

from .collision import CollisionChecker, Obstacle
from .description import LimbDescription, LimbRole, Reachability, RobotDescription
from .errors import RobotError, UnknownRobotError
from .ik import IKOptions, IKResult, Target, holding_target, solve_ik
from .registry import DEFAULT_ROBOT, describe, load_humanoid, load_robot, register_robot, robot_names
from .robot import Limb, Robot

__all__ = [
    "DEFAULT_ROBOT",
    "CollisionChecker",
    "IKOptions",
    "IKResult",
    "Limb",
    "LimbDescription",
    "LimbRole",
    "Obstacle",
    "Reachability",
    "Robot",
    "RobotDescription",
    "RobotError",
    "Target",
    "UnknownRobotError",
    "describe",
    "holding_target",
    "load_humanoid",
    "load_robot",
    "register_robot",
    "robot_names",
    "solve_ik",
]
