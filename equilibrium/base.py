"""The protocol every equilibrium backend implements, and the shared plumbing."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from . import certified
from ._validate import float_array
from .catalogue import supporting
from .errors import SolverError
from .polygon import EDGE_TOLERANCE, clip, convex_hull, dedupe
from .problem import EquilibriumProblem
from .region import REGION_HALF_WIDTH, REGION_TOLERANCE, outside_region_box  # noqa: F401 (re-exported)


@runtime_checkable
class EquilibriumTest(Protocol):
    """A (robust) static-equilibrium test for one contact configuration.

    CoMs are in metres, world frame, z up; forces in newtons; the verdict does not
    depend on the CoM height (section II-B).
    """

    problem: EquilibriumProblem

    def is_stable(self, com) -> bool: ...
    def are_stable(self, coms) -> np.ndarray: ...
    def robustness(self, com) -> float: ...
    def forces(self, com) -> np.ndarray | None: ...
    def support_polygon(self) -> np.ndarray: ...


class BaseTest:
    """Input validation and the defaults shared by the built-in backends.

    Subclasses implement ``_decide(rel_xy) -> (n,) bool`` on CoM xy relative to
    ``problem.origin``; they may override the other ``_`` hooks.
    """

    name = "base"
    #: The capabilities of :data:`equilibrium.catalogue.CAPABILITIES` this backend implements.
    supports: frozenset[str] = frozenset()
    #: Modules the backend imports beyond the core ones, with their install hints.
    requires: dict[str, str] = {}

    def __init__(self, problem: EquilibriumProblem) -> None:
        if not isinstance(problem, EquilibriumProblem):
            raise TypeError(f"problem must be an EquilibriumProblem, got {type(problem).__name__}")
        self.problem = problem

    # -- public protocol ---------------------------------------------------------------
    def is_stable(self, com) -> bool:
        """True when the CoM ``com`` (3,) allows (robust) static equilibrium."""
        c = float_array("com", com, 1, 3)
        return bool(self._decide(self.problem.relative_xy(c[None]))[0])

    def are_stable(self, coms) -> np.ndarray:
        """(n,) bool verdicts for the (n, 3) CoMs ``coms``."""
        c = float_array("coms", coms, 2, 3)
        if len(c) == 0:
            return np.zeros(0, dtype=bool)
        return np.asarray(self._decide(self.problem.relative_xy(c)), dtype=bool)

    def robustness(self, com) -> float:
        """The signed robustness margin ``e`` (N) of ``com``: one definition for every method.

        - ``e >= 0``: the largest ``e_max`` for which the method's robust test passes at
          ``com`` (every contact-force error with ``|R_i e_i| <= e`` componentwise is
          tolerated, section V).
        - ``e < 0``: the CoM fails even at ``e_max = 0``; ``-e`` is the smallest outward
          move of the cones' apexes, ``-e kappa_i`` along ``n_i`` (``kappa_i``: the
          method's robust shift per newton of error, ``(l1_max + mu cos(pi/m)) /
          (mu cos(pi/m))`` for the linearised cones, ``1 + sqrt(2) / mu`` for the exact
          ones; the two agree for 4 and 8 generators), that balances it: the continuation
          of the inward shift of section V-B.
        - ``+inf`` when no error breaks the equilibrium (squeezed between opposing walls),
          ``-inf`` when no move of the apexes balances the CoM.

        The verdict at ``e_max = E`` is ``robustness >= E`` (to the solver's tolerance).
        """
        raise NotImplementedError(f"method {self.name!r} does not compute robustness; {_those_that('robustness')}")

    def forces(self, com) -> np.ndarray | None:
        """(k, 3) contact forces (N) realising the equilibrium at ``com``, or None.

        They satisfy eq. (3) with the static wrench and lie in the (shifted) linearised
        cones. The default solves the span-form LP (8) by non-negative least squares.
        """
        c = float_array("com", com, 1, 3)
        if not self.is_stable(c):
            return None
        return self._span_forces(self.problem.relative_xy(c[None])[0])

    def support_polygon(self) -> np.ndarray:
        """(v, 2) counter-clockwise vertices of the (robust) support section."""
        raise NotImplementedError(
            f"method {self.name!r} does not build a support polygon; {_those_that('support_polygon')}"
        )

    def __repr__(self) -> str:
        p = self.problem
        return f"<{type(self).__name__} {self.name!r}: {len(p.contacts)} points, m={p.generators}, e_max={p.e_max} N>"

    # -- shared helpers ------------------------------------------------------------------
    def _span_forces(self, rel_xy: np.ndarray) -> np.ndarray:
        beta, _ = self.problem.solve_span(self.problem.wrench(rel_xy[None])[0])
        return self.problem.forces(beta)

    def _lp_decide(self, rel_xy: np.ndarray, origin: np.ndarray | None = None) -> np.ndarray:
        """Exact span-form feasibility (LP (8)) of the CoMs ``rel_xy - origin``
        (:func:`equilibrium.certified.decide`)."""
        return certified.decide(self.problem, rel_xy, origin)

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError


def _those_that(capability: str) -> str:
    return f"methods that do: {', '.join(supporting(frozenset([capability])))}"


class IncrementalTest(BaseTest):
    """Shared query loop of the incremental methods (``ip``, ``ipr``).

    Subclasses keep an inner and an outer approximation of the section and implement
    ``_in_inner``, ``_in_outer`` (vectorised over relative CoMs) and ``_refine`` (one LP
    aimed at deciding a CoM; False when it cannot refine). A CoM still undecided after
    ``MAX_ITERATIONS`` refinements goes to the exact LP (counted in ``fallbacks``), as do
    CoMs outside the region square. ``lp_count`` counts the LPs solved and
    ``lp_seconds`` the wall time spent in them (phase 1 included; Test 2's Fig. 5
    splits each method's time into its LPs and the rest with it).
    """

    MAX_ITERATIONS = 100

    def __init__(self, problem: EquilibriumProblem) -> None:
        super().__init__(problem)
        self.lp_count = 0
        self.lp_seconds = 0.0
        self.fallbacks = 0
        #: set when the LP solver failed (HiGHS "solve error" on a degenerate set): every
        #: verdict is then the exact LP's
        self.solver_failed = False
        #: support polygons that did not converge and are sv's certified section instead
        self.polygon_fallbacks = 0
        self._d = problem.wrench(np.zeros((1, 2)))[0]  # d - A l (scaled): w0 at c = origin

    def _refine(self, rel_xy: np.ndarray) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def _resolve(self, c: np.ndarray) -> bool:
        for _ in range(self.MAX_ITERATIONS):
            if not self._in_outer(c[None])[0]:
                return False
            if self._in_inner(c[None])[0]:
                return True
            try:
                if not self._refine(c):
                    break
            except SolverError:
                self.solver_failed = True
                break
        self.fallbacks += 1
        return bool(self._lp_decide(c[None])[0])

    def _converged_polygon(self) -> np.ndarray | None:  # pragma: no cover - abstract
        """The relative polygon once inner and outer approximations meet, else None."""
        raise NotImplementedError

    def _refine_polygon(self) -> bool:  # pragma: no cover - abstract
        """One refinement towards convergence; False when none is possible."""
        raise NotImplementedError

    def support_polygon(self) -> np.ndarray:
        """Counter-clockwise vertices (world xy, m) of the section, refined to convergence.

        Empty region: (0, 2). Unbounded, or bounded but larger than the square of half
        width ``REGION_HALF_WIDTH`` (m) around the contacts' centroid: clipped to it (as
        every region method; CoMs beyond it are decided by the LP). When the LP solver
        failed (``solver_failed``), the section is ``sv``'s certified one, as the verdicts
        are then the exact LP's.
        """
        for _ in range(5 * self.MAX_ITERATIONS):
            if self.solver_failed:  # HiGHS could not solve an LP: the certified section instead
                return self._certified_section()
            if self.empty:
                return np.zeros((0, 2))
            poly = self._converged_polygon()
            if poly is not None:  # ccw, near-coincident vertices merged, clipped to the square
                poly = dedupe(convex_hull(poly), EDGE_TOLERANCE)
                for a in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):
                    poly = clip(poly, np.array(a), REGION_HALF_WIDTH)
                return poly + self.problem.origin[:2]
            if not self._refine_polygon():
                break
        # no convergence (HiGHS's inexact optima on a degenerate or thin section): the
        # certified section, counted, rather than an exception
        self.polygon_fallbacks += 1
        return self._certified_section()

    def _certified_section(self) -> np.ndarray:
        """``sv``'s certified section (world xy), the fallback of ``support_polygon``."""
        return certified.section(self.problem) + self.problem.origin[:2]

    def _in_inner(self, rel_xy: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _in_outer(self, rel_xy: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _decide(self, rel_xy: np.ndarray) -> np.ndarray:
        if self.solver_failed:
            self.fallbacks += len(rel_xy)
            return self._lp_decide(rel_xy)
        out = np.zeros(len(rel_xy), dtype=bool)
        far = outside_region_box(rel_xy)
        if np.any(far):
            out[far] = self._lp_decide(rel_xy[far])
        near = np.flatnonzero(~far)
        inside = self._in_inner(rel_xy[near])
        outside = ~self._in_outer(rel_xy[near])
        out[near[inside]] = True
        for i in near[~inside & ~outside]:
            out[i] = self._resolve(rel_xy[i])
        return out
