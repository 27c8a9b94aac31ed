"""What the review draws for one state, as numbers (no meshcat): the meshcat-free half.

:func:`state_overlay` computes, for state ``i`` of a plan, everything a person needs to
judge its robustness: the contact points with their linearised cones
(:func:`equilibrium.cone_generators`), the contact forces with the largest robustness
margin (:func:`equilibrium.most_robust_forces`, N), the nominal and the robust support
sections, the CoM and its vertical projection, and the numbers of the caption. World
frame, z up, metres, newtons.

The sections are built with the plan's own method (``plan.settings["method"]``) where it
builds support polygons (``eq.available_methods(supports="support_polygon")``) and
accepts the contact set; otherwise with :data:`planner.stance.REGION_METHOD` (the exact section),
and the overlay says so (``section_method``). They are drawn just above the highest
contact point (``section_height``), so that neither the feet nor the blocks hide them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

import equilibrium as eq

from ..headings import frame_yaw, heading
from ..plan import Plan
from ..stance import REGION_METHOD, contact_set

#: Height (m) of the drawn sections above the highest contact point.
SECTION_LIFT = 0.01


@dataclass(frozen=True)
class StateOverlay:
    """One state's overlay and caption (world frame, metres, newtons).

    ``points`` (k, 3) contact points, ``generators`` (k, m, 3) unit cone edges,
    ``forces`` (k, 3) planned forces or None (no equilibrium), ``robust_section`` and
    ``nominal_section`` (v, 2) ccw world xy at ``section_height``, ``com`` (3,) and
    ``com_on_section`` (3,) its vertical projection at ``section_height``; ``heading_deg``
    the root's heading (degrees about world z, 0 along +x).
    """

    plan_name: str
    index: int
    total: int
    kind: str
    moving: str | None
    next_limb: str | None
    contacts: tuple[tuple[str, str, int], ...]
    method: str
    section_method: str
    e_max: float
    robustness: float
    border_distance: float
    robust: bool
    points: np.ndarray
    generators: np.ndarray
    forces: np.ndarray | None
    robust_section: np.ndarray
    nominal_section: np.ndarray
    section_height: float
    com: np.ndarray
    com_on_section: np.ndarray
    heading_deg: float = 0.0

    def caption(self) -> list[str]:
        """The caption's lines: which state, what moves, what touches what, how robust."""
        lines = [
            f"{self.plan_name}: state {self.index} of {self.total}, from 0 ({self.kind}"
            + (f", {self.moving} moves)" if self.moving else ")"),
            "contacts: " + (", ".join(f"{limb} on {surface}" for limb, surface, _ in self.contacts) or "none"),
            f"robustness {self.robustness:.2f} N against e_max {self.e_max:g} N: "
            + ("robust" if self.robust else "NOT robust"),
            f"CoM to the robust section's border: {100 * self.border_distance:.1f} cm",
            f"method {self.method}"
            + (f" (sections: {self.section_method})" if self.section_method != self.method else ""),
        ]
        return lines


def _section(method: str, cs: eq.ContactSet, mass: float, generators: int, e_max: float) -> np.ndarray | None:
    try:
        return eq.make_test(method, cs, mass=mass, generators=generators, e_max=e_max).support_polygon()
    except (eq.NotQuasiFlatError, eq.SolverError):
        return None


def heading_arrow(o: StateOverlay, length: float) -> np.ndarray:
    """(2, 2) start and end (world xy, m) of the heading arrow, from the CoM's projection."""
    start = np.asarray(o.com[:2], float)
    return np.array([start, start + length * heading(np.radians(o.heading_deg))[0][:2]])


def root_yaw_deg(q: np.ndarray) -> float:
    """The heading (degrees, about world z) of the root of configuration ``q`` (pinocchio's
    free flyer: quaternion x, y, z, w at ``q[3:7]``)."""
    return float(np.degrees(frame_yaw(pin.Quaternion(np.asarray(q[3:7], float)).matrix())))


def state_overlay(plan: Plan, index: int, mass: float, name: str = "plan") -> StateOverlay:
    """The overlay of state ``index`` of ``plan`` for a robot of ``mass`` kg."""
    if not isinstance(plan, Plan):
        raise TypeError(f"plan must be a planner.Plan, got {type(plan).__name__}")
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < len(plan.states):
        raise ValueError(f"index must be a state of the plan (0..{len(plan.states) - 1}), got {index!r}")
    state = plan.states[index]
    nxt = plan.states[index + 1].moving if index + 1 < len(plan.states) else None
    method = str(plan.settings.get("method", REGION_METHOD))
    generators = int(plan.settings.get("generators", 4))
    e_max = float(plan.settings.get("e_max", 0.0))
    contacts = tuple((limb, c.surface, len(c.points)) for limb, c in sorted(state.contacts.items()))
    com = np.asarray(state.com, dtype=float)
    empty2 = np.zeros((0, 2))
    section_method, robust, nominal, forces = method, empty2, empty2, None
    if state.contacts:
        cs = contact_set(state.contacts)
        points, gens = cs.points, eq.cone_generators(cs, generators)
        height = float(points[:, 2].max()) + SECTION_LIFT
        if method not in eq.available_methods(supports="support_polygon"):
            section_method = REGION_METHOD
        robust = _section(section_method, cs, mass, generators, e_max)
        nominal = _section(section_method, cs, mass, generators, 0.0)
        if robust is None or nominal is None:  # the plan's method refuses this set (qf: not quasi-flat)
            section_method = REGION_METHOD
            robust = _section(section_method, cs, mass, generators, e_max)
            nominal = _section(section_method, cs, mass, generators, 0.0)
        robust = empty2 if robust is None else robust
        nominal = empty2 if nominal is None else nominal
        best = eq.most_robust_forces(eq.EquilibriumProblem(cs, mass=mass, generators=generators), com)
        forces = None if best is None else best[1]
    else:  # no contacts: nothing to draw but the CoM
        points, gens, height = np.zeros((0, 3)), np.zeros((0, generators, 3)), float(com[2]) - 1.0
    return StateOverlay(
        plan_name=name,
        index=index,
        total=len(plan.states),
        kind=state.kind,
        moving=state.moving,
        next_limb=nxt,
        contacts=contacts,
        method=method,
        section_method=section_method,
        e_max=e_max,
        robustness=float(state.robustness),
        border_distance=float(state.border_distance),
        robust=bool(state.robust),
        points=points,
        generators=gens,
        forces=forces,
        robust_section=robust,
        nominal_section=nominal,
        section_height=height,
        com=com,
        com_on_section=np.array([com[0], com[1], height]),
        heading_deg=root_yaw_deg(state.q),
    )
