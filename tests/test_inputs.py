"""Bad input gets a ValueError/TypeError naming the argument, never a wrong answer."""

import numpy as np
import pytest

import equilibrium as eq

PTS = np.array([[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]])
NRM = np.tile([0.0, 0.0, 1.0], (4, 1))


def good():
    return eq.ContactSet(PTS, NRM, 0.5)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(points=np.full((4, 3), np.nan)), ValueError, "points"),
        (dict(points=np.full((4, 3), np.inf)), ValueError, "points"),
        (dict(points=PTS[:, :2]), ValueError, "points"),
        (dict(points=np.zeros((0, 3)), normals=np.zeros((0, 3))), ValueError, "points"),
        (dict(points="abc"), TypeError, "points"),
        (dict(normals=NRM[:3]), ValueError, "normals"),
        (dict(normals=np.zeros((4, 3))), ValueError, "normals"),
        (dict(normals=NRM * 1.1), ValueError, "normals"),
        (dict(normals=np.full((4, 3), np.nan)), ValueError, "normals"),
        (dict(mu=0.0), ValueError, "mu"),
        (dict(mu=-0.3), ValueError, "mu"),
        (dict(mu=float("nan")), ValueError, "mu"),
        (dict(mu=[0.5, 0.5]), ValueError, "mu"),
        (dict(mu="high"), TypeError, "mu"),
        (dict(tangents=np.tile([0.0, 0.0, 1.0], (4, 1))), ValueError, "tangents"),
        (dict(tangents=np.tile([1.0, 0.0, 0.0], (3, 1))), ValueError, "tangents"),
        (dict(tangents=np.zeros((4, 3))), ValueError, "tangents"),
    ],
)
def test_contact_set_rejects(kwargs, exc, match):
    args = dict(points=PTS, normals=NRM, mu=0.5) | kwargs
    with pytest.raises(exc, match=match):
        eq.ContactSet(args["points"], args["normals"], args["mu"], tangents=args.get("tangents"))


def test_near_unit_normals_are_normalised_and_tangents_default():
    cs = eq.ContactSet(PTS, NRM * (1 + 5e-4), [0.5, 0.6, 0.7, 0.8])
    np.testing.assert_allclose(np.linalg.norm(cs.normals, axis=1), 1.0)
    np.testing.assert_allclose(cs.t1, np.tile([1.0, 0, 0], (4, 1)))
    np.testing.assert_allclose(cs.t2, np.tile([0.0, 1, 0], (4, 1)))
    with pytest.raises(ValueError):
        cs.points[0, 0] = 1.0  # read-only


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(mass=0.0), ValueError, "mass"),
        (dict(mass=-1.0), ValueError, "mass"),
        (dict(mass=float("nan")), ValueError, "mass"),
        (dict(mass="58"), TypeError, "mass"),
        (dict(generators=2), ValueError, "generators"),
        (dict(generators=4.0), TypeError, "generators"),
        (dict(e_max=-1.0), ValueError, "e_max"),
        (dict(e_max=float("nan")), ValueError, "e_max"),
        (dict(gravity=(0.0, 9.81, 0.0)), ValueError, "gravity"),
        (dict(gravity=(0.0, 0.0, 9.81)), ValueError, "gravity"),
    ],
)
@pytest.mark.parametrize("method", ["lp", "pp"])
def test_make_test_rejects(method, kwargs, exc, match):
    args = dict(mass=58.0) | kwargs
    with pytest.raises(exc, match=match):
        eq.make_test(method, good(), **args)


def test_contacts_must_be_a_contact_set():
    with pytest.raises(TypeError, match="contacts"):
        eq.make_test("lp", PTS, mass=58.0)


def test_unknown_method_lists_available():
    with pytest.raises(eq.UnknownMethodError, match="available: ip, ipr, lp, pp, qf, socp"):
        eq.make_test("simplex", good(), mass=58.0)
    with pytest.raises(ValueError):  # UnknownMethodError is a ValueError
        eq.make_test("", good(), mass=58.0)
    with pytest.raises(TypeError, match="method"):
        eq.make_test(None, good(), mass=58.0)


@pytest.mark.parametrize("method", eq.available_methods())
@pytest.mark.parametrize(
    "call, arg, exc, match",
    [
        ("is_stable", [0.0, np.nan, 1.0], ValueError, "com"),
        ("is_stable", [0.0, 0.0], ValueError, "com"),
        ("is_stable", [[0.0, 0.0, 1.0]], ValueError, "com"),
        ("is_stable", "origin", TypeError, "com"),
        ("are_stable", [0.0, 0.0, 1.0], ValueError, "coms"),
        ("are_stable", np.zeros((3, 2)), ValueError, "coms"),
        ("are_stable", [[0.0, 0.0, np.inf]], ValueError, "coms"),
        ("forces", [np.nan, 0.0, 1.0], ValueError, "com"),
    ],
)
def test_bad_com(method, call, arg, exc, match):
    test = eq.make_test(method, good(), mass=58.0)
    with pytest.raises(exc, match=match):
        getattr(test, call)(arg)


@pytest.mark.parametrize("method", eq.available_methods())
def test_unsupported_operations_name_the_methods_that_can(method):
    test = eq.make_test(method, good(), mass=58.0)
    for call, names in (
        ("robustness", eq.available_methods(supports="robustness")),
        ("support_polygon", eq.available_methods(supports="support_polygon")),
    ):
        if method in names:
            continue
        with pytest.raises(NotImplementedError, match=", ".join(names)):
            getattr(test, call)(*([[0.0, 0.0, 1.0]] if call == "robustness" else []))


def test_empty_coms_give_empty_verdicts():
    assert eq.make_test("pp", good(), mass=58.0).are_stable(np.zeros((0, 3))).shape == (0,)
