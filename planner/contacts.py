"""Stage 3 helpers: contact targets on surfaces, and contacts of a configuration."""

from __future__ import annotations

import numpy as np

from robots import Humanoid, Target
from scenarios import Surface

from .plan import Contact

#: Contact points must lie on their surface within this (m).
ON_SURFACE_TOLERANCE = 1e-3


def oriented_frame(normal: np.ndarray, heading: float) -> np.ndarray:
    """Rotation with z = ``normal`` and x = the heading direction projected on the plane."""
    h = np.array([np.cos(heading), np.sin(heading), 0.0])
    x = h - (h @ normal) * normal
    if np.linalg.norm(x) < 1e-6:
        x = np.array([1.0, 0.0, 0.0]) - normal[0] * normal
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(normal, x), normal])


def project(robot: Humanoid, limb: str, surface: Surface, point: np.ndarray, heading: float) -> tuple[Target, Contact]:
    """Target and contact of ``limb`` on ``surface`` nearest ``point``, whole patch on the face."""
    L = robot.limbs[limb]
    R = surface.rotation
    p, n = surface.closest_point(point)
    frame = oriented_frame(n, heading)
    # keep the contact patch inside the face: shrink the allowed area by the patch's extent
    local = R.T @ (p - surface.top_center)
    if L.kind == "foot":
        extent = np.abs((L.contact_points @ frame.T) @ R)[:, :2].max(axis=0)
    else:  # a hand may turn about the normal: keep its whole patch in, whatever the turn
        extent = np.full(2, np.linalg.norm(L.contact_points, axis=1).max())
    half = np.maximum(np.asarray(surface.size[:2]) / 2 - extent - 1e-3, 0.0)
    local[:2] = np.clip(local[:2], -half, half)
    p = surface.top_center + R @ np.array([local[0], local[1], 0.0])
    if L.kind == "foot":
        target = Target(position=p, rotation=frame)
    else:
        target = Target(position=p, normal=n)
    return target, Contact(surface.label, p, frame, surface.mu, L.contact_points @ frame.T + p)


def contact_of(robot: Humanoid, limb: str, q: np.ndarray, surface: Surface) -> Contact:
    """The contact realised by ``limb`` at configuration ``q`` on ``surface``."""
    M = robot.frame_placement(limb, q)
    R = np.array(M.rotation)
    p = np.array(M.translation)
    return Contact(surface.label, p, R, surface.mu, robot.limbs[limb].contact_points @ R.T + p)


def on_surface(contact: Contact, surface: Surface) -> bool:
    return all(surface.contains(pt, ON_SURFACE_TOLERANCE) for pt in contact.points)
