"""Methods registered by name: ``make_test``, ``register_method``, ``available_methods``."""

from __future__ import annotations

from collections.abc import Callable

from .base import EquilibriumTest
from .contacts import ContactSet
from .errors import UnknownMethodError
from .problem import GRAVITY, EquilibriumProblem

Factory = Callable[[EquilibriumProblem], EquilibriumTest]
_REGISTRY: dict[str, Factory] = {}
_CONFORMING: set[type] = set()


def register_method(name: str, factory: Factory, *, replace: bool = False) -> None:
    """Register ``factory(problem) -> test`` under ``name``.

    ``problem`` is the validated :class:`EquilibriumProblem` (contacts, mass,
    generators, e_max, gravity and the cone/wrench matrices). The returned object must
    implement :class:`EquilibriumTest`. Re-registering a name needs ``replace=True``.
    """
    if not isinstance(name, str) or not name.strip():
        raise TypeError(f"name must be a non-empty string, got {name!r}")
    if not callable(factory):
        raise TypeError(f"factory must be callable (problem -> test), got {type(factory).__name__}")
    if name in _REGISTRY and not replace:
        raise ValueError(f"method {name!r} is already registered; pass replace=True to override it")
    _REGISTRY[name] = factory


def available_methods() -> tuple[str, ...]:
    """Registered method names, sorted."""
    return tuple(sorted(_REGISTRY))


def make_test(
    method: str,
    contacts: ContactSet,
    *,
    mass: float,
    generators: int = 4,
    e_max: float = 0.0,
    gravity: tuple[float, float, float] = GRAVITY,
) -> EquilibriumTest:
    """Build the equilibrium test ``method`` for ``contacts``.

    Args:
        method: a name from :func:`available_methods`.
        contacts: the contact points, normals, friction.
        mass: robot mass, kg.
        generators: generators per linearised friction cone (>= 3; 4 is eq. (6)).
        e_max: contact-force tracking error bound, N (section V-B); 0 is the nominal test.
        gravity: m/s^2, along -z.
    """
    if not isinstance(method, str):
        raise TypeError(f"method must be a string, got {type(method).__name__}")
    if method not in _REGISTRY:
        raise UnknownMethodError(f"unknown method {method!r}; available: {', '.join(available_methods())}")
    problem = EquilibriumProblem(contacts, mass=mass, generators=generators, e_max=e_max, gravity=gravity)
    test = _REGISTRY[method](problem)
    if type(test) not in _CONFORMING:  # a Protocol isinstance check is slow: once per type
        if not isinstance(test, EquilibriumTest):
            raise TypeError(f"factory of method {method!r} returned {type(test).__name__}, not an EquilibriumTest")
        _CONFORMING.add(type(test))
    return test
