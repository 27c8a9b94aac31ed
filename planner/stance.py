"""One contact set's equilibrium facts, computed once: its test, its section, its robustness.

A planner meets the same contact set many times (a lift and the look-ahead that checked it,
the recentring of a placement, the measures written into the plan), with one or a few
CoMs each time. A :class:`Stance` builds the equilibrium test of the set once (with the
plan's method and e_max), the ``lp`` robustness test once, and the support section once.
Its key is the exact bytes of the contacts (limb names, points, frames, friction), limbs
in sorted order, so that the same set always gives the same problem (the same rows in the
same order: the same verdicts to the bit, whatever the order the contacts were made in).
"""

from __future__ import annotations

import numpy as np

import equilibrium as eq

from .plan import Contact

#: The method that builds the exact support sections of the planner (CoM targets, the
#: look-ahead), of its explanations and of the review (exact and the fastest): the one
#: home of this choice, and the filter's default (:data:`planner.settings.DEFAULT_METHOD`).
REGION_METHOD = "sv"


def stance_key(contacts: dict[str, Contact]) -> bytes:
    """The exact identity of a contact set (bytes; limbs sorted)."""
    parts = []
    for limb in sorted(contacts):
        c = contacts[limb]
        parts += [
            limb.encode(),
            c.surface.encode(),
            c.points.tobytes(),
            c.rotation.tobytes(),
            np.float64(c.mu).tobytes(),
        ]
    return b"\0".join(parts)


def contact_set(contacts: dict[str, Contact]) -> eq.ContactSet:
    """The contact points of ``contacts`` (limbs in sorted order) as an :class:`eq.ContactSet`:
    per point the limb's normal (its frame's z), tangent (its frame's x) and friction."""
    cs = [contacts[limb] for limb in sorted(contacts)]
    pts = np.vstack([c.points for c in cs])
    normals = np.vstack([np.tile(c.normal, (len(c.points), 1)) for c in cs])
    tangents = np.vstack([np.tile(c.rotation[:, 0], (len(c.points), 1)) for c in cs])
    mu = np.concatenate([np.full(len(c.points), c.mu) for c in cs])
    return eq.ContactSet(pts, normals, mu, tangents=tangents)


def error_scale_of(contacts: dict[str, Contact], limb_scale: dict[str, float] | None) -> np.ndarray | None:
    """The ``error_scale`` of :func:`contact_set`'s points: each point of a limb in
    ``limb_scale`` gets its factor, every other point 1; None when no limb is scaled (the
    paper's model, the problem unchanged to the bit)."""
    if not limb_scale or not any(limb in limb_scale for limb in contacts):
        return None
    return np.concatenate(
        [np.full(len(contacts[limb].points), float(limb_scale.get(limb, 1.0))) for limb in sorted(contacts)]
    )


class Stance:
    """A contact set with its equilibrium test (``method`` at ``e_max``), its ``lp``
    robustness test and its (robust) support section, each built on first use; with
    ``limb_scale`` (limb -> factor) a limb's points have error boxes of ``e_max factor``."""

    def __init__(
        self,
        contacts: dict[str, Contact],
        method: str,
        e_max: float,
        generators: int,
        mass: float,
        limb_scale: dict[str, float] | None = None,
    ) -> None:
        self.contacts = dict(contacts)
        self.method, self.e_max, self.generators, self.mass = method, e_max, generators, mass
        self.set = contact_set(contacts)
        self.error_scale = error_scale_of(contacts, limb_scale)
        self._test = None
        self._robustness = None
        self._section: np.ndarray | None = None
        #: the section came from ``pp`` because the region method refused the set
        self.section_fallback = False
        #: neither could certify a section (the stance is treated as having none)
        self.uncertified = False

    def _make(self, method: str, e_max: float):
        return eq.make_test(
            method, self.set, mass=self.mass, generators=self.generators, e_max=e_max, error_scale=self.error_scale
        )

    @property
    def test(self):
        """The plan's test, or None when the method refuses the set (qf: not quasi-flat)."""
        if self._test is None:
            try:
                self._test = self._make(self.method, self.e_max)
            except eq.NotQuasiFlatError:
                self._test = False
        return self._test or None

    def is_stable(self, com: np.ndarray) -> bool:
        """The method's verdict at the plan's e_max (False when the method refuses the set)."""
        test = self.test
        return bool(test.is_stable(com)) if test is not None else False

    def robustness(self, com: np.ndarray) -> float:
        """``lp`` robustness (N) at ``com``: the largest e_max it withstands (< 0: unstable)."""
        if self._robustness is None:
            self._robustness = self._make("lp", 0.0)
        return float(self._robustness.robustness(com))

    def section(self) -> np.ndarray:
        """The (robust) support section (world xy, ccw; empty (0, 2) when none).

        ``sv``'s, or ``pp``'s when ``sv`` refuses the set; when neither can certify it
        (``uncertified``), the stance is given no section: the planner never relies on a
        section it cannot certify, so it rejects the stance instead."""
        if self._section is None:
            try:
                self._section = self._make(REGION_METHOD, self.e_max).support_polygon()
            except (eq.NotQuasiFlatError, eq.SolverError):
                self.section_fallback = True
                try:
                    self._section = self._make("pp", self.e_max).support_polygon()
                except eq.SolverError:
                    self.uncertified = True
                    self._section = np.zeros((0, 2))
        return self._section

    def border_distance(self, com: np.ndarray) -> float:
        """Signed distance (m) of the CoM's xy to the border of the section, > 0 inside."""
        poly = self.section()
        if len(poly) == 0:
            return float("-inf")
        return float(-eq.polygon.signed_distance(poly, np.asarray(com, float)[None, :2])[0])
