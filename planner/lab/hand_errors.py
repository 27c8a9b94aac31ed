"""``python -m planner.lab.hand_errors``: hands under the per-point and the per-contact error models.

Two tables, run by hand (issue 29's figures):

1. **Contact sets** of the stairs' plans (seeds ``--seeds``, planned at 5 N with the hand's
   factor 0.25 so that hands appear): for each kind (one sole, one sole and a hand, two
   soles, two soles and a hand) the median over the distinct sets of their *best*
   robustness (over every CoM): the paper's per-point model, the split per-contact model
   with the hand's bound at 0.5 and 0.25 of the paper's (``error_scale``), and the
   redistributed per-contact model (``equilibrium.redistributed_robustness``) at 1 and 0.25.
2. **Plans**: the stairs, seeds ``--seeds``, at each ``--e-max`` and each hand factor
   ``--factors``: successes (each plan checked) and the share of single supports that
   hold the rail.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np

KINDS = ("one sole", "one sole + hand", "two soles", "two soles + hand")


def best_split(contacts, mass: float, scale) -> float:
    """The best robustness (N) over every CoM of the split model (point boxes ``e scale``):
    ``max e`` over ``beta >= 0`` and the CoM's xy with ``V_w beta + e u / (m g) = w0(c)``."""
    from scipy.optimize import linprog

    import equilibrium as eq

    p = eq.EquilibriumProblem(contacts, mass, 4, 0.0, error_scale=scale)
    V, u = p.V_w, p.unit_shift_wrench / p.weight
    n = V.shape[1]
    A = np.zeros((6, n + 3))
    A[:, :n], A[:, n + 2] = V, u
    A[3, n + 1], A[4, n] = -1.0, 1.0  # w0's moments (c_y, -c_x) about the origin, the CoM free
    bounds = [(0, None)] * n + [(None, None)] * 2 + [(0, p.weight)]
    res = linprog(np.r_[np.zeros(n + 2), -1.0], A_eq=A, b_eq=[0, 0, 1.0, 0, 0, 0], bounds=bounds, method="highs")
    return float(res.x[-1]) if res.status == 0 else -np.inf


def _kind(contacts) -> str:
    feet = sum(1 for k in contacts if "leg" in k)
    return ("one sole" if feet == 1 else "two soles") + (" + hand" if any("arm" in k for k in contacts) else "")


def _plan(task):
    import planner
    from planner.check import check_plan
    from planner.settings import resolve, scenario_of
    from robots import load_robot

    e_max, factor, seed = task
    robot = load_robot()
    scenario = scenario_of("stairs", seed)
    _, options = resolve(scenario, e_max=e_max, seed=seed, hand_error_factor=factor)
    plan = planner.plan(scenario, robot, e_max=e_max, seed=seed, options=options)
    singles = [s for s in plan.states if sum(1 for k in s.contacts if "leg" in k) == 1]
    held = sum(1 for s in singles if any("arm" in k for k in s.contacts))
    checked = plan.success and check_plan(plan, robot).ok
    return {"e_max": e_max, "factor": factor, "seed": seed, "ok": checked, "singles": len(singles), "held": held}


def contact_set_table(seeds) -> str:
    import equilibrium as eq
    import planner
    from planner.settings import resolve, scenario_of
    from planner.stability import Stability
    from planner.stance import stance_key
    from robots import load_robot

    robot = load_robot()
    sets: dict[str, dict] = {}
    for seed in seeds:
        scenario = scenario_of("stairs", seed)
        _, options = resolve(scenario, e_max=5.0, seed=seed, hand_error_factor=0.25)
        for s in planner.plan(scenario, robot, e_max=5.0, seed=seed, options=options).states:
            sets.setdefault(_kind(s.contacts), {})[stance_key(s.contacts)] = s.contacts
    lines = [
        "| contact sets (count) | per point (paper) | split, hand x0.5 | split, hand x0.25 "
        "| redistributed, hand x1 | redistributed, hand x0.25 |",
        "|---|---|---|---|---|---|",
    ]
    for kind in KINDS:
        rows = []
        for contacts in sets.get(kind, {}).values():
            cs = Stability.contact_set(contacts)
            limbs = sorted(contacts)
            labels = np.concatenate([np.full(len(contacts[k].points), i) for i, k in enumerate(limbs)])
            points = np.array([len(contacts[k].points) for k in limbs])
            hand = np.array([robot.limbs[k].kind.name == "HAND" for k in limbs])
            row = [best_split(cs, robot.mass, None)]
            row += [
                best_split(cs, robot.mass, eq.split_scale(labels, np.where(hand, points * f, points)))
                for f in (0.5, 0.25)
            ]
            row += [
                eq.redistributed_robustness(cs, labels, np.where(hand, points * f, points), None, mass=robot.mass)
                for f in (1.0, 0.25)
            ]
            rows.append(row)
        if rows:
            med = np.median(np.array(rows), axis=0)
            lines.append(f"| {kind} ({len(rows)}) | " + " | ".join(f"{v:.1f} N" for v in med) + " |")
    return "\n".join(lines)


def plan_table(seeds, e_maxes, factors, jobs: int) -> str:
    tasks = [(e, f, s) for e in e_maxes for f in factors for s in seeds]
    with Pool(jobs) as pool:
        rows = pool.map(_plan, tasks, chunksize=1)
    lines = ["| e_max | hand factor | plans checked | single supports holding the rail |", "|---|---|---|---|"]
    for e in e_maxes:
        for f in factors:
            g = [r for r in rows if r["e_max"] == e and r["factor"] == f]
            singles, held = sum(r["singles"] for r in g), sum(r["held"] for r in g)
            share = f"{held}/{singles} ({held / singles:.2f})" if singles else "-"
            lines.append(f"| {e:g} N | {f:g} | {sum(r['ok'] for r in g)}/{len(g)} | {share} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    from equilibrium._validate import seeds_of

    parser = argparse.ArgumentParser(prog="python -m planner.lab.hand_errors", description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", default="0-9", help="stairs seeds, e.g. 0-9 (default)")
    parser.add_argument("--e-max", default="5,12", help="e_max values of the plan table, N (default 5,12)")
    parser.add_argument("--factors", default="1,0.25", help="hand error factors of the plan table (default 1,0.25)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes of the plan table (default 2)")
    args = parser.parse_args(argv)
    seeds = seeds_of(args.seeds)
    try:
        e_maxes = [float(x) for x in args.e_max.split(",")]
        factors = [float(x) for x in args.factors.split(",")]
    except ValueError:
        parser.error(f"--e-max and --factors: expected comma-separated numbers, got {args.e_max!r}, {args.factors!r}")
    print(contact_set_table(seeds), flush=True)
    print()
    print(plan_table(seeds, e_maxes, factors, args.jobs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
