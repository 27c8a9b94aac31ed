"""The multi-contact planner end to end: hands, turns, strict robust mode, explained failures.

Every plan that succeeds is re-validated by ``planner check`` (independent of the planner);
the slope's "feet alone cannot cross" property is proved from the friction cones' generators
and confirmed by the LP at sampled CoMs.
"""

import numpy as np
import pytest

import equilibrium as eq
import planner
import scenarios as sc
from planner.check import check_plan
from planner.contacts import oriented_frame
from robots import load_humanoid


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def hands_in(plan, robot):
    return [s for s in plan.states if any(robot.limbs[k].kind == "hand" for k in s.contacts)]


def sole_on(surface, robot, xy, yaw=0.0):
    """Points, normals, tangents and friction of a sole lying on ``surface`` at ``xy``."""
    p, n = surface.closest_point(np.array([xy[0], xy[1], 5.0]))
    F = oriented_frame(n, yaw)
    pts = robot.limbs["left_leg"].contact_points @ F.T + p
    return pts, np.tile(n, (4, 1)), np.tile(F[:, 0], (4, 1)), np.full(4, surface.mu)


def test_no_feet_only_stance_on_the_slope_is_in_equilibrium(robot):
    """Proof: every generator of a sole's friction pyramid on the slope points downhill
    (negative x), so no non-negative combination is vertical and gravity cannot be
    balanced, whatever the CoM; the LP agrees at sampled stances and CoMs."""
    s = sc.slope()
    slope = s.surface("slope")
    rng = np.random.default_rng(0)
    x_lo, x_hi = slope.top_corners[:, 0].min() + 0.13, slope.top_corners[:, 0].max() - 0.13
    for generators in (4, 8, 16):
        for _ in range(20):
            feet = [sole_on(slope, robot, (rng.uniform(x_lo, x_hi), y), rng.uniform(-0.3, 0.3)) for y in (0.1, -0.1)]
            for stance in (feet, feet[:1]):
                pts, nrm, tan = (np.vstack([f[i] for f in stance]) for i in range(3))
                mu = np.concatenate([f[3] for f in stance])
                cs = eq.ContactSet(pts, nrm, mu, tangents=tan)
                test = eq.make_test("lp", cs, mass=robot.mass, generators=generators)
                centre = pts.mean(axis=0)
                for com in centre + rng.uniform([-0.4, -0.3, 0.6], [0.4, 0.3, 1.0], (10, 3)):
                    assert not test.is_stable(com)
    # the cone by hand, independently of the library: every edge of the exact friction cone
    # (so every generator of any inscribed pyramid) pushes downhill
    n = slope.normal
    t1 = slope.rotation[:, 0]
    t2 = np.cross(n, t1)
    for k in range(64):
        a = 2 * np.pi * k / 64
        g = n + slope.mu * (np.cos(a) * t1 + np.sin(a) * t2)  # the exact cone's edge
        assert g[0] < 0


@pytest.mark.slow
def test_feet_alone_fail_on_the_slope_and_hands_cross_it(robot):
    s = sc.slope()
    never = planner.PlannerOptions(hand_policy="never", work_budget=300)
    feet_only = planner.plan(s, robot, e_max=0.0, seed=0, options=never)
    assert not feet_only.success
    with_hands = planner.plan(s, robot, e_max=0.0, seed=0)  # default policy: hands when needed
    assert with_hands.success, with_hands.reason
    assert check_plan(with_hands, robot).ok

    def feet_on_slope_only(st):
        feet = [c.surface for k, c in st.contacts.items() if robot.limbs[k].kind == "foot"]
        return bool(feet) and all(f == "slope" for f in feet)

    # the crossing has stances whose feet are all on the slope, and each of them holds a rail
    critical = [st for st in with_hands.states if feet_on_slope_only(st)]
    assert critical and all(any(robot.limbs[k].kind == "hand" for k in st.contacts) for st in critical)
    # and feet alone never stood on the slope alone
    assert not any(feet_on_slope_only(st) for st in feet_only.states)


@pytest.mark.slow
def test_the_robust_slope_crossing_is_robust_in_every_state(robot):
    s = sc.slope()
    e = float(s.parameters["e_max"])
    p = planner.plan(s, robot, e_max=e, seed=1)
    assert p.success, p.reason
    assert check_plan(p, robot).ok
    assert all(st.robust for st in p.states)
    assert min(st.robustness for st in p.states) >= e - 1e-6
    assert min(st.border_distance for st in p.states) > 0


@pytest.mark.slow
def test_stairs_with_the_rail_on_either_side_use_it(robot):
    for name in ("stairs", "stairs_left"):
        s = sc.load(name)
        p = planner.plan(s, robot, e_max=0.0, seed=0)
        assert p.success, (name, p.reason)
        assert check_plan(p, robot).ok
        side = "right_arm" if name == "stairs" else "left_arm"
        assert any(side in st.contacts for st in p.states), name
        single = [st for st in p.states if sum(robot.limbs[k].kind == "foot" for k in st.contacts) == 1]
        assert any(side in st.contacts for st in single), name


@pytest.mark.parametrize("angle", [90.0, 180.0, -135.0])
def test_turns_on_flat_ground(robot, angle):
    s = sc.turn(angle)
    p = planner.plan(s, robot, e_max=5.0, seed=0)
    assert p.success, p.reason
    assert check_plan(p, robot).ok
    last = p.states[-1]
    for foot in ("left_leg", "right_leg"):
        R = last.contacts[foot].rotation
        yaw = np.degrees(np.arctan2(R[1, 0], R[0, 0]))
        assert abs((yaw - angle + 180) % 360 - 180) < 20, (foot, yaw)
    root = last.q[3:7]  # x, y, z, w: the trunk turned with the feet
    root_yaw = np.degrees(2 * np.arctan2(root[2], root[3]))
    assert abs((root_yaw - angle + 180) % 360 - 180) < 20


@pytest.mark.slow
def test_a_turn_on_the_landing(robot):
    s = sc.landing_turn()
    p = planner.plan(s, robot, e_max=float(s.parameters["e_max"]), seed=0)
    assert p.success, p.reason
    assert check_plan(p, robot).ok
    R = p.states[-1].contacts["left_leg"].rotation
    assert abs(np.degrees(np.arctan2(R[1, 0], R[0, 0])) - 90.0) < 20


@pytest.mark.slow
def test_no_robust_crossing_fails_fast_and_says_where_and_how_close(robot):
    """Two soles on the 10-degree ramp reach 9.2 N: at 14 N no stance exists there. Said at
    once by the cut bound; and by the search where it runs (the bound aside)."""
    s = sc.ramp(10.0)
    fast = planner.plan(s, robot, e_max=14.0, seed=0)
    assert not fast.success and fast.stats["counts"].get("ik", 0) == 0
    assert "no stance across the root path reaches e_max 14 N" in fast.reason and "on ramp" in fast.reason
    bound = float(fast.reason.split("has at most ")[1].split(" N")[0])
    assert 0 < bound < 14
    options = planner.PlannerOptions(work_budget=600, search="dfs", bounds=False)
    p = planner.plan(s, robot, e_max=14.0, seed=0, options=options)
    assert not p.success
    assert "no stance at key pose" in p.reason and "reaches e_max 14 N: best" in p.reason
    best = float(p.reason.split("best ")[1].split(" N")[0])
    assert 0 < best <= bound + 1e-6  # the search's best stance is never above the bound
    assert "work budget of 600 IK solves spent" in p.reason
    assert 600 <= p.stats["counts"]["ik"] <= 601  # a candidate's retry without the CoM target completes
    assert all(st.robust for st in p.states)  # strict: the deepest branch kept is robust too


def test_accepting_non_robust_states_is_explicit_and_said(robot):
    s = sc.ramp(10.0)
    options = planner.PlannerOptions(accept_non_robust=True)
    p = planner.plan(s, robot, e_max=14.0, seed=0, options=options)
    assert p.success, p.reason
    below = [st for st in p.states if not st.robust]
    assert below and "accept_non_robust" in p.reason and str(len(below)) in p.reason
    assert p.settings["accept_non_robust"] is True
    assert check_plan(p, robot).ok  # states flagged non-robust are checked at e_max = 0


@pytest.mark.slow
def test_a_failure_reports_the_budget_that_stopped_it(robot):
    s = sc.slope()  # (without hands the bound says so at once: measured here, the search alone)
    work = planner.PlannerOptions(hand_policy="never", work_budget=500, search="dfs", bounds=False)
    p = planner.plan(s, robot, e_max=0.0, seed=0, options=work)
    assert not p.success and "work budget of 500 IK solves spent" in p.reason
    assert "blocked at key pose" in p.reason and "rejected there:" in p.reason
    guard = planner.PlannerOptions(hand_policy="never", time_budget=2.0, search="dfs", bounds=False)  # the guard
    p = planner.plan(s, robot, e_max=0.0, seed=0, options=guard)
    assert not p.success and "time guard of 2 s spent (this outcome depends on the machine" in p.reason


def test_a_time_guard_spent_in_the_footstep_stage_is_a_failure_that_says_so(robot, monkeypatch):
    """The footstep stage takes longer than the wall-clock guard and finds no footsteps: no
    move is searched (neither the guided search nor the depth-first fallback ran), and the
    plan is a failure naming the guard, not an exception."""
    import time

    from planner.footsteps import FootstepPlanner, NoFootsteps

    def slow_and_empty(self, start, at_goal, banned=()):
        time.sleep(0.3)
        return NoFootsteps(True, 0.0, 1.0, 0, {})

    monkeypatch.setattr(FootstepPlanner, "plan", slow_and_empty)
    options = planner.PlannerOptions(time_budget=0.2, search="staged", bounds=False)
    p = planner.plan(sc.slope(), robot, e_max=0.0, seed=0, options=options)
    assert not p.success and "time guard of 0.2 s spent" in p.reason
    assert p.stats["counts"]["key_pose_visits"] == 0 and len(p.states) == 1


@pytest.mark.slow
def test_no_null_moves(robot):
    """No limb is placed again within 2 cm of where it was lifted, on the same surface."""
    for scenario in (sc.rubble(3), sc.slope()):
        p = planner.plan(scenario, robot, e_max=0.0, seed=3)
        assert p.success, p.reason
        replaced = 0
        for i in range(1, len(p.states) - 1):
            a, b = p.states[i], p.states[i + 1]
            if a.kind == "lift" and b.kind == "place" and a.moving == b.moving:
                old, new = p.states[i - 1].contacts[b.moving], b.contacts[b.moving]
                if old.surface == new.surface:
                    replaced += 1
                    assert np.linalg.norm(old.position - new.position) >= 0.02 - 1e-9
        assert replaced > 0


def test_a_hand_costs_robustness_under_the_per_point_error_model(robot):
    """Every contact point must carry e_max kappa (the paper's model), so a hand on the rail
    lowers the best robustness of a stairs stance (LP, best CoM on a grid): with the soles on
    step 1 and the hand on the rail about 37 -> 8 N for one sole, 19 -> 7 N for two. At the
    stairs' e_max (5 N) the hand stances exist; at 10 N (the first choice) none does."""
    s = sc.stairs()

    def patch(surface, point, limb):
        p, n = surface.closest_point(np.asarray(point, float))
        F = oriented_frame(n, 0.0)
        return robot.limbs[limb].contact_points @ F.T + p, np.tile(n, (4, 1)), np.tile(F[:, 0], (4, 1)), surface.mu

    def best(parts):
        cs = eq.ContactSet(
            np.vstack([p[0] for p in parts]),
            np.vstack([p[1] for p in parts]),
            np.concatenate([np.full(4, p[3]) for p in parts]),
            tangents=np.vstack([p[2] for p in parts]),
        )
        test = eq.make_test("lp", cs, mass=robot.mass, generators=int(s.parameters["generators"]))
        grid = np.linspace(0.4, 1.1, 22), np.linspace(-1.1, -0.4, 22)
        return max(test.robustness(np.array([x, y, 1.0])) for x in grid[0] for y in grid[1])

    left = patch(s.surface("step_1"), [0.70, -0.6, 1.0], "left_leg")
    right = patch(s.surface("step_1"), [0.70, -0.8, 1.0], "right_leg")
    hand = patch(s.surface("handrail"), [0.85, -1.2, 1.2], "right_arm")
    one, one_hand = best([right]), best([right, hand])
    two, two_hand = best([left, right]), best([left, right, hand])
    assert one_hand < one / 3 and two_hand < two / 2, (one, one_hand, two, two_hand)
    e_max = float(s.parameters["e_max"])
    assert min(one_hand, two_hand) > e_max and max(one_hand, two_hand) < 10.0


def wall_scenario(face_y, hand_min_normal_z):
    """Flat ground, 1 m to walk, a wall on the left whose face (normal -y) is at ``face_y``."""
    ground = sc.Surface("ground", "ground", (0.5, 0.0, -0.05), (3.0, 2.0, 0.1), (0, 0, 0), 0.6, (0.6, 0.6, 0.6))
    wall = sc.Surface("wall", "block", (0.6, face_y + 0.05, 1.0), (2.0, 0.8, 0.1), (90.0, 0, 0), 0.6, (0.7, 0.7, 0.7))
    params = {"generators": 4, "e_max": 5.0, "root_height": 0.9265, "hand_policy": "reachable"}
    params["hand_min_normal_z"] = hand_min_normal_z
    return sc.Scenario("wall", (ground, wall), sc.Pose((0.0, 0.0, 0.9265)), sc.Pose((1.0, 0.0, 0.9265)), params, "")


@pytest.mark.slow
def test_hands_push_on_vertical_faces_only_when_the_scenario_allows_it(robot):
    for allowed, hand_min_normal_z in ((False, 0.4), (True, -0.1)):
        s = wall_scenario(0.53, hand_min_normal_z)
        assert s.surface("wall").normal[2] == pytest.approx(0.0, abs=1e-12)
        p = planner.plan(s, robot, e_max=0.0, seed=0)
        assert p.success, p.reason
        assert check_plan(p, robot).ok
        on_wall = [st for st in p.states if any(c.surface == "wall" for c in st.contacts.values())]
        assert bool(on_wall) == allowed
        assert all(k == "left_arm" for st in on_wall for k, c in st.contacts.items() if c.surface == "wall")


def test_a_start_posture_in_collision_is_refused(robot):
    from planner.errors import StartError

    with pytest.raises(StartError, match="the start posture collides: .*env:wall"):
        planner.plan(wall_scenario(0.40, 0.4), robot, e_max=0.0, seed=0)
