"""Environments as data: oriented-box surfaces, start and goal, parameters.

File format (JSON, ``format = "robust-equilibrium-scenario"``, ``version = 1``)::

    {
      "format": "robust-equilibrium-scenario", "version": 1,
      "name": "rubble", "description": "...",
      "parameters": {"generators": 8, "e_max": 12.0},      # suggested equilibrium settings
      "start": {"position": [x, y, z], "yaw_deg": 0.0},      # root pose, m / degrees
      "goal":  {"position": [x, y, z], "yaw_deg": 0.0},
      "surfaces": [
        {"label": "block_0_1", "kind": "block", "center": [x, y, z], "size": [lx, ly, lz],
         "rpy_deg": [roll, pitch, yaw], "mu": 0.5, "color": [r, g, b]}
      ]
    }

Units: metres, degrees, colours in [0, 1]. A surface is a box (``size`` its full
extents along its own axes, rotation ``Rz(yaw) Ry(pitch) Rx(roll)``); its contact face is
the top face (local +z), whose outward normal is the contact normal. Every field is
required except ``description`` and ``parameters``; unknown keys are errors.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from .errors import ScenarioError
from .rules import Choice, Document, Field, Invalid, ListOf, Number, Object, String, Vector, check_value, unique

FORMAT = "robust-equilibrium-scenario"
VERSION = 1
KINDS = ("ground", "block", "step", "landing", "handrail", "post", "slope", "stone")
#: When a planner's hands make contacts (the planner's ``hand_policy``).
HAND_POLICIES = ("never", "needed", "reachable")
#: Parameters a scenario may suggest; values are numbers, but ``hand_policy``: a string.
PARAMETERS = {
    "generators": "generators per linearised friction cone (integer >= 3)",
    "e_max": "robust contact-force error bound, N (>= 0; 0: the planner plans non-robustly)",
    "root_height": "height of the start and goal poses above the support surface under them, m",
    "hand_policy": f"when the hands make contacts, one of {', '.join(HAND_POLICIES)}",
    "hand_min_normal_z": "hands may touch faces whose normal has z >= this, in [-1, 1] (0 or less: walls too)",
    "hazard_deg": "a foot on a surface inclined more than this, degrees, is on a hazard (the rubble's red blocks)",
}
#: What each parameter means when a scenario does not give it (the one home of these
#: defaults: the planner's settings and options read them; the schema and
#: ``python -m scenarios show`` print them).
PARAMETER_DEFAULTS = {
    "generators": 4,
    "e_max": 0.0,
    "root_height": 0.9,
    "hand_policy": "needed",
    "hand_min_normal_z": 0.4,
    "hazard_deg": None,  # no hazard
}
#: The ``root_height`` of a scenario that gives none (m).
DEFAULT_ROOT_HEIGHT = PARAMETER_DEFAULTS["root_height"]

# -- the format, declared once: files read from disk and values built in code ---------------
_POSITIVE = Number(lo=0, lo_open=True)
_UNIQUE_LABELS = unique("surfaces", "label")
SURFACE_RULE = Object(
    {
        "label": Field(String(description="unique name of the surface")),
        "kind": Field(Choice(KINDS)),
        "center": Field(Vector(3, description="box centre, m (world)")),
        "size": Field(Vector(3, _POSITIVE, description="full extents along the box axes, m")),
        "rpy_deg": Field(Vector(3, description="roll, pitch, yaw, degrees: R = Rz(yaw) Ry(pitch) Rx(roll)")),
        "mu": Field(Number(lo=0, lo_open=True, description="friction coefficient of the top face")),
        "color": Field(Vector(3, Number(0.0, 1.0), description="RGB in [0, 1]")),
    },
    description="an oriented box whose top face (local +z) supports contacts",
)
POSE_RULE = Object(
    {
        "position": Field(Vector(3, description="root position, m (world)")),
        "yaw_deg": Field(Number(description="heading about z, degrees"), required=False, default=0.0),
    }
)
_PARAMETER_RULES = {
    "generators": Number(lo=3, integer=True),
    "e_max": Number(lo=0.0),
    "root_height": Number(lo=0.0),
    "hand_policy": Choice(HAND_POLICIES),
    "hand_min_normal_z": Number(-1.0, 1.0),
    "hazard_deg": Number(0.0, 90.0),
}
PARAMETERS_RULE = Object(
    {
        k: Field(
            dataclasses.replace(r, description=f"{PARAMETERS[k]}; default {PARAMETER_DEFAULTS[k]!r}"), required=False
        )
        for k, r in _PARAMETER_RULES.items()
    },
    unknown="parameter",
    description="suggested planner and equilibrium settings",
)
SCENARIO_FORMAT = Document(
    FORMAT,
    VERSION,
    Object(
        {
            "name": Field(String()),
            "description": Field(String(empty=True), required=False, default=""),
            "parameters": Field(PARAMETERS_RULE, required=False),
            "start": Field(POSE_RULE),
            "goal": Field(POSE_RULE),
            "surfaces": Field(ListOf(SURFACE_RULE, nonempty=True, noun="surfaces")),
        },
        checks=(_UNIQUE_LABELS,),
    ),
    ScenarioError,
    description="an environment for the planner: oriented-box surfaces, start and goal root poses",
)


def rotation_rpy_deg(rpy_deg) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` from ``(roll, pitch, yaw)`` in degrees (scipy's
    intrinsic z-y-x Euler angles)."""
    roll, pitch, yaw = (float(v) for v in rpy_deg)
    return Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True).as_matrix()


def rpy_deg_of(R) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` in degrees of a rotation matrix: the inverse of
    :func:`rotation_rpy_deg`."""
    yaw, pitch, roll = Rotation.from_matrix(np.asarray(R, float)).as_euler("ZYX", degrees=True)
    return float(roll), float(pitch), float(yaw)


def boxes_overlap(c1, R1, h1, c2, R2, h2, tol: float = 0.0) -> bool:
    """True when two oriented boxes (centres ``c``, rotations ``R`` whose columns are the
    box axes, half extents ``h``; m, world) overlap by more than ``tol`` along every one of
    the 15 separating axes (face normals of both and their cross products)."""
    R1, R2 = np.asarray(R1, float), np.asarray(R2, float)
    h1, h2 = np.asarray(h1, float), np.asarray(h2, float)
    t = np.asarray(c2, float) - np.asarray(c1, float)
    axes = [R1[:, i] for i in range(3)] + [R2[:, i] for i in range(3)]
    for i in range(3):
        for j in range(3):
            a = np.cross(R1[:, i], R2[:, j])
            n = np.linalg.norm(a)
            if n > 1e-9:
                axes.append(a / n)
    for a in axes:
        r1 = np.abs(R1.T @ a) @ h1
        r2 = np.abs(R2.T @ a) @ h2
        if abs(t @ a) >= r1 + r2 - tol:
            return False
    return True


@dataclass(frozen=True)
class Surface:
    """An oriented box whose top face can support contacts.

    Attributes:
        label: unique name. kind: one of ``KINDS``.
        center: (3,) m. size: (3,) full extents, m, > 0. rpy_deg: (3,) degrees.
        mu: friction coefficient (> 0). color: (3,) RGB in [0, 1].
    """

    label: str
    kind: str
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    rpy_deg: tuple[float, float, float]
    mu: float
    color: tuple[float, float, float]

    def __post_init__(self) -> None:
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for name, value in check_value(SURFACE_RULE, values, ScenarioError, f"surface {self.label!r}").items():
            object.__setattr__(self, name, value)

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """World orientation of the box (read-only, computed once)."""
        R = rotation_rpy_deg(self.rpy_deg)
        R.setflags(write=False)
        return R

    @property
    def normal(self) -> np.ndarray:
        """Outward unit normal of the top face (world)."""
        return self.rotation[:, 2]

    @property
    def inclination_deg(self) -> float:
        """Angle between the top-face normal and the vertical, degrees."""
        return float(np.degrees(np.arccos(np.clip(self.normal[2], -1.0, 1.0))))

    @property
    def top_center(self) -> np.ndarray:
        return np.asarray(self.center) + self.rotation @ np.array([0.0, 0.0, self.size[2] / 2])

    @property
    def top_corners(self) -> np.ndarray:
        """(4, 3) corners of the top face (world, m), counter-clockwise about its normal."""
        hx, hy = self.size[0] / 2, self.size[1] / 2
        local = np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])
        return local @ self.rotation.T + self.top_center

    @property
    def corners(self) -> np.ndarray:
        """(8, 3) corners of the whole box (world, m)."""
        signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
        return (signs * np.asarray(self.size) / 2) @ self.rotation.T + np.asarray(self.center)

    def closest_point(self, point) -> tuple[np.ndarray, np.ndarray]:
        """Closest point of the top face to ``point`` (m, world) and the face normal."""
        R = self.rotation
        local = R.T @ (np.asarray(point, float) - self.top_center)
        half = np.asarray(self.size[:2]) / 2
        local = np.array([np.clip(local[0], -half[0], half[0]), np.clip(local[1], -half[1], half[1]), 0.0])
        return self.top_center + R @ local, R[:, 2]

    def distance(self, point) -> float:
        """Distance (m) from ``point`` to the top face."""
        return float(np.linalg.norm(self.closest_point(point)[0] - np.asarray(point, float)))

    def contains(self, point, tol: float = 1e-3, margin: float = 0.0) -> bool:
        """True when ``point`` lies on the top face within ``tol`` (m), ``margin`` inside its edges."""
        R = self.rotation
        local = R.T @ (np.asarray(point, float) - self.top_center)
        half = np.asarray(self.size[:2]) / 2 - margin
        return bool(abs(local[2]) <= tol and np.all(np.abs(local[:2]) <= half + tol))

    def transform(self) -> np.ndarray:
        """4x4 homogeneous world transform of the box centre."""
        T = np.eye(4)
        T[:3, :3] = self.rotation
        T[:3, 3] = self.center
        return T

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "kind": self.kind,
            "center": list(self.center),
            "size": list(self.size),
            "rpy_deg": list(self.rpy_deg),
            "mu": self.mu,
            "color": list(self.color),
        }


@dataclass(frozen=True)
class Pose:
    """A root pose: position (m) and heading (degrees about z)."""

    position: tuple[float, float, float]
    yaw_deg: float = 0.0

    def __post_init__(self) -> None:
        values = check_value(POSE_RULE, {"position": self.position, "yaw_deg": self.yaw_deg}, ScenarioError, "pose")
        object.__setattr__(self, "position", values["position"])
        object.__setattr__(self, "yaw_deg", values["yaw_deg"])

    def to_dict(self) -> dict:
        return {"position": list(self.position), "yaw_deg": self.yaw_deg}


@dataclass(frozen=True)
class Scenario:
    """An environment: surfaces, start and goal root poses, suggested parameters."""

    name: str
    surfaces: tuple[Surface, ...]
    start: Pose
    goal: Pose
    parameters: dict[str, float | str] = field(default_factory=dict)
    description: str = ""

    def __post_init__(self) -> None:
        what = f"scenario {self.name!r}"
        check_value(String(), self.name, ScenarioError, what, "name")
        check_value(String(empty=True), self.description, ScenarioError, what, "description")
        surfaces = self.surfaces
        if not isinstance(surfaces, (tuple, list)) or not surfaces or not all(isinstance(s, Surface) for s in surfaces):
            raise ScenarioError(f"{what}: surfaces: expected a non-empty tuple of Surface")
        for name, pose in (("start", self.start), ("goal", self.goal)):
            if not isinstance(pose, Pose):
                raise ScenarioError(f"{what}: {name}: expected a Pose")
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        params = check_value(PARAMETERS_RULE, self.parameters, ScenarioError, what, "parameters")
        object.__setattr__(self, "parameters", params)
        try:
            _UNIQUE_LABELS({"surfaces": [{"label": s.label} for s in self.surfaces]})
        except Invalid as exc:
            raise ScenarioError(f"{what}: {exc}") from None

    @property
    def hazard_deg(self) -> float | None:
        """The hazard inclination (degrees, ``parameters["hazard_deg"]``), or None: no hazard."""
        value = self.parameters.get("hazard_deg")
        return None if value is None else float(value)

    @property
    def hazards(self) -> frozenset[str]:
        """Labels of the surfaces inclined more than :attr:`hazard_deg` (empty without one):
        a foot placed there is on a hazard; hands on them are not counted."""
        h = self.hazard_deg
        return frozenset() if h is None else frozenset(s.label for s in self.surfaces if s.inclination_deg > h)

    @property
    def root_height(self) -> float:
        """Height (m) of the start and goal poses above the surface under them
        (``parameters["root_height"]``, :data:`DEFAULT_ROOT_HEIGHT` when not given)."""
        return float(self.parameters.get("root_height", DEFAULT_ROOT_HEIGHT))

    # -- queries the planner needs -----------------------------------------------------------
    def surface(self, label: str) -> Surface:
        for s in self.surfaces:
            if s.label == label:
                return s
        raise KeyError(f"no surface {label!r} in scenario {self.name!r}")

    def contact_surfaces(self, min_normal_z: float = 0.0) -> tuple[Surface, ...]:
        """Surfaces whose top-face normal has z >= ``min_normal_z`` (posts excluded)."""
        return tuple(s for s in self.surfaces if s.kind != "post" and s.normal[2] >= min_normal_z)

    def surfaces_near(self, point, radius: float, min_normal_z: float = 0.0) -> list[Surface]:
        """Contact surfaces whose top face is within ``radius`` (m) of ``point``, nearest first."""
        near = [(s.distance(point), s) for s in self.contact_surfaces(min_normal_z)]
        return [s for d, s in sorted(near, key=lambda t: t[0]) if d <= radius]

    def surface_at(self, point, tol: float = 1e-3) -> Surface | None:
        """The surface whose top face holds ``point`` within ``tol`` (m), or None."""
        hits = [s for s in self.contact_surfaces(-1.0) if s.contains(point, tol)]
        return min(hits, key=lambda s: s.distance(point)) if hits else None

    def boxes_overlapping(self, center, rotation, half, exclude: tuple[str, ...] = (), tol: float = 0.0) -> list[str]:
        """Labels of the surfaces (boxes) other than ``exclude`` that the oriented box
        (``center``, ``rotation`` columns = its axes, ``half`` extents; m, world) overlaps
        by more than ``tol`` (m)."""
        out = []
        for s in self.surfaces:
            if s.label in exclude:
                continue
            if boxes_overlap(center, rotation, half, s.center, s.rotation, np.asarray(s.size) / 2, tol):
                out.append(s.label)
        return out

    def with_friction(self, mu: float) -> Scenario:
        """The same scenario with every surface's friction coefficient set to ``mu`` (> 0).

        The geometry (including a seeded layout) is unchanged: a friction sweep compares
        plans on the same ground."""
        if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not (math.isfinite(mu) and mu > 0):
            raise ScenarioError(f"with_friction: mu must be a finite number > 0, got {mu!r}")
        return dataclasses.replace(self, surfaces=tuple(dataclasses.replace(s, mu=float(mu)) for s in self.surfaces))

    # -- files --------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {
            **SCENARIO_FORMAT.header(),
            "name": self.name,
            "description": self.description,
            "parameters": dict(self.parameters),
            "start": self.start.to_dict(),
            "goal": self.goal.to_dict(),
            "surfaces": [s.to_dict() for s in self.surfaces],
        }

    def save(self, path: str | os.PathLike) -> Path:
        """Write the scenario as JSON, atomically (temporary file, then rename)."""
        return SCENARIO_FORMAT.write(path, self.to_dict(), indent=1)

    @staticmethod
    def load(path: str | os.PathLike) -> Scenario:
        """Read and validate a scenario file (``ScenarioError`` names file, field, expectation)."""
        return build_scenario(SCENARIO_FORMAT.read(path))


def from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a parsed scenario document and build the :class:`Scenario`."""
    return build_scenario(SCENARIO_FORMAT.check(data, source))


def build_scenario(doc: dict) -> Scenario:
    """The :class:`Scenario` of a document checked by :data:`SCENARIO_FORMAT`."""
    return Scenario(
        doc["name"],
        tuple(Surface(**s) for s in doc["surfaces"]),
        Pose(**doc["start"]),
        Pose(**doc["goal"]),
        doc.get("parameters", {}),
        doc["description"],
    )
