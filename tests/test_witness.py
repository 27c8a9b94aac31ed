"""Witness postures (``planner.witness``): whole-body IK solved afresh for a support.

Each witness is checked independently of the solver that made it: forward kinematics of
the posture against the contacts it must hold, the robust equilibrium of its CoM by the
``lp`` test built from those contacts, the lifted foot's height, joint limits; and the
footstep stage's use of them on a stub world (a stub witness rule, checked on the plan).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_footsteps import Filter, stage, strip_scene

import equilibrium as eq
import planner.witness as wt
from planner.contacts import project
from planner.stability import Stability
from robots import load_humanoid


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


class _Scene:
    """The one lookup :class:`~planner.witness.Witnesses` makes of a scenario."""

    def __init__(self, surfaces):
        self.surfaces = {s.label: s for s in surfaces}

    def surface(self, label):
        return self.surfaces[label]


def _ground():
    import scenarios as sc

    return sc.Surface("ground", "ground", (0.0, 0.0, -0.05), (4.0, 4.0, 0.1), (0, 0, 0), 0.6, (0.5, 0.5, 0.5))


def _feet(robot, ground, left=(0.0, 0.1), right=(0.0, -0.1)):
    return {
        f: project(robot, f, ground, np.array([*xy, 0.0]), 0.0)[1]
        for f, xy in zip(robot.feet, (left, right), strict=True)
    }


def _witnesses(robot, ground, e_max=2.0):
    stability = Stability("lp", e_max, 4, robot.mass)
    return wt.Witnesses(robot, stability, _Scene([ground]), 0.05), stability


def _check(robot, q, held, e_max):
    """Every contact held at its placement (FK), the CoM robustly balanced (lp on the
    contacts' points), within joint limits."""
    for limb, c in held.items():
        M = robot.frame_placement(limb, q)
        assert np.linalg.norm(np.asarray(M.translation) - c.position) < 1e-4, limb
        assert np.abs(np.asarray(M.rotation) - c.rotation).max() < 1e-3, limb
    m = robot.model
    assert np.all(q[7:] >= m.lowerPositionLimit[7:] - 1e-9) and np.all(q[7:] <= m.upperPositionLimit[7:] + 1e-9)
    cs = Stability.contact_set(held)
    assert eq.make_test("lp", cs, mass=robot.mass, generators=4, e_max=e_max).is_stable(robot.com(q))


def _double(robot):
    """A witness of both feet on flat ground, robust at 2 N: (witnesses, contacts, posture)."""
    ground = _ground()
    w, _ = _witnesses(robot, ground)
    held = _feet(robot, ground)
    q = w.support(held)
    assert q is not None
    return w, held, q


def test_a_double_support_on_flat_ground_has_a_witness(robot):
    _, held, q = _double(robot)
    _check(robot, q, held, 2.0)
    R = robot.frame_placement(robot.feet[0], q).rotation
    assert abs(R[2, 2] - 1.0) < 1e-6  # (the sole flat, as held)


def test_a_single_support_lifts_the_other_foot_to_its_height(robot):
    ground = _ground()
    w, _ = _witnesses(robot, ground, e_max=0.0)
    feet = _feet(robot, ground)
    stay, go = robot.feet
    q = w.support({stay: feet[stay]}, (go, feet[go]))
    assert q is not None
    _check(robot, q, {stay: feet[stay]}, 0.0)
    lifted = np.asarray(robot.frame_placement(go, q).translation)
    assert np.linalg.norm(lifted - (feet[go].position + 0.05 * feet[go].normal)) < 1e-4


def test_feet_out_of_reach_have_no_witness_and_the_answer_is_cached(robot):
    ground = _ground()
    w, _ = _witnesses(robot, ground, e_max=0.0)
    held = _feet(robot, ground, left=(0.0, 0.9), right=(0.0, -0.9))  # 1.8 m apart
    assert w.support(held) is None
    solves = w.solves
    assert solves > 0
    assert w.support(held) is None and w.solves == solves  # (no IK the second time)


def test_seeds_are_the_witnesses_of_nearby_contacts_only(robot):
    w, held, q = _double(robot)
    left = robot.feet[0]

    def moved(d):
        c = held[left]
        return {**held, left: dataclasses.replace(c, position=c.position + d, points=c.points + d)}

    assert len(w.seeds(held)) == 1 and np.array_equal(w.seeds(held)[0], q)
    assert len(w.seeds(moved(np.array([0.03, 0.0, 0.0])))) == 1  # within ``NEAR``
    assert w.seeds(moved(np.array([0.10, 0.0, 0.0]))) == []  # beyond it
    assert w.seeds({left: held[left]}) == []  # another support
    assert w.seeds(held, lifted=robot.feet[1]) == []  # the same contacts with a foot lifted
    turned = {**held, left: wt.turned(robot, left, held[left], 0.5)}
    assert w.seeds(turned) == []  # a turned foot is another placement


def test_the_budget_stops_the_solves(robot, monkeypatch):
    ground = _ground()
    monkeypatch.setattr(wt, "BUDGET", 0)
    w, _ = _witnesses(robot, ground)
    assert w.support(_feet(robot, ground)) is None
    assert w.spent and w.solves == 0


def test_turned_keeps_the_normal_and_position_and_turns_the_points(robot):
    ground = _ground()
    hand = robot.hands[0]
    c = project(robot, hand, ground, np.array([0.2, 0.1, 0.0]), 0.3)[1]
    t = wt.turned(robot, hand, c, np.pi / 2)
    assert np.allclose(t.normal, c.normal) and np.allclose(t.position, c.position)
    assert np.allclose(t.rotation[:, 0], c.rotation[:, 1])  # x turned onto y about z
    local = robot.limbs[hand].contact_points
    assert np.allclose(t.points, local @ t.rotation.T + t.position)
    back = wt.turned(robot, hand, t, -np.pi / 2)
    assert np.allclose(back.rotation, c.rotation) and np.allclose(back.points, c.points)


class RuleWitnesses:
    """A stub of :class:`~planner.witness.Witnesses`: a single support with a hand has a
    witness only when the hand lies within ``REACH`` m of its sole along x (a stand-in for
    the arm's reach with the CoM shifted); every other support has one."""

    REACH = 0.25

    def __init__(self):
        self.asked = []
        self.last = {}

    def support(self, held, lifted=None, free_turn=None):
        hands = [c for k, c in held.items() if k.endswith("arm")]
        feet = [c for k, c in held.items() if k.endswith("leg")]
        self.asked.append((dict(held), lifted))
        for k, c in held.items():
            if k.endswith("arm"):
                self.last[k] = c
        ok = len(feet) != 1 or all(abs(h.position[0] - feet[0].position[0]) <= self.REACH for h in hands)
        return np.zeros(1) if ok else None

    def hand_contact(self, hand, q, surface_label):
        return self.last[hand]


def _hold_stretches(steps):
    """(place, soles held) for each single support a hand holds while a foot is on the strip."""
    out = []
    for before, step in zip(steps.steps, steps.steps[1:], strict=False):
        if step.grasp is not None and before.contact.surface == "strip":
            out.append((step.grasp, before.contact))
    return out


@pytest.mark.slow  # (the stage on the strip twice, 10-20 s)
def test_with_witnesses_every_held_place_has_one_and_never_changes_while_needed(robot, monkeypatch):
    """On a strip only a hand holds, the footstep stage with witnesses keeps only hand
    places its (stub) witnesses accept for every single support they hold, and never gives
    a place up while the stance needs it (checked on the plan against the stub's rule);
    with witnesses that accept no hand, there are no footsteps (not a plan that breaks)."""
    import planner.footsteps as fs

    scenario = strip_scene(0.94, 1.5)
    original = fs.FootstepPlanner.__init__

    def with_rule(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self.use_witnesses(RuleWitnesses())

    monkeypatch.setattr(fs.FootstepPlanner, "__init__", with_rule)
    steps = stage(robot, scenario, Filter(bad={"strip"}))
    assert isinstance(steps, fs.Footsteps), steps
    held = _hold_stretches(steps)
    assert held
    for (_, place), sole in held:
        assert abs(place.position[0] - sole.position[0]) <= RuleWitnesses.REACH
    places = {tuple(np.round(c.position, 3)) for (_, c), _ in held}
    assert len(places) == 1, places

    class Never(RuleWitnesses):
        def support(self, held, lifted=None, free_turn=None):
            super().support(held, lifted, free_turn)
            return None if any(k.endswith("arm") for k in held) else np.zeros(1)

    def never(self, *args, **kwargs):
        original(self, *args, **kwargs)
        self.use_witnesses(Never())

    monkeypatch.setattr(fs.FootstepPlanner, "__init__", never)
    assert isinstance(stage(robot, scenario, Filter(bad={"strip"})), fs.NoFootsteps)
