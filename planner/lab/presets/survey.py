"""``planner survey``: every built-in kind of scenario over seeds, robust and not, in one table.

Each cell plans one scenario (its layout and the planner drawn from the seed) with the
scenario's suggested options, once at e_max = 0 and once at the scenario's e_max, and
re-validates every success with :func:`planner.check.check_plan` (a sweep:
:func:`planner.lab.sweep.run_sweep`, resumable, local or on Dask). The table gives per
scenario and mode the successes, the plans that check, plan times (median, 95th
percentile, the slowest failure), the mean share of states with a hand contact in the
successful plans, and the smallest robustness over all their states.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from scenarios.files import write_text_atomic

from ..sweep import OWN, group_records, make_grid, run_sweep

#: The kinds the planner is judged on (built-in names).
KINDS = ("rubble", "stairs", "stairs_left", "stairs_down", "slope", "ramp", "stones", "turn", "landing_turn")


def survey_row(records: list[dict]) -> dict:
    """The survey's figures of the records of one scenario and mode."""
    rows = [r["row"] for r in records]
    ok = [row for row in rows if row["status"] == "success"]
    secs = [row["seconds"] for row in rows if row["status"] != "crashed"]
    failed = [row["seconds"] for row in rows if row["status"] == "failure"]
    rob = [v for r in records if r["row"]["status"] == "success" for v in r["per_state"]["robustness"]]
    hand = [row["hand_state_share"] for row in ok if math.isfinite(row["hand_state_share"])]
    return {
        "plans": len(rows),
        "success": len(ok),
        "checked": sum(bool(row["checked"]) for row in rows),
        "seconds_median": float(np.median(secs)) if secs else math.nan,
        "seconds_p95": float(np.percentile(secs, 95)) if secs else math.nan,
        "slowest_failure": max(failed) if failed else None,
        "hand_state_share": float(np.mean(hand)) if hand else 0.0,
        "robustness_min": min(rob) if rob else None,
        "reasons": sorted({row["reason"][:160] for row in rows if row["status"] != "success"}),
    }


def run_survey(seeds: tuple[int, ...], method: str, out: Path, executor, kinds=KINDS) -> dict:
    """Plan every kind over ``seeds``, both modes, on ``executor``; print the table, write JSON."""
    cells = make_grid(kinds, tuple(seeds), e_max=(0.0, OWN), methods=(method,))
    records, _, stats, _ = run_sweep(cells, out, executor, figures=False)
    table = {f"{k[0]} e_max={k[3]:g}": survey_row(v) for k, v in group_records(records).items()}
    print(
        f"{'scenario, mode':26s} {'success':>8s} {'checked':>8s} {'median s':>9s} {'p95 s':>6s} "
        f"{'fail max s':>10s} {'hand share':>10s} {'min rob N':>9s}"
    )
    for name, r in table.items():
        fail = "-" if r["slowest_failure"] is None else f"{r['slowest_failure']:.1f}"
        rob = "-" if r["robustness_min"] is None else f"{r['robustness_min']:.2f}"
        print(
            f"{name:26s} {r['success']:>4d}/{r['plans']:<3d} {r['checked']:>4d}/{r['plans']:<3d} "
            f"{r['seconds_median']:9.1f} {r['seconds_p95']:6.1f} {fail:>10s} {r['hand_state_share']:10.2f} {rob:>9s}"
        )
        for reason in r["reasons"]:
            print(f"    failure: {reason}")
    print(stats.line())
    path = write_text_atomic(
        out / "survey.json", json.dumps({"method": method, "seeds": list(seeds), "table": table}, indent=1)
    )
    print(f"wrote {path}")
    return table
