"""Seeded random contact configurations of the paper's Tests 1 and 2 (world frame, metres).

A foot (rectangular contact) is four corner points of a ``FOOT_LENGTH x FOOT_WIDTH``
rectangle; its centre is drawn in the 1 x 1 x 0.5 m box of section VI-A, its yaw
uniformly and its tilt (the angle of its normal from the vertical) uniformly in
``[0, max_tilt]`` about a random horizontal axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Friction coefficient of every contact in the paper's tests.
MU = 0.3
#: Robot mass (kg): HRP-2's.
MASS = 58.0
FOOT_LENGTH, FOOT_WIDTH = 0.24, 0.14
BOX_LOW, BOX_HIGH = np.array([-0.5, -0.5, 0.0]), np.array([0.5, 0.5, 0.5])


@dataclass(frozen=True)
class Configuration:
    """``points`` (k, 3), unit ``normals`` (k, 3), ``mu``; CoMs (n, 3) to test."""

    points: np.ndarray
    normals: np.ndarray
    mu: float
    coms: np.ndarray


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def feet(rng: np.random.Generator, n_feet: int, max_tilt: float) -> tuple[np.ndarray, np.ndarray]:
    """(4 n_feet, 3) points and normals of ``n_feet`` random rectangular contacts."""
    corners = 0.5 * np.array(
        [[FOOT_LENGTH, FOOT_WIDTH], [-FOOT_LENGTH, FOOT_WIDTH], [-FOOT_LENGTH, -FOOT_WIDTH], [FOOT_LENGTH, -FOOT_WIDTH]]
    )
    corners = np.column_stack([corners, np.zeros(4)])
    pts, nrm = [], []
    for _ in range(n_feet):
        yaw = _axis_angle(np.array([0.0, 0.0, 1.0]), rng.uniform(-np.pi, np.pi))
        tilt = _axis_angle(np.array([*rng.normal(size=2), 0.0]), rng.uniform(0.0, max_tilt))
        R = tilt @ yaw
        centre = rng.uniform(BOX_LOW, BOX_HIGH)
        pts.append(centre + corners @ R.T)
        nrm.append(np.tile(R[:, 2], (4, 1)))
    return np.vstack(pts), np.vstack(nrm)


def coms_around(rng: np.random.Generator, points: np.ndarray, n: int, margin: float = 0.1) -> np.ndarray:
    """``n`` CoMs uniform in the xy bounding box of the points grown by ``margin`` (relative), 0.8 m up."""
    lo, hi = points[:, :2].min(0), points[:, :2].max(0)
    pad = margin * (hi - lo) + 0.02
    xy = rng.uniform(lo - pad, hi + pad, size=(n, 2))
    return np.column_stack([xy, np.full(n, points[:, 2].mean() + 0.8)])
