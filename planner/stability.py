"""The pluggable (robust) equilibrium filter of the planner and the measures it reports.

:class:`Stability` holds one :class:`~planner.stance.Stance` per distinct contact set met
in a plan (built once, reused by every test, section and measure of that set) and counts
the tests made. The verdicts come from the plan's method at its e_max; the robustness
written into the plan is always ``lp``'s (independent of the method); the sections
(CoM targets, CoM-to-border distances) are the exact ones of ``sv``, ``pp`` standing in
when ``sv`` refuses a set.
"""

from __future__ import annotations

import numpy as np

import equilibrium as eq

from .plan import Contact
from .stance import REGION_METHOD, Stance, contact_set, stance_key

__all__ = ["REGION_METHOD", "Stability", "limb_error_scale"]


def limb_error_scale(robot, hand_error_factor: float) -> dict[str, float] | None:
    """limb -> factor of its points' error boxes for ``hand_error_factor`` (every hand of
    ``robot``; None for 1, the paper's model)."""
    factor = float(hand_error_factor)
    return None if factor == 1.0 else dict.fromkeys(robot.hands, factor)


class Stability:
    """Equilibrium facts of contact states with one registered method, counted.

    Attributes:
        tests: verdicts asked for. stances: distinct contact sets built.
        record: when a list, every verdict is appended to it as ``(contact_set, com,
            verdict)`` (``plan(..., tests=[])``, ``planner plan --dump-tests``).
    """

    def __init__(
        self, method: str, e_max: float, generators: int, mass: float, limb_scale: dict[str, float] | None = None
    ) -> None:
        if method not in eq.available_methods():
            raise eq.UnknownMethodError(f"unknown method {method!r}; available: {', '.join(eq.available_methods())}")
        self.method, self.e_max, self.generators, self.mass = method, float(e_max), int(generators), float(mass)
        #: limb -> factor of its points' error boxes (None: e_max at every point, the paper's)
        self.limb_scale = dict(limb_scale) if limb_scale else None
        self.region_method = REGION_METHOD
        self.tests = 0
        self.record: list | None = None
        self._stances: dict[bytes, Stance] = {}

    contact_set = staticmethod(contact_set)

    @property
    def stances(self) -> int:
        return len(self._stances)

    @property
    def uncertified(self) -> int:
        """Contact sets whose section no method could certify (rejected by the planner)."""
        return sum(s.uncertified for s in self._stances.values())

    @property
    def region_fallbacks(self) -> int:
        return sum(s.section_fallback for s in self._stances.values())

    def stance(self, contacts: dict[str, Contact]) -> Stance:
        """The (cached) stance of ``contacts``."""
        key = stance_key(contacts)
        s = self._stances.get(key)
        if s is None:
            s = self._stances[key] = Stance(
                contacts, self.method, self.e_max, self.generators, self.mass, self.limb_scale
            )
        return s

    def is_stable(self, contacts: dict[str, Contact], com: np.ndarray) -> bool:
        """The method's verdict at the plan's e_max (False for an empty contact set)."""
        if not contacts:
            return False
        st = self.stance(contacts)
        ok = st.is_stable(com)
        self.tests += 1
        if self.record is not None:
            self.record.append((st.set, np.array(com, dtype=float), bool(ok)))
        return ok

    def robustness(self, contacts: dict[str, Contact], com: np.ndarray) -> float:
        """``lp`` robustness (N) of the state."""
        return self.stance(contacts).robustness(com)

    def support_polygon(self, contacts: dict[str, Contact]) -> np.ndarray:
        """The (robust) support section of ``contacts`` (world xy, ccw)."""
        return self.stance(contacts).section()

    def border_distance(self, contacts: dict[str, Contact], com: np.ndarray) -> float:
        """Signed distance (m) of the CoM's xy to the border of the robust section, > 0 inside."""
        return self.stance(contacts).border_distance(com)
