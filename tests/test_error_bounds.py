"""Errors bounded per contact (``equilibrium.error_bounds``, ``error_scale``).

Every backend with per-point scaled error boxes against the independent face-form LP of
``tests/reference.py`` (the appendix's ``b . f <= -e_i ||R b||_1`` per point); the split
model against the paper's (``b_c = p_c``: the same test), and against the redistributed
LP (never more permissive; equal on one-point contacts); a flat foot by construction;
bad input.
"""

import functools

import numpy as np
import pytest
from cases import MASS, battery
from reference import near_boundary, reference_stable, shift_model_robustness

import equilibrium as eq
from equilibrium.error_bounds import redistributed_robustness, split_scale

E = 3.0  # N
FOOT = np.array([[0.1, 0.05, 0.0], [0.1, -0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]])
UP = np.tile([0.0, 0.0, 1.0], (4, 1))


def _scales(rng, k):
    """Per-point factors: per contact (of 4 points) one of 0, 0.5, 1 and 2.5, as a split gives."""
    per_contact = rng.choice([0.0, 0.5, 1.0, 2.5], size=k // 4)
    return split_scale(np.arange(k) // 4, per_contact * 4)


@functools.cache
def _scaled_battery(per_group: int):
    """(case, scale, m, reference verdicts) of the agreement test, computed once for every backend."""
    rng = np.random.default_rng(7)
    out = []
    for _, case in battery(seed=2, per_group=per_group):
        scale = _scales(rng, len(case.points))
        for m in (4, 8):
            ref = np.array([reference_stable(*case.arrays(), MASS, m, E * scale, com) for com in case.coms])
            out.append((case, scale, m, ref))
    return out


@pytest.mark.parametrize("per_group", [5, pytest.param(16, marks=pytest.mark.slow)], ids=["quick", "whole"])
@pytest.mark.parametrize("method", eq.available_methods())
def test_every_backend_agrees_with_the_reference_on_scaled_boxes(method, per_group):
    checked = stable = 0
    for case, scale, m, ref in _scaled_battery(per_group):
        try:
            test = eq.make_test(method, case.contacts(), mass=MASS, generators=m, e_max=E, error_scale=scale)
        except eq.NotQuasiFlatError:
            continue
        got = test.are_stable(case.coms)
        if method == "socp":  # exact cones: accepts what the inscribed pyramid accepts
            wrong = ref & ~got
        elif method == "qf":  # sufficient: never accepts what the LP rejects
            wrong = got & ~ref
        else:
            wrong = got != ref
        for j in np.flatnonzero(wrong):
            assert near_boundary(case, m, E * scale, case.coms[j], 1e-6), (method, m, j, scale)
        checked += len(got)
        stable += int(ref.sum())
    assert checked > (25 if method == "qf" else 10 * per_group) and 5 < stable < checked - 5  # both verdicts occur


@pytest.mark.parametrize("method", [m for m in eq.available_methods(supports="robustness") if m != "socp"])
def test_robustness_with_scaled_boxes_is_the_reference_shift_model(method):
    """(``socp``'s robustness is that of the exact cones: its verdicts are checked above.)"""
    rng = np.random.default_rng(3)
    compared = 0
    for _, case in battery(seed=4, per_group=4):
        scale = _scales(rng, len(case.points))
        test = eq.make_test(method, case.contacts(), mass=MASS, generators=4, error_scale=scale)
        for com in case.coms[:6]:
            want = shift_model_robustness(*case.arrays(), MASS, 4, com, scale)
            got = test.robustness(com)
            if np.isfinite(want) and abs(want) < 500:
                assert got == pytest.approx(want, abs=1e-4), (method, com, scale)
                compared += 1
    assert compared >= 10


def test_the_split_model_with_bounds_p_c_is_the_papers():
    for _, case in battery(seed=5, per_group=3):
        k = len(case.points)
        scale = split_scale(np.arange(k) // 4, np.full(k // 4, 4.0))
        np.testing.assert_array_equal(scale, np.ones(k))
        paper = eq.make_test("lp", case.contacts(), mass=MASS, e_max=E)
        split = eq.make_test("lp", case.contacts(), mass=MASS, e_max=E, error_scale=scale)
        np.testing.assert_array_equal(paper.are_stable(case.coms), split.are_stable(case.coms))
        for com in case.coms[:4]:
            assert split.robustness(com) == pytest.approx(paper.robustness(com), abs=1e-9)


def test_a_flat_foot_by_construction():
    """One sole, every point's box scaled by s: the section is the paper's at e_max s, and a
    sole whose bound is 0 is the nominal rectangle."""
    cs = eq.ContactSet(FOOT, UP, 0.5)
    xs = np.linspace(-0.125, 0.125, 26)  # 5 mm off the borders
    coms = np.array([[x, 0.0, 0.9] for x in xs])
    for s in (0.0, 0.5, 2.0):
        scaled = eq.make_test("sv", cs, mass=MASS, e_max=E, error_scale=np.full(4, s)).are_stable(coms)
        paper = eq.make_test("lp", cs, mass=MASS, e_max=E * s).are_stable(coms)
        np.testing.assert_array_equal(scaled, paper)
    nominal = eq.make_test("lp", cs, mass=MASS, e_max=50.0, error_scale=np.zeros(4)).are_stable(coms)
    np.testing.assert_array_equal(nominal, np.abs(xs) < 0.1 - 1e-9)


def test_split_never_exceeds_redistributed_and_equals_it_on_points():
    rng = np.random.default_rng(11)
    compared = 0
    for _, case in battery(seed=6, per_group=3):
        k = len(case.points)
        labels = np.arange(k) // 4
        bounds = rng.uniform(0.5, 4.0, size=k // 4)
        cs = case.contacts()
        split = eq.make_test("lp", cs, mass=MASS, error_scale=split_scale(labels, bounds))
        for com in case.coms[:5]:
            s = split.robustness(com)
            r = redistributed_robustness(cs, labels, bounds, com, mass=MASS)
            if s >= 0:  # (a CoM that is not stable has no error bound to compare)
                assert r >= s - 1e-6, (com, s, r)
                compared += 1
    assert compared >= 5
    # one point per contact (ball feet): nothing to redistribute, the two are the paper's model
    pts = np.array([[0.3, 0.2, 0.0], [0.3, -0.2, 0.0], [-0.3, 0.0, 0.05]])
    nrm = np.array([[0.0, 0.0, 1.0], [0.0, 0.2, 1.0], [0.1, 0.0, 1.0]])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    cs = eq.ContactSet(pts, nrm, 0.6)
    paper = eq.make_test("lp", cs, mass=MASS)
    for com in ([0.05, 0.0, 0.9], [0.1, 0.05, 0.9], [-0.1, 0.0, 0.9]):
        want = paper.robustness(np.array(com))
        assert redistributed_robustness(cs, [0, 1, 2], [1, 1, 1], com, mass=MASS) == pytest.approx(want, abs=1e-5)


def test_two_soles_redistribution_tolerates_more_than_the_split():
    """A CoM near one sole's edge: the split loads every point alike, the redistributed
    model lets the loaded points take the error (strictly larger robustness)."""
    pts = np.vstack([FOOT + [0.0, 0.12, 0.0], FOOT + [0.0, -0.12, 0.0]])
    cs = eq.ContactSet(pts, np.tile([0.0, 0.0, 1.0], (8, 1)), 0.5)
    labels, bounds = [0] * 4 + [1] * 4, [4.0, 4.0]
    com = np.array([0.08, 0.0, 0.9])
    split = eq.make_test("lp", cs, mass=MASS, error_scale=split_scale(labels, bounds)).robustness(com)
    assert split > 0
    assert redistributed_robustness(cs, labels, bounds, com, mass=MASS) > split + 1.0


def test_the_best_com_of_the_redistributed_model():
    """With the CoM free, the LP gives the most robust CoM's value: at least every CoM's of a
    grid, and within a grid step of the best of them."""
    pts = np.vstack([FOOT + [0.0, 0.12, 0.0], FOOT + [0.05, -0.12, 0.1]])
    nrm = np.vstack([np.tile([0.0, 0.0, 1.0], (4, 1)), np.tile([0.0, 0.26, 0.97], (4, 1))])
    cs = eq.ContactSet(pts, nrm / np.linalg.norm(nrm, axis=1, keepdims=True), 0.5)
    labels, bounds = [0] * 4 + [1] * 4, [4.0, 1.0]
    best = redistributed_robustness(cs, labels, bounds, None, mass=MASS)
    grid = [
        redistributed_robustness(cs, labels, bounds, [x, y, 0.9], mass=MASS)
        for x in np.linspace(-0.1, 0.15, 11)
        for y in np.linspace(-0.15, 0.15, 13)
    ]
    assert best >= max(grid) - 1e-6
    assert best <= max(grid) + 2.0  # (2.5 cm steps: the fine grid of 1 cm gives 25.95 N against 26.08 N)
    assert best > 0


@pytest.mark.parametrize(
    "scale, match",
    [
        (np.ones(3), r"error_scale must have shape \(4,\)"),
        (np.array([1.0, -1.0, 1.0, 1.0]), r"error_scale\[1\] is negative"),
        ("abc", "error_scale must be an array of numbers"),
    ],
)
def test_bad_error_scale(scale, match):
    cs = eq.ContactSet(FOOT, UP, 0.5)
    with pytest.raises((ValueError, TypeError), match=match):
        eq.make_test("lp", cs, mass=MASS, error_scale=scale)


def test_bad_contact_labels_and_bounds():
    with pytest.raises(ValueError, match="every label 0..2"):
        split_scale([0, 0, 2, 2], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="bounds must be 2 factors >= 0"):
        split_scale([0, 0, 1, 1], [1.0, -1.0])
    with pytest.raises(ValueError, match="one label per contact point"):
        redistributed_robustness(eq.ContactSet(FOOT, UP, 0.5), [0, 0, 0], [1.0], [0, 0, 0.9], mass=MASS)
    with pytest.raises(TypeError, match="contact_of must be a sequence"):
        split_scale("0011", [1.0, 1.0])
