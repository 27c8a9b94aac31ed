"""``python -m planner check PLAN``: re-validate a plan file independently (exit 1 on a problem)."""

from __future__ import annotations

from pathlib import Path

from .common import PLAN_HELP


def add_parser(sub) -> None:
    c = sub.add_parser("check", help="re-validate a plan file independently")
    c.add_argument("plan", type=Path, help=PLAN_HELP)


def run(args) -> int:
    from ..check import check_plan
    from ..plan import load_plans

    (checked,), robot = load_plans([args.plan])
    report = check_plan(checked, robot)
    for problem in report.problems:
        print(problem)
    print(f"{args.plan}: {report.states} states, {'valid' if report.ok else f'{len(report.problems)} problem(s)'}")
    return 0 if report.ok else 1
