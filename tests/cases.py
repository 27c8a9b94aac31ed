"""Seeded random contact configurations built by construction (feet of 4 corner points)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

import equilibrium as eq

FOOT = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])
MASS = 58.0


def rotation(axis, angle):
    """Rotation by ``angle`` (rad) about ``axis`` (scipy's rotation vector)."""
    return Rotation.from_rotvec(angle * np.asarray(axis, float) / np.linalg.norm(axis)).as_matrix()


@dataclass(frozen=True)
class Case:
    points: np.ndarray
    normals: np.ndarray
    t1: np.ndarray
    mu: float
    coms: np.ndarray
    mass: float = MASS

    def contacts(self) -> eq.ContactSet:
        return eq.ContactSet(self.points, self.normals, self.mu, tangents=self.t1)

    def arrays(self):
        t2 = np.cross(self.normals, self.t1)
        return self.points, self.normals, self.t1, t2, self.mu


def random_case(rng: np.random.Generator, n_feet: int, max_tilt_deg: float = 50.0, n_coms: int = 12) -> Case:
    """``n_feet`` rectangular contacts in a 1 x 1 x 0.5 m box, random yaw and tilt."""
    pts, nrm, tan = [], [], []
    for _ in range(n_feet):
        yaw = rotation(np.array([0.0, 0.0, 1.0]), rng.uniform(-np.pi, np.pi))
        tilt_axis = np.array([*rng.normal(size=2), 0.0])
        tilt = rotation(tilt_axis, np.deg2rad(rng.uniform(0.0, max_tilt_deg)))
        R = tilt @ yaw
        centre = rng.uniform([-0.5, -0.5, 0.0], [0.5, 0.5, 0.5])
        pts.append(centre + FOOT @ R.T)
        nrm.append(np.tile(R[:, 2], (4, 1)))
        tan.append(np.tile(R[:, 0], (4, 1)))
    points = np.vstack(pts)
    lo, hi = points[:, :2].min(0) - 0.15, points[:, :2].max(0) + 0.15
    near = points[:, :2].mean(0) + rng.uniform(-0.25, 0.25, size=(n_coms // 2, 2))
    xy = np.vstack([rng.uniform(lo, hi, size=(n_coms - n_coms // 2, 2)), near])
    coms = np.column_stack([xy, np.full(n_coms, 0.9)])
    mu = float(rng.uniform(0.3, 1.0))
    return Case(points, np.vstack(nrm), np.vstack(tan), mu, coms)


def battery(seed: int, per_group: int) -> list[tuple[int, Case]]:
    rng = np.random.default_rng(seed)
    return [(n, random_case(rng, n)) for n in (2, 4) for _ in range(per_group)]


def cdd_hard_cases() -> list[tuple[int, Case]]:
    """(generators, case) pairs on which floating-point cdd (pycddlib 3.0) drops facets.

    Regenerated from seed 7: the 2-foot case 7 and the 4-foot case 2 of the m = 8 groups
    (found by running ``pp`` and counting its certification cuts).
    """
    rng = np.random.default_rng(7)
    out = []
    for n_feet in (2, 4):
        for m in (4, 8):
            group = [random_case(rng, n_feet, max_tilt_deg=30.0, n_coms=100) for _ in range(15)]
            if m == 8:
                out.append((m, group[7 if n_feet == 2 else 2]))
    return out
