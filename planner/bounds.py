"""An upper bound on the robustness any stance on given faces can have: one LP over placements and CoMs.

A stance puts ``n_F`` contact points (4 per sole, 4 per hand) anywhere in a convex region
``R_F`` of each face ``F`` (a face cut to what a limb reaches). Under the paper's
per-point error model, as the library implements it (:class:`equilibrium.EquilibriumProblem`:
each point's force is its cone's apex shift ``e kappa_F n_F`` plus a force of the
linearised cone ``V_F beta``), the stance balances the weight with robustness ``e`` when

    sum_i (e kappa_F n_F + V_F beta_i) = m g z,
    sum_i p_i x (e kappa_F n_F + V_F beta_i) = m g (c_y, -c_x, 0)          (CoM c free).

A point ``p_i = sum_j lambda_ij c_j`` of ``R_F`` (corners ``c_j``) carries the same wrench
as the corner forces ``lambda_ij V_F beta_i`` (still in the cone), and the apex shifts of
the ``n_F`` points sum to ``n_F e kappa_F n_F`` at their mean, itself a convex combination
``sum_j mu_j c_j``. With ``g_Fj`` the corner forces and ``nu_Fj = e mu_j >= 0`` the
problem is linear:

    max e  s.t.  sum_Fj V_F gamma_Fj + n_F kappa_F nu_Fj n_F = m g z,
                 sum_Fj c_j x (V_F gamma_Fj + n_F kappa_F nu_Fj n_F) = m g (c_y, -c_x, 0),
                 sum_j nu_Fj = e (each face),   gamma, nu >= 0,  e >= 0.

Every real stance on those regions is a feasible point, so its optimum bounds the
robustness of every such stance from above: when it is below e_max, no stance on those
faces reaches e_max, whatever the placements and the CoM. (Infeasible: no stance on them
is even in equilibrium with e >= 0; the bound is then -inf. Unbounded, e.g. faces that
squeeze the body between them: +inf.)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

import equilibrium as eq
from equilibrium._lp import OPTIMAL, UNBOUNDED, solve_lp
from robots import LimbRole

#: gravity, m/s^2 (the library's)
G = 9.81


def robustness_bound(faces: Sequence[tuple[np.ndarray, np.ndarray, float, int]], mass: float, generators: int) -> float:
    """The bound (N) for ``faces``: each ``(corners (k, 3), normal (3,), mu, n_points)``, or
    with a fifth ``error_factor``: each of the face's points has an error box of ``e
    error_factor`` (default 1, the paper's model; a hand's ``hand_error_factor``).

    ``mass`` kg; ``generators``: the linearised cones' (the plan's). Returns -inf when no
    stance on the faces balances with e >= 0.
    """
    if not faces:
        raise ValueError("faces: expected at least one (corners, normal, mu, n_points)")
    normals = np.array([np.asarray(f[1], float) / np.linalg.norm(f[1]) for f in faces])
    anchors = np.array([np.asarray(f[0], float)[0] for f in faces])
    problem = eq.EquilibriumProblem(
        eq.ContactSet(anchors, normals, np.array([float(f[2]) for f in faces])), mass=mass, generators=generators
    )
    gens, kappa = problem.generator_dirs, problem.kappa
    m = gens.shape[1]
    blocks = []
    for k, face in enumerate(faces):
        corners, n_points = np.asarray(face[0], float), face[3]
        factor = float(face[4]) if len(face) > 4 else 1.0
        if corners.ndim != 2 or corners.shape[1] != 3 or len(corners) < 1:
            raise ValueError(f"faces[{k}]: corners must be (k, 3), got shape {corners.shape}")
        if int(n_points) < 1:
            raise ValueError(f"faces[{k}]: n_points must be >= 1, got {n_points!r}")
        if not factor >= 0.0:
            raise ValueError(f"faces[{k}]: error_factor must be >= 0, got {face[4]!r}")
        # per corner: its m generator forces (gamma), then the points' apex shifts (nu)
        shift = int(n_points) * kappa[k] if factor == 1.0 else int(n_points) * factor * kappa[k]
        forces = np.vstack([gens[k], shift * normals[k]])  # (m + 1, 3)
        f = np.broadcast_to(forces, (len(corners), m + 1, 3))
        moments = np.cross(corners[:, None, :], f)  # (k, m + 1, 3)
        block = np.zeros((len(corners), m + 1, 6 + len(faces)))
        block[..., :3], block[..., 3:6] = f, moments
        block[:, m, 6 + k] = 1.0  # sum of a face's nu = e
        blocks.append(block.reshape(-1, 6 + len(faces)))
    columns = np.vstack(blocks)
    n = len(columns)
    A = columns.T
    # CoM (c_x, c_y): the gravity moment m g (c_y, -c_x, 0) moved to the left side
    com = np.zeros((6 + len(faces), 2))
    com[3, 1] = -mass * G
    com[4, 0] = mass * G
    e_col = np.zeros((6 + len(faces), 1))
    e_col[6:, 0] = -1.0
    A_eq = np.hstack([A, com, e_col])
    b_eq = np.zeros(6 + len(faces))
    b_eq[2] = mass * G
    cost = np.zeros(n + 3)
    cost[-1] = -1.0
    bounds = [(0, None)] * n + [(None, None), (None, None), (0, None)]
    status, x, _ = solve_lp(cost, A_eq=A_eq, b_eq=b_eq, bounds=bounds)
    if status == OPTIMAL:
        return float(x[-1])
    return float("inf") if status == UNBOUNDED else float("-inf")


class SurfaceBounds:
    """:func:`robustness_bound` of stances on scenario surfaces, cached by their labels:
    two (or one) soles on foot surfaces, with or without a hand on a hand surface, each
    limb with its robot's number of contact points (a hand's error boxes scaled by
    ``hand_error_factor``). ``lps`` counts the LPs solved."""

    def __init__(self, robot, generators: int, hand_error_factor: float = 1.0) -> None:
        self.mass, self.generators = float(robot.mass), int(generators)
        self.hand_error_factor = float(hand_error_factor)
        points = {role: [len(L.contact_points) for L in robot.limbs.values() if L.kind == role] for role in LimbRole}
        self.sole_points = max(points[LimbRole.FOOT])
        self.hand_points = max(points[LimbRole.HAND], default=self.sole_points)
        self._cache: dict = {}
        self.lps = 0

    def of(self, feet: Sequence, hand=None) -> float:
        """The bound (N) of one sole on each of ``feet`` (surfaces), and a hand on ``hand``."""
        key = (tuple(f.label for f in feet), None if hand is None else hand.label)
        if key not in self._cache:
            self.lps += 1
            faces = [(f.top_corners, f.normal, f.mu, self.sole_points) for f in feet]
            if hand is not None:
                faces.append((hand.top_corners, hand.normal, hand.mu, self.hand_points, self.hand_error_factor))
            self._cache[key] = robustness_bound(faces, self.mass, self.generators)
        return self._cache[key]
