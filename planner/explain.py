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
from .stance import REGION_METHOD

#: CoMs tried per axis for the "best" figure (the verdict itself is the exact empty section).
GRID = 15
#: A foot stands at least this fraction of ``leg_reach`` below its hip.
BELOW_HIP = 0.5


def feet_alone_cannot_balance(
    robot, key_poses, first: int, validity, generators: int
) -> tuple[int, list[str], float] | None:
    """The first key pose ``j >= first`` of ``key_poses`` ((root position, yaw) pairs) where
    no stance of the robot's feet alone balances, with the surfaces in reach and the best
    ``lp`` robustness (N, < 0) found over a grid of CoMs on their corners; None when every
    key pose from ``first`` on has a balanced relaxation (or none in reach to judge).

    The root stands where the root path's reachability condition puts it
    (``validity``, a :class:`~planner.root_path.RootValidity`: the robot's root height above
    the support under the key pose's xy), not on the straight segments between path points.
    """
    for j in range(first, len(key_poses)):
        faces = faces_in_reach(robot, key_poses[j], validity)
        if not faces:
            continue  # nothing in reach: the root path would not stand here; no claim
        best = _unbalanced(list(faces.values()), robot.mass, generators)
        if best is not None:
            return j, list(faces), best
    return None


def lone_foot_cannot_balance(robot, key_pose, validity, generators: int) -> list[tuple[str, float]]:
    """The surfaces in reach of ``key_pose`` on which a foot alone cannot balance (every
    single support there fails: the LP over the face's corners in reach), each with the best
    ``lp`` robustness (N, < 0) over a grid of CoMs. A step lifts a foot and leaves the other
    alone, so no step ends with a foot alone on one of them."""
    out = []
    for label, face in faces_in_reach(robot, key_pose, validity).items():
        best = _unbalanced([face], robot.mass, generators)
        if best is not None:
            out.append((label, best))
    return out


def faces_in_reach(robot, key_pose, validity) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
    """label -> (corners (k, 3), normal, mu) of the foot faces in reach of either hip at
    ``key_pose`` (the root where ``validity`` stands it), clipped to the reach."""
    reach = robot.reachability
    position = validity.root(np.asarray(key_pose[0], float)[:2])
    if position is None:
        return {}
    R = yaw_rotation(float(key_pose[1]))
    hx, hy, hz = reach.hip_offset
    hips = [position + R @ np.array([hx, s * hy, hz]) for s in (1.0, -1.0)]
    out = {}
    for surface in validity.supports:
        corners = [c for c in (_clipped_face(surface, hip, reach.leg_reach) for hip in hips) if c is not None]
        if corners:
            out[surface.label] = (np.vstack(corners), surface.normal, surface.mu)
    return out


def _unbalanced(faces, mass: float, generators: int) -> float | None:
    """None when some CoM balances on the corners of ``faces`` (their exact section is not
    empty) or when the section cannot be certified (no claim then), else the best ``lp``
    robustness (N, < 0) over a grid of CoMs."""
    pts = np.vstack([c for c, _, _ in faces])
    nrm = np.vstack([np.tile(n, (len(c), 1)) for c, n, _ in faces])
    mus = np.concatenate([np.full(len(c), mu) for c, _, mu in faces])
    contacts = eq.ContactSet(pts, nrm, mus)
    try:
        if len(eq.make_test(REGION_METHOD, contacts, mass=mass, generators=generators).support_polygon()) > 0:
            return None
    except eq.SolverError:
        return None  # an explanation must be certain: an uncertified section proves nothing
    lp = eq.make_test("lp", contacts, mass=mass, generators=generators)
    lo, hi = pts[:, :2].min(axis=0), pts[:, :2].max(axis=0)
    xs, ys = np.linspace(lo[0], hi[0], GRID), np.linspace(lo[1], hi[1], GRID)
    return float(max(lp.robustness([x, y, float(pts[:, 2].max()) + 0.8]) for x in xs for y in ys))


def _clipped_face(surface, hip: np.ndarray, radius: float) -> np.ndarray | None:
    """(4, 3) corners of ``surface``'s top face cut to the square around the disc where the
    sphere of ``radius`` about ``hip`` cuts the face's plane (in the face's frame), or None
    when no point of the face is in reach and at least ``BELOW_HIP * radius`` below the hip."""
    hip = np.asarray(hip, float)
    closest, _ = surface.closest_point(hip)
    if np.linalg.norm(closest - hip) > radius or closest[2] > hip[2] - BELOW_HIP * radius:
        return None
    local = surface.rotation.T @ (hip - surface.top_center)
    disc = float(np.sqrt(max(radius**2 - local[2] ** 2, 0.0)))
    return surface.clipped(local[:2] - disc, local[:2] + disc)
