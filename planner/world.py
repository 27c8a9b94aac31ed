"""A scenario's surfaces as a coal world, built once per plan.

The scenarios package is pure data (numpy geometry, no coal, no pinocchio); this module
is its adapter to the robot stack: one coal box per surface, placed in the world frame
(z up, metres). The same boxes serve the collision checker (:class:`robots.CollisionChecker`)
and the root path's trunk test (:class:`planner.root_path.RootValidity`).
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from robots import Obstacle
from scenarios import Scenario


@dataclass(frozen=True)
class World:
    """The coal world of one scenario.

    Attributes:
        obstacles: one :class:`robots.Obstacle` per surface, named by its label (a coal box
            of the surface's full size at its centre and orientation), in scenario order.
    """

    obstacles: tuple[Obstacle, ...]

    @staticmethod
    def of(scenario: Scenario) -> World:
        """Build the world of ``scenario`` (one coal box per surface)."""
        if not isinstance(scenario, Scenario):
            raise TypeError(f"scenario must be a scenarios.Scenario, got {type(scenario).__name__}")
        return World(
            tuple(
                Obstacle(s.label, coal.Box(*s.size), pin.SE3(s.rotation, np.asarray(s.center, float)))
                for s in scenario.surfaces
            )
        )

    def collision_objects(self) -> list[coal.CollisionObject]:
        """The obstacles as coal collision objects at their placements (shared geometry)."""
        return [
            coal.CollisionObject(ob.geometry, coal.Transform3s(ob.placement.rotation, ob.placement.translation))
            for ob in self.obstacles
        ]
