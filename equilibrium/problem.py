"""The linearised static-equilibrium problem shared by every backend.

Notation of the paper (section II): forces ``f = V_f beta + l`` with ``beta >= 0``
(span form of the linearised cones, section II-E, shifted by ``l`` for robustness,
section V-B); gravito-inertial wrench ``w = A f`` (eq. 3); static equilibrium
``A f = w0(c) = D c_xy + d`` (eqs. 4-5).

Internally everything is expressed about ``origin`` (the centroid of the contact
points) and wrenches are divided by the weight ``m g``: forces are then fractions of the
weight and torques are metres, which keeps the numbers of order one. The scaled
equilibrium wrench of a CoM ``c`` (relative to ``origin``) is
``(0, 0, 1, c_y, -c_x, 0) - A l / (m g)``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import nnls

from ._validate import cross, float_array, positive_float, readonly
from .contacts import ContactSet

#: Default gravity, m/s^2, world frame (z up).
GRAVITY = (0.0, 0.0, -9.81)
#: A wrench is in the cone when the non-negative least-squares residual (scaled units:
#: fraction of the weight, metres) is at most this.
FEASIBILITY_TOLERANCE = 1e-9


@functools.lru_cache(maxsize=64)
def cone_angles(generators: int) -> tuple[np.ndarray, np.ndarray]:
    """Generator angles ``theta_j = pi/4 + 2 pi j / m`` and face angles ``theta_j + pi/m``.

    Angles are measured in the tangent plane from ``t2`` towards ``t1``: the unit vector
    at angle ``a`` is ``sin(a) t1 + cos(a) t2``.
    """
    theta = np.pi / 4 + 2 * np.pi * np.arange(generators) / generators
    return readonly(theta), readonly(theta + np.pi / generators)


@dataclass(frozen=True, eq=False)
class EquilibriumProblem:
    """Validated inputs of a test and the matrices every method builds on.

    Args:
        contacts: the :class:`ContactSet`.
        mass: robot mass, kg, > 0.
        generators: number ``m >= 3`` of generators of each linearised cone.
        e_max: bound on the contact-force tracking error, N, >= 0 (section V-B:
            ``|R_i e_i| <= e_max`` componentwise in the contact frame).
        gravity: gravity acceleration, m/s^2; must point along -z (the support section
            is a vertical cylinder only then, section II-B).

    Linearised cone (``m`` generators, inscribed in the true cone)::

        generator j:  n + mu (sin(theta_j) t1 + cos(theta_j) t2),  theta_j = pi/4 + 2 pi j/m
        face j:       (sin(phi_j) t1 + cos(phi_j) t2 - mu cos(pi/m) n) . f <= 0,
                      phi_j = theta_j + pi/m

    For ``m = 4`` the faces are eq. (6) divided by sqrt(2).

    Robustness (appendix, generalised): ``B(f + e) <= 0`` for every error in the box
    holds iff each face row ``b_j`` satisfies ``b_j . f <= -e_max ||R b_j||_1``. Moving
    the cone apex along the normal by ``s`` gives ``b_j . f <= -s mu cos(pi/m)``, so
    the shift ``l_i = e_max kappa_i n_i`` with
    ``kappa_i = max_j ||R b_j||_1 / (mu_i cos(pi/m))`` is sufficient for every face.
    When all faces have the same L1 norm (m = 4, m = 8: ``exact_shift`` is True) it is
    also necessary, and for m = 4 it is the paper's
    ``l_i = e_max (sqrt(2) + mu_i) / mu_i n_i``; for other m it is conservative.
    """

    contacts: ContactSet
    mass: float
    generators: int = 4
    e_max: float = 0.0
    gravity: tuple[float, float, float] = GRAVITY
    origin: np.ndarray = field(init=False, repr=False)
    weight: float = field(init=False, repr=False)
    generator_dirs: np.ndarray = field(init=False, repr=False)
    faces: np.ndarray = field(init=False, repr=False)
    kappa: np.ndarray = field(init=False, repr=False)
    exact_shift: bool = field(init=False, repr=False)
    V_w: np.ndarray = field(init=False, repr=False)
    unit_shift_wrench: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.contacts, ContactSet):
            raise TypeError(f"contacts must be an equilibrium.ContactSet, got {type(self.contacts).__name__}")
        mass = positive_float("mass", self.mass)
        if isinstance(self.generators, bool) or not isinstance(self.generators, (int, np.integer)):
            raise TypeError(f"generators must be an integer >= 3, got {self.generators!r}")
        if self.generators < 3:
            raise ValueError(f"generators must be an integer >= 3, got {self.generators}")
        e_max = positive_float("e_max", self.e_max, allow_zero=True)
        gravity = float_array("gravity", self.gravity, 1, 3)
        g0 = float(np.linalg.norm(gravity))
        if g0 <= 0.0 or np.linalg.norm(gravity[:2]) > 1e-12 * g0 or gravity[2] >= 0:
            raise ValueError(f"gravity must point along -z (world frame, z up), got {tuple(gravity)}")
        c = self.contacts
        m = int(self.generators)
        theta, phi = cone_angles(m)
        mu = c.mu[:, None, None]
        tang = lambda a: np.sin(a)[None, :, None] * c.t1[:, None, :] + np.cos(a)[None, :, None] * c.t2[:, None, :]  # noqa: E731
        gens = c.normals[:, None, :] + mu * tang(theta)
        gens /= np.linalg.norm(gens, axis=2, keepdims=True)
        cos_m = np.cos(np.pi / m)
        faces = tang(phi) - mu * cos_m * c.normals[:, None, :]
        # ||R b_j||_1 in the contact frame: |sin phi| + |cos phi| + mu cos(pi/m).
        l1 = (np.abs(np.sin(phi)) + np.abs(np.cos(phi)))[None, :] + c.mu[:, None] * cos_m
        kappa = l1.max(axis=1) / (c.mu * cos_m)
        origin = c.points.mean(axis=0)
        rel = c.points - origin
        k = len(c)
        gens_flat = gens.reshape(k * m, 3)
        torques = cross(np.repeat(rel, m, axis=0), gens_flat)
        V_w = np.vstack([gens_flat.T, torques.T])
        weight = mass * g0
        unit_shift = kappa[:, None] * c.normals
        unit_shift_wrench = np.concatenate([unit_shift.sum(0), cross(rel, unit_shift).sum(0)])
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "generators", m)
        object.__setattr__(self, "e_max", e_max)
        object.__setattr__(self, "gravity", tuple(float(x) for x in gravity))
        object.__setattr__(self, "origin", readonly(origin))
        object.__setattr__(self, "weight", weight)
        object.__setattr__(self, "generator_dirs", readonly(gens))
        object.__setattr__(self, "faces", readonly(faces))
        object.__setattr__(self, "kappa", readonly(kappa))
        object.__setattr__(self, "exact_shift", bool(np.ptp(l1, axis=1).max() < 1e-12))
        object.__setattr__(self, "V_w", readonly(V_w))
        object.__setattr__(self, "unit_shift_wrench", readonly(unit_shift_wrench))

    # -- conversions -----------------------------------------------------------------
    def robust_shift(self, e_max: float | None = None) -> np.ndarray:
        """(k, 3) cone apex shifts ``l_i = e_max kappa_i n_i`` in newtons (section V-B)."""
        e = self.e_max if e_max is None else e_max
        return e * self.kappa[:, None] * self.contacts.normals

    def relative_xy(self, coms: np.ndarray) -> np.ndarray:
        """CoM xy relative to ``origin`` (the z coordinate does not matter, section II-B)."""
        return coms[..., :2] - self.origin[:2]

    def wrench(self, rel_xy: np.ndarray, e_max: float | None = None) -> np.ndarray:
        """(n, 6) scaled equilibrium wrenches ``(w0(c) - A l) / (m g)`` for relative CoMs."""
        e = self.e_max if e_max is None else e_max
        rel_xy = np.atleast_2d(rel_xy)
        w = np.zeros((rel_xy.shape[0], 6))
        w[:, 2] = 1.0
        w[:, 3] = rel_xy[:, 1]
        w[:, 4] = -rel_xy[:, 0]
        return w - (e / self.weight) * self.unit_shift_wrench

    def forces(self, beta: np.ndarray, e_max: float | None = None) -> np.ndarray:
        """(k, 3) contact forces in newtons from generator weights ``beta`` (scaled units)."""
        k, m = len(self.contacts), self.generators
        f = np.einsum("kmj,km->kj", self.generator_dirs, beta.reshape(k, m)) * self.weight
        return f + self.robust_shift(e_max)

    def solve_span(self, wrench: np.ndarray) -> tuple[np.ndarray, float]:
        """Non-negative least squares ``min ||V_w beta - wrench||, beta >= 0`` (scaled).

        This is the feasibility LP (8) in span form: the wrench is in the cone iff the
        residual is zero (Lawson-Hanson active set, exact in finitely many steps).
        When the residual ``r = wrench - V_w beta`` is not zero it is a separating
        direction: ``V_w^T r <= 0`` and ``r . wrench = ||r||^2 > 0``.
        """
        beta, res = nnls(self.V_w, wrench, maxiter=50 * self.V_w.shape[1])
        return beta, float(res)
