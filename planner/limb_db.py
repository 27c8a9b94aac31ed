"""Per-limb databases of configurations sampled offline within joint limits.

Each sample stores the limb's joint values and the placement of its contact frame in
the root frame (root at the origin, other joints at the reference posture). A query
puts the samples at a root placement and keeps those whose effector lies within a
distance of a supporting surface (vectorised over samples and surfaces), the octree of
the original planner being replaced by a brute-force numpy pass (10 000 samples x 20
surfaces take about a millisecond).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from robots import Robot
from scenarios import Surface


@dataclass(frozen=True)
class Candidates:
    """Samples near surfaces: indices, world effector positions, rotations, surface per sample."""

    index: np.ndarray
    position: np.ndarray
    rotation: np.ndarray
    surface: list[Surface]
    distance: np.ndarray


class LimbDatabase:
    """``n`` seeded samples of one limb's joints and its effector placement (root frame)."""

    def __init__(self, robot: Robot, limb: str, n: int, rng: np.random.Generator) -> None:
        L = robot.limbs[limb]
        self.limb = limb
        span = L.upper - L.lower
        self.joints = L.lower + 0.02 * span + rng.random((n, len(L.joints))) * 0.96 * span
        q = robot.q_ref.copy()
        q[:7] = [0, 0, 0, 0, 0, 0, 1]
        fid = robot.model.getFrameId(L.frame)
        pos = np.empty((n, 3))
        rot = np.empty((n, 3, 3))
        idx = list(L.idx_q)
        model, data = robot.model, robot.data
        for i in range(n):
            q[idx] = self.joints[i]
            pin.forwardKinematics(model, data, q)
            M = pin.updateFramePlacement(model, data, fid)
            pos[i] = M.translation
            rot[i] = M.rotation
        self.position = pos
        self.rotation = rot
        self._boxes: tuple = (None, None)  # (surfaces, (lo, hi)) of the last query

    def _face_boxes(self, surfaces) -> tuple[np.ndarray, np.ndarray]:
        """(n, 3) world boxes of the surfaces' top faces, kept for the same surfaces."""
        if self._boxes[0] is not surfaces:
            bounds = [s.face_bounds() for s in surfaces]
            self._boxes = (surfaces, (np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])))
        return self._boxes[1]

    def query(
        self, root_R: np.ndarray, root_p: np.ndarray, surfaces, distance: float, min_alignment: float
    ) -> Candidates:
        """Samples whose effector, with the root at (R, p), is within ``distance`` of a surface
        and whose frame z axis is within ``arccos(min_alignment)`` of that surface's normal."""
        P = self.position @ root_R.T + root_p
        Z = np.einsum("ij,njk->nik", root_R, self.rotation)[:, :, 2]
        best_d = np.full(len(P), np.inf)
        best_s = np.full(len(P), -1)
        # broad phase: a surface whose top face's box is farther than ``distance`` from the
        # samples' box cannot be the nearest within ``distance`` of any sample (same result)
        lo, hi = self._face_boxes(surfaces)
        near = np.all((lo <= P.max(axis=0) + distance) & (hi >= P.min(axis=0) - distance), axis=1)
        for k in np.flatnonzero(near).tolist():
            # only the samples within ``distance`` of the face's box can be within
            # ``distance`` of the face (the others' nearest surface is another, or none)
            sel = np.flatnonzero(np.all((P >= lo[k] - distance) & (P <= hi[k] + distance), axis=1))
            if not len(sel):
                continue
            s = surfaces[k]
            d = s.face_distances(P[sel])
            ok = (Z[sel] @ s.rotation[:, 2] >= min_alignment) & (d < best_d[sel])
            best_d[sel[ok]] = d[ok]
            best_s[sel[ok]] = k
        keep = np.flatnonzero(best_d <= distance)
        return Candidates(
            keep,
            P[keep],
            np.einsum("ij,njk->nik", root_R, self.rotation[keep]),
            [surfaces[i] for i in best_s[keep]],
            best_d[keep],
        )
