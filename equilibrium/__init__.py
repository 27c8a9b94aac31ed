"""Robust static-equilibrium tests for legged robots in multi-contact.

Implements the methods of Del Prete, Tonneau and Mansard, "Fast Algorithms to Test
Robust Static Equilibrium for Legged Robots" (ICRA 2016) behind one protocol::

    import equilibrium as eq
    contacts = eq.ContactSet(points, normals, mu)
    test = eq.make_test("ipr", contacts, mass=58.0, generators=4, e_max=5.0)
    test.is_stable([0.0, 0.0, 0.8])

Errors bounded per contact instead of per point (hands tracked better than feet):
``make_test(..., error_scale=eq.split_scale(contact_of, bounds))``; see
:mod:`equilibrium.error_bounds`.

World frame, z up, gravity along -z; metres, kilograms, newtons.
"""

from . import polygon
from .base import EquilibriumTest
from .contacts import ContactSet
from .error_bounds import redistributed_robustness, split_scale
from .errors import EquilibriumError, NotQuasiFlatError, SolverError, UnknownMethodError
from .lp import most_robust_forces
from .oneshot import are_stable
from .problem import EquilibriumProblem, cone_generators
from .qf import is_quasi_flat
from .registry import (
    available_methods,
    make_test,
    method_supports,
    register_builtin,
    register_method,
    unavailable_methods,
    unregister_method,
)
from .warmup import warm_up

for _module, _cls in (
    ("lp", "LPTest"),
    ("pp", "PPTest"),
    ("ip", "IPTest"),
    ("ipr", "IPRTest"),
    ("qf", "QFTest"),
    ("socp", "SOCPTest"),
    ("sv", "SVTest"),
):
    register_builtin(_module, _cls)
del _module, _cls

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
    "cone_generators",
    "is_quasi_flat",
    "most_robust_forces",
    "polygon",
    "make_test",
    "redistributed_robustness",
    "split_scale",
    "method_supports",
    "register_method",
    "unavailable_methods",
    "unregister_method",
    "warm_up",
]
