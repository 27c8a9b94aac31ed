"""Environments as data: surfaces (oriented boxes), start and goal, built-ins, files.

World frame, z up, metres, degrees in files.
"""

from .builtin import BUILTINS, landing_turn, load, ramp, rubble, slope, stairs, stones, turn
from .errors import ScenarioError, UnknownScenarioError
from .model import Pose, Scenario, Surface, from_dict

__all__ = [
    "BUILTINS",
    "Pose",
    "Scenario",
    "ScenarioError",
    "Surface",
    "UnknownScenarioError",
    "from_dict",
    "landing_turn",
    "load",
    "ramp",
    "rubble",
    "slope",
    "stairs",
    "stones",
    "turn",
]
