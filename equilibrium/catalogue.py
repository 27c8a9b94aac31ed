"""The table of registered methods: name -> (factory, capabilities).

It sits below every backend so that a backend can name, in its own error, the methods
that do what it does not (``BaseTest.robustness`` of a method without it lists those
with it), without importing the registry that builds on the backends.
:mod:`equilibrium.registry` is the only writer (``register_method``,
``unregister_method``); read it through ``equilibrium.available_methods``.
"""

from __future__ import annotations

from collections.abc import Callable

#: What a backend may support beyond verdicts and forces (which every backend gives); each
#: backend class lists its own in ``supports``, and the registry derives the lists from it.
CAPABILITIES = ("robustness", "support_polygon")

#: name -> (factory(problem) -> test, frozenset of capabilities); filled by the registry.
METHODS: dict[str, tuple[Callable, frozenset[str]]] = {}


def supporting(capabilities: frozenset[str]) -> tuple[str, ...]:
    """The registered names, sorted, whose capabilities include every one of ``capabilities``."""
    return tuple(sorted(name for name, (_, caps) in METHODS.items() if capabilities <= caps))
