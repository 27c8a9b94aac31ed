"""``socp``: the exact test with the true (circular) friction cones (section II-C).

Feasibility of ``A f = w0(c)``, ``||(t1.f, t2.f)|| <= mu n.f`` as a second-order cone
program solved by Clarabel (interior point). With ``e_max = E > 0`` the robust condition
"``f + e`` in the cone for every ``|R e| <= E`` (componentwise)" is imposed exactly: the
tangential error square is inside the disc of radius ``mu (n.f - E)`` iff its four
corners are, i.e. four cones per contact
``||(t1.f +- E, t2.f +- E)|| <= mu (n.f - E)``.

It is the ground truth for the false-negative rates of the linearised methods: every
inscribed pyramid (and its shifted robust form) lies inside these sets.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

from ._validate import float_array
from .base import BaseTest
from .contacts import ContactSet
from .errors import SolverError
from .problem import EquilibriumProblem

#: Clarabel statuses that decide a CoM.
_SETTLED = ("Solved", "AlmostSolved", "PrimalInfeasible", "AlmostPrimalInfeasible")
#: Generators of the pyramids that decide the CoMs Clarabel cannot.
_BRACKET = 64

_SIGNS = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])


def _clarabel():
    try:
        import clarabel
    except ImportError as exc:  # pragma: no cover - installed with the package
        raise ImportError("the socp method needs clarabel: pip install clarabel") from exc
    return clarabel


class SOCPTest(BaseTest):
    """Exact circular-cone test (and its exact box-robust form)."""

    name = "socp"
    supports = frozenset({"robustness"})
    requires = {"clarabel": "clarabel (pip install clarabel)"}

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        c = problem.contacts
        k = len(c)
        rel = c.points - problem.origin
        # equality rows: A f (scaled by the weight) = w0
        Aeq = np.zeros((6, 3 * k))
        for i in range(k):
            Aeq[:3, 3 * i : 3 * i + 3] = np.eye(3)
            px, py, pz = rel[i]
            Aeq[3:, 3 * i : 3 * i + 3] = [[0, -pz, py], [pz, 0, -px], [-py, px, 0]]
        self._Aeq = Aeq
        self._rel = rel

    def _cone_rows(self, E: float | None) -> tuple[np.ndarray, np.ndarray, int]:
        """Rows ``G x + s = h`` of the friction cones; ``E = None``: E is a variable."""
        c = self.problem.contacts
        k = len(c)
        signs = _SIGNS if (E is None or E > 0) else _SIGNS[:1] * 0
        nvar = 3 * k + (1 if E is None else 0)
        scale = np.ones(k) if self.problem.error_scale is None else self.problem.error_scale
        G, h = [], []
        for i in range(k):
            for sg in signs:
                rows = np.zeros((3, nvar))
                rows[0, 3 * i : 3 * i + 3] = -c.mu[i] * c.normals[i]
                rows[1, 3 * i : 3 * i + 3] = -c.t1[i]
                rows[2, 3 * i : 3 * i + 3] = -c.t2[i]
                rhs = np.zeros(3)
                if E is None:  # point i's box: E error_scale[i]
                    rows[:, -1] = np.array([c.mu[i], -sg[0], -sg[1]]) * scale[i]
                else:
                    rhs = np.array([-c.mu[i] * E, sg[0] * E, sg[1] * E]) * scale[i]
                G.append(rows)
                h.append(rhs)
        return np.vstack(G), np.concatenate(h), len(G)

    def _solve(self, rel_xy: np.ndarray, maximise_e: bool, equilibrate: bool = True):
        cl = _clarabel()
        p = self.problem
        E = None if maximise_e else p.e_max / p.weight
        G, h, ncones = self._cone_rows(E)
        nvar = G.shape[1]
        w = np.array([0.0, 0.0, 1.0, rel_xy[1], -rel_xy[0], 0.0])
        Aeq = np.zeros((6, nvar))
        Aeq[:, : 3 * len(p.contacts)] = self._Aeq
        A = np.vstack([Aeq, G])
        b = np.concatenate([w, h])
        cones = [cl.ZeroConeT(6)] + [cl.SecondOrderConeT(3)] * ncones
        q = np.zeros(nvar)
        if maximise_e:
            A = np.vstack([A, -np.eye(1, nvar, nvar - 1)])  # E >= 0
            b = np.append(b, 0.0)
            cones.append(cl.NonnegativeConeT(1))
            q[-1] = -1.0
        settings = cl.DefaultSettings()
        settings.verbose = False
        settings.equilibrate_enable = equilibrate
        solver = cl.DefaultSolver(sparse.csc_matrix((nvar, nvar)), q, sparse.csc_matrix(A), b, cones, settings)
        return solver.solve()

    @staticmethod
    def _status(sol) -> str:
        return str(sol.status).split(".")[-1]

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        out = np.zeros(len(rel_xy), dtype=bool)
        for i, c in enumerate(rel_xy):
            status = self._status(self._solve(c, maximise_e=False))
            if status not in _SETTLED:  # degenerate (e.g. the vertical on a cone's surface)
                status = self._status(self._solve(c, maximise_e=False, equilibrate=False))
            if status in ("Solved", "AlmostSolved"):
                out[i] = True
            elif status not in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
                out[i] = self._bracket(c, status)
        return out

    def _bracket(self, rel_xy: np.ndarray, status: str) -> bool:
        """Decide a CoM Clarabel could not settle by the 64-sided pyramids around the cones.

        The inscribed pyramid (its robust shift is sufficient) being stable proves the
        exact cones stable; at e_max = 0 the circumscribed one being unstable proves
        them unstable. Between the two (a band of 0.12 % of the friction): SolverError.
        """
        p, c = self.problem, self.problem.contacts
        rel = np.asarray(rel_xy, float).reshape(1, 2)
        for mu, sufficient in ((c.mu, True), (c.mu / np.cos(np.pi / _BRACKET), False)):
            if not sufficient and p.e_max > 0:
                break
            cs = ContactSet(c.points, c.normals, mu, tangents=c.t1)
            verdict = BaseTest(EquilibriumProblem(cs, p.mass, _BRACKET, p.e_max, p.gravity, p.error_scale))._lp_decide(
                rel
            )[0]
            if sufficient and verdict:
                return True
            if not sufficient and not verdict:
                return False
        raise SolverError(f"socp: Clarabel returned {status} and the 64-sided pyramids do not decide the CoM")

    def forces(self, com) -> np.ndarray | None:
        """(k, 3) forces (N) inside the true (robust) cones, or None."""
        c = float_array("com", com, 1, 3)
        sol = self._solve(self.problem.relative_xy(c[None])[0], maximise_e=False)
        if self._status(sol) not in ("Solved", "AlmostSolved"):
            return None
        k = len(self.problem.contacts)
        return np.array(sol.x[: 3 * k]).reshape(k, 3) * self.problem.weight

    def robustness(self, com) -> float:
        """The signed robustness margin (N) of ``com`` with the exact cones (the library's
        one definition: :meth:`equilibrium.base.BaseTest.robustness`).

        ``E >= 0``: the largest E for which the exact robust cones admit equilibrium (every
        error with ``|R e| <= E`` componentwise tolerated). ``E < 0``: the CoM is not
        stable even nominally, and ``-E`` is the smallest outward move of the cones'
        apexes, ``-E * kappa_i`` along ``n_i`` with the exact cone's robust shift per
        newton ``kappa_i = 1 + sqrt(2) / mu_i``, that balances it. ``+inf`` when no E
        breaks it.
        """
        c = float_array("com", com, 1, 3)
        rel = self.problem.relative_xy(c[None])[0]
        sol = self._solve(rel, maximise_e=True)
        status = self._status(sol)
        if status in ("Solved", "AlmostSolved"):
            return float(sol.x[-1]) * self.problem.weight
        if status in ("DualInfeasible", "AlmostDualInfeasible"):
            return float("inf")
        if status in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
            return -self._outward_shift(rel)
        raise SolverError(f"socp: Clarabel returned {status}")

    def _outward_shift(self, rel_xy: np.ndarray) -> float:
        """Smallest s (N) with ``A (g - s kappa n) = w0``, each ``g_i`` in its exact cone:
        the apexes moved outwards by ``s kappa_i`` (always feasible when the contacts span
        the wrench space)."""
        cl = _clarabel()
        p, c = self.problem, self.problem.contacts
        n = 3 * len(c)
        kappa = 1.0 + np.sqrt(2.0) / c.mu
        Aeq = np.zeros((6, n + 1))
        Aeq[:, :n] = self._Aeq
        Aeq[:, n] = -self._Aeq @ (kappa[:, None] * c.normals).ravel()
        G, h, ncones = self._cone_rows(0.0)
        G = np.hstack([G, np.zeros((len(G), 1))])
        w = np.array([0.0, 0.0, 1.0, rel_xy[1], -rel_xy[0], 0.0])
        q = np.zeros(n + 1)
        q[-1] = 1.0
        cones = [cl.ZeroConeT(6)] + [cl.SecondOrderConeT(3)] * ncones
        A = sparse.csc_matrix(np.vstack([Aeq, G]))
        settings = cl.DefaultSettings()
        settings.verbose = False
        sol = cl.DefaultSolver(sparse.csc_matrix((n + 1, n + 1)), q, A, np.concatenate([w, h]), cones, settings).solve()
        status = self._status(sol)
        if status in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
            return float("inf")  # no move of the apexes balances the CoM
        if status not in ("Solved", "AlmostSolved"):
            raise SolverError(f"socp: Clarabel returned {status} for the outward shift of an unstable CoM")
        return float(sol.x[-1]) * p.weight
