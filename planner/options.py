"""Planner settings (frozen; units in the field docs)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlannerOptions:
    """Settings of :func:`planner.plan`.

    Attributes:
        step_length: distance between key poses along the root path, m (default 0.15).
        rrt_iterations: maximum RRT iterations for the root path (default 2000).
        rrt_step: RRT extension step, m (default 0.25).
        shortcut_tries: random shortcut attempts on the root path (default 100).
        min_normal_z: a surface supports contacts when its normal has z >= this (0.4, the
            original planner's value).
        db_samples: limb configurations sampled per limb for the candidate database
            (default 10000, as in the original).
        contact_distance: a database sample is a candidate when its effector is within
            this of a surface, m (default 0.10).
        candidates: candidates tried (IK, collision, equilibrium) per contact search (default 25).
        lift_height: how far a limb is lifted from its surface in the "lift" state, m (0.05).
        max_key_pose_attempts: contact changes tried at the final pose to reach the goal (6).
        goal_tolerance: the plan succeeds when both feet are within this of the goal's xy, m (0.35).
        max_foot_distance: largest horizontal distance between two feet contacts, m (0.45).
        search_budget: contact changes explored (depth-first with backtracking) before the
            search gives up (default 80).
        limbs: the limbs the planner may move.
    """

    step_length: float = 0.15
    rrt_iterations: int = 2000
    rrt_step: float = 0.25
    shortcut_tries: int = 100
    min_normal_z: float = 0.4
    db_samples: int = 10000
    contact_distance: float = 0.10
    candidates: int = 25
    lift_height: float = 0.05
    max_key_pose_attempts: int = 6
    goal_tolerance: float = 0.35
    max_foot_distance: float = 0.45
    search_budget: int = 80
    limbs: tuple[str, ...] = ("left_leg", "right_leg", "left_arm", "right_arm")

    def __post_init__(self) -> None:
        for name in (
            "step_length",
            "rrt_step",
            "contact_distance",
            "lift_height",
            "goal_tolerance",
            "max_foot_distance",
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0):
                raise ValueError(f"{name} must be a number > 0 (m), got {v!r}")
        for name in (
            "rrt_iterations",
            "shortcut_tries",
            "db_samples",
            "candidates",
            "max_key_pose_attempts",
            "search_budget",
        ):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {v!r}")
        if not -1.0 <= self.min_normal_z <= 1.0:
            raise ValueError(f"min_normal_z must be in [-1, 1], got {self.min_normal_z!r}")
        if not self.limbs or len(set(self.limbs)) != len(self.limbs):
            raise ValueError(f"limbs must be a non-empty tuple of distinct names, got {self.limbs!r}")
