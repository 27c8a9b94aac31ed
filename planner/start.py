"""The start stance, checked like the goal before any search: each foot's contact patch on
a surface, the posture free of collisions. A start that fails is bad input
(:class:`~planner.errors.StartError`, one line naming the limb, the surface and the
distance), never a failed plan."""

from __future__ import annotations

import numpy as np

from robots import CollisionChecker, Robot
from scenarios import Scenario

from .contacts import ON_SURFACE_TOLERANCE, contact_of, patch_obstructions, patch_offsets
from .errors import StartError
from .plan import Contact

#: A start foot's sole centre must be within this of a surface's top face (m).
START_TOLERANCE = 5e-3


def start_contacts(scenario: Scenario, robot: Robot, q: np.ndarray, collisions: CollisionChecker) -> dict[str, Contact]:
    """The feet's contacts at the start configuration ``q``; raises :class:`StartError` when
    a sole is not on a surface (names the gap and the parameter that sets it), reaches
    beyond a surface's edge, is covered by another surface, or the posture collides."""
    contacts = {}
    for leg in robot.feet:
        points = robot.contact_points_world(leg, q)
        centre = points.mean(axis=0)
        surface = scenario.surface_at(centre, tol=START_TOLERANCE)
        if surface is None:
            nearest = min(scenario.surfaces, key=lambda s: s.distance(centre))
            gap = nearest.distance(centre)
            closest, _ = nearest.closest_point(centre)
            height = centre[2] - closest[2]
            fix = (
                f"; the start's z stands its root {scenario.root_height:g} m above the ground (the scenario's "
                f"root_height parameter): set root_height to {scenario.root_height + height:.4g} m, or lower the start"
                if abs(height) > 0.5 * gap
                else ""
            )
            raise StartError(
                f"the start pose does not put {leg} on a surface: its sole centre is {gap:.3f} m from the nearest, "
                f"{nearest.label} ({'above' if height > 0 else 'below'} it by {abs(height):.3f} m){fix}"
            )
        normal_gap, overshoot = patch_offsets(surface, points)
        if overshoot > ON_SURFACE_TOLERANCE:
            raise StartError(
                f"the start pose puts {leg}'s sole {overshoot * 1000:.0f} mm beyond the edge of {surface.label} "
                f"(tolerance {ON_SURFACE_TOLERANCE * 1000:g} mm): move the start"
            )
        if normal_gap > START_TOLERANCE:
            raise StartError(
                f"the start pose puts {leg}'s sole {normal_gap * 1000:.0f} mm off the plane of {surface.label} "
                f"(tolerance {START_TOLERANCE * 1000:g} mm): the surface is tilted or uneven under it"
            )
        contact = contact_of(robot, leg, q, surface)
        blocked = patch_obstructions(scenario, contact)
        if blocked:
            raise StartError(f"the start pose puts {leg}'s sole on {surface.label} under {', '.join(blocked)}")
        contacts[leg] = contact
    hits = collisions.colliding_pairs(q, [(limb, c.surface) for limb, c in contacts.items()])
    if hits:
        pairs = "; ".join(f"{a} with {b}" for a, b in hits[:3])
        raise StartError(f"the start posture collides: {pairs}{' ...' if len(hits) > 3 else ''}")
    return contacts
