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

from .bounds import SurfaceBounds
from .footsteps import HAND_MIN_RISE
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
    """label -> (corners (k, 3), normal, mu) of the foot faces in reach of a hip at
    ``key_pose`` (the root where ``validity`` stands it), clipped to the reach."""
    reach = robot.reachability
    position = validity.root(np.asarray(key_pose[0], float)[:2])
    if position is None:
        return {}
    R = yaw_rotation(float(key_pose[1]))
    hips = [position + R @ offset for offset in reach.hip_offsets()]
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


#: A hand face within this (m) of the region of a cut may hold (the arm's reach, generously),
#: when its top is at least ``footsteps.HAND_MIN_RISE`` above the lowest foot face there
#: (more than ``footsteps.HAND_REACH``: a bound must not leave out a face the search may use).
HAND_REACH = 0.85


class StanceBounds:
    """Upper bounds on the robustness of the stances a walk must make to cross the root path.

    A walk along the root path (its feet within ``corridor`` of it: the staged search's
    footholds) alternates double supports whose midpoints move by at most
    ``max_foot_distance`` from one to the next (a foot travels at most twice that). Across
    the line normal to the path at arc length ``s`` (a *cut*), some double support has its
    midpoint within ``max_foot_distance / 2`` of the line, so both its feet lie within
    ``max_foot_distance`` of it, at most ``corridor + max_foot_distance / 2`` to either
    side. The bound of the cut is the largest :func:`~planner.bounds.robustness_bound` (over
    every placement on the whole faces and every CoM) of two feet on the foot faces meeting
    that rectangle, with or without one hand on a hand face within ``HAND_REACH`` of it
    (heights included). Below e_max, no stance there reaches e_max, and no walk of that
    model crosses: the planner fails at once and says so. Bounds are cached per face set.
    """

    def __init__(
        self,
        robot,
        supports,
        hand_supports,
        generators: int,
        hands: bool,
        reach: float,
        corridor: float,
        hand_error_factor: float = 1.0,
    ):
        self.robot, self.generators = robot, int(generators)
        self.supports = tuple(supports)
        self.hand_supports = tuple(hand_supports) if hands else ()
        self.reach, self.corridor = float(reach), float(corridor)
        self.bounds = SurfaceBounds(robot, generators, hand_error_factor)

    @property
    def lps(self) -> int:
        """LPs solved."""
        return self.bounds.lps

    @staticmethod
    def _meets(surface, origin, ahead, along: float, across: float, dz: tuple | None = None) -> bool:
        """Whether ``surface``'s face box meets the rectangle of half extents (along, across)
        about ``origin`` (xy) in the frame of ``ahead`` (and the height range ``dz``)."""
        c = (surface.top_corners[:, :2] - origin) @ np.column_stack([ahead, [-ahead[1], ahead[0]]])
        lo, hi = c.min(axis=0), c.max(axis=0)
        if np.any(lo > [along, across]) or np.any(hi < [-along, -across]):
            return False
        if dz is not None:
            z = surface.top_corners[:, 2]
            return bool(z.min() <= dz[1] and z.max() >= dz[0])
        return True

    def at(self, origin: np.ndarray, ahead: np.ndarray, need: float = np.inf) -> tuple[float, list[str]] | None:
        """(bound N, the foot faces) of the cut through ``origin`` (xy) normal to ``ahead``
        (a unit xy vector), or None when no foot face meets it. The bounds are solved until
        one reaches ``need`` (N; that one is returned: the cut is not refused)."""
        across = self.corridor + self.reach / 2
        feet = [f for f in self.supports if self._meets(f, origin, ahead, self.reach, across)]
        if not feet:
            return None
        top = max(float(f.top_corners[:, 2].max()) for f in feet) + self.robot.root_height
        low = min(float(f.top_corners[:, 2].min()) for f in feet) + HAND_MIN_RISE
        hands = [None] + [
            h
            for h in self.hand_supports
            if self._meets(h, origin, ahead, self.reach + HAND_REACH, across + HAND_REACH, (low, top + HAND_REACH))
        ]
        pairs = [(a, b) for i, a in enumerate(feet) for b in feet[i:]]
        best = -np.inf
        for p in pairs:
            for h in hands:
                best = max(best, self.bounds.of(p, h))
                if best >= need:
                    return best, [f.label for f in feet]  # (no proof here: the rest need not be solved)
        return best, [f.label for f in feet]


def no_robust_stance(bounds: StanceBounds, guide, e_max: float, step: float) -> tuple[float, float, list] | None:
    """The first cut of the root path (``guide``: a :class:`~planner.footsteps.Guide`,
    cuts every ``step`` m of arc length, ends excluded) whose bound is below ``e_max`` (or
    where no stance balances at all, e_max 0): (arc length m, the bound N, the faces), or None."""
    for s in np.arange(step, guide.total - step / 2, step):
        a, b = guide.at(max(s - 0.05, 0.0)), guide.at(min(s + 0.05, guide.total))
        d = b - a
        if np.linalg.norm(d) < 1e-9:
            continue
        # (e_max 0: any finite bound is an equilibrium somewhere; -inf is none)
        found = bounds.at(guide.at(s), d / np.linalg.norm(d), e_max if e_max > 0 else -1e300)
        if found is None:
            continue
        if found[0] < e_max if e_max > 0 else found[0] == -np.inf:
            return float(s), found[0], found[1]
    return None
