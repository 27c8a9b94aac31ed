"""An independent reference for the test suite: the face-form LP (8) with HiGHS.

Written from the paper's formulas without importing the library's cone code: the
linearised cone faces come from cross products of adjacent generators (eq. (6) for
m = 4), robustness is the appendix's ``B (f + e) <= 0`` for every error in the box,
i.e. ``b . f <= -e_max ||R b||_1`` per face, and the wrench is built with cross products written out
in the world frame (no centroid shift, no scaling).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

G = 9.81


def _cross(a, b) -> np.ndarray:
    """``a x b`` of two 3-vectors (written out: ``np.cross`` costs ~15 us a call)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _cross_matrix(p) -> np.ndarray:
    """The matrix of ``f -> p x f``."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def generators(n, t1, t2, mu, m):
    theta = np.pi / 4 + 2 * np.pi * np.arange(m) / m
    return n + mu * (np.sin(theta)[:, None] * t1 + np.cos(theta)[:, None] * t2)


def faces(n, t1, t2, mu, m):
    """Outward face normals b_j (b . f <= 0 inside) from adjacent generator cross products."""
    g = generators(n, t1, t2, mu, m)
    b = np.cross(g, np.roll(g, -1, axis=0))
    b[b @ n > 0] *= -1.0
    return b / np.linalg.norm(b, axis=1, keepdims=True)


def robust_face_bounds(n, t1, t2, mu, m, e_max):
    B = faces(n, t1, t2, mu, m)
    R = np.array([t1, t2, n])
    return B, -e_max * np.abs(B @ R.T).sum(axis=1)


def reference_stable(points, normals, t1, t2, mu, mass, m, e_max, com) -> bool:
    """True iff the face-form LP (8) (robust form of the appendix) is feasible; ``e_max``
    a scalar or one bound per point."""
    k = len(points)
    mu = np.broadcast_to(mu, (k,))
    e_max = np.broadcast_to(np.asarray(e_max, float), (k,))
    A_ub, b_ub = [], []
    for i in range(k):
        B, b = robust_face_bounds(normals[i], t1[i], t2[i], mu[i], m, e_max[i])
        row = np.zeros((m, 3 * k))
        row[:, 3 * i : 3 * i + 3] = B
        A_ub.append(row)
        b_ub.append(b)
    A_eq = np.zeros((6, 3 * k))
    for i in range(k):
        A_eq[:3, 3 * i : 3 * i + 3] = np.eye(3)
        A_eq[3:, 3 * i : 3 * i + 3] = _cross_matrix(points[i])  # p x f as a matrix acting on f
    g = np.array([0.0, 0.0, -G])
    w0 = np.concatenate([-mass * g, -mass * _cross(com, g)])
    problem = {"A_ub": np.vstack(A_ub), "b_ub": np.concatenate(b_ub), "A_eq": A_eq, "b_eq": w0}
    # HiGHS' default (dual simplex after presolve) can end with "model status unknown" on a
    # nearly degenerate draw; its interior point, then its simplex without presolve, decide it
    for method, options in (("highs", {}), ("highs-ipm", {}), ("highs-ds", {"presolve": False})):
        res = linprog(np.zeros(3 * k), **problem, bounds=[(None, None)] * (3 * k), method=method, options=options)
        if res.status in (0, 2):
            return res.status == 0
    raise RuntimeError(res.message)


def near_boundary(case, m, e_max, com, delta) -> bool:
    """True when the reference verdict changes within ``delta`` (m) of ``com`` in x or y."""
    v = [
        reference_stable(*case.arrays(), case.mass, m, e_max, com + d)
        for d in delta * np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])
    ]
    return len(set(v)) > 1


def shift_factors(normals, t1, t2, mu, m):
    """Per contact ``max_j ||R b_j||_1 / |b_j . n|`` over its faces (the documented shift model).

    Moving the apex of a cone by ``s n`` turns ``b . f <= 0`` into ``b . f <= s (b . n)``;
    ``s = e_max`` times this factor makes every face at least as tight as the appendix's
    ``b . f <= -e_max ||R b||_1`` (equal for every face when m = 4 or 8).
    """
    k = len(normals)
    mu = np.broadcast_to(mu, (k,))
    out = np.empty(k)
    for i in range(k):
        B = faces(normals[i], t1[i], t2[i], mu[i], m)
        R = np.array([t1[i], t2[i], normals[i]])
        out[i] = np.max(np.abs(B @ R.T).sum(axis=1) / np.abs(B @ normals[i]))
    return out


def _shift_lp(points, normals, t1, t2, mu, mass, m, com, e_max, scale=None):
    """Face-form LP (8) of the shift model: feasibility at ``e_max``, or ``max e`` when None;
    point ``i``'s box scaled by ``scale[i]`` when given."""
    k = len(points)
    mu = np.broadcast_to(mu, (k,))
    kappa = shift_factors(normals, t1, t2, mu, m) * (1.0 if scale is None else np.asarray(scale, float))
    n_var = 3 * k + (1 if e_max is None else 0)
    A_ub, b_ub = [], []
    for i in range(k):
        B = faces(normals[i], t1[i], t2[i], mu[i], m)
        row = np.zeros((m, n_var))
        row[:, 3 * i : 3 * i + 3] = B
        tight = kappa[i] * (B @ normals[i])  # <= 0: b . f <= e kappa (b . n)
        if e_max is None:
            row[:, -1] = -tight
            A_ub.append(row)
            b_ub.append(np.zeros(m))
        else:
            A_ub.append(row)
            b_ub.append(e_max * tight)
    A_eq = np.zeros((6, n_var))
    for i in range(k):
        A_eq[:3, 3 * i : 3 * i + 3] = np.eye(3)
        A_eq[3:, 3 * i : 3 * i + 3] = _cross_matrix(points[i])
    g = np.array([0.0, 0.0, -G])
    w0 = np.concatenate([-mass * g, -mass * _cross(com, g)])
    cost = np.zeros(n_var)
    if e_max is None:
        cost[-1] = -1.0
    for method in ("highs", "highs-ds", "highs-ipm"):  # HiGHS's choice, then its two solvers
        res = linprog(
            cost,
            A_ub=np.vstack(A_ub),
            b_ub=np.concatenate(b_ub),
            A_eq=A_eq,
            b_eq=w0,
            bounds=[(None, None)] * n_var,
            method=method,
        )
        if res.status in (0, 2, 3):
            return res
    raise RuntimeError(res.message)


def shift_model_stable(points, normals, t1, t2, mu, mass, m, e_max, com) -> bool:
    """The documented model's verdict (the library's): the face-form LP with shifted apexes."""
    return _shift_lp(points, normals, t1, t2, mu, mass, m, com, float(e_max)).status == 0


def shift_model_robustness(points, normals, t1, t2, mu, mass, m, com, scale=None) -> float:
    """Largest e_max (N) at which ``com`` is stable in the documented model (+-inf when none);
    point ``i``'s box ``e_max scale[i]`` when ``scale`` is given."""
    res = _shift_lp(points, normals, t1, t2, mu, mass, m, com, None, scale)
    if res.status == 0:
        return float(res.x[-1])
    return float("inf") if res.status == 3 else float("-inf")
