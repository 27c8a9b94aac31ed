"""Headings: angles about the world z axis (rad), their unit vectors, rotations and means."""

from __future__ import annotations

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


def mean_yaw(yaws: list[float]) -> float:
    """Circular mean of headings (rad)."""
    return float(np.arctan2(np.mean(np.sin(yaws)), np.mean(np.cos(yaws))))


def wrap_angle(a: float) -> float:
    """``a`` (rad) wrapped to [-pi, pi)."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)
