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
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from equilibrium.files import read_json, write_text_atomic

from .errors import ScenarioError

FORMAT = "robust-equilibrium-scenario"
VERSION = 1
KINDS = ("ground", "block", "step", "landing", "handrail", "post", "slope", "stone")
#: When a planner's hands make contacts (the planner's ``hand_policy``).
HAND_POLICIES = ("never", "needed", "reachable")
#: Parameters a scenario may suggest; values are numbers, but ``hand_policy``: a string.
PARAMETERS = {
    "generators": "generators per linearised friction cone (integer >= 3)",
    "e_max": "robust contact-force error bound, N (>= 0)",
    "root_height": "nominal root height above the support surface, m",
    "hand_policy": f"when the hands make contacts, one of {', '.join(HAND_POLICIES)}",
    "hand_min_normal_z": "hands may touch faces whose normal has z >= this, in [-1, 1] (0 or less: walls too)",
}


def rotation_rpy_deg(rpy_deg) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` from degrees."""
    r, p, y = np.deg2rad(rpy_deg)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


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
        if not isinstance(self.label, str) or not self.label:
            raise ScenarioError(f"surface label must be a non-empty string, got {self.label!r}")
        if self.kind not in KINDS:
            raise ScenarioError(f"surface {self.label}: kind must be one of {list(KINDS)}, got {self.kind!r}")
        for name in ("center", "size", "rpy_deg", "color"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ScenarioError(
                    f"surface {self.label}: {name} must be 3 finite numbers, got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, tuple(float(x) for x in v))
        if min(self.size) <= 0:
            raise ScenarioError(f"surface {self.label}: size must be > 0, got {self.size}")
        if not (0 <= min(self.color) and max(self.color) <= 1):
            raise ScenarioError(f"surface {self.label}: color must be in [0, 1], got {self.color}")
        mu = float(self.mu)
        if not (np.isfinite(mu) and mu > 0):
            raise ScenarioError(f"surface {self.label}: mu must be > 0, got {self.mu!r}")
        object.__setattr__(self, "mu", mu)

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
        params = {}
        for key, value in dict(self.parameters).items():
            if key not in PARAMETERS:
                raise ScenarioError(f"parameters.{key}: unknown parameter; expected one of {sorted(PARAMETERS)}")
            if key == "hand_policy":
                if value not in HAND_POLICIES:
                    raise ScenarioError(f"parameters.hand_policy: expected one of {HAND_POLICIES}, got {value!r}")
                params[key] = value
                continue
            v = float(value)
            if key == "hand_min_normal_z" and not -1.0 <= v <= 1.0:
                raise ScenarioError(f"parameters.hand_min_normal_z: expected a number in [-1, 1], got {value!r}")
            if key == "generators":
                if v != int(v) or v < 3:
                    raise ScenarioError(f"parameters.generators: expected an integer >= 3, got {value!r}")
                v = int(v)
            params[key] = v
        object.__setattr__(self, "parameters", params)
        labels = [s.label for s in self.surfaces]
        if len(set(labels)) != len(labels):
            dup = sorted({x for x in labels if labels.count(x) > 1})
            raise ScenarioError(f"surfaces: labels must be unique, repeated: {dup}")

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

    def obstacles(self):
        """Collision objects for :class:`robots.CollisionChecker` (coal boxes)."""
        import coal
        import pinocchio as pin

        from robots.collision import Obstacle

        return [
            Obstacle(s.label, coal.Box(*s.size), pin.SE3(s.rotation, np.asarray(s.center, float)))
            for s in self.surfaces
        ]

    def visual_description(self) -> list[dict]:
        """What a viewer draws: per surface a box with size, 4x4 transform, RGB colour."""
        return [
            {"name": s.label, "kind": s.kind, "size": list(s.size), "transform": s.transform(), "color": list(s.color)}
            for s in self.surfaces
        ]

    # -- files --------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {
            "format": FORMAT,
            "version": VERSION,
            "name": self.name,
            "description": self.description,
            "parameters": dict(self.parameters),
            "start": self.start.to_dict(),
            "goal": self.goal.to_dict(),
            "surfaces": [s.to_dict() for s in self.surfaces],
        }

    def save(self, path: str | os.PathLike) -> Path:
        """Write the scenario as JSON, atomically (temporary file, then rename)."""
        return write_text_atomic(path, json.dumps(self.to_dict(), indent=1) + "\n")

    @staticmethod
    def load(path: str | os.PathLike) -> Scenario:
        """Read and validate a scenario file (``ScenarioError`` names file, field, expectation)."""
        return from_dict(read_json(path, ScenarioError), source=str(path))


# -- validation ------------------------------------------------------------------------------
class _Checker:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, what: str):
        raise ScenarioError(f"{self.source}: {where}: {what}")

    def obj(self, value, where: str, required: set[str], optional: set[str] = frozenset()) -> dict:
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {type(value).__name__}")
        missing = required - value.keys()
        if missing:
            self.fail(where, f"missing field(s) {sorted(missing)}")
        unknown = value.keys() - required - optional
        if unknown:
            self.fail(where, f"unknown key(s) {sorted(unknown)}; expected {sorted(required | optional)}")
        return value

    def number(self, value, where: str, lo: float = -math.inf, hi: float = math.inf, strict_lo=False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"expected a number, got {value!r}")
        v = float(value)
        if not math.isfinite(v):
            self.fail(where, f"expected a finite number, got {value!r}")
        if v < lo or (strict_lo and v <= lo) or v > hi:
            bound = f"> {lo}" if strict_lo else f">= {lo}"
            self.fail(where, f"expected a number {bound}{'' if hi == math.inf else f' and <= {hi}'}, got {value!r}")
        return v

    def vector(self, value, where: str, n: int = 3, **bounds) -> tuple[float, ...]:
        if not isinstance(value, list) or len(value) != n:
            self.fail(where, f"expected a list of {n} numbers, got {value!r}")
        return tuple(self.number(v, f"{where}[{i}]", **bounds) for i, v in enumerate(value))

    def string(self, value, where: str) -> str:
        if not isinstance(value, str) or not value:
            self.fail(where, f"expected a non-empty string, got {value!r}")
        return value


def from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a parsed scenario document and build the :class:`Scenario`."""
    c = _Checker(source)
    top = c.obj(
        data, "top level", {"format", "version", "name", "start", "goal", "surfaces"}, {"description", "parameters"}
    )
    if top["format"] != FORMAT:
        c.fail("format", f"expected {FORMAT!r}, got {top['format']!r}")
    if top["version"] != VERSION:
        c.fail("version", f"expected {VERSION}, got {top['version']!r}")
    name = c.string(top["name"], "name")
    description = top.get("description", "")
    if not isinstance(description, str):
        c.fail("description", "expected a string")
    params_in = top.get("parameters", {})
    params = {}
    if not isinstance(params_in, dict):
        c.fail("parameters", "expected an object")
    for key, value in params_in.items():
        if key not in PARAMETERS:
            c.fail(f"parameters.{key}", f"unknown parameter; expected one of {sorted(PARAMETERS)}")
        if key == "hand_policy":
            if value not in HAND_POLICIES:
                c.fail("parameters.hand_policy", f"expected one of {HAND_POLICIES}, got {value!r}")
            params[key] = value
            continue
        lo, hi = (-1.0, 1.0) if key == "hand_min_normal_z" else (0.0, math.inf)
        params[key] = c.number(value, f"parameters.{key}", lo=lo, hi=hi)
    poses = {}
    for key in ("start", "goal"):
        p = c.obj(top[key], key, {"position"}, {"yaw_deg"})
        poses[key] = Pose(c.vector(p["position"], f"{key}.position"), c.number(p.get("yaw_deg", 0.0), f"{key}.yaw_deg"))
    if not isinstance(top["surfaces"], list) or not top["surfaces"]:
        c.fail("surfaces", "expected a non-empty list of surfaces")
    surfaces = []
    fields = {"label", "kind", "center", "size", "rpy_deg", "mu", "color"}
    for i, s in enumerate(top["surfaces"]):
        w = f"surfaces[{i}]"
        c.obj(s, w, fields)
        if s["kind"] not in KINDS:
            c.fail(f"{w}.kind", f"expected one of {list(KINDS)}, got {s['kind']!r}")
        surfaces.append(
            Surface(
                label=c.string(s["label"], f"{w}.label"),
                kind=s["kind"],
                center=c.vector(s["center"], f"{w}.center"),
                size=c.vector(s["size"], f"{w}.size", lo=0.0, strict_lo=True),
                rpy_deg=c.vector(s["rpy_deg"], f"{w}.rpy_deg"),
                mu=c.number(s["mu"], f"{w}.mu", lo=0.0, strict_lo=True),
                color=c.vector(s["color"], f"{w}.color", lo=0.0, hi=1.0),
            )
        )
    try:
        return Scenario(name, tuple(surfaces), poses["start"], poses["goal"], params, description)
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
