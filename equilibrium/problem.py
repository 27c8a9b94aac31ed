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
import math
import types
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import nnls

from ._jit import jit
from ._validate import cross, float_array, freeze, positive_float, readonly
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


@functools.lru_cache(maxsize=64)
def _cone_constants(generators: int) -> tuple[np.ndarray, np.ndarray, float, float, bool]:
    """(sin, cos) of the generator angles, ``cos(pi/m)``, the largest face L1 norm
    ``max_j |sin phi_j| + |cos phi_j|`` and whether all faces share it."""
    theta, phi = cone_angles(generators)
    l1 = np.abs(np.sin(phi)) + np.abs(np.cos(phi))
    sin, cos = readonly(np.sin(theta)), readonly(np.cos(theta))
    return sin, cos, float(np.cos(np.pi / generators)), float(l1.max()), bool(np.ptp(l1) < 1e-12)


def span(points, normals, t1, t2, mu, sin, cos, cos_m, l1_max):
    """Kernel: the span form of the linearised cones about the contacts' centroid.

    Returns ``(gens, V_w, kappa, origin, unit_shift_wrench)``: (k, m, 3) unit generators
    ``(n + mu (sin t1 + cos t2)) / sqrt(1 + mu^2)``, the (6, k m) scaled wrench matrix
    (forces; torques about ``origin``), the (k,) shift factors
    ``kappa = (l1_max + mu cos(pi/m)) / (mu cos(pi/m))`` (``||R b_j||_1`` is
    ``|sin phi_j| + |cos phi_j| + mu cos(pi/m)`` in the contact frame), the centroid and
    the wrench of the unit apex shifts ``kappa_i n_i``.
    """
    k = points.shape[0]
    m = sin.shape[0]
    origin = np.zeros(3)
    for i in range(k):
        for d in range(3):
            origin[d] += points[i, d] / k
    gens = np.empty((k, m, 3))
    V_w = np.empty((6, k * m))
    kappa = np.empty(k)
    usw = np.zeros(6)
    for i in range(k):
        r0, r1, r2 = points[i, 0] - origin[0], points[i, 1] - origin[1], points[i, 2] - origin[2]
        scale = 1.0 / np.sqrt(1.0 + mu[i] * mu[i])
        for j in range(m):
            g0 = (normals[i, 0] + mu[i] * (sin[j] * t1[i, 0] + cos[j] * t2[i, 0])) * scale
            g1 = (normals[i, 1] + mu[i] * (sin[j] * t1[i, 1] + cos[j] * t2[i, 1])) * scale
            g2 = (normals[i, 2] + mu[i] * (sin[j] * t1[i, 2] + cos[j] * t2[i, 2])) * scale
            gens[i, j, 0], gens[i, j, 1], gens[i, j, 2] = g0, g1, g2
            col = i * m + j
            V_w[0, col], V_w[1, col], V_w[2, col] = g0, g1, g2
            V_w[3, col] = r1 * g2 - r2 * g1
            V_w[4, col] = r2 * g0 - r0 * g2
            V_w[5, col] = r0 * g1 - r1 * g0
        kappa[i] = (l1_max + mu[i] * cos_m) / (mu[i] * cos_m)
        s0, s1, s2 = kappa[i] * normals[i, 0], kappa[i] * normals[i, 1], kappa[i] * normals[i, 2]
        usw[0] += s0
        usw[1] += s1
        usw[2] += s2
        usw[3] += r1 * s2 - r2 * s1
        usw[4] += r2 * s0 - r0 * s2
        usw[5] += r0 * s1 - r1 * s0
    return gens, V_w, kappa, origin, usw


@functools.lru_cache(maxsize=1)
def _kernels() -> types.SimpleNamespace:
    return jit(globals(), ("span",))


def cone_generators(contacts: ContactSet, generators: int = 4) -> np.ndarray:
    """(k, m, 3) unit generators of each contact's linearised friction cone (world frame).

    ``(n + mu (sin(theta_j) t1 + cos(theta_j) t2)) / sqrt(1 + mu^2)`` with
    ``theta_j = pi/4 + 2 pi j / m`` (section II-E; ``m = 4`` is eq. (6)), the edges of the
    pyramid inscribed in the true cone: what a viewer draws as the cone of each point.
    """
    if not isinstance(contacts, ContactSet):
        raise TypeError(f"contacts must be an equilibrium.ContactSet, got {type(contacts).__name__}")
    sin, cos, cos_m, l1_max, _ = _cone_constants(check_generators(generators))
    c = contacts
    return freeze(_kernels().span(c.points, c.normals, c.t1, c.t2, c.mu, sin, cos, cos_m, l1_max)[0])


def check_gravity(value) -> tuple[tuple[float, float, float], float]:
    """``value`` (m/s^2) as a float 3-tuple along -z and its norm; ``ValueError`` otherwise."""
    if value is GRAVITY:  # the default is not re-validated
        return GRAVITY, _G0
    g = float_array("gravity", value, 1, 3)
    gravity, g0 = tuple(float(x) for x in g), float(np.linalg.norm(g))
    if g0 <= 0.0 or math.hypot(gravity[0], gravity[1]) > 1e-12 * g0 or gravity[2] >= 0:
        raise ValueError(f"gravity must point along -z (world frame, z up), got {gravity}")
    return gravity, g0


def check_generators(value) -> int:
    """``value`` as an int >= 3 (generators per linearised cone); ``TypeError``/``ValueError``."""
    if type(value) is not int and (isinstance(value, bool) or not isinstance(value, (int, np.integer))):
        raise TypeError(f"generators must be an integer >= 3, got {value!r}")
    if value < 3:
        raise ValueError(f"generators must be an integer >= 3, got {value}")
    return int(value)


_G0 = float(np.linalg.norm(GRAVITY))
_ZERO_WRENCH = readonly(np.zeros(6))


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
        error_scale: optional (k,) factors >= 0, one per contact point: point ``i``'s error
            box is ``|R_i e_i| <= e_max error_scale[i]`` (None: 1 for every point, the
            paper's model). :func:`equilibrium.error_bounds.split_scale` gives the factors
            of bounds per contact (a contact's resultant error shared by its points), and
            robustness is then the largest ``e_max`` the scaled boxes tolerate.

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
    error_scale: np.ndarray | None = None
    weight: float = field(init=False, repr=False)
    exact_shift: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.contacts, ContactSet):
            raise TypeError(f"contacts must be an equilibrium.ContactSet, got {type(self.contacts).__name__}")
        mass = positive_float("mass", self.mass)
        m = check_generators(self.generators)
        e_max = positive_float("e_max", self.e_max, allow_zero=True)
        gravity, g0 = check_gravity(self.gravity)
        scale = self.error_scale
        if scale is not None:
            scale = float_array("error_scale", scale, 1)
            k = len(self.contacts)
            if scale.shape != (k,):
                raise ValueError(f"error_scale must have shape ({k},), one factor per contact point; got {scale.shape}")
            if np.any(scale < 0.0):
                raise ValueError(f"error_scale must be factors >= 0; error_scale[{int(np.argmin(scale))}] is negative")
            scale = freeze(scale)
        # every input is checked here; the matrices are built on first use (:attr:`span_form`):
        # ``lp`` decides its first CoMs in one compiled call that builds what it needs itself.
        # The frozen fields are set at once: one dict update.
        self.__dict__.update(
            mass=mass,
            generators=m,
            e_max=e_max,
            gravity=gravity,
            error_scale=scale,
            weight=mass * g0,
            exact_shift=_cone_constants(m)[4],
        )

    @functools.cached_property
    def span_form(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(generator_dirs, V_w, kappa, origin, unit_shift_wrench)``, read-only (kernel ``span``)."""
        c = self.contacts
        sin, cos, cos_m, l1_max, _ = _cone_constants(self.generators)
        gens, V_w, kappa, origin, usw = _kernels().span(c.points, c.normals, c.t1, c.t2, c.mu, sin, cos, cos_m, l1_max)
        if self.error_scale is not None:  # each point's shift scaled with its error box
            kappa = kappa * self.error_scale
            shifts = kappa[:, None] * c.normals
            usw = np.concatenate([shifts.sum(axis=0), cross(c.points - origin, shifts).sum(axis=0)])
        return tuple(map(freeze, (gens, V_w, kappa, origin, usw)))

    @property
    def generator_dirs(self) -> np.ndarray:
        """(k, m, 3) unit generators of the linearised cones (world frame)."""
        return self.span_form[0]

    @property
    def V_w(self) -> np.ndarray:
        """(6, k m) scaled wrench matrix of the generators (forces; torques about ``origin``)."""
        return self.span_form[1]

    @property
    def kappa(self) -> np.ndarray:
        """(k,) apex shift per newton of ``e_max`` along each normal (section V-B; times the
        point's ``error_scale``)."""
        return self.span_form[2]

    @property
    def origin(self) -> np.ndarray:
        """(3,) the contact points' centroid, m (world): the torques' reference point."""
        return self.span_form[3]

    @property
    def unit_shift_wrench(self) -> np.ndarray:
        """(6,) wrench of the apex shifts ``kappa_i n_i`` for ``e_max`` = 1 N (newtons; metres)."""
        return self.span_form[4]

    @functools.cached_property
    def shift_wrench(self) -> np.ndarray:
        """(6,) scaled wrench ``A l / (m g)`` of the apex shifts at ``e_max``."""
        if self.e_max == 0.0:
            return _ZERO_WRENCH
        return freeze(self.unit_shift_wrench * (self.e_max / self.weight))

    @functools.cached_property
    def faces(self) -> np.ndarray:
        """(k, m, 3) face normals ``sin(phi_j) t1 + cos(phi_j) t2 - mu cos(pi/m) n`` (world)."""
        c = self.contacts
        _, phi = cone_angles(self.generators)
        tang = np.sin(phi)[None, :, None] * c.t1[:, None, :] + np.cos(phi)[None, :, None] * c.t2[:, None, :]
        return freeze(tang - (c.mu * np.cos(np.pi / self.generators))[:, None, None] * c.normals[:, None, :])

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
