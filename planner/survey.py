"""``planner survey``: every built-in kind of scenario over seeds, robust and not, in one table.

Each cell plans one scenario (its layout and the planner drawn from the seed) with the
scenario's suggested options, once at e_max = 0 and once at the scenario's e_max, and
re-validates every success with :func:`planner.check.check_plan`. The table gives per
scenario and mode the successes, the plans that check, plan times (median, 95th
percentile, the slowest failure), the share of states with a hand contact, and the
smallest robustness over all states of the successful plans.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from equilibrium.files import write_text_atomic

from .test3 import limbs_by_kind, run_jobs

#: The kinds the planner is judged on (built-in names).
KINDS = ("rubble", "stairs", "stairs_left", "stairs_down", "slope", "ramp", "stones", "turn", "landing_turn")


def _row(outcomes: list[tuple], hands: set[str]) -> dict:
    docs = [o[3] for o in outcomes]
    secs = [o[4] for o in outcomes]
    ok = [d["status"] == "success" for d in docs]
    states = [s for d, good in zip(docs, ok, strict=True) if good for s in d["states"]]
    with_hand = [any(k in hands for k in s["contacts"]) for s in states]
    rob = [float(s["robustness"]) for s in states]
    failed = [t for t, good in zip(secs, ok, strict=True) if not good]
    return {
        "plans": len(docs),
        "success": int(sum(ok)),
        "checked": int(sum(o[5] for o in outcomes)),
        "seconds_median": float(np.median(secs)),
        "seconds_p95": float(np.percentile(secs, 95)),
        "slowest_failure": max(failed) if failed else None,
        "hand_state_share": float(np.mean(with_hand)) if with_hand else 0.0,
        "robustness_min": min(rob) if rob else None,
        "reasons": sorted({d["reason"][:160] for d, good in zip(docs, ok, strict=True) if not good}),
    }


def run_survey(seeds: int, method: str, out: Path, jobs: int = 2, kinds=KINDS) -> dict:
    """Plan every kind over seeds 0..seeds-1, both modes; print the table, write JSON."""
    import scenarios

    _, hands = limbs_by_kind()
    e_of = {k: float(scenarios.load(k).parameters.get("e_max", 0.0)) for k in kinds}
    jobs_list = [(k, seed, method, e) for k in kinds for e in (0.0, e_of[k]) for seed in range(seeds)]
    outcomes = run_jobs(jobs_list, jobs)
    table = {}
    for k in kinds:
        for e in (0.0, e_of[k]):
            sel = [o for j, o in zip(jobs_list, outcomes, strict=True) if j[0] == k and j[3] == e]
            table[f"{k} e_max={e:g}"] = _row(sel, hands)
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
    out.mkdir(parents=True, exist_ok=True)
    path = write_text_atomic(
        out / "survey.json", json.dumps({"method": method, "seeds": seeds, "table": table}, indent=1)
    )
    print(f"wrote {path}")
    return table
