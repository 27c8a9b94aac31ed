"""A user's own backend plugs in by name, with the same protocol."""

import numpy as np
import pytest

import equilibrium as eq
from equilibrium.base import BaseTest


class Conservative(BaseTest):
    """A user backend: stable only within 1 cm of the contacts' centroid (and LP-stable)."""

    name = "user-conservative"

    def _decide(self, rel_xy):
        return (np.linalg.norm(rel_xy, axis=1) < 0.01) & self._lp_decide(rel_xy)


def test_register_and_use_a_user_method():
    eq.register_method("user-conservative", Conservative)
    try:
        assert "user-conservative" in eq.available_methods()
        cs = eq.ContactSet([[0.1, 0, 0], [-0.1, 0, 0], [0, 0.1, 0]], np.tile([0, 0, 1.0], (3, 1)), 0.5)
        test = eq.make_test("user-conservative", cs, mass=10.0)
        assert isinstance(test, eq.EquilibriumTest)
        assert test.is_stable([0.0, 1 / 30, 0.5])
        assert not test.is_stable([0.05, 0.0, 0.5])
        with pytest.raises(ValueError, match="already registered"):
            eq.register_method("user-conservative", Conservative)
        eq.register_method("user-conservative", Conservative, replace=True)
    finally:
        eq.registry._REGISTRY.pop("user-conservative", None)


def test_register_rejects_bad_arguments():
    with pytest.raises(TypeError, match="name"):
        eq.register_method("", Conservative)
    with pytest.raises(TypeError, match="factory"):
        eq.register_method("x", 42)


def test_factory_must_return_a_test():
    eq.register_method("broken", lambda problem: object())
    try:
        cs = eq.ContactSet([[0, 0, 0.0]], [[0, 0, 1.0]], 0.5)
        with pytest.raises(TypeError, match="EquilibriumTest"):
            eq.make_test("broken", cs, mass=1.0)
    finally:
        eq.registry._REGISTRY.pop("broken", None)
