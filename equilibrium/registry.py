"""Methods registered by name, each with what it supports.

``make_test`` builds one; ``register_method`` / ``unregister_method`` add and remove
them; ``available_methods(supports=...)`` lists them, optionally only those with given
capabilities (``CAPABILITIES``: ``"robustness"``, ``"support_polygon"``; every method
decides CoMs and gives forces). A built-in method whose optional dependency is missing is
not registered; ``unavailable_methods()`` says why, and asking for it by name raises an
``UnknownMethodError`` with that reason and the install hint.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable, Iterable

from .base import EquilibriumTest
from .catalogue import CAPABILITIES, METHODS, supporting
from .contacts import ContactSet
from .errors import UnknownMethodError
from .problem import GRAVITY, EquilibriumProblem

Factory = Callable[[EquilibriumProblem], EquilibriumTest]
_REGISTRY: dict[str, tuple[Factory, frozenset[str]]] = METHODS  # the catalogue, below the backends
_UNAVAILABLE: dict[str, str] = {}
_CONFORMING: set[type] = set()


def _capabilities(value, what: str) -> frozenset[str]:
    """``value`` (a capability name or an iterable of them) as a checked frozenset."""
    names = (value,) if isinstance(value, str) else value
    try:
        out = frozenset(names)
    except TypeError:
        raise TypeError(f"{what} must be a capability name or names from {CAPABILITIES}, got {value!r}") from None
    unknown = sorted(str(n) for n in out - set(CAPABILITIES))
    if unknown:
        raise ValueError(f"{what}: unknown capability {', '.join(unknown)}; capabilities: {', '.join(CAPABILITIES)}")
    return out


def register_method(
    name: str, factory: Factory, *, supports: Iterable[str] | None = None, replace: bool = False
) -> None:
    """Register ``factory(problem) -> test`` under ``name``.

    ``problem`` is the validated :class:`EquilibriumProblem` (contacts, mass,
    generators, e_max, gravity and the cone/wrench matrices). The returned object must
    implement :class:`EquilibriumTest`. ``supports``: the capabilities it implements
    (default: the factory's ``supports`` attribute, as the built-in classes declare it,
    else none). Re-registering a name needs ``replace=True``.
    """
    if not isinstance(name, str) or not name.strip():
        raise TypeError(f"name must be a non-empty string, got {name!r}")
    if not callable(factory):
        raise TypeError(f"factory must be callable (problem -> test), got {type(factory).__name__}")
    if name in _REGISTRY and not replace:
        raise ValueError(f"method {name!r} is already registered; pass replace=True to override it")
    caps = _capabilities(getattr(factory, "supports", ()) if supports is None else supports, "supports")
    _REGISTRY[name] = (factory, caps)
    _UNAVAILABLE.pop(name, None)


def unregister_method(name: str) -> None:
    """Remove the method ``name`` (``UnknownMethodError`` when it is not registered)."""
    if name not in _REGISTRY:
        raise UnknownMethodError(f"unknown method {name!r}; available: {', '.join(available_methods())}")
    del _REGISTRY[name]


def available_methods(supports: str | Iterable[str] | None = None) -> tuple[str, ...]:
    """Registered method names, sorted; with ``supports``, only those with every capability named."""
    if supports is None:
        return tuple(sorted(_REGISTRY))
    return supporting(_capabilities(supports, "supports"))


def method_supports(name: str) -> frozenset[str]:
    """The capabilities of the registered method ``name``."""
    _check_name(name)
    return _REGISTRY[name][1]


def unavailable_methods() -> dict[str, str]:
    """Built-in methods that are not registered, and why (a missing optional dependency)."""
    return dict(_UNAVAILABLE)


def register_builtin(module: str, cls_name: str) -> None:
    """Register the built-in class ``cls_name`` of ``equilibrium.<module>``, if it can run.

    The class's ``requires`` maps the modules it imports to their install hints; a missing
    one (or a failing import of the backend's module) leaves the method out, with the
    reason in :func:`unavailable_methods`, and the other methods unaffected.
    """
    try:
        cls = getattr(importlib.import_module(f".{module}", __package__), cls_name)
    except ImportError as exc:
        _UNAVAILABLE[module] = f"it could not be imported ({exc})"
        return
    missing = [hint for mod, hint in getattr(cls, "requires", {}).items() if _missing(mod)]
    if missing:
        _UNAVAILABLE[cls.name] = f"it needs {' and '.join(missing)}"
        return
    register_method(cls.name, cls, replace=True)


def _missing(module: str) -> bool:
    if module in sys.modules:
        return sys.modules[module] is None  # None: an import that is known to fail
    return importlib.util.find_spec(module) is None


def _check_name(method) -> None:
    if not isinstance(method, str):
        raise TypeError(f"method must be a string, got {type(method).__name__}")
    if method not in _REGISTRY:
        why = f" (not available: {_UNAVAILABLE[method]})" if method in _UNAVAILABLE else ""
        raise UnknownMethodError(f"unknown method {method!r}{why}; available: {', '.join(available_methods())}")


def make_test(
    method: str,
    contacts: ContactSet,
    *,
    mass: float,
    generators: int = 4,
    e_max: float = 0.0,
    gravity: tuple[float, float, float] = GRAVITY,
    error_scale=None,
) -> EquilibriumTest:
    """Build the equilibrium test ``method`` for ``contacts``.

    Args:
        method: a name from :func:`available_methods`.
        contacts: the contact points, normals, friction.
        mass: robot mass, kg.
        generators: generators per linearised friction cone (>= 3; 4 is eq. (6)).
        e_max: contact-force tracking error bound, N (section V-B); 0 is the nominal test.
        gravity: m/s^2, along -z.
        error_scale: optional (k,) factors of each point's error box (see
            :class:`EquilibriumProblem`; :func:`equilibrium.error_bounds.split_scale`).
    """
    _check_name(method)
    problem = EquilibriumProblem(contacts, mass, generators, e_max, gravity, error_scale)
    test = _REGISTRY[method][0](problem)
    if type(test) not in _CONFORMING:  # a Protocol isinstance check is slow: once per type
        if not isinstance(test, EquilibriumTest):
            raise TypeError(f"factory of method {method!r} returned {type(test).__name__}, not an EquilibriumTest")
        _CONFORMING.add(type(test))
    return test
