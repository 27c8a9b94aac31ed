"""The contact searches side by side on the same scenes: success, plan time, contact changes.

    python -m planner.lab.search_bench [--scenes corridor,lanes,...] [--seeds 0-2] [--jobs 2] [--searches staged,dfs]

Each (scene, seed, robust or not, search) is one plan; the table gives, per scene, mode and
search, the successes, the median plan time (s, wall clock: quote ratios from one run) and
the median contact changes of the successful plans, and every plan is checked
(``planner check``'s :func:`~planner.check.check_plan`). Run by hand: the timings depend on
the machine; the decisions do not.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor

#: The scenes of the table by default: the crossings and two built-ins.
SCENES = ("corridor", "lanes", "turned_rubble", "wall_walkway", "ramp_posts", "rubble", "stairs")
SEARCHES = ("staged", "dfs")


def _one(task: tuple) -> dict:
    import dataclasses

    import planner
    from planner.check import check_plan
    from planner.settings import resolve, scenario_of
    from robots import DEFAULT_ROBOT, load_robot

    name, seed, robust, search = task
    robot = load_robot(DEFAULT_ROBOT)
    scenario = scenario_of(name, seed)
    e_max = None if robust else 0.0
    options = dataclasses.replace(resolve(scenario, e_max=e_max, seed=seed)[1], search=search)
    plan = planner.plan(scenario, robot, e_max=e_max, seed=seed, options=options)
    checked = plan.success and check_plan(plan, robot).ok
    changes = sum(1 for s in plan.states if s.kind == "place")
    return {
        "scene": name,
        "seed": seed,
        "robust": robust,
        "search": search,
        "success": plan.success,
        "checked": checked,
        "seconds": plan.stats["seconds"],
        "changes": changes,
        "reason": plan.reason,
    }


def table(rows: list[dict]) -> str:
    """The table of ``rows`` (one per plan), a line per scene, mode and search."""
    out = [f"{'scene':15s} {'mode':8s} {'search':7s} {'success':>8s} {'checked':>8s} {'median s':>9s} {'changes':>8s}"]
    keys = sorted({(r["scene"], r["robust"], r["search"]) for r in rows}, key=lambda k: (k[0], not k[1], k[2]))
    for scene, robust, search in keys:
        group = [r for r in rows if (r["scene"], r["robust"], r["search"]) == (scene, robust, search)]
        ok = [r for r in group if r["success"]]
        med = statistics.median(r["seconds"] for r in group)
        changes = f"{statistics.median(r['changes'] for r in ok):.0f}" if ok else "-"
        out.append(
            f"{scene:15s} {'robust' if robust else 'e_max 0':8s} {search:7s} {len(ok):>4d}/{len(group):<3d} "
            f"{sum(r['checked'] for r in group):>4d}/{len(group):<3d} {med:9.1f} {changes:>8s}"
        )
    return "\n".join(out)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m planner.lab.search_bench", description=__doc__.splitlines()[0])
    p.add_argument("--scenes", default=",".join(SCENES), help="comma-separated built-ins or files")
    p.add_argument("--seeds", default="0-2", help="A-B or a comma-separated list (default 0-2)")
    p.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--searches", default=",".join(SEARCHES), help="comma-separated searches (default staged,dfs)")
    args = p.parse_args(argv)
    searches = [x.strip() for x in args.searches.split(",") if x.strip()]
    unknown = sorted(set(searches) - set(SEARCHES))
    if unknown or not searches:
        p.error(f"--searches: expected some of {', '.join(SEARCHES)}, got {args.searches!r}")
    if "-" in args.seeds:
        a, b = (int(x) for x in args.seeds.split("-"))
        seeds = list(range(a, b + 1))
    else:
        seeds = [int(x) for x in args.seeds.split(",")]
    scenes = [x.strip() for x in args.scenes.split(",") if x.strip()]
    tasks = [(n, s, r, m) for n in scenes for s in seeds for r in (True, False) for m in searches]
    rows = []
    with ProcessPoolExecutor(max(1, args.jobs)) as pool:
        for i, row in enumerate(pool.map(_one, tasks), 1):
            rows.append(row)
            print(
                f"[{i}/{len(tasks)}] {row['scene']} seed {row['seed']} {'robust' if row['robust'] else 'e_max 0'} "
                f"{row['search']}: {'ok' if row['success'] else 'failed'} in {row['seconds']:.1f} s",
                file=sys.stderr,
                flush=True,
            )
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
