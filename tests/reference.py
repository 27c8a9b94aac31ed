"""An independent reference for the test suite: the face-form LP (8) with HiGHS.

Written from the paper's formulas without importing the library's cone code: the
linearised cone faces come from cross products of adjacent generators (eq. (6) for
m = 4), robustness is the appendix's ``B (f + e) <= 0`` for every error in the box,
i.e. ``b . f <= -e_max ||R b||_1`` per face, and the wrench is built with ``np.cross``
in the world frame (no centroid shift, no scaling).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

G = 9.81


def generators(n, t1, t2, mu, m):
    theta = np.pi / 4 + 2 * np.pi * np.arange(m) / m
    return np.array([n + mu * (np.sin(a) * t1 + np.cos(a) * t2) for a in theta])


def faces(n, t1, t2, mu, m):
    """Outward face normals b_j (b . f <= 0 inside) from adjacent generator cross products."""
    g = generators(n, t1, t2, mu, m)
    rows = []
    for j in range(m):
        b = np.cross(g[j], g[(j + 1) % m])
        if b @ n > 0:
            b = -b
        rows.append(b / np.linalg.norm(b))
    return np.array(rows)


def robust_face_bounds(n, t1, t2, mu, m, e_max):
    B = faces(n, t1, t2, mu, m)
    R = np.array([t1, t2, n])
    return B, -e_max * np.abs(B @ R.T).sum(axis=1)


def reference_stable(points, normals, t1, t2, mu, mass, m, e_max, com) -> bool:
    """True iff the face-form LP (8) (robust form of the appendix) is feasible."""
    k = len(points)
    mu = np.broadcast_to(mu, (k,))
    A_ub, b_ub = [], []
    for i in range(k):
        B, b = robust_face_bounds(normals[i], t1[i], t2[i], mu[i], m, e_max)
        row = np.zeros((m, 3 * k))
        row[:, 3 * i : 3 * i + 3] = B
        A_ub.append(row)
        b_ub.append(b)
    A_eq = np.zeros((6, 3 * k))
    for i in range(k):
        A_eq[:3, 3 * i : 3 * i + 3] = np.eye(3)
        # p x f as a matrix acting on f
        A_eq[3:, 3 * i : 3 * i + 3] = np.array([np.cross(points[i], e) for e in np.eye(3)]).T
    g = np.array([0.0, 0.0, -G])
    w0 = np.concatenate([-mass * g, -mass * np.cross(com, g)])
    res = linprog(
        np.zeros(3 * k),
        A_ub=np.vstack(A_ub),
        b_ub=np.concatenate(b_ub),
        A_eq=A_eq,
        b_eq=w0,
        bounds=[(None, None)] * (3 * k),
        method="highs",
    )
    if res.status not in (0, 2):
        raise RuntimeError(res.message)
    return res.status == 0


def near_boundary(case, m, e_max, com, delta) -> bool:
    """True when the reference verdict changes within ``delta`` (m) of ``com`` in x or y."""
    v = [
        reference_stable(*case.arrays(), case.mass, m, e_max, com + d)
        for d in delta * np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])
    ]
    return len(set(v)) > 1
