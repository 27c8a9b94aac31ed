"""The start stance is checked like the goal, before any search: bad input, never a failed plan."""

import dataclasses
import subprocess
import sys

import pytest
from test_planner import flat_walk

import planner
import scenarios as sc
from planner.errors import StartError
from robots import load_humanoid


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def _moved_start(scenario, dx=0.0, dz=0.0):
    x, y, z = scenario.start.position
    return dataclasses.replace(scenario, start=dataclasses.replace(scenario.start, position=(x + dx, y, z + dz)))


def test_a_start_above_the_ground_names_the_gap_and_the_parameter(robot):
    with pytest.raises(StartError, match=r"does not put left_leg on a surface: .* 5\.0\d\d m from the nearest, ground"):
        planner.plan(_moved_start(flat_walk(), dz=5.0), robot, seed=0)
    with pytest.raises(StartError, match="root_height parameter"):
        planner.plan(_moved_start(flat_walk(), dz=5.0), robot, seed=0)


def test_a_sole_over_the_edge_of_its_pad_is_refused(robot):
    """The only surface stops 3 cm inside the left sole's outer side: the sole's centre is
    on it, 3 cm of the sole is not."""
    s = flat_walk()
    outer = float(robot.contact_points_world("left_leg", robot.q_ref)[:, 1].max())  # y at the reference stance
    edge = outer - 0.03
    pad = dataclasses.replace(s.surfaces[0], label="pad", center=(0.5, edge - 1.0, -0.05), size=(3.0, 2.0, 0.1))
    with pytest.raises(StartError, match=r"puts left_leg's sole 30 mm beyond the edge of pad"):
        planner.plan(dataclasses.replace(s, surfaces=(pad,)), robot, seed=0)


def test_the_command_line_exits_2_with_one_line_and_writes_no_plan(tmp_path):
    scenario = _moved_start(sc.load("rubble"), dz=5.0)
    path = scenario.save(tmp_path / "floating.json")
    out = tmp_path / "plan.json"
    done = subprocess.run(
        [sys.executable, "-m", "planner", "plan", str(path), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 2, done.stderr
    errors = [line for line in done.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and "does not put left_leg on a surface" in errors[0] and " m from the nearest" in errors[0]
    assert not out.exists()
