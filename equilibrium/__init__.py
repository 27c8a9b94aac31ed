"""Robust static-equilibrium tests for legged robots in multi-contact.

Implements the methods of Del Prete, Tonneau and Mansard, "Fast Algorithms to Test
Robust Static Equilibrium for Legged Robots" (ICRA 2016) behind one protocol::

    import equilibrium as eq
    contacts = eq.ContactSet(points, normals, mu)
    test = eq.make_test("ipr", contacts, mass=58.0, generators=4, e_max=5.0)
    test.is_stable([0.0, 0.0, 0.8])

World frame, z up, gravity along -z; metres, kilograms, newtons.
"""

from .base import EquilibriumTest
from .contacts import ContactSet
from .errors import EquilibriumError, NotQuasiFlatError, SolverError, UnknownMethodError
from .ip import IPTest
from .ipr import IPRTest
from .lp import LPTest, most_robust_forces
from .oneshot import are_stable
from .pp import PPTest
from .problem import EquilibriumProblem
from .qf import QFTest, is_quasi_flat
from .registry import available_methods, make_test, register_method
from .socp import SOCPTest
from .sv import SVTest
from .warmup import warm_up

for _cls in (LPTest, PPTest, IPTest, IPRTest, QFTest, SOCPTest, SVTest):
    register_method(_cls.name, _cls)
del _cls

__all__ = [
    "ContactSet",
    "EquilibriumError",
    "EquilibriumProblem",
    "EquilibriumTest",
    "NotQuasiFlatError",
    "SolverError",
    "UnknownMethodError",
    "are_stable",
    "available_methods",
    "is_quasi_flat",
    "most_robust_forces",
    "make_test",
    "register_method",
    "warm_up",
]
