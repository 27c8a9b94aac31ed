"""The summary of a group of a sweep's plans (one scenario, mu, method and e_max), with
95 % intervals (:mod:`planner.lab.stats`).

- Rates (success, plans using a red block): Wilson score interval of ``k`` successes in
  ``n`` independent plans (one per seed).
- Medians (plan time): percentile bootstrap over the plans, seeded (same data, same
  interval).
- The red-contact rate (red foot contacts / foot contacts) pools contacts of several
  plans, which are not independent: its interval is a bootstrap over plans (each
  resample draws whole plans), not a binomial interval over contacts.

Figures of a group are over its **successful** plans (the plans a user would run), except
the success rate, the crash count and the plan time, which are over all its plans.
"""

from __future__ import annotations

import math

from ..stats import bootstrap_median, bootstrap_ratio, mean, quantile, wilson
from .cell import TRIAL_FACTORS


def summarise(records: list[dict]) -> dict:
    """The figures of a group of plans (records of one scenario, mu, method and e_max)."""
    rows = [r["row"] for r in records]
    ok = [r for r in records if r["row"]["status"] == "success"]
    ok_rows = [r["row"] for r in ok]
    rob = [v for r in ok for v in r["per_state"]["robustness"]]
    border = [v for r in ok for v in r["per_state"]["border_distance"]]
    kps = [v for r in records for v in r["per_state"]["key_pose_seconds"]]
    stages = sorted({k for row in rows for k in row if k.startswith("time_")})
    n_kp = max(sum(row["key_poses"] for row in rows), 1)
    success = wilson(len(ok), len(rows))
    uses_red = wilson(sum(bool(row["uses_red"]) for row in ok_rows), len(ok_rows))
    red = bootstrap_ratio([row["red_foot_contacts"] for row in ok_rows], [row["foot_contacts"] for row in ok_rows])
    seconds = bootstrap_median([row["seconds"] for row in rows if row["status"] != "crashed"])
    return {
        "plans": len(rows),
        "successes": len(ok),
        "checked": sum(bool(row["checked"]) for row in rows),
        "crashed": sum(row["status"] == "crashed" for row in rows),
        "success_rate": success[0],
        "success_rate_ci": success[1:],
        "states_median": quantile([row["states"] for row in ok_rows], 50),
        "contact_changes_median": quantile([row["contact_changes"] for row in ok_rows], 50),
        "red_foot_contact_fraction": red[0],
        "red_foot_contact_fraction_ci": red[1:],
        "plans_using_red": uses_red[0],
        "plans_using_red_ci": uses_red[1:],
        "hand_state_fraction": mean([row["hand_state_share"] for row in ok_rows]),
        "single_support_hand_fraction": sum(row["single_support_hand_states"] for row in ok_rows)
        / max(sum(row["single_support_states"] for row in ok_rows), 1),
        "non_robust_states": sum(row["non_robust_states"] for row in ok_rows),
        "robustness_min": quantile(rob, 0),
        "robustness_p10": quantile(rob, 10),
        "robustness_median": quantile(rob, 50),
        "border_min": quantile(border, 0),
        "border_median": quantile(border, 50),
        "key_pose_seconds_median": quantile(kps, 50),
        "key_pose_seconds_p95": quantile(kps, 95),
        "plan_seconds_median": seconds[0],
        "plan_seconds_median_ci": seconds[1:],
        "plan_seconds_p95": quantile([row["seconds"] for row in rows if row["status"] != "crashed"], 95),
        "stage_seconds_per_key_pose": {
            s[5:]: sum(row[s] for row in rows if row["status"] != "crashed") / n_kp for s in stages
        },
        "equilibrium_tests_per_key_pose": sum(row["equilibrium_tests"] for row in rows) / n_kp,
        **_trial_figures(ok_rows),
    }


def _trial_figures(rows: list[dict]) -> dict:
    """Per error factor f (level = f x the scenario's e_max), over the plans with trials:
    the mean plan survival (min over states) and the share of plans that held every trial
    of every state, with its Wilson interval."""
    out = {}
    for f in TRIAL_FACTORS:
        values = [row.get(f"trial_plan_x{f:g}", math.nan) for row in rows]
        values = [v for v in values if isinstance(v, float) and math.isfinite(v)]
        held = wilson(sum(v == 1.0 for v in values), len(values))
        out[f"trial_plans_x{f:g}"] = len(values)
        out[f"trial_plan_survival_x{f:g}"] = mean(values)
        out[f"trial_all_held_x{f:g}"] = held[0]
        out[f"trial_all_held_x{f:g}_ci"] = held[1:]
    return out
