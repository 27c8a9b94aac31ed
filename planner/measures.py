"""The numbers a plan shows, recomputed from each state's ``q`` and the plan's scenario.

A plan file stores per state its CoM, ``lp`` robustness and CoM-to-border distance, but a
file can be edited or come from another program: ``planner check`` compares what it
stores with :func:`recompute` (and reports every difference), and the report and the
review draw :func:`recomputed` plans, never the stored numbers.

Per state: the contacts are those the configuration realises on their surfaces
(:func:`planner.contacts.contact_of`: forward kinematics, the frame turned onto the
surface's normal), the CoM is the robot's at ``q``, the robustness is ``lp``'s (N, the
largest e_max the CoM withstands, < 0: unstable) and the border distance is the signed
distance (m, > 0 inside) of the CoM's xy to the exact robust section (``sv``) at the
plan's e_max, as the planner computes them.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .contacts import contact_of
from .plan import Plan
from .stability import Stability, limb_error_scale


def _stability(settings: dict, robot) -> Stability:
    """``lp`` at the plan's e_max, generators and error model (its ``hand_error_factor``)."""
    scale = limb_error_scale(robot, settings.get("hand_error_factor", 1.0))
    return Stability("lp", float(settings["e_max"]), int(settings["generators"]), robot.mass, scale)


#: Stored and recomputed robustness may differ by this much (N) plus a relative 1e-4: the
#: planner measures its IK targets, which the configuration realises to 1e-4 m (measured
#: differences: at most 3e-4 N on the rubble and stairs plans).
ROBUSTNESS_TOLERANCE = 0.01
#: Stored and recomputed border distance may differ by this much (m; measured: 2e-6 m).
BORDER_TOLERANCE = 1e-4
#: Stored and recomputed CoM may differ by this much (m).
COM_TOLERANCE = 1e-6


@dataclass(frozen=True)
class StateMeasures:
    """What a state shows, recomputed: CoM (m, world), ``lp`` robustness (N), border distance (m)."""

    com: np.ndarray
    robustness: float
    border_distance: float

    def below(self, e_max: float) -> bool:
        """Whether the state withstands less than ``e_max`` (N)."""
        return self.robustness < e_max - 1e-9


def recompute(plan: Plan, robot) -> tuple[StateMeasures, ...]:
    """The measures of every state of ``plan`` for ``robot``, from ``q`` and the scenario."""
    settings = plan.settings
    stability = _stability(settings, robot)
    out = []
    for s in plan.states:
        contacts = {
            limb: contact_of(robot, limb, s.q, plan.scenario.surface(c.surface), c) for limb, c in s.contacts.items()
        }
        com = robot.com(s.q)
        if contacts:
            rob, border = stability.robustness(contacts, com), stability.border_distance(contacts, com)
        else:
            rob, border = -math.inf, -math.inf
        out.append(StateMeasures(np.asarray(com, float), float(rob), float(border)))
    return tuple(out)


def recomputed(plan: Plan, robot) -> Plan:
    """``plan`` with every state's CoM, robustness and border distance recomputed."""
    states = tuple(
        dataclasses.replace(s, com=m.com, robustness=m.robustness, border_distance=m.border_distance)
        for s, m in zip(plan.states, recompute(plan, robot), strict=True)
    )
    return dataclasses.replace(plan, states=states)


def differences(plan: Plan, measures: tuple[StateMeasures, ...], robot=None) -> list[str]:
    """Where the numbers stored in ``plan`` disagree with ``measures`` (one line each).

    With ``robot``, a stored robustness or border distance that disagrees is excused when it
    is the one of the plan's own stored contacts (at the recomputed CoM): the stored contacts
    are those the configuration realises to the IK's tolerance (``planner check`` tests that
    apart, and re-tests equilibrium on the realised ones), and near a knife edge a
    micrometre moves the number more than the tolerance (a quadruped's tripod whose feet are
    almost in line: 0.05 N for 3e-6 m, 7e4 N per m; measured on HyQ's rubble plan, seed 7).
    """
    out = []
    own = None
    if robot is not None:
        settings = plan.settings
        own = _stability(settings, robot)
    for i, (s, m) in enumerate(zip(plan.states, measures, strict=True)):
        rob_ok = _close(s.robustness, m.robustness, ROBUSTNESS_TOLERANCE + 1e-4 * abs(m.robustness))
        border_ok = _close(s.border_distance, m.border_distance, BORDER_TOLERANCE)
        if own is not None and s.contacts and not (rob_ok and border_ok):
            rob_ok = rob_ok or _close(s.robustness, own.robustness(s.contacts, m.com), ROBUSTNESS_TOLERANCE)
            border_ok = border_ok or _close(s.border_distance, own.border_distance(s.contacts, m.com), BORDER_TOLERANCE)
        if not rob_ok:
            out.append(f"state {i}: stored robustness {s.robustness:.4g} N, recomputed {m.robustness:.4g} N")
        if not border_ok:
            out.append(
                f"state {i}: stored CoM-border distance {s.border_distance:.4g} m, recomputed {m.border_distance:.4g} m"
            )
        if float(np.max(np.abs(np.asarray(s.com) - m.com))) > COM_TOLERANCE:
            out.append(
                f"state {i}: stored CoM {np.round(s.com, 4).tolist()} m, recomputed {np.round(m.com, 4).tolist()}"
            )
    return out


def _close(a: float, b: float, tol: float) -> bool:
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= tol
