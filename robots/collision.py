"""Collision checks of a posture against itself and an environment (coal via Pinocchio).

The environment is a list of named coal geometries with world placements (the
scenario's surfaces). Robot-robot pairs are the SRDF-filtered ones; every robot
geometry is paired with every environment object. ``ignore`` excludes the pairs between
an end effector's geometries and the surface it stands on (soles touch the ground).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from .robot import Robot


@dataclass(frozen=True)
class Obstacle:
    """A named environment object: coal geometry and world placement."""

    name: str
    geometry: coal.CollisionGeometry
    placement: pin.SE3


class CollisionChecker:
    """Self and environment collision checks for one robot and one environment.

    Robot-robot pairs go through Pinocchio's geometry model. Robot-environment pairs are
    tested by coal directly, after a broad phase: only the obstacles whose world AABB
    overlaps a robot geometry's world AABB are tested against it, so a scenario of
    10 000 surfaces costs about what its few nearby ones do (building one collision
    pair per robot geometry and obstacle took minutes there, and every check tested a
    million pairs).
    """

    def __init__(self, robot: Robot, obstacles: Sequence[Obstacle] = ()) -> None:
        self.robot = robot
        gm = pin.GeometryModel()
        for obj in robot.collision_model.geometryObjects:
            gm.addGeometryObject(obj)
        for pair in robot.collision_model.collisionPairs:
            gm.addCollisionPair(pin.CollisionPair(pair.first, pair.second))
        names = set()
        for ob in obstacles:
            if ob.name in names:
                raise ValueError(f"obstacle names must be unique, {ob.name!r} repeats")
            names.add(ob.name)
        self.geometry_model = gm
        self.geometry_data = gm.createData()
        self._obstacles = list(obstacles)
        self._env_index = {ob.name: j for j, ob in enumerate(self._obstacles)}
        self._env_transforms = [coal.Transform3s(ob.placement.rotation, ob.placement.translation) for ob in obstacles]
        self._env_lo, self._env_hi = _world_aabbs(
            _local_boxes([ob.geometry for ob in obstacles]), [ob.placement for ob in obstacles]
        )
        self._robot_boxes = _local_boxes([obj.geometry for obj in gm.geometryObjects])
        self._robot_index = {obj.name: i for i, obj in enumerate(robot.collision_model.geometryObjects)}
        self._request = coal.CollisionRequest()

    def _ignored_pairs(self, ignore: Iterable[tuple[str, str]]) -> set[tuple[int, int]]:
        out = set()
        for limb, surface in ignore:
            if limb not in self.robot.limbs:
                raise ValueError(f"unknown limb {limb!r} in ignore; limbs: {', '.join(self.robot.limbs)}")
            if surface not in self._env_index:
                raise ValueError(f"unknown obstacle {surface!r} in ignore")
            j = self._env_index[surface]
            out |= {(self._robot_index[g], j) for g in self.robot.limbs[limb].links}
        return out

    def colliding_pairs(self, q: np.ndarray, ignore: Iterable[tuple[str, str]] = ()) -> list[tuple[str, str]]:
        """Names of every colliding geometry pair at ``q`` (robot-robot, then robot-environment).

        Args:
            q: configuration (model.nq,).
            ignore: (limb, obstacle name) pairs whose contact is intended.
        """
        q = np.asarray(q, float)
        model, data = self.robot.model, self.robot.data
        if q.shape != (model.nq,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q must be a finite ({model.nq},) configuration")
        skipped = self._ignored_pairs(ignore)
        gm, gd = self.geometry_model, self.geometry_data
        pin.computeCollisions(model, data, gm, gd, q, False)  # also updates the geometry placements
        objs = gm.geometryObjects
        hits = [
            (objs[gm.collisionPairs[k].first].name, objs[gm.collisionPairs[k].second].name)
            for k, r in enumerate(gd.collisionResults)
            if r.isCollision()
        ]
        if not self._obstacles:
            return hits
        placements = [gd.oMg[i] for i in range(len(objs))]
        lo, hi = _world_aabbs(self._robot_boxes, placements)
        near = np.all(lo[:, None, :] <= self._env_hi[None], axis=2) & np.all(
            hi[:, None, :] >= self._env_lo[None], axis=2
        )
        for i, j in zip(*(idx.tolist() for idx in np.nonzero(near)), strict=True):
            if (i, j) in skipped:
                continue
            M = placements[i]
            result = coal.CollisionResult()
            tf = coal.Transform3s(M.rotation, M.translation)
            if coal.collide(
                objs[i].geometry, tf, self._obstacles[j].geometry, self._env_transforms[j], self._request, result
            ):
                hits.append((objs[i].name, f"env:{self._obstacles[j].name}"))
        return hits

    def is_collision_free(self, q: np.ndarray, ignore: Iterable[tuple[str, str]] = ()) -> bool:
        """True when no active pair collides at ``q``."""
        return not self.colliding_pairs(q, ignore)


def _local_boxes(geometries) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) centres and half extents of each geometry's box in its own frame (computed once)."""
    centres, halves = np.zeros((len(geometries), 3)), np.zeros((len(geometries), 3))
    for k, g in enumerate(geometries):
        g.computeLocalAABB()
        box_lo, box_hi = np.asarray(g.aabb_local.min_), np.asarray(g.aabb_local.max_)
        centres[k], halves[k] = (box_lo + box_hi) / 2, (box_hi - box_lo) / 2
    return centres, halves


def _world_aabbs(boxes: tuple[np.ndarray, np.ndarray], placements) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) world-frame lower and upper corners bounding local ``boxes`` at their placements."""
    centres, halves = boxes
    lo, hi = np.zeros_like(centres), np.zeros_like(centres)
    for k, M in enumerate(placements):
        R = np.asarray(M.rotation)
        centre = R @ centres[k] + np.asarray(M.translation)
        half = np.abs(R) @ halves[k]
        lo[k], hi[k] = centre - half - _AABB_MARGIN, centre + half + _AABB_MARGIN
    return lo, hi


#: Slack (m) of the broad phase's boxes: touching objects are always tested.
_AABB_MARGIN = 1e-6
