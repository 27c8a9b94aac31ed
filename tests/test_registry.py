"""The registry: a user's own backend plugs in by name; methods describe what they support."""

import subprocess
import sys

import numpy as np
import pytest

import equilibrium as eq
from equilibrium.base import BaseTest
from equilibrium.catalogue import CAPABILITIES


class Conservative(BaseTest):
    """A user backend: stable only within 1 cm of the contacts' centroid (and LP-stable)."""

    name = "user-conservative"

    def _decide(self, rel_xy):
        return (np.linalg.norm(rel_xy, axis=1) < 0.01) & self._lp_decide(rel_xy)


def test_register_and_use_a_user_method():
    eq.register_method("user-conservative", Conservative)
    try:
        assert "user-conservative" in eq.available_methods()
        assert eq.method_supports("user-conservative") == frozenset()
        assert "user-conservative" not in eq.available_methods(supports="robustness")
        cs = eq.ContactSet([[0.1, 0, 0], [-0.1, 0, 0], [0, 0.1, 0]], np.tile([0, 0, 1.0], (3, 1)), 0.5)
        test = eq.make_test("user-conservative", cs, mass=10.0)
        assert isinstance(test, eq.EquilibriumTest)
        assert test.is_stable([0.0, 1 / 30, 0.5])
        assert not test.is_stable([0.05, 0.0, 0.5])
        with pytest.raises(NotImplementedError, match="methods that do: lp, pp, socp, sv"):
            test.robustness([0.0, 0.0, 0.5])
        with pytest.raises(ValueError, match="already registered"):
            eq.register_method("user-conservative", Conservative)
        eq.register_method("user-conservative", Conservative, replace=True, supports=["robustness"])
        assert "user-conservative" in eq.available_methods(supports="robustness")
    finally:
        eq.unregister_method("user-conservative")
    assert "user-conservative" not in eq.available_methods()
    with pytest.raises(eq.UnknownMethodError, match="unknown method 'user-conservative'; available: ip, ipr"):
        eq.unregister_method("user-conservative")


def test_capability_lists_come_from_the_backends():
    assert CAPABILITIES == ("robustness", "support_polygon")
    assert eq.available_methods(supports="robustness") == ("lp", "pp", "socp", "sv")
    assert eq.available_methods(supports="support_polygon") == ("ip", "ipr", "pp", "qf", "sv")
    assert eq.available_methods(supports=("robustness", "support_polygon")) == ("pp", "sv")
    assert eq.available_methods(supports=()) == eq.available_methods()
    for method in eq.available_methods():
        test = eq.make_test(method, eq.ContactSet([[0, 0, 0.0]], [[0, 0, 1.0]], 0.5), mass=1.0)
        for capability in CAPABILITIES:  # a declared capability is implemented, and only those
            implemented = getattr(type(test), capability) is not getattr(BaseTest, capability)
            assert implemented == (capability in eq.method_supports(method)), (method, capability)
    with pytest.raises(ValueError, match="unknown capability forces; capabilities: robustness, support_polygon"):
        eq.available_methods(supports="forces")
    with pytest.raises(TypeError, match="supports"):
        eq.available_methods(supports=3)


def test_register_rejects_bad_arguments():
    with pytest.raises(TypeError, match="name"):
        eq.register_method("", Conservative)
    with pytest.raises(TypeError, match="factory"):
        eq.register_method("x", 42)
    with pytest.raises(ValueError, match="unknown capability flying"):
        eq.register_method("x", Conservative, supports=["flying"])
    assert "x" not in eq.available_methods()


def test_factory_must_return_a_test():
    eq.register_method("broken", lambda problem: object())
    try:
        cs = eq.ContactSet([[0, 0, 0.0]], [[0, 0, 1.0]], 0.5)
        with pytest.raises(TypeError, match="EquilibriumTest"):
            eq.make_test("broken", cs, mass=1.0)
    finally:
        eq.unregister_method("broken")


def test_a_missing_optional_dependency_leaves_only_its_method_out():
    """Without pycddlib, ``pp`` is not registered (and says why); every other method works."""
    code = """
import sys
sys.modules["cdd"] = None  # as if pycddlib were not installed
import numpy as np, equilibrium as eq
print(",".join(eq.available_methods()))
print(eq.unavailable_methods()["pp"])
cs = eq.ContactSet([[0.1, 0, 0], [-0.1, 0, 0], [0, 0.1, 0]], np.tile([0, 0, 1.0], (3, 1)), 0.5)
print(eq.make_test("sv", cs, mass=10.0).is_stable([0.0, 0.02, 0.5]))
try:
    eq.make_test("pp", cs, mass=10.0)
except eq.UnknownMethodError as exc:
    print(exc)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0] == "ip,ipr,lp,qf,socp,sv"
    assert out[1] == "it needs pycddlib (pip install pycddlib-standalone)"
    assert out[2] == "True"
    assert out[3].startswith("unknown method 'pp' (not available: it needs pycddlib (pip install pycddlib-standalone))")
