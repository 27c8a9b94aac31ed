"""Force errors bounded per contact, beside the paper's per-point model.

The paper bounds the force error of every contact *point*: ``|R_i e_i| <= e_max``
componentwise in the point's frame (section V-B). A force-controlled limb tracks the
resultant of its patch, so its error is better stated per *contact*: contact ``c`` (the
points of one limb, sharing one frame ``R_c``) receives a resultant error ``eps_c`` with
``|R_c eps_c| <= e_max b_c`` componentwise, acting at the patch's centroid ``g_c`` (no
moment error). ``b_c`` is the contact's bound in units of ``e_max``: a hand tracked twice
as well as a foot has half the foot's ``b``. Two readings of what the patch does with it:

- **Split** (:func:`split_scale`): the patch shares the error evenly, ``e_i = eps_c / p_c``
  at each of its ``p_c`` points (the resultant is then ``eps_c`` and its moment about
  ``g_c`` is zero). Every point's force must stay in its cone for every ``eps_c`` in the
  box, which is exactly the paper's condition with point ``i``'s box scaled by
  ``b_c / p_c``: :class:`~equilibrium.problem.EquilibriumProblem`'s ``error_scale``, so
  every backend takes it (the cone apexes shift by ``e_max kappa_i b_c / p_c``).
- **Redistributed** (:func:`redistributed_robustness`): the points may share the error in
  any way that keeps each force in its cone. Robust iff, for every vertex ``v`` of the
  box, the contact's wrench plus ``(v, g_c x v)`` is a wrench of forces in the contact's
  cones: an LP over the 8 vertices of each contact's box (HiGHS), the most permissive
  reading, used here as an independent bound: split <= redistributed.

Exactly when they reduce to the paper's model: the split model with ``b_c = p_c`` for
every contact (each contact's resultant bound is ``p_c e_max``) is the paper's model,
point for point (``error_scale`` = 1). For a contact of one point (a ball foot) the
three agree at ``b_c = 1``: the error acts at the point itself and there is nothing to
redistribute. For patches of several points, the paper's model at ``e_max`` implies the
per-contact models at ``b_c = p_c``; the converse fails (the split and redistributed
models tolerate errors the point boxes do not contain, and the point boxes contain
errors with a moment about ``g_c``).

Units: newtons; contact points and CoMs in metres, world frame, z up.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ._lp import OPTIMAL, UNBOUNDED, solve_lp
from ._validate import cross, float_array
from .contacts import ContactSet
from .problem import GRAVITY, EquilibriumProblem

#: The 8 vertices of the unit box ``[-1, 1]^3``.
_VERTICES = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


def _labels(contact_of, k: int | None = None) -> np.ndarray:
    """``contact_of`` as (k,) integer labels 0..n-1, every label used; ``ValueError`` otherwise."""
    if isinstance(contact_of, (str, bytes)) or contact_of is None:
        raise TypeError(f"contact_of must be a sequence of integer contact labels, got {type(contact_of).__name__}")
    labels = np.asarray(contact_of)
    if labels.ndim != 1 or labels.size == 0 or not np.issubdtype(labels.dtype, np.integer):
        raise ValueError(f"contact_of must be a non-empty 1-D sequence of integers, got {contact_of!r}")
    if k is not None and labels.shape != (k,):
        raise ValueError(f"contact_of must have one label per contact point ({k}), got {labels.shape[0]}")
    n = int(labels.max()) + 1
    if labels.min() < 0 or len(np.unique(labels)) != n:
        raise ValueError(f"contact_of must use every label 0..{n - 1} (one per contact), got {sorted(set(labels))}")
    return labels.astype(int)


def _bounds(bounds, n: int) -> np.ndarray:
    b = float_array("bounds", bounds, 1)
    if b.shape != (n,) or np.any(b < 0.0):
        raise ValueError(f"bounds must be {n} factors >= 0, one per contact, got {bounds!r}")
    return b


def split_scale(contact_of: Sequence[int], bounds: Sequence[float]) -> np.ndarray:
    """(k,) ``error_scale`` of the split model: point ``i`` of contact ``c`` gets ``b_c / p_c``.

    Args:
        contact_of: (k,) the contact (0..n-1) of each point, e.g. ``[0, 0, 0, 0, 1, 1, 1, 1]``
            for two soles of 4 points.
        bounds: (n,) each contact's resultant error bound in units of ``e_max`` (>= 0).

    With ``bounds[c]`` = the number of points of contact ``c`` the scale is 1 everywhere:
    the paper's model.
    """
    labels = _labels(contact_of)
    b = _bounds(bounds, int(labels.max()) + 1)
    counts = np.bincount(labels)
    return b[labels] / counts[labels]


def redistributed_robustness(
    contacts: ContactSet,
    contact_of: Sequence[int],
    bounds: Sequence[float],
    com,
    *,
    mass: float,
    generators: int = 4,
    gravity: tuple[float, float, float] = GRAVITY,
) -> float:
    """The largest ``e_max`` (N) such that contact ``c`` tolerates every resultant error
    ``|R_c eps| <= e_max b_c`` at its centroid, its points sharing it in any way (LP).

    ``R_c`` is the frame of the contact's first point. ``com`` (3,) m, world; None: the
    best over every CoM (its xy free: the most robust CoM of the contact set). Returns
    ``-inf`` when no e >= 0 is tolerated (the CoM is not in static equilibrium), and the
    robot's weight when no error up to it breaks the equilibrium (squeezed between walls).
    Linearised cones of ``generators`` edges.
    """
    labels = _labels(contact_of, len(contacts) if isinstance(contacts, ContactSet) else None)
    problem = EquilibriumProblem(contacts, mass, generators, 0.0, gravity)
    c = np.zeros(3) if com is None else float_array("com", com, 1, 3)
    b = _bounds(bounds, int(labels.max()) + 1)
    n, m = len(b), problem.generators
    gens = problem.generator_dirs  # (k, m, 3) unit generators
    pts = contacts.points
    # variables: w_c (6 n, free), beta_{c,v} (>= 0, one block per contact and vertex), e (>= 0)
    blocks = []  # (contact, vertex, columns)
    col = 6 * n
    for ci in range(n):
        idx = np.flatnonzero(labels == ci)
        for v in range(len(_VERTICES)):
            blocks.append((ci, v, idx, col))
            col += len(idx) * m
    n_com = 2 if com is None else 0  # (c_x, c_y) columns before e when the CoM is free
    n_var = col + n_com + 1
    rows = 6 * len(blocks) + 6
    A = np.zeros((rows, n_var))
    rhs = np.zeros(rows)
    weight = problem.weight
    for r, (ci, v, idx, start) in enumerate(blocks):
        R = np.array([contacts.t1[idx[0]], contacts.t2[idx[0]], contacts.normals[idx[0]]])
        g = pts[idx].mean(axis=0)
        err = R.T @ (_VERTICES[v] * b[ci])  # the vertex in the world frame, per newton of e
        d = np.concatenate([err, cross(g, err)])
        dirs = gens[idx].reshape(-1, 3)
        arms = np.repeat(pts[idx], m, axis=0)
        block = np.vstack([dirs.T, cross(arms, dirs).T]) * weight  # forces in newtons
        rr = slice(6 * r, 6 * r + 6)
        A[rr, start : start + len(idx) * m] = block
        A[rr, 6 * ci : 6 * ci + 6] = -np.eye(6)
        A[rr, -1] = -d
    # the nominal wrenches balance gravity at the CoM (eq. 3 in newtons, moments about 0)
    grav = np.array([0.0, 0.0, -weight])
    A[-6:, : 6 * n] = np.tile(np.eye(6), n)
    rhs[-6:] = -np.concatenate([grav, cross(c, grav)])
    if com is None:  # - c x grav = weight (c_y, -c_x, 0): moved to the left side
        A[-3, col + 1], A[-2, col] = -weight, weight
    cost = np.zeros(n_var)
    cost[-1] = -1.0
    free = [(None, None)] * n_com
    bounds_lp = [(None, None)] * (6 * n) + [(0.0, None)] * (col - 6 * n) + free + [(0.0, weight)]
    status, x, _ = solve_lp(cost, A_eq=A, b_eq=rhs, bounds=bounds_lp)
    if status == OPTIMAL:
        return float(x[-1])
    if status == UNBOUNDED:  # pragma: no cover - e is capped
        return weight
    return -np.inf
