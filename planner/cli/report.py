"""``python -m planner report PLAN [--compare PLAN]``: the plan report, page and PNG."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import check_output

from .common import PLAN_HELP, plan_names


def add_parser(sub) -> None:
    r = sub.add_parser("report", help="a plan's report: contact timeline, robustness, border distance, times")
    r.add_argument("plan", type=Path, help=PLAN_HELP)
    r.add_argument("--compare", type=Path, default=None, help="a second plan, side by side")
    r.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("out/report.html"),
        help="page, PNG beside it (default out/report.html)",
    )


def run(args) -> int:
    from ..plan import load_plans
    from ..view.report import write_report

    paths = [p for p in [args.plan, args.compare] if p is not None]
    check_output(args.output, "-o")
    plans, robot = load_plans(paths)
    for path in write_report(plans, plan_names(paths), args.output, robot):
        print(f"wrote {path}")
    return 0
