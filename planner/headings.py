"""Headings: angles about the world z axis (rad), their unit vectors, rotations and means."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin


def heading(yaw: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (3,) along the heading ``yaw`` and to its left."""
    h = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    return h, np.array([-h[1], h[0], 0.0])


def yaw_rotation(yaw: float) -> np.ndarray:
    """Rotation by ``yaw`` (rad) about the world z axis (pinocchio's ``rpyToMatrix``)."""
    return pin.rpy.rpyToMatrix(0.0, 0.0, float(yaw))


def frame_yaw(R: np.ndarray) -> float:
    """Heading (rad) of a frame's x axis projected on the horizontal plane."""
    return float(np.arctan2(R[1, 0], R[0, 0]))


def mean_yaw(yaws) -> float:
    """Circular mean of headings (rad): the heading of the mean of their unit vectors (in
    plain floats: the footstep stage asks this of two headings some 10^5 times a plan)."""
    n = len(yaws)
    if n == 0:
        raise ValueError("mean_yaw: yaws is empty; expected at least one heading")
    s = c = 0.0
    for y in yaws:
        s += math.sin(y)
        c += math.cos(y)
    return math.atan2(s / n, c / n)


def wrap_angle(a: float) -> float:
    """``a`` (rad) wrapped to [-pi, pi)."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)
