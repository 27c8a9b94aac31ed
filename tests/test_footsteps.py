"""The surface-sequence stage on its own (a stub equilibrium filter), and the bound LP.

The stub :class:`Filter` gives a contact set a section unless one of its surfaces is in
``bad`` (no single support there) or the set's surfaces are a pair in ``bad_pairs``, so
that the search's own logic (lanes off the root path, bans, exhaustion, hands) is what is
tested. Every geometric claim is checked on the returned contacts, not on the stage's
own bookkeeping. The bound is checked against the library's ``lp`` robustness of real
stances drawn inside the faces (it must never be below them) and equals it where the
stance is the relaxation's optimum.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import equilibrium as eq
import planner
import scenarios as sc
from planner.bounds import robustness_bound
from planner.contacts import project
from planner.footsteps import FootstepOptions, FootstepPlanner, Footsteps, NoFootsteps
from planner.goal import goal_miss
from planner.headings import wrap_angle
from planner.limb_db import LimbDatabase
from planner.root_path import RootValidity
from robots import LimbRole, load_humanoid

GREY = (0.6, 0.6, 0.6)
ROOT = 0.9265


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


class Filter:
    """A stub of ``planner.stability.Stability``: a section unless a surface is bad."""

    def __init__(self, bad=(), bad_pairs=(), e_max=0.0):
        self.bad, self.bad_pairs, self.e_max, self.generators = set(bad), {frozenset(p) for p in bad_pairs}, e_max, 4
        self.limb_scale = None  # (the paper's error model)
        self.calls = 0

    def support_polygon(self, contacts):
        self.calls += 1
        labels = {c.surface for c in contacts.values()}
        feet = {c.surface for k, c in contacts.items() if k.endswith("leg")}
        if labels & self.bad and not any(k.endswith("arm") for k in contacts):
            return np.empty((0, 2))
        if len(feet) == 2 and frozenset(feet) in self.bad_pairs:
            return np.empty((0, 2))
        centre = np.mean([c.position[:2] for c in contacts.values()], axis=0)  # a section over the contacts
        return centre + np.array([[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05], [-0.05, 0.05]])


def box(label, x0, x1, y0, y1, top=0.0, kind="ground"):
    return sc.Surface(
        label, kind, ((x0 + x1) / 2, (y0 + y1) / 2, top - 0.05), (x1 - x0, y1 - y0, 0.1), (0, 0, 0), 0.6, GREY
    )


def scene(surfaces, goal_x=2.0, goal_y=0.0):
    return sc.Scenario(
        "test", tuple(surfaces), sc.Pose((-0.3, 0.0, ROOT)), sc.Pose((goal_x, goal_y, ROOT)), {"root_height": ROOT}, ""
    )


def stage(robot, scenario, stability, path=None, banned=(), options=None, seed=0):
    planner_, start, at_goal = footstep_planner(robot, scenario, stability, path, options, seed)
    return planner_.plan(start, at_goal, banned)


def footstep_planner(robot, scenario, stability, path=None, options=None, seed=0):
    """A :class:`FootstepPlanner` on ``scenario``, the start stance and the goal test."""
    options = options or planner.PlannerOptions(limbs=tuple(robot.limbs), db_samples=2000)
    validity = RootValidity(scenario, options, robot.reachability, robot.root_height)
    supports = {
        LimbRole.FOOT: scenario.contact_surfaces(options.min_normal_z),
        LimbRole.HAND: scenario.contact_surfaces(options.hand_min_normal_z),
    }
    rng = np.random.default_rng(seed)
    dbs = {x: LimbDatabase(robot, x, options.db_samples, rng) for x in robot.limbs if robot.limbs[x].kind == "hand"}
    start = {
        f: project(robot, f, scenario.surface("start"), np.array([-0.3, 0.08 * s, 0.0]), 0.0)[1]
        for f, s in zip(robot.feet, (1, -1), strict=True)
    }
    if path is None:
        path = np.array([[-0.3, 0.0, ROOT], [scenario.goal.position[0], scenario.goal.position[1], ROOT]])

    def at_goal(c):
        return goal_miss(c, scenario, options.goal_tolerance, robot) is None

    return FootstepPlanner(robot, scenario, stability, validity, dbs, options, supports, path), start, at_goal


def lanes_scene():
    """Start and goal grounds, between them a pit crossed by stones in a lane 0.35 m to the
    left of the straight line (the root path runs along y = 0)."""
    stones = [box(f"stone_{i}", 0.3 + 0.3 * i, 0.55 + 0.3 * i, 0.22, 0.55, 0.05, "stone") for i in range(4)]
    return scene([box("start", -1.0, 0.25, -0.6, 0.6), *stones, box("goal", 1.55, 3.0, -0.6, 0.6)])


def test_footsteps_take_the_lane_beside_the_root_path(robot):
    scenario = lanes_scene()
    steps = stage(robot, scenario, Filter())
    assert isinstance(steps, Footsteps), steps
    pit = [s for s in steps.steps if 0.25 < s.contact.position[0] < 1.55]
    assert pit and all(s.contact.surface.startswith("stone") for s in pit)
    assert all(s.contact.position[1] > 0.2 for s in pit)  # off the straight line, on the stones
    # the feet alternate, each stance keeps its feet apart within the step limits
    feet = {f: None for f in robot.feet}
    last = None
    opts = planner.PlannerOptions()
    for s in steps.steps:
        assert s.limb != last
        last = s.limb
        feet[s.limb] = s.contact
        if all(feet.values()):
            d = np.linalg.norm(feet[robot.feet[0]].position[:2] - feet[robot.feet[1]].position[:2])
            assert opts.weights.min_foot_gap <= d <= opts.max_foot_distance + opts.footsteps.reach_slack + 1e-9
        for c in feet.values():  # every planned patch lies on its face
            if c is not None:
                assert all(scenario.surface(c.surface).contains(p, tol=1e-6) for p in c.points)
    assert goal_miss(feet, scenario, opts.goal_tolerance, robot) is None


def test_the_same_inputs_give_the_same_footsteps(robot):
    a, b = stage(robot, lanes_scene(), Filter()), stage(robot, lanes_scene(), Filter())
    assert [(s.limb, s.hold, s.contact.position.tolist()) for s in a.steps] == [
        (s.limb, s.hold, s.contact.position.tolist()) for s in b.steps
    ]


def test_a_banned_step_is_not_planned_again(robot):
    first = stage(robot, lanes_scene(), Filter())
    step = next(s for s in first.steps if s.contact.surface.startswith("stone"))
    again = stage(robot, lanes_scene(), Filter(), banned={step.ban})
    assert isinstance(again, Footsteps)
    assert all(s.ban != step.ban for s in again.steps)


def test_a_replan_keeps_a_ban_where_the_staying_foot_was_realised_a_few_cm_off(robot):
    """The staged search replans from the contacts it realised, which lie within a few cm of
    the planned ones: a ban names the staying foot's surface, not its exact foothold."""
    planner_, start, at_goal = footstep_planner(robot, lanes_scene(), Filter())
    first = planner_.plan(start, at_goal)
    made, failed = first.steps[0], first.steps[1]
    c = made.contact
    realised = {
        **start,
        made.limb: project(robot, made.limb, lanes_scene().surface(c.surface), c.position + [0.02, 0.01, 0], made.yaw)[
            1
        ],
    }
    free = planner_.plan(realised, at_goal)
    assert (free.steps[0].limb, free.steps[0].hold) == (failed.limb, failed.hold)  # the same step again
    again = planner_.plan(realised, at_goal, banned={failed.ban})
    assert isinstance(again, Footsteps)
    assert all(s.ban != failed.ban for s in again.steps)
    keys = [(s.limb, s.hold, s.stay) for s in planner_.plan(start, at_goal).steps]
    assert keys == [(s.limb, s.hold, s.stay) for s in first.steps]  # replans leave the first plan as it was


def test_a_surface_that_cannot_hold_a_foot_alone_is_only_crossed_otherwise(robot):
    """Two lanes; the stones of the left one cannot hold a single support: the right one is used."""
    left = [box(f"bad_{i}", 0.3 + 0.3 * i, 0.55 + 0.3 * i, 0.05, 0.4, 0.05, "stone") for i in range(4)]
    right = [box(f"ok_{i}", 0.3 + 0.3 * i, 0.55 + 0.3 * i, -0.4, -0.05, 0.05, "stone") for i in range(4)]
    scenario = scene([box("start", -1.0, 0.25, -0.6, 0.6), *left, *right, box("goal", 1.55, 3.0, -0.6, 0.6)])
    steps = stage(robot, scenario, Filter(bad={f"bad_{i}" for i in range(4)}))
    assert isinstance(steps, Footsteps), steps
    assert not any(s.contact.surface.startswith("bad") for s in steps.steps)
    assert any(s.contact.surface.startswith("ok") for s in steps.steps)


def test_no_footsteps_over_a_pit_wider_than_a_step(robot):
    # (a start ground just wide enough for the stance: every stance on it is expanded)
    scenario = scene([box("start", -0.6, 0.25, -0.4, 0.4), box("goal", 1.0, 3.0, -0.6, 0.6)])
    options = planner.PlannerOptions(db_samples=2000, footsteps=FootstepOptions(max_expansions=20000))
    out = stage(robot, scenario, Filter(), options=options)
    assert isinstance(out, NoFootsteps) and out.exhausted
    assert out.expansions < 20000 and out.progress < 0.6  # every stance on the start ground, then none


def strip_scene(strip_end, rail_end):
    """Start and goal grounds with a strip between them from x 0.32 to ``strip_end`` (a
    "slope": the stubs make it one no foot alone holds), a rail beside it from x -0.1 to
    ``rail_end``, its top 0.95 m up."""
    centre, length = round((rail_end - 0.1) / 2, 6), round(rail_end + 0.1, 6)
    rail = sc.Surface("rail", "handrail", (centre, -0.42, 0.925), (length, 0.05, 0.05), (0, 0, 0), 0.6, GREY)
    return scene(
        [
            box("start", -1.0, 0.3, -0.6, 0.6),
            box("strip", 0.32, strip_end, -0.4, 0.4, 0.0, "slope"),
            box("goal", strip_end + 0.02, 3.0, -0.6, 0.6),
            rail,
        ]
    )


@pytest.mark.slow  # (11-16 s: the stage twice on the strip; the quick suite keeps the other hand tests)
def test_a_stance_that_needs_a_hand_is_marked_and_refused_without_hands(robot):
    """A strip no foot alone can stand on, a rail above it: the steps onto it need a hand;
    with ``hand_policy="never"`` there are no footsteps."""
    scenario = strip_scene(1.3, 1.9)
    steps = stage(robot, scenario, Filter(bad={"strip"}))
    assert isinstance(steps, Footsteps), steps
    on_strip = [s for s in steps.steps if s.contact.surface == "strip"]
    assert on_strip and all(s.hand for s in on_strip)
    for step in on_strip:  # the hand place the stage found: on the rail, and it holds the stance
        hand, place = step.grasp
        assert robot.limbs[hand].kind == LimbRole.HAND and place.surface == "rail"
    # a hand that holds a stance no foot alone holds cannot let go there: the next swing
    # keeps its place while it still holds (a plan that regrasps with both feet on the strip
    # cannot be realised); a place that changes moves on along the rail, with the robot
    kept = moved = 0
    for step, after in itertools.pairwise(steps.steps):
        if step.grasp is None or after.grasp is None:
            continue
        (hand, a), (hand_after, b) = step.grasp, after.grasp
        if hand == hand_after and np.allclose(a.position, b.position):
            kept += 1
        else:
            moved += 1
            assert b.position[0] > a.position[0] + 0.1
    assert kept >= 1
    never = stage(
        robot, scenario, Filter(bad={"strip"}), options=planner.PlannerOptions(db_samples=2000, hand_policy="never")
    )
    assert isinstance(never, NoFootsteps)


def test_footstep_options_are_validated():
    with pytest.raises(ValueError, match="spacing"):
        FootstepOptions(spacing=0.0)
    with pytest.raises(ValueError, match="max_expansions"):
        FootstepOptions(max_expansions=0)
    with pytest.raises(ValueError, match="search"):
        planner.PlannerOptions(search="bfs")
    with pytest.raises(TypeError, match="bounds"):
        planner.PlannerOptions(bounds="yes")
    with pytest.raises(ValueError, match="restarts"):
        planner.PlannerOptions(restarts=-1)


# -- the bound LP ---------------------------------------------------------------------------------
SOLE = np.array([[0.1, 0.065, 0], [0.1, -0.065, 0], [-0.1, -0.065, 0], [-0.1, 0.065, 0]])


def real_best(points, normals, mus, mass=60.0):
    """The largest ``lp`` robustness of the stance over a grid of CoMs (its true best, nearly)."""
    test = eq.make_test("lp", eq.ContactSet(points, normals, mus), mass=mass, generators=4)
    xs = np.linspace(points[:, 0].min() - 0.1, points[:, 0].max() + 0.1, 21)
    ys = np.linspace(points[:, 1].min() - 0.1, points[:, 1].max() + 0.1, 21)
    return max(test.robustness([x, y, 1.0]) for x in xs for y in ys)


def test_the_bound_is_never_below_a_real_stance_on_its_faces():
    rng = np.random.default_rng(7)
    for _ in range(25):
        faces, pts, nrm, mus = [], [], [], []
        for f in range(int(rng.integers(1, 3))):
            R = Rotation.from_rotvec(rng.normal(size=3) * np.deg2rad(rng.uniform(0, 25))).as_matrix()
            c = np.array([0.35 * f, rng.uniform(-0.2, 0.2), rng.uniform(0.0, 0.2)])
            half = rng.uniform(0.12, 0.3, 2)
            corners = c + np.array([[1, 1, 0], [1, -1, 0], [-1, -1, 0], [-1, 1, 0]]) * [half[0], half[1], 0] @ R.T
            mu = rng.uniform(0.3, 0.9)
            faces.append((corners, R[:, 2], mu, 4))
            off = np.array([rng.uniform(-1, 1) * (half[0] - 0.1), rng.uniform(-1, 1) * (half[1] - 0.065), 0.0])
            pts.append(c + (SOLE + off) @ R.T)
            nrm.append(np.tile(R[:, 2], (4, 1)))
            mus.append(np.full(4, mu))
        bound = robustness_bound(faces, 60.0, 4)
        best = real_best(np.vstack(pts), np.vstack(nrm), np.concatenate(mus))
        if bound == -np.inf:
            assert best < 0
        else:
            assert best <= bound + 1e-6, (best, bound)


def test_the_bound_is_tight_for_two_soles_on_one_plane():
    """On a plane the positions do not change the per-point bound: two real soles reach it."""
    R = Rotation.from_rotvec([0.0, -np.deg2rad(10.0), 0.0]).as_matrix()
    corners = np.array([[1, 0.6, 0], [1, -0.6, 0], [-1, -0.6, 0], [-1, 0.6, 0]]) @ R.T
    bound = robustness_bound([(corners, R[:, 2], 0.5, 4)] * 2, 60.0, 4)
    pts = np.vstack([(SOLE + [0, 0.1, 0]) @ R.T, (SOLE + [0.05, -0.1, 0]) @ R.T])
    best = real_best(pts, np.tile(R[:, 2], (8, 1)), np.full(8, 0.5))
    assert best == pytest.approx(bound, abs=0.02 * abs(bound))


def test_the_bound_refuses_bad_faces():
    with pytest.raises(ValueError, match="at least one"):
        robustness_bound([], 60.0, 4)
    with pytest.raises(ValueError, match="n_points"):
        robustness_bound([(SOLE, np.array([0, 0, 1.0]), 0.5, 0)], 60.0, 4)


class Reach(Filter):
    """A stub whose hand holds a single support only within ``REACH`` m of the sole along
    x, and a stance only between its feet (``REACH / 3`` beyond them): the arm's reach
    as the planner's stability test would see it on a strip only a hand holds."""

    REACH = 0.2

    def support_polygon(self, contacts):
        feet = [c.position[0] for k, c in contacts.items() if k.endswith("leg")]
        hands = [c.position[0] for k, c in contacts.items() if k.endswith("arm")]
        if hands and any(c.surface == "strip" for c in contacts.values()):
            x = hands[0]
            lo, hi = (feet[0] - self.REACH, feet[0] + self.REACH) if len(feet) == 1 else (min(feet), max(feet))
            if len(feet) == 2:
                lo, hi = lo - self.REACH / 3, hi + self.REACH / 3
            if not lo <= x <= hi:
                return np.empty((0, 2))
        return super().support_polygon(contacts)


def test_one_hand_place_serves_every_single_support_it_must_hold(robot, monkeypatch):
    """A strip only a hand holds, 0.62 m long: both feet stand on it, so the hand that
    holds the first single support on it must hold the stance and the second single
    support too. The place nearest the first sole is out of reach of the second where the
    second foot lands a full stride on; the search (branching on where the hand grasps, a
    place given up at ``BREAK_COST``) keeps one place for all three, by the place or by the
    footholds (checked against the stub's own reach rule). Without both (the nearest place
    only, free to change) the place changes while both feet are on the strip: a plan the
    realisation cannot make."""
    scenario = strip_scene(0.94, 1.5)

    def on_strip_grasps(steps):
        """The places that hold while a foot is on the strip, in order, and the single
        supports (the staying foot's x) each held."""
        held = []
        for before, step in itertools.pairwise(steps.steps):
            if step.grasp is not None and before.contact.surface == "strip":
                held.append((step.grasp, before.contact.position[0]))
        return held

    steps = stage(robot, scenario, Reach(bad={"strip"}))
    assert isinstance(steps, Footsteps), steps
    held = on_strip_grasps(steps)
    assert len(held) >= 2, [(s.limb, s.contact.surface, s.grasp) for s in steps.steps]
    places = {(hand, tuple(np.round(c.position, 3))) for (hand, c), _ in held}
    assert len(places) == 1, places  # one place for every single support on the strip
    for (_, c), sole_x in held:  # and it holds each (the stub's rule, independently)
        assert abs(c.position[0] - sole_x) <= Reach.REACH
    import planner.footsteps as fs

    monkeypatch.setattr(fs, "HAND_BRANCHES", 1)
    monkeypatch.setattr(fs, "BREAK_COST", 0.0)
    greedy = stage(robot, scenario, Reach(bad={"strip"}))
    assert isinstance(greedy, Footsteps)
    assert len({(h, tuple(np.round(c.position, 3))) for (h, c), _ in on_strip_grasps(greedy)}) > 1


def test_a_stance_whose_legs_collided_rules_out_those_as_narrow_and_as_turned(robot):
    """:meth:`FootstepPlanner.learn_clash`: once a planned stance's legs collided (the
    whole-body stage says so), the stage plans no stance at least as narrow with a heading
    gap at least as large; a wider one, or one less turned, it still plans. The shapes are
    the lanes bridge's (seed 1): nearly in line, 0.40 m along, headings 25 degrees apart."""
    planner_, _, _ = footstep_planner(robot, lanes_scene(), Filter())
    holds = {}

    def foothold(limb, xy, yaw_deg):
        planner_.holds.append(planner_.holds[0].__class__(planner_.holds[0].surface, np.array([*xy, 0.0]), 0.0, 0.0))
        key = (len(planner_.holds) - 1, np.deg2rad(yaw_deg))
        holds[key] = planner_.contact(limb, key)
        return key

    def beside(yaw_deg, across, along=0.40):  # the left foot ``across`` to its side, ``along`` ahead of the right
        m = np.deg2rad(0.5 * (yaw_deg - 155.0))
        ahead, side = np.array([np.cos(m), np.sin(m)]), np.array([-np.sin(m), np.cos(m)])
        return np.array([0.0, -0.08]) + along * ahead + across * side

    # on "start" (x -1.0 to 0.25): the right foot heading -155 degrees, the left ahead of it
    stay = foothold("right_leg", (0.0, -0.08), -155)
    clash = foothold("left_leg", beside(-180, 0.013), -180)
    wider = foothold("left_leg", beside(-180, 0.07), -180)  # 6 cm more to its side
    straighter = foothold("left_leg", beside(-165, 0.013), -165)  # as narrow, 15 degrees less turned
    cases = (clash, wider, straighter)
    assert all(planner_.pair_ok(a, stay, "left_leg", "right_leg") for a in cases)  # before: all planned
    planner_.learn_clash("left_leg", holds[clash], clash[1], holds[stay], stay[1])
    assert not planner_.pair_ok(clash, stay, "left_leg", "right_leg")
    assert planner_.pair_ok(wider, stay, "left_leg", "right_leg")
    assert planner_.pair_ok(straighter, stay, "left_leg", "right_leg")


def turned_stance(planner_):
    """Three footholds added to ``planner_`` on its first surface: the left foot staying
    heading -155 degrees (``stay``, a (foothold, heading)); where the right foot may land,
    0.42 m ahead and 1.3 cm across the mean of -155 and -180 degrees, under a guide at -180
    (``land``); and where the right foot was (``old``)."""
    surface = planner_.holds[0].surface

    def foothold(xy, guide_yaw_deg):
        hold = planner_.holds[0].__class__(surface, np.array([*xy, 0.0]), np.deg2rad(guide_yaw_deg), 0.0)
        planner_.holds.append(hold)
        return len(planner_.holds) - 1

    m = np.deg2rad(0.5 * (-180.0 - 155.0))  # the mean heading of the turned stance
    ahead, left = np.array([np.cos(m), np.sin(m)]), np.array([-np.sin(m), np.cos(m)])
    stay = (foothold((0.0, 0.08), -155), np.deg2rad(-155))
    land = foothold(np.array([0.0, 0.08]) + 0.42 * ahead - 0.013 * left, -180)
    old = foothold((0.35, -0.10), -155)
    planner_.pos = np.array([h.position for h in planner_.holds])
    planner_.hold_yaw = np.array([h.yaw for h in planner_.holds])
    planner_.hold_s = np.array([h.s for h in planner_.holds])
    return stay, land, old


def landing_headings(planner_, stay, land, old) -> list[int]:
    """The headings (degrees) at which the right foot may land on foothold ``land`` beside
    ``stay`` (:meth:`FootstepPlanner._landings`), from ``old``."""
    landings = planner_._landings(stay, -1.0, old, set())
    return sorted(round(float(np.degrees(wrap_angle(y)))) for i, y in landings if i == land)


def test_after_a_clash_a_foot_may_also_land_turned_half_as_far(robot):
    """Where the guide turns, a landing's heading is the guide's there, clipped to the step's
    turn. Once legs collided (:meth:`FootstepPlanner.learn_clash`), the turn that collided is
    refused, and the foot may also land turned half as far from the staying foot (to the
    5-degree grid), which the stance conditions then admit: here the right foot, on the
    inside of a turn to the right, lands 0.42 m ahead and 1.3 cm across (the lanes bridge's
    stances, seeds 1 and 3: the guide at -180 degrees, the staying foot at -155)."""
    planner_, _, _ = footstep_planner(robot, lanes_scene(), Filter())
    stay, land, old = turned_stance(planner_)

    def headings():
        return landing_headings(planner_, stay, land, old)

    assert headings() == [-180]  # the guide's heading, 25 degrees from the staying foot
    full, half = (land, np.deg2rad(-180.0)), (land, np.deg2rad(-170.0))
    assert planner_.pair_ok(full, stay, "right_leg", "left_leg")
    planner_.learn_clash(
        "right_leg", planner_.contact("right_leg", full), full[1], planner_.contact("left_leg", stay), stay[1]
    )
    assert not planner_.pair_ok(full, stay, "right_leg", "left_leg")
    assert headings() == [-180, -170]  # and half the turn: -155 - 12.5, to the grid
    assert planner_.pair_ok(half, stay, "right_leg", "left_leg")  # 5 cm across now, 15 degrees turned


def test_where_no_footsteps_are_found_the_search_runs_again_with_half_turns(robot, monkeypatch):
    """:meth:`FootstepPlanner.plan`: a search that finds no footsteps runs once more with
    every landing also turned half as far (``half_turns``, then kept), and the expansions of
    both count; a search that finds footsteps, or one already with half turns, runs once."""
    planner_, start, at_goal = footstep_planner(robot, lanes_scene(), Filter())
    calls = []

    def search(start, at_goal, banned):
        calls.append(planner_.half_turns)
        if planner_.half_turns:
            return Footsteps((), 7, 0)
        return NoFootsteps(False, 1.0, 2.0, 4000, {})

    monkeypatch.setattr(planner_, "_search", search)
    found = planner_.plan(start, at_goal)
    assert calls == [False, True] and isinstance(found, Footsteps) and found.expansions == 4007
    calls.clear()
    assert isinstance(planner_.plan(start, at_goal), Footsteps) and calls == [True]  # kept for the replans
    # with half turns, a landing beside a foot turned from the guide is offered at both headings
    fresh, _, _ = footstep_planner(robot, lanes_scene(), Filter())
    stance = turned_stance(fresh)
    assert landing_headings(fresh, *stance) == [-180]
    fresh.half_turns = True
    assert landing_headings(fresh, *stance) == [-180, -170]
