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

from .humanoid import Humanoid


@dataclass(frozen=True)
class Obstacle:
    """A named environment object: coal geometry and world placement."""

    name: str
    geometry: coal.CollisionGeometry
    placement: pin.SE3


class CollisionChecker:
    """Self and environment collision checks for one robot and one environment."""

    def __init__(self, robot: Humanoid, obstacles: Sequence[Obstacle] = ()) -> None:
        self.robot = robot
        gm = pin.GeometryModel()
        for obj in robot.collision_model.geometryObjects:
            gm.addGeometryObject(obj)
        n_robot = len(robot.collision_model.geometryObjects)
        for pair in robot.collision_model.collisionPairs:
            gm.addCollisionPair(pin.CollisionPair(pair.first, pair.second))
        names = set()
        for ob in obstacles:
            if ob.name in names:
                raise ValueError(f"obstacle names must be unique, {ob.name!r} repeats")
            names.add(ob.name)
            obj = pin.GeometryObject(f"env:{ob.name}", 0, 0, ob.placement, ob.geometry)
            gm.addGeometryObject(obj)
        self._env_index = {ob.name: n_robot + i for i, ob in enumerate(obstacles)}
        for j in self._env_index.values():
            for i in range(n_robot):
                gm.addCollisionPair(pin.CollisionPair(i, j))
        self.geometry_model = gm
        self.geometry_data = gm.createData()
        self._pair_index = {(p.first, p.second): k for k, p in enumerate(gm.collisionPairs)}
        self._robot_index = {obj.name: i for i, obj in enumerate(robot.collision_model.geometryObjects)}

    def _ignored_pairs(self, ignore: Iterable[tuple[str, str]]) -> list[int]:
        out = []
        for limb, surface in ignore:
            if limb not in self.robot.limbs:
                raise ValueError(f"unknown limb {limb!r} in ignore; limbs: {', '.join(self.robot.limbs)}")
            if surface not in self._env_index:
                raise ValueError(f"unknown obstacle {surface!r} in ignore")
            j = self._env_index[surface]
            out += [self._pair_index[(self._robot_index[g], j)] for g in self.robot.limbs[limb].links]
        return out

    def colliding_pairs(self, q: np.ndarray, ignore: Iterable[tuple[str, str]] = ()) -> list[tuple[str, str]]:
        """Names of every colliding geometry pair at ``q``.

        Args:
            q: configuration (model.nq,).
            ignore: (limb, obstacle name) pairs whose contact is intended.
        """
        q = np.asarray(q, float)
        model, data = self.robot.model, self.robot.data
        if q.shape != (model.nq,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q must be a finite ({model.nq},) configuration")
        gm, gd = self.geometry_model, self.geometry_data
        skipped = self._ignored_pairs(ignore)
        for k in skipped:
            gd.deactivateCollisionPair(k)
        try:
            pin.computeCollisions(model, data, gm, gd, q, False)
            hits = [k for k, r in enumerate(gd.collisionResults) if gd.activeCollisionPairs[k] and r.isCollision()]
        finally:
            for k in skipped:
                gd.activateCollisionPair(k)
        objs = gm.geometryObjects
        return [(objs[gm.collisionPairs[k].first].name, objs[gm.collisionPairs[k].second].name) for k in hits]

    def is_collision_free(self, q: np.ndarray, ignore: Iterable[tuple[str, str]] = ()) -> bool:
        """True when no active pair collides at ``q``."""
        return not self.colliding_pairs(q, ignore)
