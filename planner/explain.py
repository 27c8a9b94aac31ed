"""Failures an LP can explain: no stance of feet alone balances within reach of a key pose.

The model is the root path's (the reachability condition): at a key pose each foot of the
upright robot stands within ``leg_reach`` of its hip and below it, by at least half a
leg (:data:`BELOW_HIP` of ``leg_reach``; a foot is never raised to a rail at hip height).
Every such stance puts its contact points on the foot surfaces (normal z >=
``min_normal_z``) inside the disc where the reach sphere cuts each face. A force at a point
inside a planar face is the same wrench as forces at the corners of a rectangle around it,
weighted as the point is by them; so the corners of each face cut to the square around
that disc carry every wrench any such stance can. When no CoM balances even on those
corners (their exact section, ``sv``, at e_max = 0, is empty), no stance of feet alone
balances there, whatever the search does, and the planner says so instead of only naming
the budget it spent.
"""

from __future__ import annotations

import numpy as np

import equilibrium as eq

from .headings import yaw_rotation

#: CoMs tried per axis for the "best" figure (the verdict itself is the exact empty section).
GRID = 15
#: A foot stands at least this fraction of ``leg_reach`` below its hip.
BELOW_HIP = 0.5


def feet_alone_cannot_balance(
    scenario, robot, key_poses, first: int, validity, generators: int
) -> tuple[int, list[str], float] | None:
    """The first key pose ``j >= first`` of ``key_poses`` ((root position, yaw) pairs) where
    no stance of the robot's feet alone balances, with the surfaces in reach and the best
    ``lp`` robustness (N, < 0) found over a grid of CoMs on their corners; None when every
    key pose from ``first`` on has a balanced relaxation (or none in reach to judge).

    The root stands where the root path's reachability condition puts it
    (``validity``, a :class:`~planner.root_path.RootValidity`: the robot's root height above
    the support under the key pose's xy), not on the straight segments between path points.
    """
    reach = robot.reachability
    surfaces = validity.supports
    for j in range(first, len(key_poses)):
        xy, yaw = np.asarray(key_poses[j][0], float)[:2], key_poses[j][1]
        position = validity.root(xy)
        if position is None:
            continue
        R = yaw_rotation(float(yaw))
        hx, hy, hz = reach.hip_offset
        hips = [np.asarray(position, float) + R @ np.array([hx, s * hy, hz]) for s in (1.0, -1.0)]
        points, normals, mu, labels = [], [], [], []
        for surface in surfaces:
            corners = [_clipped_face(surface, hip, reach.leg_reach) for hip in hips]
            corners = [c for c in corners if c is not None]
            if not corners:
                continue
            labels.append(surface.label)
            for c in corners:
                points.append(c)
                normals.append(np.tile(surface.normal, (len(c), 1)))
                mu.append(np.full(len(c), surface.mu))
        if not points:
            continue  # nothing in reach: the root path would not stand here; no claim
        pts, nrm, mus = np.vstack(points), np.vstack(normals), np.concatenate(mu)
        contacts = eq.ContactSet(pts, nrm, mus)
        section = eq.make_test("sv", contacts, mass=robot.mass, generators=generators).support_polygon()
        if len(section) > 0:
            continue
        lp = eq.make_test("lp", contacts, mass=robot.mass, generators=generators)
        lo, hi = pts[:, :2].min(axis=0), pts[:, :2].max(axis=0)
        xs, ys = np.linspace(lo[0], hi[0], GRID), np.linspace(lo[1], hi[1], GRID)
        best = max(lp.robustness([x, y, float(pts[:, 2].max()) + 0.8]) for x in xs for y in ys)
        return j, labels, float(best)
    return None


def _clipped_face(surface, hip: np.ndarray, radius: float) -> np.ndarray | None:
    """(4, 3) corners of ``surface``'s top face cut to the square around the disc where the
    sphere of ``radius`` about ``hip`` cuts the face's plane (in the face's frame), or None
    when no point of the face is in reach and at least ``BELOW_HIP * radius`` below the hip."""
    hip = np.asarray(hip, float)
    closest, _ = surface.closest_point(hip)
    if np.linalg.norm(closest - hip) > radius or closest[2] > hip[2] - BELOW_HIP * radius:
        return None
    R = surface.rotation
    local = R.T @ (hip - surface.top_center)
    disc = float(np.sqrt(max(radius**2 - local[2] ** 2, 0.0)))
    half = np.asarray(surface.size[:2]) / 2
    lo = np.maximum(-half, local[:2] - disc)
    hi = np.minimum(half, local[:2] + disc)
    if np.any(hi <= lo):
        return None
    corners = np.array([[lo[0], lo[1], 0.0], [hi[0], lo[1], 0.0], [hi[0], hi[1], 0.0], [lo[0], hi[1], 0.0]])
    return corners @ R.T + surface.top_center
