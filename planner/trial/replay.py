"""A simulated trial replayed in meshcat: the state's planned overlay and the robot's
simulated motion, as a self-contained HTML page (meshcat's static page with its
animation; open it in a browser, press play in the animation controls)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from scenarios.files import write_text_atomic

from ..plan import Plan
from .control import setpoint
from .model import build_model
from .options import TrialOptions
from .simulate import TrialOutcome, simulate, unit_draws

#: frames per second of simulated time in the replay
REPLAY_FPS = 50


def record_trial(
    plan: Plan, index: int, level: float, trial: int, seed: int, options: TrialOptions, robot
) -> tuple[TrialOutcome, np.ndarray]:
    """Rerun trial ``trial`` of state ``index`` at ``level`` (N), recording the pinocchio
    configurations at ``REPLAY_FPS``; the outcome equals the unrecorded run's."""
    sim = build_model(robot, plan.scenario, options)
    sp = setpoint(robot, sim, plan.states[index], int(plan.settings["generators"]))
    draws = unit_draws(seed, index, trial, len(sp.points), options)
    every = max(1, int(round(1.0 / (REPLAY_FPS * options.timestep))))
    outcome, qpos = simulate(sim, sp, level, draws, options, record=every)
    return outcome, np.array([sim.pinocchio_q(x) for x in qpos])


def write_replay(plan: Plan, index: int, trajectory: np.ndarray, robot, path: str | os.PathLike) -> Path:
    """Write the replay page of ``trajectory`` (configurations at ``REPLAY_FPS``) to ``path``."""
    from ..view import build_replay, drawn_page

    html = drawn_page(lambda vis: build_replay(vis, plan, index, trajectory, robot, REPLAY_FPS))
    return write_text_atomic(path, html)
