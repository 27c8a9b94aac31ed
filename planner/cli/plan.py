"""``python -m planner plan SCENARIO``: plan a built-in or a scenario file; the summary."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from equilibrium.cli import at_least, check_output, non_negative_float, positive_float, safe_file_name
from equilibrium.errors import UsageError
from robots.registry import DEFAULT_ROBOT, robot_names
from scenarios.model import HAND_POLICIES

from ..options import SEARCHES
from ..settings import DEFAULT_METHOD


def add_parser(sub) -> None:
    p = sub.add_parser("plan", help="plan a scenario (built-in name or scenario file)")
    p.add_argument("scenario", help="a built-in name (python -m scenarios list) or a scenario file (.json)")
    p.add_argument("--method", default=DEFAULT_METHOD, help=f"equilibrium method (default {DEFAULT_METHOD})")
    p.add_argument(
        "--e-max", type=non_negative_float, default=None, help="robust force-error bound, N (default: the scenario's)"
    )
    p.add_argument("--seed", type=at_least(0), default=0, help="random seed, >= 0 (default 0)")
    p.add_argument("-o", "--output", type=Path, default=None, help="plan file (default out/<scenario>_plan.json)")
    p.add_argument("--view", action="store_true", help="open the result in the meshcat viewer")
    p.add_argument("--dump-tests", type=Path, default=None, help="also write every equilibrium test made (JSON)")
    p.add_argument(
        "--hands",
        choices=HAND_POLICIES,
        default=None,
        help="when the hands make contacts (default: the scenario's suggestion, else 'needed')",
    )
    p.add_argument(
        "--accept-non-robust",
        action="store_true",
        help="when no stance passes at e_max, accept the most robust nominally stable one (default: strict)",
    )
    p.add_argument(
        "--hand-error",
        type=non_negative_float,
        default=None,
        help="a hand point's force-error box as a fraction of e_max: errors bounded per contact, a hand's resultant "
        "shared by its points (default 1: the paper's per-point model)",
    )
    p.add_argument(
        "--torque-limits",
        action="store_true",
        help="a posture passes only with its joint torques within the URDF's effort limits (default: blind to them)",
    )
    p.add_argument(
        "--work-budget", type=at_least(1), default=None, help="IK solves of contact search before giving up (3000)"
    )
    p.add_argument(
        "--time-budget", type=positive_float, default=None, help="wall-clock guard on the contact search, s (90)"
    )
    p.add_argument(
        "--search",
        choices=SEARCHES,
        default=None,
        help="contact search: 'staged' (footholds first, then postures; falls back to 'dfs') or 'dfs' (depth-first "
        "along the root path); default staged",
    )
    p.add_argument("--limbs", default=None, help="comma-separated limbs the planner may move (default: every limb)")
    p.add_argument(
        "--robot", default=None, help=f"robot to plan for, one of {', '.join(robot_names())} (default {DEFAULT_ROBOT})"
    )


def run(args) -> int:
    from robots import load_robot

    from ..sequence import plan
    from ..settings import resolve, scenario_of

    scenario = scenario_of(args.scenario, args.seed)
    out = args.output or check_output(Path("out") / f"{safe_file_name(scenario.name)}_plan.json", "-o")
    name = args.robot or DEFAULT_ROBOT
    if name not in robot_names():
        raise UsageError(f"--robot: expected one of {', '.join(robot_names())}, got {name!r}")
    print(f"loading the robot {name} ...", file=sys.stderr, flush=True)
    robot = load_robot(name)
    tests = [] if args.dump_tests else None
    overrides = {"accept_non_robust": args.accept_non_robust}
    if args.hands is not None:
        overrides["hand_policy"] = args.hands
    if args.time_budget is not None:
        overrides["time_budget"] = args.time_budget
    if args.work_budget is not None:
        overrides["work_budget"] = args.work_budget
    if args.search is not None:
        overrides["search"] = args.search
    if args.torque_limits:
        overrides["torque_limits"] = True
    if args.hand_error is not None:
        overrides["hand_error_factor"] = args.hand_error
    if args.limbs is not None:
        limbs = tuple(x.strip() for x in args.limbs.split(",") if x.strip())
        unknown = [x for x in limbs if x not in robot.limbs]
        if unknown or not all(f in limbs for f in robot.feet):
            raise UsageError(
                f"--limbs: expected the feet {', '.join(robot.feet)} and any of {', '.join(robot.limbs)}, "
                f"got {args.limbs!r}"
            )
        overrides["limbs"] = limbs
    settings, options = resolve(scenario, method=args.method, e_max=args.e_max, seed=args.seed, **overrides)
    print(f"settings: {settings.describe()}", file=sys.stderr, flush=True)
    result = plan(
        scenario,
        robot,
        method=settings.method,
        e_max=settings.e_max,
        seed=settings.seed,
        options=options,
        progress=True,
        tests=tests,
    )
    result.save(out)
    if args.dump_tests:
        from ..recording import dump_tests

        dump_tests(args.dump_tests, tests, scenario.name, result.settings)
        print(f"wrote {args.dump_tests} ({len(tests)} equilibrium tests)")
    print(summary(result, scenario, robot))
    print(f"wrote {out}")
    if args.view:
        from .. import view

        view.serve([result], robot)
    return 0 if result.success else 1


def summary(plan, scenario, robot) -> str:
    """The one-screen summary of a plan for people."""
    if not plan.states:
        return f"status: {plan.status} ({plan.reason})\nsettings: {settings_line(plan)}\nstates: 0"
    place = [s for s in plan.states if s.kind == "place"]
    feet = [s.contacts[s.moving].surface for s in place if s.moving in robot.feet]
    hazards = scenario.hazards
    red = [f for f in feet if f in hazards]
    hands = sum(any(k not in robot.feet for k in s.contacts) for s in plan.states)
    rob = np.array([s.robustness for s in plan.states])
    bor = np.array([s.border_distance for s in plan.states])
    t = plan.stats.get("timers", {})
    counts = plan.stats.get("counts", {})
    lines = [
        f"status: {plan.status} ({plan.reason})",
        f"settings: {settings_line(plan)}",
        f"states: {len(plan.states)}, contact changes: {len(place)}, "
        f"key poses: {counts.get('key_poses')} (numbered from 0, as states are), visited "
        f"{counts.get('key_pose_visits')} times; states with a hand contact: {hands}",
        *(
            [
                f"search: staged ({counts.get('footstep_expansions', 0)} stances expanded, "
                f"{counts.get('restarts', 0)} replans)"
                + (": gave up, then dfs along the root path" if counts.get("dfs_fallback") else "")
            ]
            if plan.stats.get("search") == "staged"
            else []
        ),
        *(
            [f"foot contacts on hazards (surfaces inclined > {scenario.hazard_deg:g} deg): {len(red)} / {len(feet)}"]
            if scenario.hazard_deg is not None
            else []
        ),
        f"robustness (lp) of the states: min {np.min(rob):.2f} N, median {np.median(rob):.2f} N; "
        f"CoM-border distance: min {np.min(bor):.4f} m, median {np.median(bor):.4f} m",
        f"states below e_max: {sum(not s.robust for s in plan.states)}",
        f"time {plan.stats.get('seconds', 0):.1f} s: " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(t.items())),
        f"equilibrium verdicts: {plan.stats.get('equilibrium_tests')}; contact sets built (tests, sections, "
        f"robustness, each once): {plan.stats.get('contact_sets')}",
    ]
    return "\n".join(lines)


def settings_line(plan) -> str:
    """The plan's stored settings for people (``key value, ...``), not a Python dict."""
    return ", ".join(f"{k} {v}" for k, v in plan.settings.items())
