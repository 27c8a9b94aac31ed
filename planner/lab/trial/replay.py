"""A simulated trial recorded for its replay: the robot's simulated configurations at
``REPLAY_FPS`` (the page that shows them with the state's planned overlay is
:func:`planner.view.write_replay`)."""

from __future__ import annotations

import numpy as np

from ...plan import Plan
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
