"""The contact planner: valid plans, determinism, every method, plan files, failures."""

import dataclasses
import json

import pytest

import equilibrium as eq
import planner
import scenarios as sc
from planner.check import check_plan
from robots import load_humanoid

SMALL = planner.PlannerOptions(db_samples=3000, candidates=15, search_budget=30)


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def flat_walk(length=0.6):
    """A small scenario: flat ground, walk ``length`` m forward."""
    ground = sc.Surface("ground", "ground", (0.5, 0.0, -0.05), (3.0, 2.0, 0.1), (0.0, 0.0, 0.0), 0.6, (0.6, 0.6, 0.6))
    return sc.Scenario(
        "flat",
        (ground,),
        sc.Pose((0.0, 0.0, 0.9265)),
        sc.Pose((length, 0.0, 0.9265)),
        {"generators": 4, "e_max": 5.0, "root_height": 0.9265},
        "flat ground",
    )


@pytest.fixture(scope="module")
def rubble_plan(robot):
    return planner.plan(sc.rubble(0), robot, method="lp", e_max=12.0, seed=0)


def test_rubble_plan_is_valid_and_robust(rubble_plan, robot):
    assert rubble_plan.success, rubble_plan.reason
    report = check_plan(rubble_plan, robot)
    assert report.ok, report.problems
    assert all(s.robust for s in rubble_plan.states)
    assert min(s.robustness for s in rubble_plan.states) >= 12.0 - 1e-6
    scenario = sc.rubble(0)
    feet = [s.contacts[s.moving].surface for s in rubble_plan.states if s.kind == "place" and "leg" in s.moving]
    assert feet and all(scenario.surface(f).inclination_deg < 17.5 for f in feet)
    assert any(f.startswith("block") for f in feet)  # it crossed the blocks, not around them
    # the kernels are loaded under their own timer, before the stages that use them
    assert set(rubble_plan.stats["timers"]) >= {"kernels", "equilibrium", "measures", "search"}


def test_same_seed_same_plan(robot):
    a = planner.plan(flat_walk(), robot, method="lp", e_max=5.0, seed=3, options=SMALL)
    b = planner.plan(flat_walk(), robot, method="lp", e_max=5.0, seed=3, options=SMALL)
    assert a.success
    # bitwise: the IK's QP answers are polished to the same bits (robots/box_qp.py)
    assert [x.to_dict() for x in a.states] == [y.to_dict() for y in b.states]


@pytest.mark.parametrize("method", eq.available_methods())
def test_every_method_drives_the_planner(robot, method):
    p = planner.plan(flat_walk(0.4), robot, method=method, e_max=5.0, seed=1, options=SMALL)
    assert p.success, (method, p.reason)
    assert p.settings["method"] == method
    assert check_plan(p, robot).ok


def test_plan_file_round_trip(tmp_path, rubble_plan, robot):
    path = rubble_plan.save(tmp_path / "plan.json")
    back = planner.Plan.load(path, nq=robot.model.nq)
    assert back.to_dict() == json.loads(path.read_text())
    assert back.to_dict() == json.loads(json.dumps(rubble_plan.to_dict()))
    assert check_plan(back, robot).ok


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda d: d.__setitem__("version", 9), "version: expected 1"),
        (lambda d: d.pop("states"), r"missing field\(s\) \['states'\]"),
        (lambda d: d["states"][0].__setitem__("q", [0.0] * 5), r"states\[0\].q: expected finite numbers of shape"),
        (lambda d: d["states"][0]["contacts"]["left_leg"].__setitem__("surface", "lava"), "no surface 'lava'"),
        (lambda d: d["robot"].__setitem__("nq", 12), "robot.nq"),
        (lambda d: d["settings"].__setitem__("generators", 2), "settings.generators"),
        (lambda d: d["scenario"]["surfaces"][0].__setitem__("size", [1, -1, 1]), r"surfaces\[0\].size\[1\]"),
        (lambda d: d["states"][0].__setitem__("kind", "jump"), r"states\[0\].kind"),
    ],
)
def test_malformed_plan_files_are_refused(tmp_path, rubble_plan, robot, mutate, match):
    doc = json.loads(json.dumps(rubble_plan.to_dict()))
    mutate(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(planner.PlanFileError, match=match):
        planner.Plan.load(path, nq=robot.model.nq)


def test_unreachable_goal_is_a_failure_result(robot):
    s = flat_walk()
    far = sc.Scenario("island", s.surfaces, s.start, sc.Pose((9.0, 0.0, 0.9265)), s.parameters, "goal off the ground")
    p = planner.plan(far, robot, method="lp", e_max=0.0, seed=0, options=SMALL)
    assert p.status == "failure"
    assert "no support surface under it" in p.reason  # found before any search


def test_check_detects_a_broken_plan(rubble_plan, robot):
    bad_state = rubble_plan.states[3]
    q = bad_state.q.copy()
    q[2] -= 0.05  # sink the robot: contacts off their surfaces
    broken = planner.Plan(
        rubble_plan.status,
        rubble_plan.reason,
        (
            *rubble_plan.states[:3],
            planner.State(
                bad_state.kind,
                bad_state.moving,
                q,
                bad_state.com,
                bad_state.contacts,
                bad_state.robustness,
                bad_state.border_distance,
                bad_state.robust,
            ),
        ),
        rubble_plan.scenario,
        rubble_plan.settings,
        rubble_plan.stats,
        robot=rubble_plan.robot,
    )
    report = check_plan(broken, robot)
    assert not report.ok
    assert any("state 3" in p for p in report.problems)


def test_bad_arguments(robot):
    with pytest.raises(eq.UnknownMethodError):
        planner.plan(flat_walk(), robot, method="magic", options=SMALL)
    with pytest.raises(ValueError, match="e_max"):
        planner.plan(flat_walk(), robot, e_max=-1.0, options=SMALL)
    with pytest.raises(TypeError, match="seed"):
        planner.plan(flat_walk(), robot, seed=1.5, options=SMALL)
    with pytest.raises(ValueError, match="search_budget"):
        planner.PlannerOptions(search_budget=0)


@pytest.mark.parametrize("e_max", [0.0, pytest.param(10.0, marks=pytest.mark.slow)])
def test_stairs_plans_are_valid(robot, e_max):
    p = planner.plan(sc.stairs(), robot, method="lp", e_max=e_max, seed=0)
    assert p.success, p.reason
    assert check_plan(p, robot).ok
    assert p.states[-1].contacts["left_leg"].surface == "landing"


def test_a_plan_built_in_code_is_checked_like_a_file(rubble_plan):
    """One set of rules for plan files and Plan values (scenario surfaces, sizes, names)."""
    state = rubble_plan.states[1]
    limb = next(iter(state.contacts))
    lava = dataclasses.replace(state.contacts[limb], surface="lava")
    bad = dataclasses.replace(state, contacts={**state.contacts, limb: lava})
    with pytest.raises(planner.PlanFileError, match=rf"states\[1\].contacts.{limb}.surface: no surface 'lava'"):
        dataclasses.replace(rubble_plan, states=(rubble_plan.states[0], bad))
    short = dataclasses.replace(state, q=state.q[:-1])
    with pytest.raises(planner.PlanFileError, match=r"states\[1\].q: expected finite numbers of shape"):
        dataclasses.replace(rubble_plan, states=(rubble_plan.states[0], short))
    with pytest.raises(planner.PlanFileError, match=r"settings.generators: expected an integer >= 3"):
        dataclasses.replace(rubble_plan, settings={**rubble_plan.settings, "generators": 2})
    with pytest.raises(planner.PlanFileError, match=r"scenario: expected a scenarios.Scenario"):
        dataclasses.replace(rubble_plan, scenario=rubble_plan.scenario.to_dict())
    with pytest.raises(planner.PlanFileError, match=r"robot.name: expected a non-empty string"):
        dataclasses.replace(rubble_plan, robot="")


def test_a_plan_for_another_robot_is_refused(tmp_path, rubble_plan, robot):
    path = dataclasses.replace(rubble_plan, robot="another-robot").save(tmp_path / "other.json")
    with pytest.raises(planner.PlanFileError, match=r"robot.name: plan was made for robot 'another-robot'"):
        planner.Plan.load(path, robot=robot.name)


def test_hazards_are_a_scenario_fact_counted_for_feet_only(rubble_plan, robot):
    """The rubble's red blocks are its ``hazard_deg`` (17.5): the summary and the report count
    feet placed on surfaces steeper than that, and say nothing where a scenario has none."""
    import dataclasses

    from planner.cli.plan import summary as _summary
    from planner.view.report import report_figure

    scenario = rubble_plan.scenario
    assert scenario.hazard_deg == 17.5 and scenario.hazards == {
        s.label for s in scenario.surfaces if s.inclination_deg > 17.5
    }
    placed = [s.contacts[s.moving].surface for s in rubble_plan.states if s.kind == "place" and s.moving in robot.feet]
    on_red = sum(scenario.surface(f).inclination_deg > 17.5 for f in placed)  # from the geometry
    expected = f"foot contacts on hazards (surfaces inclined > 17.5 deg): {on_red} / {len(placed)}"
    assert on_red == 0 and expected in _summary(rubble_plan, scenario, robot)
    # a lower bound makes the 15-degree blocks hazards: counted from the geometry, independently
    lower = dataclasses.replace(scenario, parameters={**scenario.parameters, "hazard_deg": 10.0})
    n = sum(lower.surface(f).inclination_deg > 10.0 for f in placed)
    assert n > 0
    plan = dataclasses.replace(rubble_plan, scenario=lower)
    assert f"foot contacts on hazards (surfaces inclined > 10 deg): {n} / {len(placed)}" in _summary(plan, lower, robot)
    titles = [ax.get_title() for ax in report_figure([plan], ["low"], robot).axes]
    assert any(f"x: a foot on a hazard, > 10 deg, {n} placed" in t for t in titles), titles
    # no hazard_deg: no hazard line, no marks
    none = dataclasses.replace(scenario, parameters={k: v for k, v in scenario.parameters.items() if k != "hazard_deg"})
    assert "hazard" not in _summary(dataclasses.replace(rubble_plan, scenario=none), none, robot)
    titles = [
        ax.get_title() for ax in report_figure([dataclasses.replace(rubble_plan, scenario=none)], ["n"], robot).axes
    ]
    assert not any("hazard" in t for t in titles)
