"""Contact points, their normals, tangents and friction coefficients.

World frame, z up, gravity along -z, metres. A contact point ``p_i`` has an inward unit
normal ``n_i`` (pointing from the environment into the robot: the direction in which
the environment can push), tangents ``t1_i`` and ``t2_i = n_i x t1_i`` and a Coulomb
friction coefficient ``mu_i`` (section II-A of the paper).
"""

from __future__ import annotations

import functools
import types
from dataclasses import dataclass, field

import numpy as np

from ._jit import jit
from ._validate import float_rows, freeze

#: Normals whose norm differs from 1 by at most this are normalised; others are refused.
NORMAL_NORM_TOLERANCE = 1e-3
#: Largest friction coefficient accepted. Beyond it the generators' normal component
#: (``1 / sqrt(1 + mu^2)``) falls to the solvers' tolerances and the cones degenerate
#: into half-spaces numerically (at mu = 1e12 every method said "not stable" where the
#: LP with robustness +71 N says stable); no contact has a friction coefficient near it.
MAX_FRICTION = 1e6
#: Tangents must be orthogonal to their normal to this (|t1 . n| after normalisation).
TANGENT_ORTHOGONALITY_TOLERANCE = 1e-6


def default_tangents(normals: np.ndarray) -> np.ndarray:
    """The documented deterministic choice of ``t1`` for each (unit) normal.

    ``t1`` is the world x axis projected on the contact plane and normalised, so that a
    horizontal contact (n = z) gets ``t1 = x`` and ``t2 = y``; when the normal is within
    about 45 degrees of x (|n_x| > 0.7) the world y axis is projected instead.
    """
    normals = np.ascontiguousarray(normals, dtype=np.float64)
    return _kernels().frames(normals, normals, normals, False, np.ones(len(normals)))[4]


_OK, _BAD_NORMAL, _ZERO_TANGENT, _OBLIQUE_TANGENT, _NOT_FINITE, _BAD_MU = 0, 1, 2, 3, 4, 5
_NAMES = ("points", "normals", "tangents")


def frames(points, normals, tangents, given, mu):
    """Kernel: checks, unit normals and the frames ``t1``, ``t2 = n x t1`` of each contact.

    ``tangents`` is used when ``given`` (normalised, checked orthogonal, re-projected),
    else :func:`default_tangents`. Returns ``(status, index, value, n, t1, t2)``; a
    non-zero status names the first offending row and its value (for a non-finite
    entry, ``value`` is 0, 1 or 2 for points, normals, tangents).
    """
    k = normals.shape[0]
    n = np.empty((k, 3))
    t1 = np.empty((k, 3))
    t2 = np.empty((k, 3))
    for i in range(k):
        for d in range(3):
            if not np.isfinite(points[i, d]):
                return _NOT_FINITE, i, 0.0, n, t1, t2
            if not np.isfinite(normals[i, d]):
                return _NOT_FINITE, i, 1.0, n, t1, t2
            if given and not np.isfinite(tangents[i, d]):
                return _NOT_FINITE, i, 2.0, n, t1, t2
        if not (mu[i] > 0.0 and mu[i] <= MAX_FRICTION):
            return _BAD_MU, i, mu[i], n, t1, t2
        norm = np.sqrt(normals[i, 0] ** 2 + normals[i, 1] ** 2 + normals[i, 2] ** 2)
        if abs(norm - 1.0) > NORMAL_NORM_TOLERANCE:
            return _BAD_NORMAL, i, norm, n, t1, t2
        n0, n1, n2 = normals[i, 0] / norm, normals[i, 1] / norm, normals[i, 2] / norm
        if given:
            a0, a1, a2 = tangents[i, 0], tangents[i, 1], tangents[i, 2]
            size = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            if size < 1e-9:
                return _ZERO_TANGENT, i, size, n, t1, t2
            a0, a1, a2 = a0 / size, a1 / size, a2 / size
            dot = a0 * n0 + a1 * n1 + a2 * n2
            if abs(dot) > TANGENT_ORTHOGONALITY_TOLERANCE:
                return _OBLIQUE_TANGENT, i, abs(dot), n, t1, t2
        else:
            a0, a1, a2 = (0.0, 1.0, 0.0) if abs(n0) > 0.7 else (1.0, 0.0, 0.0)
            dot = a0 * n0 + a1 * n1 + a2 * n2
        a0, a1, a2 = a0 - dot * n0, a1 - dot * n1, a2 - dot * n2
        size = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        a0, a1, a2 = a0 / size, a1 / size, a2 / size
        n[i, 0], n[i, 1], n[i, 2] = n0, n1, n2
        t1[i, 0], t1[i, 1], t1[i, 2] = a0, a1, a2
        t2[i, 0], t2[i, 1], t2[i, 2] = n1 * a2 - n2 * a1, n2 * a0 - n0 * a2, n0 * a1 - n1 * a0
    return _OK, -1, 0.0, n, t1, t2


def frame_error(status: int, i: int, value: float) -> ValueError:
    """The ``ValueError`` naming the argument and row of a non-zero :func:`frames` status."""
    if status == _NOT_FINITE:
        name = _NAMES[int(value)]
        return ValueError(f"{name} must be finite (no NaN or inf); {name}[{i}] is not")
    if status == _BAD_MU:
        return ValueError(f"mu must be > 0 and <= {MAX_FRICTION:g} for every contact; mu[{i}] = {value!r}")
    if status == _BAD_NORMAL:
        return ValueError(
            f"normals must be unit vectors (norm within {NORMAL_NORM_TOLERANCE} of 1); "
            f"normals[{i}] has norm {value:.6g}"
        )
    if status == _ZERO_TANGENT:
        return ValueError(f"tangents must be non-zero vectors; tangents[{i}] has norm {value:.3g}")
    if status == _OBLIQUE_TANGENT:
        return ValueError(
            f"tangents must be orthogonal to their normal (|t1.n| <= "
            f"{TANGENT_ORTHOGONALITY_TOLERANCE}); tangents[{i}] has |t1.n| = {value:.3g}"
        )
    return ValueError(f"contacts: unknown kernel status {status}")  # pragma: no cover


@functools.lru_cache(maxsize=1)
def _kernels() -> types.SimpleNamespace:
    return jit(globals(), ("frames",))


@dataclass(frozen=True, eq=False)
class ContactSet:
    """``k`` contact points with their friction cones.

    Args:
        points: (k, 3) contact positions, metres, world frame.
        normals: (k, 3) unit normals (norms within ``NORMAL_NORM_TOLERANCE`` of 1 are
            normalised, others raise ``ValueError``).
        mu: friction coefficient, a scalar or (k,) array, every value in (0, ``MAX_FRICTION``].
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
        points = float_rows("points", self.points)  # finiteness: in the kernel
        if points is self.points:
            points = points.copy()  # the set keeps its own read-only copy
        k = points.shape[0]
        if k == 0:
            raise ValueError("points must hold at least one contact point, got an empty (0, 3) array")
        normals = float_rows("normals", self.normals)  # read by the kernel, which returns its own
        if normals.shape[0] != k:
            raise ValueError(f"normals must have shape ({k}, 3) like points, got {normals.shape}")
        mu = self.mu
        if type(mu) is float:  # the common case: one coefficient for every contact
            mu_arr = np.empty(k)
            mu_arr.fill(mu)  # (a third of np.full's cost)
        elif isinstance(mu, (bool, str, bytes)) or mu is None:
            raise TypeError(f"mu must be a number or an array of numbers, got {type(mu).__name__}")
        else:
            try:
                mu_arr = np.array(mu, dtype=np.float64)
            except (TypeError, ValueError):
                raise TypeError(f"mu must be a number or an array of numbers, got {mu!r}") from None
            if mu_arr.ndim == 0:
                mu_arr = np.full(k, float(mu_arr))
            if mu_arr.shape != (k,):
                raise ValueError(f"mu must be a scalar or have shape ({k},), got shape {mu_arr.shape}")
        if self.tangents is None:
            tangents = normals
        else:
            tangents = float_rows("tangents", self.tangents)
            if tangents.shape[0] != k:
                raise ValueError(f"tangents must have shape ({k}, 3) like points, got {tangents.shape}")
        status, i, value, normals, t1, t2 = _kernels().frames(
            points, normals, tangents, self.tangents is not None, mu_arr
        )
        if status != _OK:
            raise frame_error(status, i, value)
        # every array here is a fresh copy: freezing it in place is enough (the frozen fields
        # set at once: one dict update, not six object.__setattr__ calls)
        self.__dict__.update(
            points=freeze(points),
            normals=freeze(normals),
            mu=freeze(mu_arr),
            t1=freeze(t1),
            t2=freeze(t2),
            tangents=t1 if self.tangents is not None else None,
        )

    def __len__(self) -> int:
        return self.points.shape[0]

    @property
    def rotations(self) -> np.ndarray:
        """(k, 3, 3) matrices ``R_i = [t1_i t2_i n_i]^T`` of section V-B (world -> local)."""
        return np.stack([self.t1, self.t2, self.normals], axis=1)
