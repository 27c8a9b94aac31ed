"""Simulated trials (MuJoCo): the model against pinocchio, the controller's forces against
the equations of statics, outcomes on states built by construction, determinism, files
and the command line."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

import equilibrium as eq
import scenarios
from planner.__main__ import main
from planner.errors import TrialError
from planner.lab.trial import results as results_file
from planner.lab.trial.control import setpoint
from planner.lab.trial.model import build_model
from planner.lab.trial.options import TrialOptions
from planner.lab.trial.run import parse_states, trial_plan
from planner.lab.trial.simulate import simulate, unit_draws
from planner.plan import Contact, Plan, State
from planner.stance import contact_set
from robots import load_humanoid
from robots.ik import Target, solve_ik

MU = 0.5
GENERATORS = 8


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


def _scenario(boxes: list[tuple[str, tuple, tuple]]) -> scenarios.Scenario:
    """A scenario of flat boxes (label, centre, size), top faces at z = 0."""
    doc = scenarios.load("rubble", seed=0).to_dict()
    doc["surfaces"] = [
        {
            "label": label,
            "kind": "ground",
            "center": [c[0], c[1], -size[2] / 2],
            "size": list(size),
            "rpy_deg": [0.0, 0.0, 0.0],
            "mu": MU,
            "color": [0.6, 0.6, 0.6],
        }
        for label, c, size in boxes
    ]
    return scenarios.from_dict(doc)


def _on_ground(robot, q: np.ndarray) -> np.ndarray:
    """``q`` lowered so that the lowest sole point is at z = 0."""
    q = q.copy()
    q[2] -= min(robot.contact_points_world(limb, q)[:, 2].min() for limb in ("left_leg", "right_leg"))
    return q


def _state(robot, q: np.ndarray, limbs: tuple[str, ...], surface: str) -> State:
    contacts = {}
    for limb in limbs:
        pts = robot.contact_points_world(limb, q)
        contacts[limb] = Contact(surface, pts.mean(axis=0), np.eye(3), MU, pts)
    com = robot.com(q)
    cs = contact_set(contacts)
    rob = eq.make_test("lp", cs, mass=robot.mass, generators=GENERATORS).robustness(com)
    return State("start", None, q, com, contacts, rob, 0.0, rob >= 0)


def _plan(scenario, states, robot) -> Plan:
    settings = {"method": "sv", "e_max": 0.0, "generators": GENERATORS, "seed": 0}
    return Plan("success", "constructed", tuple(states), scenario, settings, {}, robot=robot.name)


@pytest.fixture(scope="module")
def standing(robot):
    """Both soles flat on one ground box at the reference posture."""
    scenario = _scenario([("ground", (0.0, 0.0), (2.0, 2.0, 0.1))])
    q = _on_ground(robot, robot.q_ref)
    return scenario, _state(robot, q, ("left_leg", "right_leg"), "ground")


@pytest.fixture(scope="module")
def outside(robot):
    """The left sole alone on a small box, the root shifted to the right so that the CoM is
    at least 10 cm outside the sole (the right foot hangs over nothing)."""
    q0 = _on_ground(robot, robot.q_ref)
    foot = robot.frame_placement("left_leg", q0)
    q = q0.copy()
    q[1] -= 0.115
    ik = solve_ik(robot, q, {"left_leg": Target.from_placement(foot)})
    assert ik.success, ik.reason
    centre = foot.translation
    scenario = _scenario([("block", (centre[0], centre[1]), (0.4, 0.3, 0.1))])
    return scenario, _state(robot, ik.q, ("left_leg",), "block")


def test_model_mass_and_com_equal_pinocchio(robot, standing, outside):
    mujoco = pytest.importorskip("mujoco")
    for scenario, state in (standing, outside):
        sim = build_model(robot, scenario, TrialOptions())
        data = mujoco.MjData(sim.model)
        rng = np.random.default_rng(0)
        qs = [state.q, pin.randomConfiguration(robot.model)]
        qs[1][:7] = state.q[:7]
        for q in qs + [np.concatenate([state.q[:7], rng.uniform(-0.3, 0.3, robot.model.nq - 7)])]:
            data.qpos[:] = sim.qpos(q)
            mujoco.mj_forward(sim.model, data)
            assert abs(float(sim.model.body_mass.sum()) - robot.mass) < 1e-3  # 1 g
            assert np.linalg.norm(data.subtree_com[1] - robot.com(q)) < 1e-3  # 1 mm
            np.testing.assert_allclose(sim.pinocchio_q(data.qpos), q, atol=1e-12)
        # the contact boxes sit on the planned contact points
        for limb, contact in state.contacts.items():
            g = sim.contact_geoms[limb]
            data.qpos[:] = sim.qpos(state.q)
            mujoco.mj_forward(sim.model, data)
            half = sim.model.geom_size[g]
            R, c = data.geom_xmat[g].reshape(3, 3), data.geom_xpos[g]
            corners = np.array(
                [c + R @ [sx * half[0], sy * half[1], -half[2]] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
            )
            np.testing.assert_allclose(corners, contact.points, atol=1e-9)


def test_planned_forces_balance_gravity_within_their_margin(robot, standing):
    scenario, state = standing
    sim = build_model(robot, scenario, TrialOptions())
    sp = setpoint(robot, sim, state, GENERATORS)
    weight = robot.mass * 9.81
    np.testing.assert_allclose(sp.forces.sum(axis=0), [0, 0, weight], atol=1e-6 * weight)
    moment = np.cross(sp.points, sp.forces).sum(axis=0)
    np.testing.assert_allclose(moment, np.cross(sp.com, [0, 0, weight]), atol=1e-6 * weight)
    assert sp.base_residual < 1e-6 * weight
    # the margin is the state's lp robustness (the independent LP of the equilibrium package)
    assert sp.margin == pytest.approx(state.robustness, rel=1e-6)
    # every corner of the error box keeps every force inside the true (circular) cone
    for f in sp.forces:
        for signs in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
            g = f + 0.999 * sp.margin * signs
            assert np.hypot(g[0], g[1]) <= MU * g[2] + 1e-9


def test_zero_error_holds_and_com_outside_falls(robot, standing, outside):
    opts = TrialOptions()
    scenario, state = standing
    sim = build_model(robot, scenario, opts)
    sp = setpoint(robot, sim, state, GENERATORS)
    out, _ = simulate(sim, sp, 0.0, unit_draws(0, 0, 0, len(sp.points), opts), opts)
    assert out.outcome == "held" and out.slip < 1e-3 and out.drop < 5e-3, out
    scenario, state = outside
    section = eq.make_test("sv", contact_set(state.contacts), mass=robot.mass, generators=GENERATORS).support_polygon()
    xy = state.com[:2]
    edges = zip(section, np.roll(section, -1, axis=0), strict=True)
    inside = all((b - a)[0] * (xy - a)[1] - (b - a)[1] * (xy - a)[0] >= 0 for a, b in edges)
    distance = min(
        np.linalg.norm(xy - (a + np.clip(np.dot(xy - a, b - a) / np.dot(b - a, b - a), 0, 1) * (b - a)))
        for a, b in zip(section, np.roll(section, -1, axis=0), strict=True)
    )
    assert not inside and distance >= 0.10, distance
    sim = build_model(robot, scenario, opts)
    sp = setpoint(robot, sim, state, GENERATORS)
    assert sp.margin < 0
    out, _ = simulate(sim, sp, 0.0, unit_draws(0, 0, 0, len(sp.points), opts), opts)
    assert out.outcome == "fell" and out.time < 1.0, out


def test_survival_falls_with_the_error_level_and_holds_within_the_margin(robot, standing):
    scenario, state = standing
    margin = state.robustness
    assert 10 < margin < 100
    levels = (0.0, 0.9 * margin, 2 * margin, 4 * margin)
    plan = _plan(scenario, [state], robot)
    res = trial_plan(plan, "standing", levels=levels, trials=6, seed=3)
    surv = res.survival()[0]
    assert surv[0] == 1.0 and surv[1] == 1.0  # the paper's claim, on a state built by construction
    assert all(a >= b for a, b in zip(surv, surv[1:], strict=False)), surv
    assert surv[-1] < 1.0, surv  # the test can fail: far beyond the margin the feet move
    # same seed, same outcomes; the draws depend on the seed
    again = trial_plan(plan, "standing", levels=levels, trials=6, seed=3)
    assert again.states[0].outcomes == res.states[0].outcomes
    assert not np.array_equal(unit_draws(3, 0, 0, 8, TrialOptions()), unit_draws(4, 0, 0, 8, TrialOptions()))


def test_worker_processes_give_the_same_outcomes(robot, standing):
    scenario, state = standing
    plan = _plan(scenario, [state, state], robot)
    levels = (0.0, 3 * state.robustness)
    one = trial_plan(plan, "p", levels=levels, trials=2, seed=1)
    two = trial_plan(plan, "p", levels=levels, trials=2, seed=1, jobs=2)  # fresh (spawned) processes
    assert [s.outcomes for s in one.states] == [s.outcomes for s in two.states]


def test_bad_input_is_refused(robot, standing):
    scenario, state = standing
    plan = _plan(scenario, [state], robot)
    with pytest.raises(TrialError, match="states"):
        parse_states("0,7", 3)
    with pytest.raises(TrialError, match="not an integer"):
        parse_states("a", 3)
    assert parse_states("all", 3) == (0, 1, 2) and parse_states("-1,0", 3) == (0, 2)
    with pytest.raises(TrialError, match="level"):
        trial_plan(plan, levels=(-1.0,))
    with pytest.raises(TrialError, match="trials"):
        trial_plan(plan, trials=0)
    with pytest.raises(TrialError, match="out of range"):
        trial_plan(plan, states=(4,))
    with pytest.raises(TrialError, match="timestep"):
        TrialOptions(timestep=0.0)
    with pytest.raises(TrialError, match="error_draw"):
        TrialOptions(error_draw="gauss")


def test_results_file_round_trip_and_validation(tmp_path, robot, standing):
    scenario, state = standing
    res = trial_plan(_plan(scenario, [state], robot), "standing", levels=(0.0, 200.0), trials=2, seed=0)
    path = results_file.save([res], tmp_path / "trials.json")
    back = results_file.load(path)
    assert back[0].states[0].outcomes == res.states[0].outcomes and back[0].options == res.options
    doc = json.loads(path.read_text())
    doc["plans"][0]["states"][0]["outcomes"][1][0]["outcome"] = "wobbled"
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(TrialError, match=r"outcomes\[1\]\[0\].outcome"):
        results_file.load(tmp_path / "bad.json")
    doc = json.loads(path.read_text())
    doc["plans"][0]["states"][0]["outcomes"][0].pop()
    (tmp_path / "short.json").write_text(json.dumps(doc))
    with pytest.raises(TrialError, match="expected a list of 2 items"):
        results_file.load(tmp_path / "short.json")


def test_trial_command_writes_results_figure_and_replay(tmp_path, robot, standing, capsys):
    scenario, state = standing
    plan_file = _plan(scenario, [state], robot).save(tmp_path / "standing.json")
    out = tmp_path / "out"
    code = main(["trial", str(plan_file), "--errors", "0,250", "--trials", "2", "--seconds", "1", "--out", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    assert "plan survival" in text and "replay.html" in text
    back = results_file.load(out / "trials.json")
    assert back[0].levels == (0.0, 250.0) and back[0].survival()[0, 0] == 1.0 and back[0].survival()[0, 1] < 1.0
    assert (out / "survival.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    page = (out / "replay.html").read_text()
    assert "animation" in page.lower() and len(page) > 10_000
    from planner.__main__ import run

    assert run(main, ["trial", str(plan_file), "--states", "3"], "planner") == 2
    assert "out of range" in capsys.readouterr().err
    assert run(main, ["trial", str(plan_file), "--errors", "0,x"], "planner") == 2
    assert "--errors" in capsys.readouterr().err


def test_a_recorded_trial_has_the_unrecorded_outcome(robot, standing):
    from planner.lab.trial.replay import REPLAY_FPS, record_trial

    scenario, state = standing
    plan = _plan(scenario, [state], robot)
    opts = TrialOptions(seconds=1.0)
    res = trial_plan(plan, "standing", levels=(250.0,), trials=2, seed=5, options=opts)
    outcome, traj = record_trial(plan, 0, 250.0, 1, 5, opts, robot)
    assert outcome == res.states[0].outcomes[0][1] and not outcome.held
    assert traj.shape == (int(opts.seconds * REPLAY_FPS) + 1, robot.model.nq)
    np.testing.assert_allclose(traj[0], state.q, atol=1e-12)
    assert np.linalg.norm(traj[-1][:3] - state.q[:3]) > 1e-3  # it moved: something to see


def test_the_wrench_loop_realises_the_planned_distribution(robot, standing):
    """Two soles: statics leave the distribution free; the loop brings each sole's force to
    the planned one (the measure is taken before any error acts, so it does not depend on
    the error level)."""
    scenario, state = standing
    weight = robot.mass * 9.81
    errors = {}
    for gain in (0.0, 20.0):
        opts = TrialOptions(force_gain=gain)
        sim = build_model(robot, scenario, opts)
        sp = setpoint(robot, sim, state, GENERATORS)
        outs = [simulate(sim, sp, level, unit_draws(0, 0, 0, 8, opts), opts)[0] for level in (0.0, 10.0)]
        assert outs[0].tracking == outs[1].tracking
        errors[gain] = outs[0].tracking
    assert errors[20.0] < 0.02 * weight and errors[20.0] < 0.5 * errors[0.0], errors


@pytest.mark.slow
def test_clamped_motors_hold_within_their_limits_and_fail_beyond(robot, standing):
    """``torque_limits``: the PD and the torques in actuators clamped to the URDF's limits.
    Standing (far inside every limit) holds as with unlimited motors; with every limit cut
    to 5 % the knees cannot hold the posture and the robot falls."""
    scenario, state = standing
    clamped = TrialOptions(torque_limits=True)
    sim = build_model(robot, scenario, clamped)
    limits = robot.effort_limits
    assert sim.model.nu == len(limits)
    np.testing.assert_allclose(sim.model.actuator_forcerange[:, 1], limits)
    sp = setpoint(robot, sim, state, GENERATORS)
    out, _ = simulate(sim, sp, 0.0, unit_draws(0, 0, 0, len(sp.points), clamped), clamped)
    assert out.outcome == "held" and out.drop < 5e-3, out
    assert build_model(robot, scenario, TrialOptions()).model.nu == 0  # the default: joint springs

    weak = sim.model
    weak.actuator_forcerange[:] *= 0.05
    out, _ = simulate(sim, sp, 0.0, unit_draws(0, 0, 0, len(sp.points), clamped), clamped)
    assert out.outcome != "held", out
