"""One resolution of a plan's settings (``planner.settings.resolve``), used by the library's
``plan()`` and the command line alike."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

import planner
import scenarios as sc
from planner.settings import DEFAULT_E_MAX, DEFAULT_GENERATORS, DEFAULT_METHOD, resolve, scenario_e_max
from robots import load_humanoid
from scenarios import Scenario


def _with(scenario: Scenario, **parameters) -> Scenario:
    return dataclasses.replace(scenario, parameters=parameters)


def test_the_user_wins_then_the_scenario_then_the_default():
    stairs = sc.stairs()  # suggests e_max 5 N, 4 generators, hands "reachable"
    s, o = resolve(stairs)
    assert (s.method, s.e_max, s.generators, s.hand_policy) == (DEFAULT_METHOD, 5.0, 4, "reachable")
    assert o.hand_policy == "reachable" and dict(s.origin)["e_max"] == "scenario"
    s, o = resolve(stairs, method="lp", e_max=0.0, seed=3, hand_policy="never", time_budget=10.0)
    assert (s.method, s.e_max, s.seed, s.hand_policy, o.hand_policy, o.time_budget) == (
        "lp",
        0.0,
        3,
        "never",
        "never",
        10.0,
    )
    assert dict(s.origin)["e_max"] == dict(s.origin)["hand_policy"] == "user"
    # an explicit options value is the user's whole choice: the scenario suggests nothing over it
    s, o = resolve(stairs, options=planner.PlannerOptions())
    assert s.hand_policy == o.hand_policy == "needed" and dict(s.origin)["hand_policy"] == "user"
    bare = _with(stairs, root_height=stairs.root_height)
    s, _ = resolve(bare)
    assert (s.e_max, s.generators) == (DEFAULT_E_MAX, DEFAULT_GENERATORS) == (scenario_e_max(bare), 4)
    assert dict(s.origin)["e_max"] == "default" and "not robust" in s.describe()
    assert "e_max 5 N (scenario)" in resolve(stairs)[0].describe()


def test_bad_settings_are_refused():
    with pytest.raises(TypeError, match="options must be a PlannerOptions"):
        resolve(sc.stairs(), options={"hand_policy": "never"})
    with pytest.raises(ValueError, match="hand_policy must be one of"):
        resolve(sc.stairs(), hand_policy="always")
    with pytest.raises(ValueError, match="unknown option"):
        resolve(sc.stairs(), hand_polcy="never")


@pytest.mark.slow
def test_the_library_plans_what_the_command_line_plans(tmp_path):
    """``plan(scenario, robot)`` and ``python -m planner plan NAME``: the same settings and the
    same states to the bit (the stairs suggest e_max, generators and the hand policy)."""
    out = tmp_path / "cli.json"
    cmd = [sys.executable, "-m", "planner", "plan", "stairs", "--seed", "0", "-o", str(out)]
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)  # side by side
    api = planner.plan(sc.load("stairs"), load_humanoid(), seed=0)
    _, err = child.communicate(timeout=600)
    assert child.returncode == 0, err
    assert "settings: method sv, e_max 5 N (scenario)" in err
    cli = planner.Plan.load(out)
    assert api.settings == cli.settings
    assert api.settings["e_max"] == 5.0 and api.settings["hand_policy"] == "reachable"
    assert len(api.states) == len(cli.states) and any(len(s.contacts) > 2 for s in api.states)
    for a, b in zip(api.states, cli.states, strict=True):
        assert np.array_equal(a.q, b.q) and a.contacts.keys() == b.contacts.keys()


def test_a_name_loads_the_built_in_with_its_layout_drawn_by_the_plans_seed():
    """``plan("rubble", robot, seed=1)`` is ``planner plan rubble --seed 1``: layout 1, not 0."""
    from planner.settings import scenario_of

    assert scenario_of("rubble", 1).to_dict() == sc.load("rubble", seed=1).to_dict()
    assert scenario_of("rubble", 1).to_dict() != sc.load("rubble", seed=0).to_dict()
    given = sc.load("rubble", seed=0)
    assert scenario_of(given, 1) is given  # a scenario value is planned as it is
    quick = planner.PlannerOptions(search="dfs", search_budget=1, db_samples=200)  # one move: the plan is not the point
    p = planner.plan("rubble", load_humanoid(), seed=1, options=quick)
    assert p.scenario.to_dict() == sc.load("rubble", seed=1).to_dict() and p.settings["seed"] == 1
    with pytest.raises(TypeError, match="scenario must be a scenarios.Scenario"):
        planner.plan(42, load_humanoid())
