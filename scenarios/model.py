"""Environments as data: surfaces (boxes, convex polygons, meshes), start and goal, parameters.

File format (JSON, ``format = "robust-equilibrium-scenario"``, ``version = 1``)::

    {
      "format": "robust-equilibrium-scenario", "version": 1,
      "name": "rubble", "description": "...",
      "parameters": {"generators": 8, "e_max": 12.0},      # suggested equilibrium settings
      "start": {"position": [x, y, z], "yaw_deg": 0.0},      # root pose, m / degrees
      "goal":  {"position": [x, y, z], "yaw_deg": 0.0},
      "surfaces": [                                          # boxes
        {"label": "block_0_1", "kind": "block", "center": [x, y, z], "size": [lx, ly, lz],
         "rpy_deg": [roll, pitch, yaw], "mu": 0.5, "color": [r, g, b]}
      ],
      "polygons": [                                          # planar convex polygons
        {"label": "pad", "kind": "ground", "vertices": [[x, y, z], ...], "mu": 0.6,
         "color": [r, g, b], "thickness": 0.05}
      ],
      "meshes": [                                            # obstacles and extracted faces
        {"label": "stairs", "file": "stairs.urdf", "position": [x, y, z], "rpy_deg": [...],
         "scale": 1.0, "mu": 0.5, "color": [r, g, b], "extraction": {"walls": false, ...}}
      ]
    }

Units: metres, degrees, colours in [0, 1]. A box surface has ``size`` its full extents
along its own axes and rotation ``Rz(yaw) Ry(pitch) Rx(roll)``; its contact face is the top
face (local +z), whose outward normal is the contact normal. A polygon's corners run
counter-clockwise about its outward normal; ``thickness`` (default 0.05 m) is the slab under
it that the planner collides with. A mesh is a ``file`` (.stl, .obj, .dae, .urdf: relative
to the scenario file, absolute, or ``package://``) or ``vertices`` and ``faces`` inline; its
contact faces are extracted on reading (:mod:`scenarios.extract`), never written. At least
one of the three lists holds something; ``description``, ``parameters`` and the lists are
optional, unknown keys are errors.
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

from . import geometry
from .errors import ScenarioError
from .extract import EXTRACTION_RULE, Extraction, extract
from .meshes import check_mesh
from .rules import (
    Array,
    Choice,
    Document,
    Field,
    Invalid,
    ListOf,
    Number,
    Object,
    String,
    Vector,
    check_value,
    unique,
)

FORMAT = "robust-equilibrium-scenario"
VERSION = 1
KINDS = ("ground", "block", "step", "landing", "handrail", "post", "slope", "stone", "face", "wall")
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


def _UNIQUE_LABELS(doc: dict) -> None:
    """Labels are unique across boxes, polygons and meshes."""
    entries = [{"label": e["label"]} for key in ("surfaces", "polygons", "meshes") for e in doc.get(key, ())]
    unique("surfaces", "label")({"surfaces": entries})


def _SOMETHING_TO_STAND_ON(doc: dict) -> None:
    if not any(doc.get(key) for key in ("surfaces", "polygons", "meshes")):
        raise Invalid("surfaces", "expected at least one surface (boxes in surfaces, polygons or meshes)")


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
#: Depth of the slab under a polygon surface of the scenario's own, m (0: the face alone).
DEFAULT_THICKNESS = 0.05
POLYGON_RULE = Object(
    {
        "label": Field(String(description="unique name of the surface")),
        "kind": Field(Choice(KINDS)),
        "vertices": Field(
            Array((-1, 3), description="corners, m (world): planar, convex, counter-clockwise about the normal")
        ),
        "mu": Field(Number(lo=0, lo_open=True, description="friction coefficient of the face")),
        "color": Field(Vector(3, Number(0.0, 1.0), description="RGB in [0, 1]")),
        "thickness": Field(
            Number(lo=0.0, description="depth of the solid slab under the face, m (0: the face alone)"),
            required=False,
            default=DEFAULT_THICKNESS,
        ),
    },
    description="a planar convex polygon that supports contacts (its outward normal: counter-clockwise corners)",
)
MESH_FIELDS = {
    "label": Field(String(description="unique name of the mesh; its surfaces are <label>_<k>")),
    "position": Field(Vector(3, description="mesh frame origin, m (world)"), required=False, default=(0.0, 0.0, 0.0)),
    "rpy_deg": Field(
        Vector(3, description="mesh frame roll, pitch, yaw, degrees: R = Rz(yaw) Ry(pitch) Rx(roll)"),
        required=False,
        default=(0.0, 0.0, 0.0),
    ),
    "scale": Field(
        Number(lo=0, lo_open=True, description="factor on every coordinate (0.001: a file in millimetres)"),
        required=False,
        default=1.0,
    ),
    "mu": Field(Number(lo=0, lo_open=True, description="friction coefficient of its surfaces")),
    "color": Field(Vector(3, Number(0.0, 1.0), description="RGB in [0, 1]"), required=False, default=(0.7, 0.7, 0.7)),
}
MESH_FIELDS_RULE = Object(MESH_FIELDS)
MESH_RULE = Object(
    {
        **MESH_FIELDS,
        "file": Field(
            String(
                description="an .stl, .obj, .dae or .urdf file: relative to the scenario file, absolute, or "
                "package://NAME/..."
            ),
            required=False,
        ),
        "vertices": Field(
            Array((-1, 3), description="the mesh inline: its vertices, m (instead of file)"), required=False
        ),
        "faces": Field(Array((-1, 3), description="the mesh inline: triangles as vertex indices"), required=False),
        "extraction": Field(EXTRACTION_RULE, required=False),
    },
    description="a mesh: an obstacle as a whole, its upward (and, with walls, vertical) faces contact surfaces",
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
            "surfaces": Field(ListOf(SURFACE_RULE, noun="surfaces"), required=False, default=()),
            "polygons": Field(ListOf(POLYGON_RULE, noun="polygon surfaces"), required=False, default=()),
            "meshes": Field(ListOf(MESH_RULE, noun="meshes"), required=False, default=()),
        },
        checks=(_UNIQUE_LABELS, _SOMETHING_TO_STAND_ON),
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


class _Face:
    """What every contact surface derives from its frame ``rotation`` (z: the outward normal)."""

    @property
    def normal(self) -> np.ndarray:
        """Outward unit normal of the contact face (world)."""
        return self.rotation[:, 2]

    @property
    def inclination_deg(self) -> float:
        """Angle between the face normal and the vertical, degrees."""
        return float(np.degrees(np.arccos(np.clip(self.normal[2], -1.0, 1.0))))


@dataclass(frozen=True)
class Surface(_Face):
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

    @property
    def face(self) -> np.ndarray:
        """(4, 2) counter-clockwise corners of the top face in its frame (``rotation``'s x, y
        about ``top_center``), m."""
        hx, hy = self.size[0] / 2, self.size[1] / 2
        return np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])

    @property
    def area(self) -> float:
        """Area of the top face, m^2."""
        return float(self.size[0] * self.size[1])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounds (lo, hi) of the whole box (m): the broad phase of
        collision queries."""
        c = self.corners
        return c.min(axis=0), c.max(axis=0)

    def face_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounds (lo, hi) of the top face (m)."""
        c = self.top_corners
        return c.min(axis=0), c.max(axis=0)

    def footprint_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """A horizontal square (lo, hi; m) that holds the top face whatever its yaw."""
        r = max(self.size[:2]) / 2
        return np.asarray(self.top_center[:2]) - r, np.asarray(self.top_center[:2]) + r

    def offsets(self, points) -> tuple[float, float]:
        """How far ``points`` (k, 3, world) are from lying on the top face, m: the largest
        distance along its normal, and the largest overshoot beyond its edges (0 inside)."""
        local = (np.asarray(points, float) - self.top_center) @ self.rotation
        half = np.asarray(self.size[:2]) / 2
        return float(np.max(np.abs(local[:, 2]))), float(max(0.0, np.max(np.abs(local[:, :2]) - half)))

    def clamp(self, points, extent, margin: float) -> np.ndarray:
        """(n, 3) points of the top face nearest ``points`` (n, 3) where a patch of half
        extents ``extent`` (2,; along the face's axes) fits ``margin`` (m) inside the edges
        (the face's centre when it does not fit)."""
        R = self.rotation
        local = (np.asarray(points, float) - self.top_center) @ R
        half = np.maximum(np.asarray(self.size[:2]) / 2 - extent - margin, 0.0)
        local[:, :2] = np.clip(local[:, :2], -half, half)
        local[:, 2] = 0.0
        return local @ R.T + self.top_center

    def face_distances(self, points) -> np.ndarray:
        """(n,) distances (m) from ``points`` (n, 3, world) to the top face."""
        local = (np.asarray(points, float) - self.top_center) @ self.rotation
        half = np.asarray(self.size[:2]) / 2
        clamped = np.column_stack(
            [np.clip(local[:, 0], -half[0], half[0]), np.clip(local[:, 1], -half[1], half[1]), np.zeros(len(local))]
        )
        return np.linalg.norm(local - clamped, axis=1)

    def depth_along(self, h) -> float:
        """The top face's extent (m) along the horizontal unit direction ``h`` (3,)."""
        R = self.rotation
        return max(abs(R[:, 0] @ h) * self.size[0], abs(R[:, 1] @ h) * self.size[1])

    def clipped(self, lo, hi) -> np.ndarray | None:
        """The top face cut to the rectangle ``lo <= x <= hi`` (2,; face frame, m), as (v, 3)
        world corners, or None when nothing is left."""
        half = np.asarray(self.size[:2]) / 2
        lo = np.maximum(-half, lo)
        hi = np.minimum(half, hi)
        if np.any(hi <= lo):
            return None
        corners = np.array([[lo[0], lo[1], 0.0], [hi[0], lo[1], 0.0], [hi[0], hi[1], 0.0], [lo[0], hi[1], 0.0]])
        return corners @ self.rotation.T + self.top_center

    def solid_hits_box(self, center, rotation, half, tol: float = 0.0) -> bool:
        """True when the oriented box (``center``, ``rotation`` columns = its axes, ``half``
        extents; m) overlaps this box by more than ``tol`` (m)."""
        return boxes_overlap(center, rotation, half, self.center, self.rotation, np.asarray(self.size) / 2, tol)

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


#: A polygon's vertices must lie within this (m) of their plane, and each must turn left
#: by more than this (m^2, twice a triangle's area) from its neighbours: strictly convex.
PLANE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class PolygonSurface(_Face):
    """A planar convex polygon that can support contacts (the model of SL1M and of
    hpp-affordance), optionally the top of a solid slab.

    Attributes:
        label: unique name. kind: one of ``KINDS``.
        vertices: (v, 3) world corners, m, v >= 3, counter-clockwise about the outward
            normal (the contact normal), on one plane, strictly convex.
        mu: friction coefficient (> 0). color: (3,) RGB in [0, 1].
        thickness: depth (m, >= 0) of the solid below the face that the planner collides
            with (a prism along the inward normal); 0: the face alone (a face extracted from
            a mesh: the mesh is the solid).
        mesh: the label of the mesh the face was extracted from, or None (a polygon of the
            scenario's own ``polygons``).
    """

    label: str
    kind: str
    vertices: tuple[tuple[float, float, float], ...]
    mu: float
    color: tuple[float, float, float]
    thickness: float = DEFAULT_THICKNESS
    mesh: str | None = None

    def __post_init__(self) -> None:
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "mesh"}
        what = f"surface {self.label!r}"
        checked = check_value(POLYGON_RULE, values, ScenarioError, what)
        V = checked["vertices"]
        object.__setattr__(self, "vertices", tuple(tuple(float(c) for c in v) for v in V))
        for name in ("label", "kind", "mu", "color", "thickness"):
            object.__setattr__(self, name, checked[name])
        if len(V) < 3:
            raise ScenarioError(f"{what}: vertices: expected at least 3 corners, got {len(V)}")
        # Newell's normal: the polygon's area vector, whatever its orientation
        nxt = np.roll(V, -1, axis=0)
        area_vec = 0.5 * np.sum(np.cross(V, nxt), axis=0)
        if np.linalg.norm(area_vec) < 1e-12:
            raise ScenarioError(f"{what}: vertices: the polygon has no area (collinear or repeated corners)")
        n = area_vec / np.linalg.norm(area_vec)
        off = np.abs((V - V.mean(axis=0)) @ n)
        if off.max() > PLANE_TOLERANCE:
            raise ScenarioError(f"{what}: vertices: not on one plane (a corner is {off.max():.2e} m off it)")
        local = (V - V.mean(axis=0)) @ geometry.face_frame(n)[:, :2]
        a, b = np.roll(local, -1, axis=0) - local, np.roll(local, -2, axis=0) - np.roll(local, -1, axis=0)
        turns = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        if np.any(turns <= PLANE_TOLERANCE**2):
            raise ScenarioError(
                f"{what}: vertices: not strictly convex and counter-clockwise about the normal "
                f"(corner {int(np.argmin(turns) + 1) % len(V)} turns the wrong way or is on a straight edge)"
            )
        object.__setattr__(self, "_normal", n)

    # -- the face and its frame --------------------------------------------------------------
    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """The face's frame (world): z the outward normal, x the world x axis on the face."""
        R = geometry.face_frame(self._normal)
        R.setflags(write=False)
        return R

    @functools.cached_property
    def top_center(self) -> np.ndarray:
        """The face's area centroid (world, m): the origin of its frame."""
        V = np.asarray(self.vertices)
        mean = V.mean(axis=0)
        c = geometry.centroid((V - mean) @ self.rotation[:, :2])
        out = mean + self.rotation[:, :2] @ c
        out.setflags(write=False)
        return out

    @functools.cached_property
    def face(self) -> np.ndarray:
        """(v, 2) counter-clockwise corners in the face frame (about ``top_center``), m."""
        out = (np.asarray(self.vertices) - self.top_center) @ self.rotation[:, :2]
        out.setflags(write=False)
        return out

    @functools.cached_property
    def _prepared(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:func:`geometry.prepared` of ``face``: its edges and half-planes, computed once."""
        return geometry.prepared(self.face)

    @property
    def area(self) -> float:
        """Area of the face, m^2."""
        return geometry.signed_area(self.face)

    @property
    def top_corners(self) -> np.ndarray:
        """(v, 3) corners of the face (world, m), counter-clockwise about its normal."""
        return np.asarray(self.vertices)

    @property
    def corners(self) -> np.ndarray:
        """Corners of the solid (world, m): the face's, and the slab's bottom when it has one."""
        V = np.asarray(self.vertices)
        return np.vstack([V, V - self.thickness * self.normal]) if self.thickness > 0 else V

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounds (lo, hi) of the solid (the face when thickness is 0), m."""
        c = self.corners
        return c.min(axis=0), c.max(axis=0)

    def face_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounds (lo, hi) of the face (m)."""
        V = np.asarray(self.vertices)
        return V.min(axis=0), V.max(axis=0)

    def footprint_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """A horizontal rectangle (lo, hi; m) that holds the face."""
        lo, hi = self.face_bounds()
        return lo[:2], hi[:2]

    # -- queries -----------------------------------------------------------------------------
    def _local(self, points) -> np.ndarray:
        return (np.asarray(points, float).reshape(-1, 3) - self.top_center) @ self.rotation

    def closest_point(self, point) -> tuple[np.ndarray, np.ndarray]:
        """Closest point of the face to ``point`` (m, world) and the face normal."""
        xy = geometry.closest(self.face, self._local(point)[:, :2], self._prepared)[0]
        return self.top_center + self.rotation[:, :2] @ xy, self.normal

    def distance(self, point) -> float:
        """Distance (m) from ``point`` to the face."""
        return float(self.face_distances(np.asarray(point, float)[None])[0])

    def face_distances(self, points) -> np.ndarray:
        """(n,) distances (m) from ``points`` (n, 3, world) to the face."""
        local = self._local(points)
        xy = geometry.closest(self.face, local[:, :2], self._prepared)
        return np.sqrt(np.sum((local[:, :2] - xy) ** 2, axis=1) + local[:, 2] ** 2)

    def contains(self, point, tol: float = 1e-3, margin: float = 0.0) -> bool:
        """True when ``point`` lies on the face within ``tol`` (m), ``margin`` inside its edges."""
        local = self._local(point)[0]
        return bool(
            abs(local[2]) <= tol
            and geometry.outside(self.face, local[None, :2], planes=self._prepared[1:])[0] <= tol - margin
        )

    def offsets(self, points) -> tuple[float, float]:
        """How far ``points`` (k, 3, world) are from lying on the face, m: the largest distance
        along its normal, and the largest overshoot beyond its edges (0 inside)."""
        local = self._local(points)
        beyond = float(np.max(geometry.outside(self.face, local[:, :2], planes=self._prepared[1:])))
        return float(np.max(np.abs(local[:, 2]))), max(0.0, beyond)

    def clamp(self, points, extent, margin: float) -> np.ndarray:
        """(n, 3) points of the face nearest ``points`` (n, 3) where a patch of half extents
        ``extent`` (2,; along the face's axes) fits ``margin`` (m) inside the edges (the
        face's centroid when it does not fit)."""
        inner = geometry.shrink(self.face, extent, margin)
        if len(inner) == 0:
            inner = np.zeros((1, 2))
        local = self._local(points)
        xy = geometry.closest(inner, local[:, :2])
        return self.top_center + xy @ self.rotation[:, :2].T

    def depth_along(self, h) -> float:
        """The face's extent (m) along the horizontal unit direction ``h`` (3,)."""
        proj = np.asarray(self.vertices) @ np.asarray(h, float)
        return float(proj.max() - proj.min())

    def clipped(self, lo, hi) -> np.ndarray | None:
        """The face cut to the rectangle ``lo <= x <= hi`` (2,; face frame, m), as (v, 3)
        world corners, or None when nothing is left."""
        poly = self.face
        for a, b in (((1.0, 0.0), hi[0]), ((-1.0, 0.0), -lo[0]), ((0.0, 1.0), hi[1]), ((0.0, -1.0), -lo[1])):
            poly = geometry.clip(poly, np.array(a), b)
        if len(poly) < 3 or geometry.signed_area(poly) <= 1e-12:
            return None
        return self.top_center + poly @ self.rotation[:, :2].T

    def solid_hits_box(self, center, rotation, half, tol: float = 0.0) -> bool:
        """True when the oriented box (``center``, ``rotation`` columns = its axes, ``half``
        extents; m) overlaps the slab below the face by more than ``tol`` (m); never for a
        face of no thickness (its mesh is the solid)."""
        if self.thickness <= 0:
            return False
        lo, hi = self.bounds()
        r = np.abs(np.asarray(rotation, float)) @ np.asarray(half, float)
        c = np.asarray(center, float)
        if np.any(c + r < lo - tol) or np.any(c - r > hi + tol):
            return False
        return geometry.box_hits_prism(
            center, rotation, half, np.asarray(self.vertices), self.normal, self.thickness, tol
        )

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "kind": self.kind,
            "vertices": [list(v) for v in self.vertices],
            "mu": self.mu,
            "color": list(self.color),
            "thickness": self.thickness,
        }


@dataclass(frozen=True, eq=False)
class MeshRef:
    """A mesh of the scene: an obstacle as a whole, and the source of contact surfaces.

    Attributes:
        label: unique name (its extracted surfaces are ``<label>_<k>``).
        vertices: (n, 3) in the mesh's own frame, m (before ``scale`` and the pose).
        faces: (m, 3) vertex indices of its triangles.
        position: (3,) m, and rpy_deg: (3,) degrees, of the mesh frame in the world
            (``R = Rz(yaw) Ry(pitch) Rx(roll)``). scale: a factor on every coordinate (> 0).
        mu: friction of its surfaces (> 0). color: (3,) RGB of the mesh in the review.
        file: the file it was read from, as the scenario names it (None: given inline).
        extraction: how its surfaces are found (:class:`~scenarios.extract.Extraction`).
    """

    label: str
    vertices: np.ndarray
    faces: np.ndarray
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: float = 1.0
    mu: float = 0.5
    color: tuple[float, float, float] = (0.7, 0.7, 0.7)
    file: str | None = None
    extraction: Any = None

    def __post_init__(self) -> None:
        what = f"mesh {self.label!r}"
        values = {k: getattr(self, k) for k in ("label", "position", "rpy_deg", "scale", "mu", "color")}
        for name, value in check_value(MESH_FIELDS_RULE, values, ScenarioError, what).items():
            object.__setattr__(self, name, value)
        V = np.array(self.vertices, dtype=float).reshape(-1, 3)
        F = np.array(self.faces).reshape(-1, 3)
        if F.size and not np.all(np.equal(np.mod(F, 1), 0)):
            raise ScenarioError(f"{what}: faces: expected integer vertex indices")
        F = F.astype(np.int64)
        extraction = Extraction() if self.extraction is None else self.extraction
        if not isinstance(extraction, Extraction):
            raise ScenarioError(f"{what}: extraction: expected an Extraction, got {type(extraction).__name__}")
        object.__setattr__(self, "extraction", extraction)
        for arr in (V, F):
            arr.setflags(write=False)
        object.__setattr__(self, "vertices", V)
        object.__setattr__(self, "faces", F)
        check_mesh(self.world_vertices, F, what if self.file is None else f"{what} ({self.file})")

    @functools.cached_property
    def world_vertices(self) -> np.ndarray:
        """(n, 3) vertices in the world (scaled, rotated, placed), m."""
        R = rotation_rpy_deg(self.rpy_deg)
        out = (np.asarray(self.vertices) * self.scale) @ R.T + np.asarray(self.position)
        out.setflags(write=False)
        return out

    @property
    def triangles(self) -> np.ndarray:
        """(m, 3, 3) world triangles, m."""
        return self.world_vertices[self.faces]

    @functools.cached_property
    def _triangle_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        T = self.triangles
        return T.min(axis=1), T.max(axis=1)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounds (lo, hi) of the mesh, m."""
        return self.world_vertices.min(axis=0), self.world_vertices.max(axis=0)

    def hits_box(self, center, rotation, half, tol: float = 0.0) -> bool:
        """True when the oriented box (``center``, ``rotation`` columns = its axes, ``half``
        extents; m) overlaps a triangle of the mesh by more than ``tol`` (m)."""
        r = np.abs(np.asarray(rotation, float)) @ np.asarray(half, float)
        c = np.asarray(center, float)
        lo, hi = self._triangle_bounds
        near = np.flatnonzero(np.all((lo <= c + r - tol) & (hi >= c - r + tol), axis=1))
        if len(near) == 0:
            return False
        return bool(np.any(geometry.box_hits_triangles(center, rotation, half, self.triangles[near], tol)))

    @functools.cached_property
    def _pieces(self) -> tuple:
        return tuple(extract(self.triangles, self.faces, self.extraction))

    @functools.cached_property
    def surfaces(self) -> tuple[PolygonSurface, ...]:
        """The contact surfaces extracted from the mesh (:func:`scenarios.extract.extract`),
        labelled ``<label>_<k>``, of no thickness (the mesh is the solid)."""
        return tuple(
            PolygonSurface(f"{self.label}_{k}", p.kind, p.vertices, self.mu, p.color, 0.0, self.label)
            for k, p in enumerate(self._pieces)
        )

    def parts(self) -> list[tuple[str, np.ndarray]]:
        """The mesh split for collision checking: (name, triangle indices) of each extracted
        surface (named by its label: a limb in contact is excused against its own face
        only), then the rest of the mesh (named by the mesh's label), when any is left."""
        out, used = [], np.zeros(len(self.faces), dtype=bool)
        for s, p in zip(self.surfaces, self._pieces, strict=True):
            idx = np.asarray(p.triangles, dtype=np.int64)
            used[idx] = True
            out.append((s.label, idx))
        rest = np.flatnonzero(~used)
        if len(rest):
            out.append((self.label, rest))
        return out

    def with_friction(self, mu: float) -> MeshRef:
        return dataclasses.replace(self, mu=float(mu))

    def to_dict(self, embed: bool = False) -> dict:
        """The scenario-file entry: the file reference, or (``embed``, or no file) the
        triangles inline, so that the document needs no other file."""
        out: dict = {"label": self.label}
        if self.file is not None and not embed:
            out["file"] = self.file
        else:
            out["vertices"] = np.asarray(self.vertices).tolist()
            out["faces"] = np.asarray(self.faces).tolist()
        out.update(
            position=list(self.position),
            rpy_deg=list(self.rpy_deg),
            scale=self.scale,
            mu=self.mu,
            color=list(self.color),
            extraction=self.extraction.to_dict(),
        )
        return out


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
    meshes: tuple[MeshRef, ...] = ()

    def __post_init__(self) -> None:
        what = f"scenario {self.name!r}"
        check_value(String(), self.name, ScenarioError, what, "name")
        check_value(String(empty=True), self.description, ScenarioError, what, "description")
        surfaces = self.surfaces
        kinds = (Surface, PolygonSurface)
        if not isinstance(surfaces, (tuple, list)) or not surfaces or not all(isinstance(s, kinds) for s in surfaces):
            raise ScenarioError(f"{what}: surfaces: expected a non-empty tuple of Surface or PolygonSurface")
        if not isinstance(self.meshes, (tuple, list)) or not all(isinstance(m, MeshRef) for m in self.meshes):
            raise ScenarioError(f"{what}: meshes: expected a tuple of MeshRef")
        object.__setattr__(self, "meshes", tuple(self.meshes))
        own = {m.label for m in self.meshes}
        stray = [
            s.label for s in surfaces if isinstance(s, PolygonSurface) and s.mesh is not None and s.mesh not in own
        ]
        if stray:
            raise ScenarioError(f"{what}: surfaces {stray} come from a mesh the scenario does not have")
        for name, pose in (("start", self.start), ("goal", self.goal)):
            if not isinstance(pose, Pose):
                raise ScenarioError(f"{what}: {name}: expected a Pose")
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        params = check_value(PARAMETERS_RULE, self.parameters, ScenarioError, what, "parameters")
        object.__setattr__(self, "parameters", params)
        try:
            _UNIQUE_LABELS({"surfaces": [{"label": s.label} for s in (*self.surfaces, *self.meshes)]})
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
        """Labels of the solids other than ``exclude`` that the oriented box (``center``,
        ``rotation`` columns = its axes, ``half`` extents; m, world) overlaps by more than
        ``tol`` (m): box surfaces, the slabs under polygon surfaces, meshes (by label)."""
        c = np.asarray(center, float)
        r = np.abs(np.asarray(rotation, float)) @ np.asarray(half, float)
        lo, hi = self._solid_bounds
        near = np.flatnonzero(np.all((lo <= c + r + tol) & (hi >= c - r - tol), axis=1))  # a broad phase
        out = [
            s.label
            for s in (self.surfaces[k] for k in near.tolist())
            if s.label not in exclude and s.solid_hits_box(center, rotation, half, tol)
        ]
        out += [m.label for m in self.meshes if m.label not in exclude and m.hits_box(center, rotation, half, tol)]
        return out

    @functools.cached_property
    def _solid_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World boxes (n, 3) of the surfaces' solids (a slab under a polygon: its bounds)."""
        bounds = [s.bounds() for s in self.surfaces]
        return np.array([b[0] for b in bounds]).reshape(-1, 3), np.array([b[1] for b in bounds]).reshape(-1, 3)

    def with_friction(self, mu: float) -> Scenario:
        """The same scenario with every surface's friction coefficient set to ``mu`` (> 0).

        The geometry (including a seeded layout) is unchanged: a friction sweep compares
        plans on the same ground."""
        if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not (math.isfinite(mu) and mu > 0):
            raise ScenarioError(f"with_friction: mu must be a finite number > 0, got {mu!r}")
        return dataclasses.replace(
            self,
            surfaces=tuple(dataclasses.replace(s, mu=float(mu)) for s in self.surfaces),
            meshes=tuple(m.with_friction(mu) for m in self.meshes),
        )

    # -- files --------------------------------------------------------------------------------
    @property
    def boxes(self) -> tuple[Surface, ...]:
        """The box surfaces."""
        return tuple(s for s in self.surfaces if isinstance(s, Surface))

    @property
    def polygons(self) -> tuple[PolygonSurface, ...]:
        """The polygon surfaces of the scenario's own (not extracted from a mesh)."""
        return tuple(s for s in self.surfaces if isinstance(s, PolygonSurface) and s.mesh is None)

    def to_dict(self, embed: bool = False) -> dict:
        """The scenario document. Meshes are written as the files they came from, or inline
        with ``embed`` (a document that needs no other file: plan files, sweep cells);
        their extracted surfaces are not written (they are found again on reading)."""
        out = {
            **SCENARIO_FORMAT.header(),
            "name": self.name,
            "description": self.description,
            "parameters": dict(self.parameters),
            "start": self.start.to_dict(),
            "goal": self.goal.to_dict(),
            "surfaces": [s.to_dict() for s in self.boxes],
        }
        if self.polygons:
            out["polygons"] = [s.to_dict() for s in self.polygons]
        if self.meshes:
            out["meshes"] = [m.to_dict(embed) for m in self.meshes]
        return out

    def save(self, path: str | os.PathLike) -> Path:
        """Write the scenario as JSON, atomically (temporary file, then rename)."""
        return SCENARIO_FORMAT.write(path, self.to_dict(), indent=1)

    @staticmethod
    def load(path: str | os.PathLike, packages: dict | None = None) -> Scenario:
        """Read and validate a scenario file (``ScenarioError`` names file, field, expectation);
        its mesh files resolve relative to its folder (``packages``: name -> folder for
        ``package://`` references)."""
        path = Path(path)
        doc = SCENARIO_FORMAT.read(path)
        try:
            return build_scenario(doc, path.resolve().parent, packages)
        except ScenarioError as exc:
            raise ScenarioError(f"{path}: {exc}") from None


def from_dict(data: Any, source: str = "<scenario>", base: str | os.PathLike | None = None) -> Scenario:
    """Validate a parsed scenario document and build the :class:`Scenario` (mesh files
    relative to ``base``, the working folder when None)."""
    return build_scenario(SCENARIO_FORMAT.check(data, source), None if base is None else Path(base))


def _mesh_of(entry: dict, base: Path | None, packages: dict | None) -> MeshRef:
    from . import meshes

    what = f"mesh {entry['label']!r}"
    has_file, inline = "file" in entry, "vertices" in entry or "faces" in entry
    if has_file == inline or (inline and not ("vertices" in entry and "faces" in entry)):
        raise ScenarioError(f"{what}: expected either file, or vertices and faces (the mesh inline)")
    if has_file:
        V, F = meshes.load(meshes.resolve(entry["file"], base, packages), packages)
    else:
        V, F = entry["vertices"], entry["faces"]
    fields = {k: entry[k] for k in MESH_FIELDS if k in entry}
    extraction = Extraction(**entry["extraction"]) if "extraction" in entry else None
    return MeshRef(vertices=V, faces=F, file=entry.get("file"), extraction=extraction, **fields)


def build_scenario(doc: dict, base: Path | None = None, packages: dict | None = None) -> Scenario:
    """The :class:`Scenario` of a document checked by :data:`SCENARIO_FORMAT` (its meshes'
    files relative to ``base``)."""
    mesh_refs = tuple(_mesh_of(m, base, packages) for m in doc.get("meshes", ()))
    surfaces = (
        *(Surface(**s) for s in doc.get("surfaces", ())),
        *(PolygonSurface(**s) for s in doc.get("polygons", ())),
        *(s for m in mesh_refs for s in m.surfaces),
    )
    if not surfaces:
        raise ScenarioError(
            f"scenario {doc['name']!r}: no contact surface: its meshes have no face inclined "
            "at most their extraction's max_inclination_deg"
        )
    return Scenario(
        doc["name"],
        surfaces,
        Pose(**doc["start"]),
        Pose(**doc["goal"]),
        doc.get("parameters", {}),
        doc["description"],
        mesh_refs,
    )
