"""The pluggable (robust) equilibrium filter of the planner and the measures it reports."""

from __future__ import annotations

import time

import numpy as np

import equilibrium as eq

from .plan import Contact

#: The method that builds support sections for the planner (exact and the fastest).
REGION_METHOD = "sv"


class Stability:
    """Equilibrium tests of contact states with one registered method, counted and timed.

    ``robustness`` is always recomputed with ``lp`` (independently of the method), and the
    support sections (CoM-to-border distance, CoM targets) are the exact ones of ``sv``
    (shadow vertex), with ``pp`` as the fallback should its trace fail.
    """

    def __init__(self, method: str, e_max: float, generators: int, mass: float) -> None:
        if method not in eq.available_methods():
            raise eq.UnknownMethodError(f"unknown method {method!r}; available: {', '.join(eq.available_methods())}")
        self.method, self.e_max, self.generators, self.mass = method, float(e_max), int(generators), float(mass)
        self.region_method = REGION_METHOD
        self.tests = 0
        self.configurations = 0
        self.region_fallbacks = 0
        self.seconds = 0.0
        #: when a list, every test is appended to it as ``(contact_set, com, verdict)``
        #: (``plan(..., tests=[])``, ``planner plan --dump-tests``)
        self.record: list | None = None

    @staticmethod
    def contact_set(contacts: dict[str, Contact]) -> eq.ContactSet:
        pts = np.vstack([c.points for c in contacts.values()])
        normals = np.vstack([np.tile(c.normal, (len(c.points), 1)) for c in contacts.values()])
        tangents = np.vstack([np.tile(c.rotation[:, 0], (len(c.points), 1)) for c in contacts.values()])
        mu = np.concatenate([np.full(len(c.points), c.mu) for c in contacts.values()])
        return eq.ContactSet(pts, normals, mu, tangents=tangents)

    def is_stable(self, contacts: dict[str, Contact], com: np.ndarray) -> bool:
        """The method's verdict at the plan's e_max (False for an empty contact set)."""
        if not contacts:
            return False
        t0 = time.perf_counter()
        try:
            test = eq.make_test(
                self.method, self.contact_set(contacts), mass=self.mass, generators=self.generators, e_max=self.e_max
            )
        except eq.NotQuasiFlatError:
            self.seconds += time.perf_counter() - t0
            return False
        ok = test.is_stable(com)
        self.seconds += time.perf_counter() - t0
        self.tests += 1
        self.configurations += 1
        if self.record is not None:
            self.record.append((test.problem.contacts, np.array(com, dtype=float), bool(ok)))
        return ok

    def robustness(self, contacts: dict[str, Contact], com: np.ndarray) -> float:
        """``lp`` robustness (N) of the state."""
        test = eq.make_test("lp", self.contact_set(contacts), mass=self.mass, generators=self.generators)
        return test.robustness(com)

    def support_polygon(self, contacts: dict[str, Contact], method: str | None = None) -> np.ndarray:
        """The (robust) support section of ``contacts`` (world xy, ccw), by ``method`` or the
        region method."""
        cs = self.contact_set(contacts)
        kwargs = dict(mass=self.mass, generators=self.generators, e_max=self.e_max)
        try:
            return eq.make_test(method or self.region_method, cs, **kwargs).support_polygon()
        except (eq.NotQuasiFlatError, eq.SolverError):  # qf refuses the set / ip, ipr did not converge
            self.region_fallbacks += 1
            return eq.make_test("pp", cs, **kwargs).support_polygon()

    def border_distance(self, contacts: dict[str, Contact], com: np.ndarray) -> float:
        """Signed distance (m) of the CoM's xy to the border of the robust section, > 0 inside."""
        poly = self.support_polygon(contacts)
        if len(poly) == 0:
            return float("-inf")
        return float(-eq.polygon.signed_distance(poly, com[None, :2])[0])
