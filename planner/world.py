"""A scenario's solids as a coal world, built once per plan.

The scenarios package is pure data (numpy geometry, no coal, no pinocchio); this module
is its adapter to the robot stack, in the world frame (z up, metres):

- a box surface: a coal box of its full size at its centre and orientation;
- a polygon surface of the scenario's own: the convex prism of its slab (coal
  ``Convex``), or its face alone (a sheet, as a BVH) when its thickness is 0;
- a mesh: coal BVH models (OBBRSS) of its triangles, split into one per extracted surface
  (named by the surface's label, so that a limb in contact is excused against its own
  face only) and one of the rest (named by the mesh's label).

The same objects serve the collision checker (:class:`robots.CollisionChecker`) and the
root path's trunk test (:class:`planner.root_path.RootValidity`).
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from robots import Obstacle
from scenarios import PolygonSurface, Scenario, Surface


def _bvh(triangles: np.ndarray) -> coal.BVHModelOBBRSS:
    """A coal BVH model of ``triangles`` (t, 3, 3), world coordinates."""
    model = coal.BVHModelOBBRSS()
    V = np.ascontiguousarray(triangles.reshape(-1, 3), dtype=float)
    F = np.arange(len(V), dtype=np.int64).reshape(-1, 3)
    model.beginModel(len(F), len(V))
    model.addVertices(V)
    model.addTriangles(F)
    model.endModel()
    return model


def _prism(surface: PolygonSurface) -> coal.Convex:
    """The slab under a polygon surface, as a coal convex polyhedron (world coordinates)."""
    top = np.asarray(surface.vertices)
    points = coal.StdVec_Vec3s()
    for point in np.vstack([top, top - surface.thickness * surface.normal]):
        points.append(point)
    return coal.Convex.convexHull(points, False, "")


def _fan(surface: PolygonSurface) -> np.ndarray:
    """(v - 2, 3, 3) triangles of a polygon surface's face (a fan from its first corner)."""
    V = np.asarray(surface.vertices)
    return np.stack([np.repeat(V[:1], len(V) - 2, axis=0), V[1:-1], V[2:]], axis=1)


@dataclass(frozen=True)
class World:
    """The coal world of one scenario.

    Attributes:
        obstacles: the :class:`robots.Obstacle` objects, named by the surface or mesh they
            stand for (see the module text), in scenario order.
        lo, hi: (k, 3) world axis-aligned bounds of each obstacle, m (broad phases).
    """

    obstacles: tuple[Obstacle, ...]
    lo: np.ndarray
    hi: np.ndarray

    @staticmethod
    def of(scenario: Scenario) -> World:
        """Build the world of ``scenario``."""
        if not isinstance(scenario, Scenario):
            raise TypeError(f"scenario must be a scenarios.Scenario, got {type(scenario).__name__}")
        identity = pin.SE3.Identity()
        obstacles, lo, hi = [], [], []
        for s in scenario.surfaces:
            if isinstance(s, Surface):
                obstacles.append(Obstacle(s.label, coal.Box(*s.size), pin.SE3(s.rotation, np.asarray(s.center, float))))
            elif s.mesh is not None:
                continue  # its mesh's parts below
            elif s.thickness > 0:
                obstacles.append(Obstacle(s.label, _prism(s), identity))
            else:
                obstacles.append(Obstacle(s.label, _bvh(_fan(s)), identity))
            b = s.bounds()
            lo.append(b[0])
            hi.append(b[1])
        for m in scenario.meshes:
            T = m.triangles
            for name, idx in m.parts():
                obstacles.append(Obstacle(name, _bvh(T[idx]), identity))
                lo.append(T[idx].reshape(-1, 3).min(axis=0))
                hi.append(T[idx].reshape(-1, 3).max(axis=0))
        return World(tuple(obstacles), np.array(lo).reshape(-1, 3), np.array(hi).reshape(-1, 3))

    def collision_objects(self) -> list[coal.CollisionObject]:
        """The obstacles as coal collision objects at their placements (shared geometry)."""
        return [
            coal.CollisionObject(ob.geometry, coal.Transform3s(ob.placement.rotation, ob.placement.translation))
            for ob in self.obstacles
        ]
