"""Contact points, their normals, tangents and friction coefficients.

World frame, z up, gravity along -z, metres. A contact point ``p_i`` has an inward unit
normal ``n_i`` (pointing from the environment into the robot: the direction in which
the environment can push), tangents ``t1_i`` and ``t2_i = n_i x t1_i`` and a Coulomb
friction coefficient ``mu_i`` (section II-A of the paper).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._validate import cross, float_array, readonly

#: Normals whose norm differs from 1 by at most this are normalised; others are refused.
NORMAL_NORM_TOLERANCE = 1e-3
#: Tangents must be orthogonal to their normal to this (|t1 . n| after normalisation).
TANGENT_ORTHOGONALITY_TOLERANCE = 1e-6


def default_tangents(normals: np.ndarray) -> np.ndarray:
    """The documented deterministic choice of ``t1`` for each normal.

    ``t1`` is the world x axis projected on the contact plane and normalised, so that a
    horizontal contact (n = z) gets ``t1 = x`` and ``t2 = y``; when the normal is within
    about 45 degrees of x (|n_x| > 0.7) the world y axis is projected instead.
    """
    axis = np.where(np.abs(normals[:, :1]) > 0.7, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    t1 = axis - np.sum(axis * normals, axis=1, keepdims=True) * normals
    return t1 / np.linalg.norm(t1, axis=1, keepdims=True)


@dataclass(frozen=True, eq=False)
class ContactSet:
    """``k`` contact points with their friction cones.

    Args:
        points: (k, 3) contact positions, metres, world frame.
        normals: (k, 3) unit normals (norms within ``NORMAL_NORM_TOLERANCE`` of 1 are
            normalised, others raise ``ValueError``).
        mu: friction coefficient, a scalar or (k,) array, every value > 0.
        tangents: optional (k, 3) first tangent ``t1`` per point, orthogonal to the
            normal; ``t2 = n x t1``. When omitted, :func:`default_tangents`.

    Attributes ``points``, ``normals``, ``mu`` (always (k,)), ``t1`` and ``t2`` are
    read-only float64 arrays.
    """

    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray
    tangents: np.ndarray | None = None
    t1: np.ndarray = field(init=False, repr=False)
    t2: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        points = float_array("points", self.points, 2, 3)
        k = points.shape[0]
        if k == 0:
            raise ValueError("points must hold at least one contact point, got an empty (0, 3) array")
        normals = float_array("normals", self.normals, 2, 3)
        if normals.shape[0] != k:
            raise ValueError(f"normals must have shape ({k}, 3) like points, got {normals.shape}")
        norms = np.linalg.norm(normals, axis=1)
        bad = np.abs(norms - 1.0) > NORMAL_NORM_TOLERANCE
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(
                f"normals must be unit vectors (norm within {NORMAL_NORM_TOLERANCE} of 1); "
                f"normals[{i}] has norm {norms[i]:.6g}"
            )
        normals = normals / norms[:, None]
        mu = self.mu
        if isinstance(mu, (bool, str, bytes)) or mu is None:
            raise TypeError(f"mu must be a number or an array of numbers, got {type(mu).__name__}")
        try:
            mu_arr = np.array(mu, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"mu must be a number or an array of numbers, got {mu!r}") from None
        if mu_arr.ndim == 0:
            mu_arr = np.full(k, float(mu_arr))
        if mu_arr.shape != (k,):
            raise ValueError(f"mu must be a scalar or have shape ({k},), got shape {mu_arr.shape}")
        if not np.all(np.isfinite(mu_arr)) or np.any(mu_arr <= 0.0):
            raise ValueError(f"mu must be finite and > 0 for every contact, got {mu!r}")
        if self.tangents is None:
            t1 = default_tangents(normals)
        else:
            t1 = float_array("tangents", self.tangents, 2, 3)
            if t1.shape[0] != k:
                raise ValueError(f"tangents must have shape ({k}, 3) like points, got {t1.shape}")
            tn = np.linalg.norm(t1, axis=1)
            if np.any(tn < 1e-9):
                raise ValueError("tangents must be non-zero vectors")
            t1 = t1 / tn[:, None]
            dots = np.abs(np.sum(t1 * normals, axis=1))
            if np.any(dots > TANGENT_ORTHOGONALITY_TOLERANCE):
                i = int(np.argmax(dots))
                raise ValueError(
                    f"tangents must be orthogonal to their normal (|t1.n| <= "
                    f"{TANGENT_ORTHOGONALITY_TOLERANCE}); tangents[{i}] has |t1.n| = {dots[i]:.3g}"
                )
            t1 = t1 - np.sum(t1 * normals, axis=1, keepdims=True) * normals
            t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
        t2 = cross(normals, t1)
        for name, value in (("points", points), ("normals", normals), ("mu", mu_arr)):
            object.__setattr__(self, name, readonly(value))
        object.__setattr__(self, "tangents", readonly(t1) if self.tangents is not None else None)
        object.__setattr__(self, "t1", readonly(t1))
        object.__setattr__(self, "t2", readonly(t2))

    def __len__(self) -> int:
        return self.points.shape[0]

    @property
    def rotations(self) -> np.ndarray:
        """(k, 3, 3) matrices ``R_i = [t1_i t2_i n_i]^T`` of section V-B (world -> local)."""
        return np.stack([self.t1, self.t2, self.normals], axis=1)
