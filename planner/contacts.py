"""Stage 3 helpers: contact targets on surfaces, and contacts of a configuration."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robots import LimbRole, Robot, Target
from scenarios import Surface

from .headings import heading as heading_vectors
from .plan import Contact

#: Contact points must lie on their surface within this (m).
ON_SURFACE_TOLERANCE = 1e-3
#: The slab over a contact patch that must be free of other surfaces: from this far above
#: the contact plane ... (m; below it, coplanar neighbours and round-off are allowed)
PATCH_CLEARANCE_LOW = 1e-3
#: ... to this far above it (m): the sole plate of a foot, the fingers of a hand. Without
#: it a sole rectangle wider than the Talos foot mesh could overlap a neighbouring block
#: (54-59 % of the rubble plans had one; MuJoCo trials showed those states slipping at
#: zero error).
PATCH_CLEARANCE_HIGH = 0.02


def oriented_frame(normal: np.ndarray, heading: float) -> np.ndarray:
    """Rotation with z = ``normal`` and x = the heading direction projected on the plane."""
    h, _ = heading_vectors(heading)
    x = h - (h @ normal) * normal
    if np.linalg.norm(x) < 1e-6:
        x = np.array([1.0, 0.0, 0.0]) - normal[0] * normal
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(normal, x), normal])


def patch_extent(robot: Robot, limb: str, surface: Surface, frame: np.ndarray) -> np.ndarray:
    """Half-extent (2,) of the limb's contact patch along the surface's face axes, m, the
    patch's frame being ``frame`` (z the normal)."""
    L = robot.limbs[limb]
    if L.ball_radius:  # the whole ball above the face
        return np.full(2, L.ball_radius)
    if L.kind == LimbRole.FOOT:
        return np.abs((L.contact_points @ frame.T) @ surface.rotation)[:, :2].max(axis=0)
    # a hand may turn about the normal: keep its whole patch in, whatever the turn
    return np.full(2, np.linalg.norm(L.contact_points, axis=1).max())


#: A projected patch keeps this far (m) inside its face's edges.
EDGE_MARGIN = 1e-3


def _clip_to_face(surface: Surface, points: np.ndarray, extent: np.ndarray) -> np.ndarray:
    """(n, 3) points of the face nearest ``points`` (n, 3) where the patch of half extents
    ``extent`` lies ``EDGE_MARGIN`` inside its edges."""
    return surface.clamp(points, extent, EDGE_MARGIN)


def project(robot: Robot, limb: str, surface: Surface, point: np.ndarray, heading: float) -> tuple[Target, Contact]:
    """Target and contact of ``limb`` on ``surface`` nearest ``point``, whole patch on the face."""
    L = robot.limbs[limb]
    n = surface.normal
    frame = oriented_frame(n, heading)
    p = _clip_to_face(surface, np.asarray(point, float)[None], patch_extent(robot, limb, surface, frame))[0]
    contact = Contact(surface.label, p, frame, surface.mu, L.contact_points @ frame.T + p)
    return target_of(robot, limb, contact), contact


def target_of(robot: Robot, limb: str, contact: Contact, lift: float = 0.0) -> Target:
    """The IK target that makes ``limb`` realise ``contact``, raised ``lift`` m along its
    normal: the sole's pose (a foot), the position and normal (a hand), or the ball's
    centre one radius above the contact point (a ball foot)."""
    return target_at(robot, limb, contact, contact.position + lift * contact.normal)


def target_at(robot: Robot, limb: str, contact: Contact, point: np.ndarray) -> Target:
    """The IK target that puts ``limb``'s contact point at ``point`` (m, world), oriented as
    ``contact`` (see :func:`target_of`)."""
    L = robot.limbs[limb]
    p = np.asarray(point, float) + L.ball_radius * contact.normal
    if L.ball_radius:
        return Target(position=p)
    if L.kind == LimbRole.FOOT:
        return Target(position=p, rotation=contact.rotation)
    return Target(position=p, normal=contact.normal)


def project_positions(robot: Robot, limb: str, surfaces, points: np.ndarray, heading: float) -> np.ndarray:
    """The target positions (n, 3) :func:`project` gives for ``points`` (n, 3) on their
    ``surfaces`` (n), vectorised per surface (the patch extent is one per surface)."""
    points = np.asarray(points, float)
    out = np.empty_like(points)
    groups: dict[int, list[int]] = {}
    for i, sf in enumerate(surfaces):
        groups.setdefault(id(sf), []).append(i)
    for idx in groups.values():
        sf = surfaces[idx[0]]
        extent = patch_extent(robot, limb, sf, oriented_frame(sf.normal, heading))
        out[idx] = _clip_to_face(sf, points[idx], extent)
    return out


#: A contact frame whose z axis is within this of its surface's normal (rad: the IK's
#: orientation tolerance) is snapped to it; its points move by at most 1.2e-5 m.
SNAP_ANGLE = 1e-4


def contact_of(robot: Robot, limb: str, q: np.ndarray, surface: Surface, like: Contact | None = None) -> Contact:
    """The contact realised by ``limb`` at configuration ``q`` on ``surface``.

    The frame is the limb's by forward kinematics, turned (by the IK's residual, at most
    ``SNAP_ANGLE``) so that its z axis is the surface's normal exactly: the environment's normal
    is the contact's (as ``planner check`` tests it), and the equilibrium problem then has
    exact axes instead of round-off tilts (a 1e-10 tilt of one sole defeated the section's
    certificates, ``tests/data/uncertified_section.json``).

    A ball foot's contact is the ball's lowest point along the normal. A ball has no
    heading: its frame is the surface's, turned as ``like``'s (the contact planned, whose
    heading is the key pose's) or else to the trunk's (the root's x axis at ``q``).
    """
    M = robot.frame_placement(limb, q)
    R = np.array(M.rotation)
    p = np.array(M.translation)
    n = surface.normal
    radius = robot.limbs[limb].ball_radius
    if radius:
        if like is not None and np.abs(like.normal - n).max() <= 1e-12:
            R = np.array(like.rotation)  # (exactly: a frame projected again would turn)
        else:
            x = (like.rotation if like is not None else pin.Quaternion(q[3:7]).normalized().toRotationMatrix())[:, 0]
            R = oriented_frame(n, float(np.arctan2(x[1], x[0])))
        p = p - radius * n
        return Contact(surface.label, p, R, surface.mu, robot.limbs[limb].contact_points @ R.T + p)
    if np.arccos(np.clip(R[:, 2] @ n, -1.0, 1.0)) <= SNAP_ANGLE:
        x = R[:, 0] - (R[:, 0] @ n) * n
        x /= np.linalg.norm(x)
        R = np.column_stack([x, np.cross(n, x), n])
    return Contact(surface.label, p, R, surface.mu, robot.limbs[limb].contact_points @ R.T + p)


def patch_obstructions(scenario, contact: Contact) -> list[str]:
    """Surfaces other than the contact's own that intersect the slab over its patch (from
    ``PATCH_CLEARANCE_LOW`` to ``PATCH_CLEARANCE_HIGH`` along its normal): a contact there
    would rest on, or be pushed by, another block."""
    R = contact.rotation
    local = (contact.points - contact.position) @ R
    half = np.abs(local).max(axis=0)
    half[2] = (PATCH_CLEARANCE_HIGH - PATCH_CLEARANCE_LOW) / 2
    centre = contact.position + R @ np.array([0.0, 0.0, (PATCH_CLEARANCE_HIGH + PATCH_CLEARANCE_LOW) / 2])
    return scenario.boxes_overlapping(centre, R, half, exclude=(contact.surface,))


def on_surface(contact: Contact, surface: Surface) -> bool:
    return all(surface.contains(pt, ON_SURFACE_TOLERANCE) for pt in contact.points)


def patch_offsets(surface: Surface, points: np.ndarray) -> tuple[float, float]:
    """How far contact ``points`` (k, 3, world) are from lying on ``surface``'s face, m:
    the largest distance along its normal, and the largest overshoot beyond its edges
    (0 when every point is inside)."""
    return surface.offsets(points)
