"""``python -m planner view PLAN``: the posture review, live, as a page, a PNG or a panel."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import at_least
from equilibrium.errors import UsageError

from ..view.scene import CAMERAS
from .common import PLAN_HELP, plan_names


def add_parser(sub) -> None:
    v = sub.add_parser("view", help="review a plan in meshcat (live, as a static page, or as a PNG)")
    v.add_argument("plan", type=Path, help=PLAN_HELP)
    v.add_argument("--compare", type=Path, default=None, help="a second plan, drawn beside the first")
    v.add_argument("--html", type=Path, default=None, help="write a self-contained page instead of serving")
    v.add_argument("--png", type=Path, default=None, help="render a picture in headless Chromium")
    v.add_argument(
        "--state",
        type=at_least(0),
        default=0,
        help="state shown by --png and --panel, from 0 (the start), as in captions, check and report (default 0)",
    )
    v.add_argument(
        "--camera",
        choices=CAMERAS,
        default="follow",
        help="follow: beside the robot, the scene moving with it (default); side, front, top: the whole plan",
    )
    v.add_argument("--hide-robot", action="store_true", help="draw only the scenario and the overlays")
    v.add_argument("--panel", type=Path, default=None, help="also write the 2-D panel of --state (PNG)")


def run(args) -> int:
    import tempfile

    from .. import view
    from ..plan import Plan, robot_of
    from ..view import browser

    paths = [p for p in [args.plan, args.compare] if p is not None]
    plans = [Plan.load(p) for p in paths]  # file errors before the robot loads
    for path, p in zip(paths, plans, strict=True):
        if not p.states:
            raise UsageError(f"{path}: the plan has no states to show ({p.status}: {p.reason})")
    n = len(plans[0].states)
    if not 0 <= args.state < n:
        raise UsageError(f"--state must be in [0, {n - 1}] for {args.plan} ({n} states), got {args.state}")
    robot = robot_of(plans, paths)
    names = plan_names(paths)
    options = view.ViewOptions(camera=args.camera, show_robot=not args.hide_robot)
    if args.panel is not None:
        from ..measures import recomputed
        from ..view.panel import panel_png

        overlay = view.state_overlay(recomputed(plans[0], robot), args.state, robot.mass, names[0])
        print(f"wrote {panel_png(overlay, args.panel)}")
    if args.html is None and args.png is None and args.panel is None:
        view.serve(plans, robot, options, names=names)
        return 0
    if args.html is not None:
        page = view.write_page(plans, robot, args.html, options, names=names)
        print(f"wrote {page}")
    if args.png is not None:
        with tempfile.TemporaryDirectory() as tmp:
            page = args.html or view.write_page(plans, robot, Path(tmp) / "review.html", options, names=names)
            png, times = browser.screenshot(page, args.png, view.state_time(args.state))
        print(f"wrote {png} (state {args.state}; " + ", ".join(f"{k} {v:.1f} s" for k, v in times.items()) + ")")
    return 0
