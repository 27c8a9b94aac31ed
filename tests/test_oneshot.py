"""``equilibrium.are_stable``, the lean path: lp's verdicts, from raw arrays, with lp's errors.

Its verdicts are checked against the independent face-form reference in the structured
batteries (``test_structured.py``, method "oneshot"); here: bit-identical to the
object path on random draws (every generator count, e_max, per-point friction,
default and given tangents), the fallback for undecided CoMs, and bad input.
"""

import numpy as np
import pytest
from cases import MASS, battery
from reference import shift_model_robustness

import equilibrium as eq
from equilibrium import oneshot

PTS = np.array([[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0]])
NRM = np.tile([0.0, 0.0, 1.0], (4, 1))
COMS = np.array([[0.0, 0.0, 0.9], [0.3, 0.0, 0.9]])


@pytest.mark.parametrize("m, e_max", [(3, 0.0), (4, 0.0), (4, 6.0), (8, 0.0), (8, 12.0), (6, 3.0)])
def test_same_verdicts_as_the_lp_object_path(m, e_max):
    decided = 0
    for i, (_, case) in enumerate(battery(seed=3, per_group=12)):
        mu = case.mu if i % 3 else np.linspace(0.3, 1.0, len(case.points))  # scalar and per point
        tangents = case.t1 if i % 2 else None  # given and default frames
        got = eq.are_stable(
            case.points, case.normals, mu, case.coms, mass=MASS, generators=m, e_max=e_max, tangents=tangents
        )
        contacts = eq.ContactSet(case.points, case.normals, mu, tangents=tangents)
        want = eq.make_test("lp", contacts, mass=MASS, generators=m, e_max=e_max).are_stable(case.coms)
        assert got.dtype == bool and got.shape == (len(case.coms),)
        np.testing.assert_array_equal(got, want)
        decided += int(got.sum())
    assert 0 < decided < 24 * 12  # both verdicts occur


def test_verdicts_match_an_independent_lp_by_construction():
    """A flat 0.2 x 0.1 m foot: the section is the rectangle (e_max = 0), shrunk by robustness."""
    xs = (-0.14, -0.11, -0.09, -0.03, 0.0, 0.05, 0.09, 0.11)  # 1 cm or more from the borders
    coms = np.array([[x, y, 0.8] for x in xs for y in (-0.06, -0.04, 0.0, 0.04, 0.06)])
    got = eq.are_stable(PTS, NRM, 0.5, coms, mass=MASS)
    inside = (np.abs(coms[:, 0]) < 0.1) & (np.abs(coms[:, 1]) < 0.05)
    np.testing.assert_array_equal(got, inside)
    t1 = np.tile([1.0, 0.0, 0.0], (4, 1))
    t2 = np.tile([0.0, 1.0, 0.0], (4, 1))
    for com, ok in zip(coms, eq.are_stable(PTS, NRM, 0.5, coms, mass=MASS, e_max=20.0, tangents=t1), strict=True):
        margin = shift_model_robustness(PTS, NRM, t1, t2, np.full(4, 0.5), MASS, 4, com) - 20.0
        if abs(margin) > 1e-6:
            assert ok == (margin > 0), (com, margin)


def test_undecided_coms_go_to_the_object_path(monkeypatch):
    """With no pivot allowed every CoM is undecided: the verdicts are still lp's."""
    _, case = battery(seed=5, per_group=1)[1]
    want = eq.are_stable(case.points, case.normals, case.mu, case.coms, mass=MASS)
    monkeypatch.setattr(oneshot, "MAX_PIVOTS", 1)
    np.testing.assert_array_equal(eq.are_stable(case.points, case.normals, case.mu, case.coms, mass=MASS), want)


def test_empty_coms_and_other_layouts():
    assert eq.are_stable(PTS, NRM, 0.5, np.zeros((0, 3)), mass=MASS).shape == (0,)
    lists = eq.are_stable(PTS.tolist(), NRM.tolist(), [0.5] * 4, COMS.tolist(), mass=58, generators=np.int64(4))
    fortran = eq.are_stable(np.asfortranarray(PTS), NRM, np.float32(0.5), COMS[:, [0, 1, 2]], mass=MASS)
    np.testing.assert_array_equal(lists, [True, False])
    np.testing.assert_array_equal(fortran, [True, False])


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(points=np.full((4, 3), np.nan)), ValueError, r"points\[0\]"),
        (dict(points=PTS[:, :2]), ValueError, "points must have shape"),
        (dict(points=np.zeros((0, 3)), normals=np.zeros((0, 3))), ValueError, "points"),
        (dict(points="abc"), TypeError, "points"),
        (dict(normals=NRM[:3]), ValueError, "normals must have shape"),
        (dict(normals=NRM * 1.1), ValueError, r"normals\[0\] has norm"),
        (dict(normals=np.zeros((4, 3))), ValueError, "normals"),
        (dict(mu=0.0), ValueError, r"mu\[0\]"),
        (dict(mu=float("nan")), ValueError, "mu"),
        (dict(mu=[0.5, 0.5]), ValueError, "mu must be a scalar or have shape"),
        (dict(mu="high"), TypeError, "mu"),
        (dict(tangents=np.tile([0.0, 0.0, 1.0], (4, 1))), ValueError, "tangents"),
        (dict(tangents=np.tile([1.0, 0.0, 0.0], (3, 1))), ValueError, "tangents must have shape"),
        (dict(coms=np.array([[0.0, np.inf, 0.9]])), ValueError, r"coms\[0\]"),
        (dict(coms=np.zeros(3)), ValueError, "coms must have shape"),
        (dict(mass=0.0), ValueError, "mass"),
        (dict(mass="58"), TypeError, "mass"),
        (dict(generators=2), ValueError, "generators"),
        (dict(generators=4.0), TypeError, "generators"),
        (dict(e_max=-1.0), ValueError, "e_max"),
        (dict(gravity=(0.0, 1.0, -9.81)), ValueError, "gravity"),
    ],
)
def test_bad_input_names_the_argument(kwargs, exc, match):
    args = dict(points=PTS, normals=NRM, mu=0.5, coms=COMS, mass=MASS) | kwargs
    with pytest.raises(exc, match=match):
        eq.are_stable(
            args.pop("points"), args.pop("normals"), args.pop("mu"), args.pop("coms"), mass=args.pop("mass"), **args
        )


def test_lp_decides_its_first_coms_in_one_call_with_the_same_verdicts(monkeypatch):
    """``lp``'s first ``are_stable`` builds the span form inside its compiled call; the
    verdicts are those of a test whose matrices were built first (``decide``), of the
    NNLS fallback, and of the face-form reference by construction (the flat foot)."""
    from equilibrium import certified

    for _, case in battery(seed=11, per_group=6):
        for e_max in (0.0, 7.0):
            contacts = eq.ContactSet(case.points, case.normals, case.mu)
            first = eq.make_test("lp", contacts, mass=MASS, e_max=e_max)
            assert "span_form" not in first.problem.__dict__  # nothing built before the first CoMs
            got = first.are_stable(case.coms)
            built = eq.make_test("lp", contacts, mass=MASS, e_max=e_max)
            built.problem.V_w  # noqa: B018 (the matrices built first: the second branch)
            np.testing.assert_array_equal(got, built.are_stable(case.coms))
            np.testing.assert_array_equal(got, first.are_stable(case.coms))  # now with the matrices
    _, case = battery(seed=5, per_group=1)[1]
    contacts = eq.ContactSet(case.points, case.normals, case.mu)
    want = eq.make_test("lp", contacts, mass=MASS).are_stable(case.coms)
    monkeypatch.setattr(certified, "MAX_PIVOTS", 1)  # every CoM undecided: NNLS decides
    np.testing.assert_array_equal(eq.make_test("lp", contacts, mass=MASS).are_stable(case.coms), want)
    inside = eq.make_test("lp", eq.ContactSet(PTS, NRM, 0.5), mass=MASS).are_stable(COMS)
    np.testing.assert_array_equal(inside, [True, False])


@pytest.mark.parametrize("built", [False, True])
def test_lp_refuses_a_com_that_is_not_finite_on_both_branches(built):
    test = eq.make_test("lp", eq.ContactSet(PTS, NRM, 0.5), mass=MASS)
    if built:
        test.problem.V_w  # noqa: B018
    with pytest.raises(ValueError, match="coms must be finite"):
        test.are_stable(np.array([[0.0, 0.0, 0.9], [np.nan, 0.0, 0.9]]))
    with pytest.raises(ValueError, match=r"coms must have shape \(n, 3\)"):
        test.are_stable(np.zeros((2, 2)))


def test_a_contact_set_keeps_its_own_copy_of_the_points():
    points = PTS.copy()
    contacts = eq.ContactSet(points, NRM, 0.5)
    points[0, 0] = 5.0
    assert contacts.points[0, 0] == PTS[0, 0] and not np.shares_memory(points, contacts.points)
    assert not contacts.points.flags.writeable
