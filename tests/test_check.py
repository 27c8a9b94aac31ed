"""``planner check`` catches what a reviewer would: each tampering below is reported."""

import copy
import json
import subprocess
import sys

import numpy as np
import pytest
from test_planner import SMALL, flat_walk

import planner
from planner.check import check_plan
from planner.errors import PlanFileError
from planner.plan import from_dict
from robots import load_humanoid


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


@pytest.fixture(scope="module")
def valid(robot):
    plan = planner.plan(flat_walk(), robot, method="lp", e_max=5.0, seed=3, options=SMALL)
    assert plan.success, plan.reason
    return plan


def tampered(plan, change) -> planner.Plan:
    doc = copy.deepcopy(plan.to_dict())
    change(doc)
    return from_dict(json.loads(json.dumps(doc)))


def problems(plan, robot) -> str:
    report = check_plan(plan, robot)
    assert not report.ok
    return "\n".join(report.problems)


def test_the_valid_plan_passes(valid, robot):
    report = check_plan(valid, robot)
    assert report.ok, report.problems


def test_stored_contact_points_off_forward_kinematics(valid, robot):
    def shift(doc):
        state = next(s for s in doc["states"][3:] if "left_leg" in s["contacts"])
        c = state["contacts"]["left_leg"]
        c["points"] = (np.array(c["points"]) + [0.05, 0.0, 0.0]).tolist()

    assert "stored contact points are 5.00e-02 m from forward kinematics" in problems(tampered(valid, shift), robot)


def test_raised_friction_is_not_trusted(valid, robot):
    def raise_mu(doc):
        for s in doc["states"]:
            for c in s["contacts"].values():
                c["mu"] = 5.0

    assert "stored mu 5 is not" in problems(tampered(valid, raise_mu), robot)


def test_success_cut_in_half(valid, robot):
    def cut(doc):
        doc["states"] = doc["states"][: len(doc["states"]) // 2]

    assert "not at the goal" in problems(tampered(valid, cut), robot)


def test_goal_floating_above_the_floor(valid, robot):
    def lift_goal(doc):
        doc["scenario"]["goal"]["position"][2] += 10.0

    assert "the goal implies" in problems(tampered(valid, lift_goal), robot)


def test_the_planner_refuses_a_floating_goal(robot):
    s = flat_walk()
    floating = type(s)(s.name, s.surfaces, s.start, type(s.goal)((0.6, 0.0, 10.9)), s.parameters, s.description)
    plan = planner.plan(floating, robot, method="lp", e_max=5.0, seed=3, options=SMALL)
    assert not plan.success and "floats 9.97 m above its root height over the surface under it" in plan.reason
    assert "root_height parameter, 0.9265 m" in plan.reason and "set root_height to 10.9 m" in plan.reason
    assert "move the goal by -9.97 m in z" in plan.reason


def test_a_removed_lift_state(valid, robot):
    def drop_lift(doc):
        i = next(i for i, s in enumerate(doc["states"]) if s["kind"] == "lift")
        del doc["states"][i]

    assert "was in contact in the previous state (not lifted)" in problems(tampered(valid, drop_lift), robot)


def test_a_failed_plan_is_reported_and_exits_non_zero(valid, robot, tmp_path):
    def fail(doc):
        doc["status"], doc["reason"] = "failure", "goal not reached: search budget exhausted"

    plan = tampered(valid, fail)
    assert "plan status is 'failure'" in problems(plan, robot)
    path = plan.save(tmp_path / "failed.json")
    out = subprocess.run([sys.executable, "-m", "planner", "check", str(path)], capture_output=True, text=True)
    assert out.returncode == 1 and "failure" in out.stdout


@pytest.mark.parametrize(
    "change, message",
    [
        (
            lambda d: d["states"][0]["contacts"].update(tail=d["states"][0]["contacts"]["left_leg"]),
            "unknown limb 'tail'",
        ),
        (lambda d: d["states"][0]["contacts"]["left_leg"].update(mu=-0.5), "friction coefficient > 0"),
    ],
    ids=["unknown-limb", "negative-friction"],
)
def test_plan_load_refuses(valid, robot, tmp_path, change, message):
    doc = copy.deepcopy(valid.to_dict())
    change(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(PlanFileError, match=message):
        planner.Plan.load(path, nq=robot.model.nq, limbs=tuple(robot.limbs))


def test_a_contact_patch_inside_another_block_is_reported(robot):
    """The regression case found by the MuJoCo trials (tests/data/patch_overlap.json): a sole
    rectangle on the ground overlapping a tilted neighbouring block."""
    from pathlib import Path

    import scenarios
    from planner.contacts import patch_obstructions
    from planner.plan import Plan

    case = json.loads((Path(__file__).parent / "data" / "patch_overlap.json").read_text())
    scenario = scenarios.load(case["scenario"], seed=case["seed"])
    doc = {
        "format": "robust-equilibrium-plan",
        "version": 1,
        "status": "success",
        "reason": "regression case",
        "robot": {"name": "hrp2-like-talos", "nq": robot.model.nq},
        "scenario": scenario.to_dict(),
        "settings": case["settings"],
        "states": [{**case["state"], "kind": "start", "moving": None}],
        "stats": {},
    }
    plan = from_dict(doc)
    assert patch_obstructions(scenario, plan.states[0].contacts["right_leg"]) == ["block_0_0"]
    assert patch_obstructions(scenario, plan.states[0].contacts["left_leg"]) == []
    assert "right_leg contact patch on ground_start intersects block_0_0" in problems(plan, robot)
    # the planner now avoids it: the same scenario and seed give a plan whose patches are clear
    fresh = planner.plan(scenario, robot, method="sv", e_max=12.0, seed=0)
    assert fresh.success, fresh.reason
    assert not [p for p in check_plan(fresh, robot).problems if "patch" in p]
    assert all(not patch_obstructions(scenario, c) for s in fresh.states for c in s.contacts.values())
    assert isinstance(fresh, Plan)


@pytest.mark.parametrize(
    "field, value, words",
    [
        ("robustness", 50.0, "stored robustness 50 N, recomputed"),
        ("border_distance", 0.5, "stored CoM-border distance 0.5 m, recomputed"),
        ("com", [0.3, 0.0, 0.8], "stored CoM [0.3, 0.0, 0.8] m, recomputed"),
    ],
)
def test_every_stored_number_is_recomputed_and_a_tampered_one_is_reported(valid, robot, field, value, words):
    """Each number a state stores, set to a lie in every state: check names it, exit 1."""

    def lie(doc):
        for s in doc["states"]:
            s[field] = value

    text = problems(tampered(valid, lie), robot)
    assert text.count(words) == len(valid.states), text


def test_report_and_caption_show_the_recomputed_numbers_not_the_stored_ones(valid, robot, tmp_path):
    from planner.measures import recompute
    from planner.view.overlay import state_overlay
    from planner.view.report import report_figure, write_report

    def lie(doc):
        for s in doc["states"]:
            s["robustness"], s["border_distance"] = 50.0, 0.5

    liar = tampered(valid, lie)
    truth = min(m.robustness for m in recompute(valid, robot))
    assert truth < 49.0
    titles = [ax.get_title() for ax in report_figure([liar], ["liar"], robot).axes]
    assert any(f"lp robustness: min {truth:.2f} N" in t for t in titles), titles
    _, page = write_report([liar], ["liar"], tmp_path / "r.html", robot)
    assert f"<td>{truth:.2f}</td>" in page.read_text() and "50.00" not in page.read_text()
    # the review draws recomputed plans (planner.view.build does this for every plan it gets)
    from planner.measures import recomputed

    caption = "\n".join(state_overlay(recomputed(liar, robot), 2, robot.mass).caption())
    assert "robustness 50.00" not in caption and f"robustness {recompute(valid, robot)[2].robustness:.2f} N" in caption


def _offsets(text: str, label: str) -> list[tuple[float, float]]:
    """(along the normal, beyond the edges) of each "contact points off" problem, m."""
    out = []
    for line in text.splitlines():
        if f"contact points off {label}:" in line:
            words = line.split(f"contact points off {label}:")[1].split()
            out.append((float(words[0]), float(words[5])))
    return out


def test_contact_points_off_their_surface_are_reported(valid, robot):
    """The ground under the plan moved: sunk by 2 cm (every contact floats 2 cm above it),
    or its back edge cut 1 m forward (the start's feet overhang it). The check measures how
    far each patch is from the face, along its normal and beyond its edges (the largest
    over the patch's points; the plan's own feet sit within 1 mm)."""

    def sink(doc):
        doc["scenario"]["surfaces"][0]["center"][2] -= 0.02

    def cut(doc):
        ground = doc["scenario"]["surfaces"][0]
        ground["center"][0] += 0.5
        ground["size"][0] -= 1.0

    sunk = _offsets(problems(tampered(valid, sink), robot), "ground")
    assert len(sunk) == sum(len(s.contacts) for s in valid.states)  # every contact of every state
    assert all(abs(normal - 0.02) < 1e-3 and beyond == 0.0 for normal, beyond in sunk), sunk
    start = valid.states[0].contacts
    back = min(p[0] for c in start.values() for p in c.points)  # the start's rearmost contact point
    edge = valid.scenario.surfaces[0].center[0] - valid.scenario.surfaces[0].size[0] / 2 + 1.0
    overhang = _offsets(problems(tampered(valid, cut), robot), "ground")
    assert overhang and all(normal < 1e-3 for normal, _ in overhang), overhang
    assert max(beyond for _, beyond in overhang) == pytest.approx(edge - back, rel=5e-3)  # 3 digits written
