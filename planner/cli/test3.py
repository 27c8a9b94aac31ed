"""``python -m planner test3``: the paper's Test 3, robust against non-robust (a sweep preset)."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import SEEDS_HELP, at_least
from robots import DEFAULT_ROBOT

from ..settings import DEFAULT_METHOD
from .common import TRIALS_HELP, executor, executor_options


def add_parser(sub) -> None:
    t = sub.add_parser("test3", help="Test 3: robust vs non-robust over seeds (a sweep preset)")
    t.add_argument("--seeds", default="0-4", help=SEEDS_HELP.format(default="0-4"))
    t.add_argument("--method", default=DEFAULT_METHOD, help=f"equilibrium method (default {DEFAULT_METHOD})")
    t.add_argument("--out", type=Path, default=Path("out/test3"), help="result folder, resumable (default out/test3)")
    t.add_argument("--trials", type=at_least(0), default=0, help=TRIALS_HELP)
    t.add_argument(
        "--scenarios",
        default=None,
        help="comma-separated built-ins or scenario files (default rubble,stairs,slope; e.g. stairs,stair_bauzil: "
        "the built-in stairs beside the paper's mesh)",
    )
    t.add_argument("--robot", default=DEFAULT_ROBOT, help=f"robot every plan is for (default {DEFAULT_ROBOT})")
    executor_options(t)


def run(args) -> int:
    from ..lab.presets.test3 import TEST3_SCENARIOS, run_test3

    names = TEST3_SCENARIOS if args.scenarios is None else tuple(x.strip() for x in args.scenarios.split(",") if x)
    with executor(args) as chosen:  # args.seeds: parsed by planner.cli.main
        run_test3(args.seeds, args.method, args.out, chosen, scenario_names=names, trials=args.trials, robot=args.robot)
    return 0
