"""``planner test3``: the paper's Test 3 over seeds, robust vs non-robust: a sweep preset.

Each scenario of :data:`TEST3_SCENARIOS` is planned at the given seeds, once at e_max = 0
(the non-robust planner) and once at the scenario's own e_max, with its own friction, by
:func:`planner.lab.sweep.run_sweep` (resumable, on local processes or Dask). The tables put the
two modes side by side, with 95 % intervals on the rates and the median plan time.
"""

from __future__ import annotations

import math
from pathlib import Path

from robots import DEFAULT_ROBOT

from ..sweep import OWN, group_label, make_grid, run_sweep
from ..sweep.cell import TRIAL_FACTORS

#: The scenarios of Test 3: the paper's two, and the one feet alone cannot cross.
TEST3_SCENARIOS = ("rubble", "stairs", "slope")

ROWS = [
    ("success rate", "success_rate", "{:.2f}"),
    ("  95 % interval (Wilson)", "success_rate_ci", "{:.2f}"),
    ("states (median)", "states_median", "{:.0f}"),
    ("contact changes (median)", "contact_changes_median", "{:.0f}"),
    ("foot contacts on red blocks", "red_foot_contact_fraction", "{:.3f}"),
    ("  95 % interval (bootstrap)", "red_foot_contact_fraction_ci", "{:.3f}"),
    ("plans using a red block", "plans_using_red", "{:.2f}"),
    ("  95 % interval (Wilson)", "plans_using_red_ci", "{:.2f}"),
    ("states with a hand contact", "hand_state_fraction", "{:.3f}"),
    ("single supports with a hand", "single_support_hand_fraction", "{:.3f}"),
    ("states below e_max (successes)", "non_robust_states", "{:.0f}"),
    ("robustness min [N]", "robustness_min", "{:.2f}"),
    ("robustness p10 [N]", "robustness_p10", "{:.2f}"),
    ("robustness median [N]", "robustness_median", "{:.2f}"),
    ("CoM-border distance min [m]", "border_min", "{:.4f}"),
    ("CoM-border distance median [m]", "border_median", "{:.4f}"),
    ("time per key pose median [s]", "key_pose_seconds_median", "{:.3f}"),
    ("time per key pose p95 [s]", "key_pose_seconds_p95", "{:.3f}"),
    ("plan time median [s]", "plan_seconds_median", "{:.1f}"),
    ("  95 % interval (bootstrap)", "plan_seconds_median_ci", "{:.1f}"),
    ("equilibrium tests per key pose", "equilibrium_tests_per_key_pose", "{:.1f}"),
]

#: Rows of the simulated trials (``--trials``), per error factor of the scenario's e_max.
TRIAL_ROWS = [
    row
    for f in TRIAL_FACTORS
    for row in (
        (f"trials at {f:g} e_max: plan survival", f"trial_plan_survival_x{f:g}", "{:.2f}"),
        ("  plans that held every trial", f"trial_all_held_x{f:g}", "{:.2f}"),
        ("  95 % interval (Wilson)", f"trial_all_held_x{f:g}_ci", "{:.2f}"),
    )
]


def table(name: str, summary: dict, e_max: float) -> str:
    lines = [
        f"== {name}: non-robust (e_max = 0) vs robust (e_max = {e_max:g} N) ==",
        f"{'':34s} {'non-robust':>12s} {'robust':>12s}",
    ]
    with_trials = summary["nominal"].get("trial_plans_x0", 0) or summary["robust"].get("trial_plans_x0", 0)
    for label, key, fmt in ROWS + (TRIAL_ROWS if with_trials else []):
        lines.append(
            f"{label:34s} {_cell(summary['nominal'][key], fmt):>12s} {_cell(summary['robust'][key], fmt):>12s}"
        )
    stages = sorted(
        set(summary["nominal"]["stage_seconds_per_key_pose"]) | set(summary["robust"]["stage_seconds_per_key_pose"])
    )
    for st in stages:
        a = summary["nominal"]["stage_seconds_per_key_pose"].get(st, 0.0)
        b = summary["robust"]["stage_seconds_per_key_pose"].get(st, 0.0)
        lines.append(f"{'  time per key pose: ' + st + ' [s]':34s} {a:12.4f} {b:12.4f}")
    return "\n".join(lines)


def _cell(value, fmt: str) -> str:
    if isinstance(value, (tuple, list)):
        return "-" if not all(math.isfinite(v) for v in value) else "-".join(fmt.format(v) for v in value)
    return fmt.format(value)


def run_test3(
    seeds: tuple[int, ...],
    method: str,
    out: Path,
    executor,
    scenario_names=TEST3_SCENARIOS,
    trials: int = 0,
    robot: str = DEFAULT_ROBOT,
) -> dict:
    """Plan every scenario over ``seeds``, robust and not, on ``executor``, for ``robot`` (a
    registered name); print the tables (one per scenario) and the run's throughput; the
    sweep files go to ``out``. With ``trials`` > 0 every plan is also simulated
    (:mod:`planner.lab.trial`)."""
    cells = make_grid(scenario_names, tuple(seeds), e_max=(0.0, OWN), methods=(method,), trials=trials, robots=(robot,))
    records, summaries, stats, written = run_sweep(cells, out, executor)
    report = {}
    labels = {c.source: c.scenario for c in cells}  # (a file's group is its scenario's label)
    for scenario in scenario_names:
        name = group_label(labels[scenario], robot)
        (nominal,) = [s for k, s in summaries.items() if k[0] == name and k[3] == 0]
        robust = [(k[3], s) for k, s in summaries.items() if k[0] == name and k[3] > 0]
        if not robust:  # a scenario whose own e_max is 0 has one mode only
            continue
        e_max, robust = robust[0]
        report[scenario] = {"e_max": e_max, "nominal": nominal, "robust": robust}
        print(table(name, report[scenario], e_max))
    print(stats.line())
    for path in written:
        print(f"wrote {path}")
    return report
