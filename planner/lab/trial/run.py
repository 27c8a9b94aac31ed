"""Trials of a plan's states: every chosen state x error level x trial, and the survival.

``trial_plan`` builds the MuJoCo model once per plan, the controller's setpoint once per
state, and runs ``trials`` seeded trials per error level (the same unit draws at every
level). The result is a :class:`PlanTrials` value; :mod:`planner.lab.trial.results` writes
and reads it.
"""

from __future__ import annotations

import json
import logging
import math
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from ...errors import TrialError
from ...plan import Plan
from ...settings import scenario_e_max
from .options import LEVEL_FACTORS, TrialOptions
from .simulate import OUTCOMES, TrialOutcome, simulate, unit_draws

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class StateTrials:
    """The trials of one state.

    Attributes:
        index: state index in the plan. kind, moving, limbs: the state's kind, moving limb
            and contact limbs. robustness: the plan's robustness of the state, N.
        margin: robustness margin of the controller's planned forces, N.
        tracking: the controller's own force-tracking error before any injected error,
            N (the largest, over limbs, norm of simulated minus planned contact force when
            the errors start; :attr:`TrialOutcome.tracking`).
        levels: error levels, N. outcomes: per level, the trials' outcomes.
        seconds: wall time of this state's trials, s.
    """

    index: int
    kind: str
    moving: str | None
    limbs: tuple[str, ...]
    robustness: float
    margin: float
    tracking: float
    levels: tuple[float, ...]
    outcomes: tuple[tuple[TrialOutcome, ...], ...]
    seconds: float

    def survival(self) -> np.ndarray:
        """(levels,) share of trials held at each level."""
        return np.array([np.mean([o.held for o in row]) if row else math.nan for row in self.outcomes])

    def counts(self, level: int) -> dict[str, int]:
        return {name: sum(o.outcome == name for o in self.outcomes[level]) for name in OUTCOMES}


@dataclass(frozen=True)
class PlanTrials:
    """The trials of a plan: settings, and one :class:`StateTrials` per chosen state."""

    plan: str
    method: str
    e_max: float
    levels: tuple[float, ...]
    trials: int
    seed: int
    options: TrialOptions
    states: tuple[StateTrials, ...]

    def survival(self) -> np.ndarray:
        """(states, levels) share of trials held."""
        return np.array([s.survival() for s in self.states])

    def plan_survival(self) -> np.ndarray:
        """(levels,) the plan's survival: the minimum over its states."""
        return self.survival().min(axis=0) if self.states else np.full(len(self.levels), math.nan)

    def mean_survival(self) -> np.ndarray:
        """(levels,) the mean survival over states."""
        return self.survival().mean(axis=0) if self.states else np.full(len(self.levels), math.nan)

    def trial_seconds(self) -> float:
        """Mean wall time of one trial, s."""
        n = sum(len(row) for s in self.states for row in s.outcomes)
        return sum(s.seconds for s in self.states) / n if n else math.nan


def parse_states(text: str, n_states: int) -> tuple[int, ...]:
    """``all`` or comma-separated indices (negative from the end) -> sorted unique indices."""
    if not isinstance(text, str) or not text.strip():
        raise TrialError(f"states must be 'all' or comma-separated indices, got {text!r}")
    if text.strip() == "all":
        return tuple(range(n_states))
    out = set()
    for part in text.split(","):
        try:
            k = int(part)
        except ValueError:
            raise TrialError(f"states: {part!r} is not an integer (expected 'all' or indices like 0,3,-1)") from None
        if not -n_states <= k < n_states:
            raise TrialError(f"states: index {k} out of range for a plan of {n_states} states")
        out.add(k % n_states)
    return tuple(sorted(out))


def check_levels(levels: Sequence[float]) -> tuple[float, ...]:
    out = []
    for x in levels:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not (0 <= x < math.inf):
            raise TrialError(f"errors: each level must be a finite number of newtons >= 0, got {x!r}")
        out.append(float(x))
    if not out:
        raise TrialError("errors: at least one error level is needed")
    return tuple(out)


def default_levels(plan: Plan) -> tuple[float, ...]:
    """0, e/2, e, 1.5 e for the plan scenario's own e_max ``e`` (N): the same levels for a
    robust plan and for the non-robust plan of the same scenario."""
    e = scenario_e_max(plan.scenario)
    if e <= 0:  # a scenario without a bound: the plan's own
        e = float(plan.settings["e_max"])
    return tuple(f * e for f in LEVEL_FACTORS) if e > 0 else (0.0,)


_WORKER: dict = {}


def _state_trials(args) -> StateTrials:
    plan_doc, index, levels, trials, seed, options = args
    from robots import load_robot

    from ...plan import from_dict
    from .control import setpoint
    from .model import build_model

    plan = plan_doc if isinstance(plan_doc, Plan) else from_dict(plan_doc)
    robot = load_robot(plan.robot)
    cache_key = (json.dumps(plan.scenario.to_dict(), sort_keys=True), options)
    sim = _WORKER.get(cache_key)
    if sim is None:
        _WORKER.clear()
        sim = _WORKER[cache_key] = build_model(robot, plan.scenario, options)
    state = plan.states[index]
    t0 = time.perf_counter()
    generators = int(plan.settings["generators"])
    forces = None
    if options.torque_limits:  # motors with limits: forces they can give, where some exist
        from ...stability import limb_error_scale
        from ...torque_limits import stance_torques

        e = float(plan.settings["e_max"]) if state.robust else 0.0
        scale = limb_error_scale(robot, plan.settings.get("hand_error_factor", 1.0))
        forces = stance_torques(robot, state.q, state.contacts, e, generators, scale).forces
    sp = setpoint(robot, sim, state, generators, forces)
    rows = []
    draws = [unit_draws(seed, index, j, len(sp.points), options) for j in range(trials)]
    for level in levels:
        rows.append(tuple(simulate(sim, sp, level, d, options)[0] for d in draws))
    return StateTrials(
        index,
        state.kind,
        state.moving,
        tuple(sorted(state.contacts)),
        float(state.robustness),
        sp.margin,
        max(o.tracking for row in rows for o in row),
        tuple(levels),
        tuple(rows),
        time.perf_counter() - t0,
    )


def trial_plan(
    plan: Plan,
    name: str = "plan",
    states: Sequence[int] | None = None,
    levels: Sequence[float] | None = None,
    trials: int = 50,
    seed: int = 0,
    options: TrialOptions | None = None,
    jobs: int = 1,
) -> PlanTrials:
    """Simulate ``trials`` trials per error level (N) of each chosen state of ``plan``.

    ``states``: indices (default all); ``levels``: default :func:`default_levels`;
    ``options``: default :class:`TrialOptions`; ``jobs``: worker processes (states are
    independent; the result does not depend on it). Progress: a line every 5 s at INFO on
    the ``planner.lab.trial.run`` logger.
    """
    if not isinstance(plan, Plan):
        raise TypeError(f"plan must be a planner.Plan, got {type(plan).__name__}")
    if not plan.states:
        raise TrialError(f"{name}: the plan has no states to simulate")
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise TrialError(f"trials must be an integer >= 1, got {trials!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise TrialError(f"seed must be an integer >= 0, got {seed!r}")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise TrialError(f"jobs must be an integer >= 1, got {jobs!r}")
    options = TrialOptions() if options is None else options
    if not isinstance(options, TrialOptions):
        raise TypeError(f"options must be a TrialOptions, got {type(options).__name__}")
    chosen = tuple(range(len(plan.states))) if states is None else tuple(states)
    for k in chosen:
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(plan.states):
            raise TrialError(f"states: index {k!r} out of range for a plan of {len(plan.states)} states")
    chosen = tuple(k for k in chosen if plan.states[k].contacts)
    levels = default_levels(plan) if levels is None else check_levels(levels)
    tasks = [(plan if jobs == 1 else plan.to_dict(), k, levels, trials, seed, options) for k in chosen]
    results: list[StateTrials] = []
    t0, last = time.monotonic(), 0.0

    def report(st: StateTrials) -> None:
        nonlocal last
        results.append(st)
        now = time.monotonic()
        if now - last > 5 or len(results) == len(tasks):
            last = now
            surv = " ".join(f"{x:.2f}" for x in st.survival())
            log.info(
                "%s: %d/%d states (%.0f s); state %d (%s, robustness %.1f N) survival %s",
                *(name, len(results), len(tasks), now - t0, st.index, st.kind, st.robustness, surv),
            )

    if jobs == 1:
        for task in tasks:
            report(_state_trials(task))
    else:
        import multiprocessing as mp

        with ProcessPoolExecutor(jobs, mp_context=mp.get_context("spawn")) as pool:
            for st in pool.map(_state_trials, tasks):
                report(st)
    return PlanTrials(
        name,
        str(plan.settings["method"]),
        float(plan.settings["e_max"]),
        tuple(levels),
        trials,
        seed,
        options,
        tuple(sorted(results, key=lambda s: s.index)),
    )
