"""Stage 1, the root path: the RRT, and the grid search that finds a path where the RRT's
samples run out and proves that none exists (at its lattice) where none does."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import planner
import scenarios as sc
from planner.root_path import GRID_CELL, RootValidity, _edge_ok, grid_path, plan_root_path, rrt_path
from robots import load_humanoid

ROOT = 0.9265
GREY = (0.6, 0.6, 0.6)


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def box(label, x0, x1, y0, y1, top=0.0, kind="ground"):
    return sc.Surface(
        label, kind, ((x0 + x1) / 2, (y0 + y1) / 2, top - 0.05), (x1 - x0, y1 - y0, 0.1), (0, 0, 0), 0.6, GREY
    )


def wall(label, x0, x1, y0, y1, height=1.5):
    return sc.Surface(
        label, "wall", ((x0 + x1) / 2, (y0 + y1) / 2, height / 2), (x1 - x0, y1 - y0, height), (0, 0, 0), 0.6, GREY
    )


def u_turn():
    """One floor split along y = 0 by a 1.5 m wall, open over its last metre (x 2.0-3.0): the
    goal, 1.5 m across the wall from the start, is 6 m away along the only way round."""
    floor = box("floor", -1.0, 3.0, -1.5, 1.5)
    divider = wall("divider", -1.0, 2.0, -0.05, 0.05)
    return sc.Scenario(
        "u-turn", (floor, divider), sc.Pose((-0.5, -0.75, ROOT)), sc.Pose((-0.5, 0.75, ROOT)), {"root_height": ROOT}, ""
    )


def pit():
    """Start and goal grounds 1.2 m apart, nothing between them."""
    return sc.Scenario(
        "pit",
        (box("start", -1.0, 0.3, -0.6, 0.6), box("goal", 1.5, 3.0, -0.6, 0.6)),
        sc.Pose((-0.3, 0.0, ROOT)),
        sc.Pose((2.0, 0.0, ROOT)),
        {"root_height": ROOT},
        "",
    )


def validity_of(scenario, robot, options=None):
    return RootValidity(scenario, options or planner.PlannerOptions(), robot.reachability, robot.root_height)


def _joined(path, validity, start, goal):
    """The path runs from start to goal through segments the root may follow."""
    assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
    return all(_edge_ok(validity, a, b) for a, b in zip(path[:-1], path[1:], strict=True))


def test_the_grid_goes_round_a_wall_where_the_rrt_runs_out(robot):
    s = u_turn()
    options = dataclasses.replace(planner.PlannerOptions(), rrt_iterations=5)
    v = validity_of(s, robot, options)
    start, goal = np.array(s.start.position[:2]), np.array(s.goal.position[:2])
    assert not _edge_ok(v, start, goal)  # the wall is in the way
    assert rrt_path(s, options, np.random.default_rng(0), v) is None  # 5 samples do not go round it
    path = grid_path(s, v)
    assert path is not None and _joined(path, v, start, goal)
    assert max(p[0] for p in path) > 2.0  # round the wall's end, not through it
    length = sum(np.linalg.norm(b - a) for a, b in zip(path[:-1], path[1:], strict=True))
    assert 5.0 < length < 1.2 * 6.5  # the way round (about 6 m), not a detour of the whole floor
    # the stage falls back to it, and shortens it: the key poses still go round
    root = plan_root_path(s, options, np.random.default_rng(0), v)
    assert root is not None and root.points[:, 0].max() > 2.0
    assert _joined([p[:2] for p in root.points], v, start, goal)


def test_the_grid_path_is_the_same_whatever_the_seed_and_the_run(robot):
    s = u_turn()
    a = grid_path(s, validity_of(s, robot))
    b = grid_path(s, validity_of(s, robot))
    assert len(a) == len(b) and all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))


def test_the_grid_proves_a_pit_has_no_root_path(robot):
    s = pit()
    v = validity_of(s, robot)
    assert grid_path(s, v) is None
    assert (
        plan_root_path(s, dataclasses.replace(planner.PlannerOptions(), rrt_iterations=50), np.random.default_rng(0), v)
        is None
    )
    # the same pit bridged by a plank: a path, straight over it
    bridged = dataclasses.replace(s, surfaces=(*s.surfaces, box("plank", 0.3, 1.5, -0.3, 0.3)))
    path = grid_path(bridged, validity_of(bridged, robot))
    assert path is not None and len(path) >= 2


def test_the_grid_cell_must_be_a_positive_length(robot):
    s = pit()
    v = validity_of(s, robot)
    for bad in (0.0, -0.1, float("nan"), "0.1"):
        with pytest.raises(ValueError, match="cell"):
            grid_path(s, v, cell=bad)
    assert GRID_CELL > 0


@pytest.mark.slow
def test_lanes_seed_7_whose_rrt_runs_out_gets_a_root_path(robot):
    """The SL1M stepping scene: 2000 RRT samples from seed 7 find no root path (1 seed in 20),
    the grid search does."""
    s = sc.load("lanes")
    options = planner.settings.resolve(s, seed=7)[1]
    v = validity_of(s, robot, options)
    assert rrt_path(s, options, np.random.default_rng(7), v) is None
    root = plan_root_path(s, options, np.random.default_rng(7), v)
    assert root is not None
    assert _joined([p[:2] for p in root.points], v, np.array(s.start.position[:2]), np.array(s.goal.position[:2]))


def test_the_footstep_stage_tests_the_trunk_alone_where_the_hips_fall_just_short(robot):
    """Over the rubble field of seed 15 at (1.94, 0.215), the root stands at its height above
    the tilted block right under it, and its hips lie 0.901 m from every foot surface,
    against a leg reach of 0.9 m: the root path's condition (ii) refuses it, though the
    trunk is clear. A stance there has its footholds, which bound the legs: the footstep
    stage tests the trunk alone (condition (i)), and the trunk collides nowhere."""
    from planner.settings import resolve, scenario_of

    scenario = scenario_of("rubble", 15)
    options = resolve(scenario, seed=15)[1]
    validity = RootValidity(scenario, options, robot.reachability, robot.root_height)
    xy = np.array([1.941, 0.215])
    root = validity.root(xy)
    assert root is not None
    hips = [root + offset for offset in robot.reachability.hip_offsets()]
    gaps = [min(f.distance(h) for f in validity.supports) for h in hips]
    assert max(gaps) > robot.reachability.leg_reach  # (ii) fails, by a few mm
    assert not validity.valid(xy, 0.0)
    assert validity.valid(xy, 0.0, hips=False)
    # ... and with a wall beside it through the trunk, (i) alone still refuses
    walled = dataclasses.replace(scenario, surfaces=(*scenario.surfaces, wall("w", 1.8, 2.1, 0.33, 0.45, 2.0)))
    assert not RootValidity(walled, options, robot.reachability, robot.root_height).valid(xy, 0.0, hips=False)
