"""Plans as values and as versioned JSON files (atomic writes, validated reads).

File (``format = "robust-equilibrium-plan"``, ``version = 1``)::

    {"format": ..., "version": 1,
     "status": "success" | "failure", "reason": "...",
     "scenario": {<the scenario document>}, "robot": {"name": ..., "nq": 39},
     "settings": {"method": "ipr", "e_max": 12.0, "generators": 8, "seed": 0,
                  "hand_policy": "needed", "accept_non_robust": false},  (the last two optional)
     "states": [{"kind": "start" | "lift" | "place", "moving": limb or null,
                 "q": [...nq], "com": [x, y, z],
                 "contacts": {limb: {"surface": label, "position": [..], "normal": [..],
                                      "rotation": [[..]x3], "mu": 0.5, "points": [[..]x4]}},
                 "robustness": N, "border_distance": m, "robust": bool}],
     "stats": {...}}
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from equilibrium.files import read_json, write_text_atomic

from .errors import PlanFileError
from .ranking import HAND_POLICIES

FORMAT = "robust-equilibrium-plan"
VERSION = 1
ROBOT_NAME = "hrp2-like-talos"


@dataclass(frozen=True)
class Contact:
    """A limb's contact: surface label, frame position (m), rotation (z = normal), points (m)."""

    surface: str
    position: np.ndarray
    rotation: np.ndarray
    mu: float
    points: np.ndarray

    @property
    def normal(self) -> np.ndarray:
        return self.rotation[:, 2]

    def to_dict(self) -> dict:
        return {
            "surface": self.surface,
            "position": self.position.tolist(),
            "normal": self.normal.tolist(),
            "rotation": self.rotation.tolist(),
            "mu": self.mu,
            "points": self.points.tolist(),
        }


@dataclass(frozen=True)
class State:
    """One configuration of the sequence with its contacts and equilibrium measures.

    Attributes:
        kind: "start", "lift" (``moving`` limb in the air) or "place" (``moving`` limb
            has just made its new contact).
        moving: the limb that changed in this state, or None.
        q: configuration. com: CoM, m. contacts: limb -> :class:`Contact`.
        robustness: ``lp`` robustness of the state (N; < 0 unstable).
        border_distance: signed distance of the CoM's xy to the border of the (robust)
            support section, m, positive inside.
        robust: whether the state passed the test at the plan's e_max.
    """

    kind: str
    moving: str | None
    q: np.ndarray
    com: np.ndarray
    contacts: dict[str, Contact]
    robustness: float
    border_distance: float
    robust: bool

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "moving": self.moving,
            "q": self.q.tolist(),
            "com": self.com.tolist(),
            "contacts": {k: c.to_dict() for k, c in self.contacts.items()},
            "robustness": _num(self.robustness),
            "border_distance": _num(self.border_distance),
            "robust": self.robust,
        }


def _num(x: float):
    return x if math.isfinite(x) else ("inf" if x > 0 else "-inf")


@dataclass(frozen=True)
class Plan:
    """A contact plan: status, reason, states, settings, statistics, and its scenario."""

    status: str
    reason: str
    states: tuple[State, ...]
    scenario: dict
    settings: dict
    stats: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return self.status == "success"

    def to_dict(self) -> dict:
        return {
            "format": FORMAT,
            "version": VERSION,
            "status": self.status,
            "reason": self.reason,
            "robot": {"name": ROBOT_NAME, "nq": len(self.states[0].q) if self.states else None},
            "scenario": self.scenario,
            "settings": self.settings,
            "states": [s.to_dict() for s in self.states],
            "stats": self.stats,
        }

    def save(self, path: str | os.PathLike) -> Path:
        """Write the plan as JSON atomically (temporary file, then rename)."""
        return write_text_atomic(path, json.dumps(self.to_dict()) + "\n")

    @staticmethod
    def load(path: str | os.PathLike, nq: int | None = None, limbs: Sequence[str] | None = None) -> Plan:
        """Read and validate a plan file; ``nq`` (if given) must match the robot's, and
        every limb named (contacts, moving) must be one of ``limbs`` (if given)."""
        return from_dict(read_json(path, PlanFileError), str(path), nq, limbs)


def _fail(src: str, where: str, what: str):
    raise PlanFileError(f"{src}: {where}: {what}")


def _array(src, where, value, shape) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        _fail(src, where, f"expected numbers of shape {shape}")
    if arr.shape != shape or not np.all(np.isfinite(arr)):
        _fail(src, where, f"expected finite numbers of shape {shape}, got shape {arr.shape}")
    return arr


def _float(src, where, value) -> float:
    if value in ("inf", "-inf"):
        return float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        _fail(src, where, f"expected a number, got {value!r}")
    return float(value)


def _positive(src, where, value) -> float:
    x = _float(src, where, value)
    if not (0.0 < x < math.inf):
        _fail(src, where, f"expected a finite friction coefficient > 0, got {value!r}")
    return x


def _keys(src, where, obj, required: set[str], optional: set[str] = frozenset()) -> dict:
    if not isinstance(obj, dict):
        _fail(src, where, "expected an object")
    missing, unknown = required - obj.keys(), obj.keys() - required - optional
    if missing:
        _fail(src, where, f"missing field(s) {sorted(missing)}")
    if unknown:
        _fail(src, where, f"unknown key(s) {sorted(unknown)}")
    return obj


def from_dict(doc, src: str = "<plan>", nq: int | None = None, limbs: Sequence[str] | None = None) -> Plan:
    """Validate a parsed plan document (``nq``, ``limbs``: the robot's, when given)."""
    from scenarios import ScenarioError
    from scenarios import from_dict as scenario_from_dict

    top = _keys(
        src,
        "top level",
        doc,
        {"format", "version", "status", "reason", "robot", "scenario", "settings", "states", "stats"},
    )
    if top["format"] != FORMAT:
        _fail(src, "format", f"expected {FORMAT!r}, got {top['format']!r}")
    if top["version"] != VERSION:
        _fail(src, "version", f"expected {VERSION}, got {top['version']!r}")
    if top["status"] not in ("success", "failure"):
        _fail(src, "status", f"expected 'success' or 'failure', got {top['status']!r}")
    robot = _keys(src, "robot", top["robot"], {"name", "nq"})
    if robot["name"] != ROBOT_NAME:
        _fail(src, "robot.name", f"expected {ROBOT_NAME!r}, got {robot['name']!r}")
    if robot["nq"] is None and top["states"]:
        _fail(src, "robot.nq", "missing for a plan with states")
    if nq is not None and robot["nq"] is not None and robot["nq"] != nq:
        _fail(src, "robot.nq", f"plan was made for nq = {robot['nq']}, this robot has nq = {nq}")
    try:
        scenario_from_dict(top["scenario"], source=f"{src}: scenario")
    except ScenarioError as exc:
        raise PlanFileError(str(exc)) from None
    labels = {s["label"] for s in top["scenario"]["surfaces"]}
    settings = _keys(
        src,
        "settings",
        top["settings"],
        {"method", "e_max", "generators", "seed"},
        {"hand_policy", "accept_non_robust"},
    )
    if settings.get("hand_policy", "needed") not in HAND_POLICIES:
        _fail(src, "settings.hand_policy", f"expected one of {HAND_POLICIES}, got {settings['hand_policy']!r}")
    if not isinstance(settings.get("accept_non_robust", False), bool):
        _fail(src, "settings.accept_non_robust", f"expected true or false, got {settings['accept_non_robust']!r}")
    if not isinstance(settings["method"], str):
        _fail(src, "settings.method", "expected a method name")
    if _float(src, "settings.e_max", settings["e_max"]) < 0:
        _fail(src, "settings.e_max", "expected >= 0")
    if not isinstance(settings["generators"], int) or settings["generators"] < 3:
        _fail(src, "settings.generators", "expected an integer >= 3")
    if not isinstance(top["states"], list):
        _fail(src, "states", "expected a list")
    n = robot["nq"]
    states = []
    for i, s in enumerate(top["states"]):
        w = f"states[{i}]"
        _keys(src, w, s, {"kind", "moving", "q", "com", "contacts", "robustness", "border_distance", "robust"})
        if s["kind"] not in ("start", "lift", "place"):
            _fail(src, f"{w}.kind", f"expected start/lift/place, got {s['kind']!r}")
        if not isinstance(s["contacts"], dict):
            _fail(src, f"{w}.contacts", "expected an object limb -> contact")
        if s["moving"] is not None and not isinstance(s["moving"], str):
            _fail(src, f"{w}.moving", f"expected a limb name or null, got {s['moving']!r}")
        for limb in [*s["contacts"], *([s["moving"]] if s["moving"] else [])]:
            if limbs is not None and limb not in limbs:
                _fail(src, f"{w}", f"unknown limb {limb!r}; the robot's limbs: {', '.join(limbs)}")
        contacts = {}
        for limb, c in s["contacts"].items():
            cw = f"{w}.contacts.{limb}"
            _keys(src, cw, c, {"surface", "position", "normal", "rotation", "mu", "points"})
            if c["surface"] not in labels:
                _fail(src, f"{cw}.surface", f"no surface {c['surface']!r} in the plan's scenario")
            R = _array(src, f"{cw}.rotation", c["rotation"], (3, 3))
            if not np.allclose(R.T @ R, np.eye(3), atol=1e-6):
                _fail(src, f"{cw}.rotation", "expected a rotation matrix")
            normal = _array(src, f"{cw}.normal", c["normal"], (3,))
            if not np.allclose(normal, R[:, 2], atol=1e-9):
                _fail(src, f"{cw}.normal", "does not match the rotation's z axis")
            contacts[limb] = Contact(
                c["surface"],
                _array(src, f"{cw}.position", c["position"], (3,)),
                R,
                _positive(src, f"{cw}.mu", c["mu"]),
                _array(src, f"{cw}.points", c["points"], (4, 3)),
            )
        if not isinstance(s["robust"], bool):
            _fail(src, f"{w}.robust", "expected true or false")
        states.append(
            State(
                s["kind"],
                s["moving"],
                _array(src, f"{w}.q", s["q"], (n,)),
                _array(src, f"{w}.com", s["com"], (3,)),
                contacts,
                _float(src, f"{w}.robustness", s["robustness"]),
                _float(src, f"{w}.border_distance", s["border_distance"]),
                s["robust"],
            )
        )
    if not isinstance(top["reason"], str) or not isinstance(top["stats"], dict):
        _fail(src, "reason/stats", "expected a string and an object")
    return Plan(top["status"], top["reason"], tuple(states), top["scenario"], dict(settings), top["stats"])
