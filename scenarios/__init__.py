"""Environments as data: surfaces (oriented boxes, convex polygons, meshes and the faces
extracted from them), start and goal, built-ins, files.

World frame, z up, metres, degrees in files.
"""

from pathlib import Path

from .builtin import landing_turn, ramp, rubble, slope, stairs, stones, turn
from .errors import ScenarioError, UnknownScenarioError
from .extract import Extraction
from .model import MeshRef, PolygonSurface, Pose, Scenario, Surface, from_dict
from .registry import BUILTINS, load

#: The public hpp-environments scenes shipped with the package (BSD-2-Clause): their URDFs
#: under ``urdf/multicontact/``, meshes under ``meshes/multicontact/``.
SCENES = Path(__file__).parent / "data" / "hpp-environments"

__all__ = [
    "BUILTINS",
    "SCENES",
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
