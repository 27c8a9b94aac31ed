"""One cell of a sweep: plan it in a worker, and its row of the table.

:func:`run_cell` runs in the worker (a local process or a Dask worker). The robot is
the cell's (``Cell.robot``), loaded once per worker process (``robots.load_robot`` is
cached), the scenario once per cell. It returns a record: the row (settings, status, figures), the per-state values the
figures need, and the plan document, which the driver writes to disk.

Row columns (one row per plan; figures over the plan's states; NaN when it has none):

- settings: ``key, scenario, source, seed, e_max`` (N), ``mu`` (or "scenario"), ``method``,
  ``trials`` (simulated trials per state and level, 0: none), ``robot`` (its registered name);
- ``status`` (success, failure, crashed), ``reason``, ``checked`` (a success that
  :func:`planner.check.check_plan` re-validates), ``seconds`` (wall time of the plan);
- ``time_<stage>``: seconds per planner stage (``planner.timing``), ``key_poses``;
- ``states``, ``contact_changes``, ``foot_contacts``, ``red_foot_contacts`` (on the
  scenario's hazards, ``Scenario.hazards``: the rubble's red blocks), ``red_contact_rate``, ``uses_red``,
  ``hand_state_share`` (states with a hand contact / states),
  ``single_support_states``, ``single_support_hand_states``;
- ``robustness_min / _p10 / _median`` (N, the plan's ``robustness`` per state),
  ``border_min / _median`` (m, CoM distance to the support border), ``non_robust_states``
  (states below e_max), ``equilibrium_tests``;
- trials (:mod:`planner.lab.trial`, NaN when the cell has none): ``trial_e_ref`` (N, the
  scenario's own e_max: the levels are ``TRIAL_FACTORS`` times it, the same for the
  robust and the non-robust plans of a scenario), ``trial_plan_x<f>`` (the plan's survival
  at level ``f e_ref``: the minimum over its states of the share of trials held),
  ``trial_mean_x<f>`` (the mean over states), ``trial_seconds`` (wall time).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...settings import scenario_e_max
from ..stats import quantile
from ..trial.options import LEVEL_FACTORS
from .grid import Cell

#: Planner stages timed in every plan (``plan.stats["timers"]``), as ``time_<stage>`` columns.
STAGES = ("root_path", "database", "search", "candidates", "ik", "collision", "equilibrium", "measures")

#: Wall times of the planner's stages, as columns.
_STAGE_COLUMNS = ("seconds", *(f"time_{s}" for s in STAGES))

#: Error levels of a cell's trials, as multiples of the scenario's own e_max.
TRIAL_FACTORS = LEVEL_FACTORS

#: The trial columns (a row written before they existed reads back with them as NaN).
TRIAL_COLUMNS = (
    "trial_e_ref",
    *(f"trial_plan_x{f:g}" for f in TRIAL_FACTORS),
    *(f"trial_mean_x{f:g}" for f in TRIAL_FACTORS),
    "trial_seconds",
)

#: Columns that are measured times: they differ between runs of the same cell.
TIME_COLUMNS = (*_STAGE_COLUMNS, "trial_seconds")

COLUMNS = (
    "key",
    "scenario",
    "source",
    "seed",
    "e_max",
    "mu",
    "method",
    "trials",
    "robot",
    "status",
    "reason",
    "checked",
    *_STAGE_COLUMNS,
    "key_poses",
    "states",
    "contact_changes",
    "foot_contacts",
    "red_foot_contacts",
    "red_contact_rate",
    "uses_red",
    "hand_state_share",
    "single_support_states",
    "single_support_hand_states",
    "robustness_min",
    "robustness_p10",
    "robustness_median",
    "border_min",
    "border_median",
    "non_robust_states",
    "equilibrium_tests",
    *TRIAL_COLUMNS,
)


def plan_row(doc: dict, scenario, feet: set[str], hands: set[str]) -> tuple[dict, dict]:
    """(figures, per-state values) of a plan document (``Plan.to_dict``) on ``scenario``."""
    states = doc["states"]
    place = [s for s in states if s["kind"] == "place"]
    foot = [s["contacts"][s["moving"]]["surface"] for s in place if s["moving"] in feet]
    hazards = scenario.hazards  # a property that scans the surfaces: once
    red = [f for f in foot if f in hazards]
    with_hand = [any(k in hands for k in s["contacts"]) for s in states]
    single = [s for s in states if sum(k in feet for k in s["contacts"]) == 1]
    rob = [float(s["robustness"]) for s in states]
    border = [float(s["border_distance"]) for s in states]
    stats = doc.get("stats", {})
    timers = stats.get("timers", {})
    row = {
        "status": doc["status"],
        "reason": doc["reason"],
        **{f"time_{s}": float(timers.get(s, 0.0)) for s in STAGES},
        "key_poses": int(stats.get("counts", {}).get("key_poses", 0)),
        "states": len(states),
        "contact_changes": len(place),
        "foot_contacts": len(foot),
        "red_foot_contacts": len(red),
        "red_contact_rate": len(red) / len(foot) if foot else math.nan,
        "uses_red": bool(red),
        "hand_state_share": float(np.mean(with_hand)) if with_hand else math.nan,
        "single_support_states": len(single),
        "single_support_hand_states": int(sum(any(k in hands for k in s["contacts"]) for s in single)),
        "robustness_min": quantile(rob, 0),
        "robustness_p10": quantile(rob, 10),
        "robustness_median": quantile(rob, 50),
        "border_min": quantile(border, 0),
        "border_median": quantile(border, 50),
        "non_robust_states": sum(not s["robust"] for s in states),
        "equilibrium_tests": int(stats.get("equilibrium_tests", 0)),
    }
    per_state = {
        "robustness": rob,
        "border_distance": border,
        "key_pose_seconds": [float(x) for x in stats.get("key_pose_seconds", [])],
    }
    return row, per_state


def run_cell(cell: Cell) -> dict:
    """Plan ``cell`` with the scenario's suggested options and re-check a success.

    Returns ``{"row": ..., "per_state": ..., "plan": plan document}``; exceptions propagate
    (the driver turns them into a "crashed" row).
    """
    from robots import load_robot

    from ...check import check_plan
    from ...sequence import plan

    scenario = cell.load_scenario()
    robot = load_robot(cell.robot)  # cached: once per worker process
    t0 = time.perf_counter()
    p = plan(scenario, robot, method=cell.method, e_max=cell.e_max, seed=cell.seed)  # the scenario's suggestions
    seconds = time.perf_counter() - t0
    doc = p.to_dict()
    figures, per_state = plan_row(doc, scenario, set(robot.feet), set(robot.hands))
    checked = bool(check_plan(p, robot).ok) if p.success else False
    row = {
        **cell.settings(),
        **figures,
        "checked": checked,
        "seconds": seconds,
        **dict.fromkeys(TRIAL_COLUMNS, math.nan),
    }
    trials = None
    if cell.trials and any(s.contacts for s in p.states):
        trials = trial_columns(p, scenario, cell, row)
    return {"row": {c: row[c] for c in COLUMNS}, "per_state": per_state, "plan": doc, "trials": trials}


def trial_columns(plan, scenario, cell: Cell, row: dict) -> dict:
    """Simulate ``cell.trials`` trials per state and level of ``plan`` (seeded by the cell's
    seed), fill the row's trial columns, and return the results document."""
    from ..trial import results
    from ..trial.run import trial_plan

    e_ref = scenario_e_max(scenario)
    factors = TRIAL_FACTORS if e_ref > 0 else (0.0,)
    t0 = time.perf_counter()
    res = trial_plan(plan, cell.key, levels=[f * e_ref for f in factors], trials=cell.trials, seed=cell.seed)
    row["trial_seconds"] = time.perf_counter() - t0
    row["trial_e_ref"] = e_ref
    for f, low, mean in zip(factors, res.plan_survival(), res.mean_survival(), strict=True):
        row[f"trial_plan_x{f:g}"] = float(low)
        row[f"trial_mean_x{f:g}"] = float(mean)
    return results.to_dict([res])


def crashed_record(cell: Cell, exc: BaseException) -> dict:
    """The record of a cell whose worker raised: status "crashed", the exception as reason."""
    row = {c: math.nan for c in COLUMNS}
    row.update(cell.settings())
    message = " ".join(f"{type(exc).__name__}: {exc}".split())
    row.update(
        status="crashed",
        reason=message[:500],
        checked=False,
        uses_red=False,
        **dict.fromkeys(
            (
                "states",
                "contact_changes",
                "foot_contacts",
                "red_foot_contacts",
                "single_support_states",
                "single_support_hand_states",
                "non_robust_states",
                "equilibrium_tests",
                "key_poses",
            ),
            0,
        ),
    )
    per_state = {"robustness": [], "border_distance": [], "key_pose_seconds": []}
    return {"row": row, "per_state": per_state, "plan": None, "trials": None}
