"""Environments as data: surfaces (oriented boxes, convex polygons, meshes and the faces
extracted from them), start and goal, built-ins, files.

World frame, z up, metres, degrees in files.
"""

from .builtin import BUILTINS, landing_turn, load, ramp, rubble, slope, stairs, stones, turn
from .errors import ScenarioError, UnknownScenarioError
from .extract import Extraction
from .model import MeshRef, PolygonSurface, Pose, Scenario, Surface, from_dict

__all__ = [
    "BUILTINS",
    "Extraction",
    "MeshRef",
    "PolygonSurface",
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
