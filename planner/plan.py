"""Plans as values and as versioned JSON files (atomic writes, validated reads).

File (``format = "robust-equilibrium-plan"``, ``version = 1``)::

    {"format": ..., "version": 1,
     "status": "success" | "failure", "reason": "...",
     "scenario": {<the scenario document>}, "robot": {"name": ..., "nq": 39},
     "settings": {"method": "ipr", "e_max": 12.0, "generators": 8, "seed": 0, "hand_policy": "needed",
                  "hand_min_normal_z": 0.4, "accept_non_robust": false},  (the last three optional;
                  planner.settings.Settings)
     "states": [{"kind": "start" | "lift" | "place", "moving": limb or null,
                 "q": [...nq], "com": [x, y, z],
                 "contacts": {limb: {"surface": label, "position": [..], "normal": [..],
                                      "rotation": [[..]x3], "mu": 0.5, "points": [[..]xk]}},
                 "robustness": N, "border_distance": m, "robust": bool}],
     "stats": {...}}

The format is declared once (:data:`PLAN_FORMAT`, rules of :mod:`scenarios.rules`): the
same rules check a file read from disk and a :class:`Plan` built in code.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from scenarios import Scenario, ScenarioError
from scenarios.model import HAND_POLICIES, SCENARIO_FORMAT, build_scenario
from scenarios.rules import (
    Anything,
    Array,
    Boolean,
    Choice,
    Document,
    Field,
    Invalid,
    ListOf,
    MapOf,
    Nullable,
    Number,
    Object,
    String,
)

from .errors import PlanFileError

FORMAT = "robust-equilibrium-plan"
VERSION = 1
KINDS = ("start", "lift", "place")

CONTACT_RULE = Object(
    {
        "surface": Field(String(description="label of the scenario surface touched")),
        "position": Field(Array((3,), description="contact frame origin, m (world)")),
        "normal": Field(Array((3,), description="contact normal (the rotation's z axis), world")),
        "rotation": Field(Array((3, 3), description="contact frame orientation, world")),
        "mu": Field(Number(lo=0, lo_open=True, noun="a finite friction coefficient")),
        "points": Field(Array((-1, 3), description="contact points, m (world): a patch's 4 corners, a ball's 1")),
    }
)
STATE_RULE = Object(
    {
        "kind": Field(Choice(KINDS)),
        "moving": Field(Nullable(String(), description="the limb that changed in this state")),
        "q": Field(Array((-1,), description="configuration (pinocchio, free-flyer root)")),
        "com": Field(Array((3,), description="centre of mass, m (world)")),
        "contacts": Field(MapOf(CONTACT_RULE, key="limb")),
        "robustness": Field(Number(infinite=True, description="lp robustness, N (< 0: unstable)")),
        "border_distance": Field(Number(infinite=True, description="CoM to section border, m, > 0 inside")),
        "robust": Field(Boolean()),
    }
)
SETTINGS_RULE = Object(
    {
        "method": Field(String(description="registered equilibrium method")),
        "e_max": Field(Number(lo=0.0, description="robust force-error bound, N")),
        "generators": Field(Number(lo=3, integer=True)),
        "seed": Field(Number(integer=True)),
        "hand_policy": Field(Choice(HAND_POLICIES), required=False),
        "hand_min_normal_z": Field(Number(-1.0, 1.0, description="hands on normals with z >= this"), required=False),
        "accept_non_robust": Field(Boolean(), required=False),
        "torque_limits": Field(Boolean(), required=False),
        "hand_error_factor": Field(
            Number(lo=0.0, description="a hand point's error box as a fraction of e_max (1: the paper's)"),
            required=False,
        ),
    }
)
_BODY = {
    "status": Field(Choice(("success", "failure"))),
    "reason": Field(String(empty=True)),
    "robot": Field(Object({"name": Field(String()), "nq": Field(Nullable(Number(lo=1, integer=True)))})),
    "settings": Field(SETTINGS_RULE),
    "states": Field(ListOf(STATE_RULE, noun="states")),
    "stats": Field(Anything()),
}
#: The plan file format (the scenario is the scenario format's document, nested).
PLAN_FORMAT = Document(
    FORMAT,
    VERSION,
    Object({**_BODY, "scenario": Field(SCENARIO_FORMAT.rule)}),
    PlanFileError,
    description="a contact plan: states (configurations, contacts, equilibrium measures) in its scenario",
)
#: The fields of a plan built in code (its scenario is a :class:`~scenarios.Scenario`).
_VALUE_RULE = Object(_BODY)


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
    """A contact plan: status, reason, states, its scenario, settings, statistics, robot.

    Checked at construction by the plan format's rules (:data:`PLAN_FORMAT`), and for
    consistency: every contact on a surface of ``scenario``, every ``q`` of the same
    size, rotations orthonormal with the normal as their z axis. ``robot``: the name of
    the robot description the plan was made for (keyword).
    """

    status: str
    reason: str
    states: tuple[State, ...]
    scenario: Scenario
    settings: dict
    stats: dict = field(default_factory=dict)
    robot: str = field(kw_only=True)

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario):
            raise PlanFileError(f"plan: scenario: expected a scenarios.Scenario, got {type(self.scenario).__name__}")
        if not isinstance(self.states, (tuple, list)) or not all(isinstance(s, State) for s in self.states):
            raise PlanFileError("plan: states: expected a tuple of planner.State")
        object.__setattr__(self, "states", tuple(self.states))
        doc = {k: v for k, v in self.to_dict().items() if k not in ("format", "version", "scenario")}
        try:
            _consistent(_VALUE_RULE.check(doc), {s.label for s in self.scenario.surfaces})
        except Invalid as exc:
            raise PlanFileError(f"plan: {exc}") from None

    @property
    def success(self) -> bool:
        return self.status == "success"

    def to_dict(self) -> dict:
        return {
            **PLAN_FORMAT.header(),
            "status": self.status,
            "reason": self.reason,
            "robot": {"name": self.robot, "nq": len(self.states[0].q) if self.states else None},
            "scenario": self.scenario.to_dict(embed=True),  # the plan needs no other file
            "settings": self.settings,
            "states": [s.to_dict() for s in self.states],
            "stats": self.stats,
        }

    def save(self, path: str | os.PathLike) -> Path:
        """Write the plan as JSON atomically (temporary file, then rename)."""
        return PLAN_FORMAT.write(path, self.to_dict())

    @staticmethod
    def load(
        path: str | os.PathLike,
        nq: int | None = None,
        limbs: Sequence[str] | None = None,
        robot: str | None = None,
    ) -> Plan:
        """Read and validate a plan file; ``nq`` (if given) must match the robot's, every
        limb named (contacts, moving) must be one of ``limbs`` (if given), and the plan's
        robot must be ``robot`` (a robot description's name, if given)."""
        return _fitted(_from_checked(PLAN_FORMAT.read(path), str(path), nq, robot), str(path), limbs=limbs)


def _fitted(plan: Plan, src: str, nq=None, limbs=None, robot=None) -> Plan:
    """``plan`` when it was made for a robot of that name, ``nq`` and ``limbs`` (each
    checked when given); else :class:`PlanFileError` naming ``src`` and the field."""
    _robot_fit(src, plan.robot, len(plan.states[0].q) if plan.states else None, nq, robot)
    for i, s in enumerate(plan.states):
        for limb in [*s.contacts, *([s.moving] if s.moving else [])]:
            if limbs is not None and limb not in limbs:
                raise PlanFileError(f"{src}: states[{i}]: unknown limb {limb!r}; the robot's limbs: {', '.join(limbs)}")
    return plan


def _robot_fit(src: str, name: str, n: int | None, nq: int | None, robot: str | None) -> None:
    """A plan made for robot ``name`` with configurations of size ``n`` must fit the robot
    called ``robot`` with ``nq`` (each compared when given)."""
    if robot is not None and name != robot:
        raise PlanFileError(f"{src}: robot.name: plan was made for robot {name!r}, this robot is {robot!r}")
    if nq is not None and n is not None and n != nq:
        raise PlanFileError(f"{src}: robot.nq: plan was made for nq = {n}, this robot has nq = {nq}")


def _consistent(doc: dict, labels: set[str]) -> None:
    """The rules across fields of a checked plan document (raise :class:`Invalid`)."""
    n = doc["robot"]["nq"]
    if n is None and doc["states"]:
        raise Invalid("robot.nq", "missing for a plan with states")
    for i, s in enumerate(doc["states"]):
        w = f"states[{i}]"
        if s["q"].shape != (n,):
            raise Invalid(f"{w}.q", f"expected finite numbers of shape ({n},), got shape {s['q'].shape}")
        for limb, c in s["contacts"].items():
            cw = f"{w}.contacts.{limb}"
            if c["surface"] not in labels:
                raise Invalid(f"{cw}.surface", f"no surface {c['surface']!r} in the plan's scenario")
            R = c["rotation"]
            if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) <= 0:
                raise Invalid(f"{cw}.rotation", "expected a rotation matrix")
            if not np.allclose(c["normal"], R[:, 2], atol=1e-9):
                raise Invalid(f"{cw}.normal", "does not match the rotation's z axis")


def from_dict(
    doc, src: str = "<plan>", nq: int | None = None, limbs: Sequence[str] | None = None, robot: str | None = None
) -> Plan:
    """Validate a parsed plan document (``nq``, ``limbs``, ``robot``: the robot's, when given)."""
    return _fitted(_from_checked(PLAN_FORMAT.check(doc, src), src, nq, robot), src, limbs=limbs)


def _from_checked(top: dict, src: str, nq: int | None = None, robot: str | None = None) -> Plan:
    """The :class:`Plan` of a checked document; a robot's name and ``nq``, when given, are
    compared with the document's first (the states' sizes follow its ``nq``)."""
    _robot_fit(src, top["robot"]["name"], top["robot"]["nq"], nq, robot)
    try:
        scenario = build_scenario(top["scenario"])  # meshes inline (Plan.to_dict embeds them)
    except ScenarioError as exc:
        raise PlanFileError(f"{src}: scenario: {exc}") from None
    labels = {s.label for s in scenario.surfaces}
    try:
        _consistent(top, labels)
    except Invalid as exc:
        raise PlanFileError(f"{src}: {exc}") from None
    states = tuple(
        State(
            s["kind"],
            s["moving"],
            s["q"],
            s["com"],
            {
                limb: Contact(c["surface"], c["position"], c["rotation"], c["mu"], c["points"])
                for limb, c in s["contacts"].items()
            },
            s["robustness"],
            s["border_distance"],
            s["robust"],
        )
        for s in top["states"]
    )
    return Plan(
        top["status"],
        top["reason"],
        states,
        scenario,
        dict(top["settings"]),
        dict(top["stats"]),
        robot=top["robot"]["name"],
    )


def load_plans(paths: Sequence[str | os.PathLike]) -> tuple[list[Plan], object]:
    """Read plan files (each once), then :func:`robot_of` them. File errors come before
    the robot loads. Returns the plans and the :class:`robots.Robot`."""
    plans = [Plan.load(p) for p in paths]
    return plans, robot_of(plans, paths)


def robot_of(plans: Sequence[Plan], sources: Sequence[str | os.PathLike]):
    """Load the robot of the first plan (``robots.load_robot(plans[0].robot)``, about a
    second; an INFO line on the ``planner.plan`` logger says so) and check that every plan
    was made for it (robot name, ``nq``, limb names; the error names the plan's source)."""
    import logging

    from robots import load_robot

    logging.getLogger(__name__).info("loading the robot %s ...", plans[0].robot)
    robot = load_robot(plans[0].robot)
    limbs = tuple(robot.limbs)
    for plan, src in zip(plans, sources, strict=True):
        _fitted(plan, str(src), robot.model.nq, limbs, robot.name)
    return robot
