"""``python -m planner survey``: every built-in kind of scenario over seeds, robust and not."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import SEEDS_HELP
from equilibrium.errors import UsageError

from ..settings import DEFAULT_METHOD
from .common import executor, executor_options


def add_parser(sub) -> None:
    u = sub.add_parser("survey", help="every built-in kind of scenario over seeds, robust and not: one table")
    u.add_argument("--seeds", default="0-9", help=SEEDS_HELP.format(default="0-9"))
    u.add_argument("--method", default=DEFAULT_METHOD, help=f"equilibrium method (default {DEFAULT_METHOD})")
    u.add_argument("--only", default=None, help="comma-separated built-in names (default: every kind)")
    u.add_argument("--out", type=Path, default=Path("out/survey"), help="result folder (default out/survey)")
    executor_options(u)


def run(args) -> int:
    import scenarios

    from ..lab.presets.survey import KINDS, run_survey

    kinds = KINDS if args.only is None else tuple(x.strip() for x in args.only.split(",") if x.strip())
    unknown = [k for k in kinds if k not in scenarios.BUILTINS]
    if unknown or not kinds:
        raise UsageError(f"--only: unknown built-in(s) {unknown}; available: {', '.join(scenarios.BUILTINS)}")
    with executor(args) as chosen:  # args.seeds: parsed by planner.cli.main
        run_survey(args.seeds, args.method, args.out, chosen, kinds=kinds)
    return 0
