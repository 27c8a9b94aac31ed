"""Command line: ``python -m planner plan | check | view | sweep | test3 | survey | trial``."""

from __future__ import annotations

import contextlib
import logging
import sys
from pathlib import Path

import numpy as np

from equilibrium.cli import Parser, at_least, check_output, non_negative_float, positive_float, run, safe_file_name
from equilibrium.errors import UsageError
from robots.registry import DEFAULT_ROBOT, robot_names
from scenarios.model import HAND_POLICIES

from .settings import DEFAULT_METHOD
from .sweep.grid import OWN
from .view.scene import CAMERAS


def _summary(plan, scenario, robot) -> str:
    if not plan.states:
        return f"status: {plan.status} ({plan.reason})\nsettings: {_settings_line(plan)}\nstates: 0"
    place = [s for s in plan.states if s.kind == "place"]
    feet = [s.contacts[s.moving].surface for s in place if s.moving in robot.feet]
    red = [f for f in feet if f in scenario.hazards]
    hands = sum(any(k not in robot.feet for k in s.contacts) for s in plan.states)
    rob = np.array([s.robustness for s in plan.states])
    bor = np.array([s.border_distance for s in plan.states])
    t = plan.stats.get("timers", {})
    counts = plan.stats.get("counts", {})
    lines = [
        f"status: {plan.status} ({plan.reason})",
        f"settings: {_settings_line(plan)}",
        f"states: {len(plan.states)}, contact changes: {len(place)}, "
        f"key poses: {counts.get('key_poses')} (numbered from 0, as states are), visited "
        f"{counts.get('key_pose_visits')} times; states with a hand contact: {hands}",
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


#: The one seed syntax of every command that takes several seeds.
SEEDS_HELP = "seeds: N (that seed), A-B (inclusive) or a list such as 0,3,7-9 (default {default})"


def _settings_line(plan) -> str:
    """The plan's stored settings for people (``key value, ...``), not a Python dict."""
    return ", ".join(f"{k} {v}" for k, v in plan.settings.items())


PROG = "python -m planner"

TRIALS_HELP = (
    "also simulate every plan in MuJoCo: trials per state at 0, 0.5, 1, 1.5 x the scenario's e_max (default 0: none)"
)

#: Local worker processes of a sweep when none are asked for (this machine has 2 cores).
DEFAULT_JOBS = 2


def main(argv: list[str] | None = None) -> int:
    """The command line (errors raise; :func:`equilibrium.cli.run` turns them into exit codes)."""
    parser = Parser(prog=PROG, description="reachability-based contact planner (--debug: tracebacks)")
    sub = parser.add_subparsers(dest="command", required=True)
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
        "--work-budget", type=at_least(1), default=None, help="IK solves of contact search before giving up (3000)"
    )
    p.add_argument(
        "--time-budget", type=positive_float, default=None, help="wall-clock guard on the contact search, s (90)"
    )
    p.add_argument("--limbs", default=None, help="comma-separated limbs the planner may move (default: every limb)")
    p.add_argument(
        "--robot", default=None, help=f"robot to plan for, one of {', '.join(robot_names())} (default {DEFAULT_ROBOT})"
    )
    c = sub.add_parser("check", help="re-validate a plan file independently")
    c.add_argument("plan", type=Path, help="plan file (written by planner plan)")
    v = sub.add_parser("view", help="review a plan in meshcat (live, as a static page, or as a PNG)")
    v.add_argument("plan", type=Path, help="plan file (written by planner plan)")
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
    r = sub.add_parser("report", help="a plan's report: contact timeline, robustness, border distance, times")
    r.add_argument("plan", type=Path, help="plan file (written by planner plan)")
    r.add_argument("--compare", type=Path, default=None, help="a second plan, side by side")
    r.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("out/report.html"),
        help="page, PNG beside it (default out/report.html)",
    )
    w = sub.add_parser("sweep", help="plans over a grid: scenarios x seeds x e_max x mu x methods (resumable)")
    w.add_argument("scenarios", nargs="+", help="built-in names or scenario files")
    w.add_argument("--seeds", default="0-9", help=SEEDS_HELP.format(default="0-9"))
    w.add_argument("--e-max", default=OWN, help=f"e_max values, N, e.g. 0,4,8 ({OWN!r}: the scenario's; default)")
    w.add_argument("--mu", default=OWN, help=f"friction on every surface, e.g. 0.4,0.7 ({OWN!r}: the scenario's)")
    w.add_argument("--methods", default=DEFAULT_METHOD, help=f"equilibrium methods (default {DEFAULT_METHOD})")
    w.add_argument("--out", type=Path, default=Path("out/sweep"), help="result folder, resumable (default out/sweep)")
    w.add_argument("--trials", type=at_least(0), default=0, help=TRIALS_HELP)
    _executor_options(w)
    t = sub.add_parser("test3", help="Test 3: robust vs non-robust over seeds (a sweep preset)")
    t.add_argument("--seeds", default="0-4", help=SEEDS_HELP.format(default="0-4"))
    t.add_argument("--method", default=DEFAULT_METHOD, help=f"equilibrium method (default {DEFAULT_METHOD})")
    t.add_argument("--out", type=Path, default=Path("out/test3"), help="result folder, resumable (default out/test3)")
    t.add_argument("--trials", type=at_least(0), default=0, help=TRIALS_HELP)
    _executor_options(t)
    u = sub.add_parser("survey", help="every built-in kind of scenario over seeds, robust and not: one table")
    u.add_argument("--seeds", default="0-9", help=SEEDS_HELP.format(default="0-9"))
    u.add_argument("--method", default=DEFAULT_METHOD, help=f"equilibrium method (default {DEFAULT_METHOD})")
    u.add_argument("--only", default=None, help="comma-separated built-in names (default: every kind)")
    u.add_argument("--out", type=Path, default=Path("out/survey"), help="result folder (default out/survey)")
    _executor_options(u)
    from .trial.cli import add_parser as add_trial_parser

    add_trial_parser(sub)
    args = parser.parse_args(argv)
    _show_progress()
    if getattr(args, "method", None) is not None:
        import equilibrium as eq

        if args.method not in eq.available_methods():
            parser.error(
                f"argument --method: unknown method {args.method!r}; available: {', '.join(eq.available_methods())}"
            )
    for option, attr in (("-o", "output"), ("--dump-tests", "dump_tests"), ("--html", "html"), ("--png", "png")):
        if getattr(args, attr, None) is not None:
            check_output(getattr(args, attr), option)
    if args.command in ("test3", "survey", "sweep"):
        from .sweep.grid import parse_seeds

        parse_seeds(args.seeds)  # a bad --seeds is refused before any folder is made
        check_output(args.out, "--out", directory=True)
    if args.command == "trial":
        from .trial.cli import run as run_trial

        return run_trial(args, check_output)
    if args.command == "sweep":  # the whole grid is checked before any work
        from .sweep import make_grid, parse_seeds, parse_values

        cells = make_grid(
            args.scenarios,
            parse_seeds(args.seeds),
            e_max=parse_values(args.e_max, "--e-max", positive=False),
            mu=parse_values(args.mu, "--mu", positive=True),
            methods=tuple(x.strip() for x in args.methods.split(",") if x.strip()),
            trials=args.trials,
        )
        return _sweep(args, cells)

    import scenarios
    from robots import load_robot

    if args.command == "plan":
        from .sequence import plan
        from .settings import resolve, scenario_of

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
            from .recording import dump_tests

            dump_tests(args.dump_tests, tests, scenario.name, result.settings)
            print(f"wrote {args.dump_tests} ({len(tests)} equilibrium tests)")
        print(_summary(result, scenario, robot))
        print(f"wrote {out}")
        if args.view:
            from . import view

            view.serve([result], robot)
        return 0 if result.success else 1
    if args.command == "check":
        from .check import check_plan
        from .plan import load_plans

        (checked,), robot = load_plans([args.plan])
        report = check_plan(checked, robot)
        for problem in report.problems:
            print(problem)
        print(f"{args.plan}: {report.states} states, {'valid' if report.ok else f'{len(report.problems)} problem(s)'}")
        return 0 if report.ok else 1
    if args.command == "view":
        return _view(args)
    if args.command == "report":
        from .plan import load_plans
        from .view.report import write_report

        paths = [p for p in [args.plan, args.compare] if p is not None]
        check_output(args.output, "-o")
        plans, robot = load_plans(paths)
        written = write_report(plans, _plan_names(paths), args.output, robot)
        for path in written:
            print(f"wrote {path}")
        return 0
    if args.command == "survey":
        from .survey import KINDS, run_survey
        from .sweep.grid import parse_seeds

        kinds = KINDS if args.only is None else tuple(x.strip() for x in args.only.split(",") if x.strip())
        unknown = [k for k in kinds if k not in scenarios.BUILTINS]
        if unknown or not kinds:
            raise UsageError(f"--only: unknown built-in(s) {unknown}; available: {', '.join(scenarios.BUILTINS)}")
        seeds = parse_seeds(args.seeds)  # refused before any worker starts
        with _executor(args) as executor:
            run_survey(seeds, args.method, args.out, executor, kinds=kinds)
        return 0
    if args.command == "test3":
        from .sweep.grid import parse_seeds
        from .test3 import run_test3

        seeds = parse_seeds(args.seeds)  # refused before any worker starts
        with _executor(args) as executor:
            run_test3(seeds, args.method, args.out, executor, trials=args.trials)
        return 0
    return 2


def _executor_options(p) -> None:
    """Where the plans of a sweep run: local processes (default), this process, or Dask."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--jobs", type=at_least(1), default=None, help="local worker processes (default 2; 1: this process)")
    g.add_argument("--dask-local", type=at_least(1), default=None, help="a Dask LocalCluster of N worker processes")
    g.add_argument("--scheduler", default=None, help="a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--dashboard", default=None, help="with --dask-local: its dashboard address, e.g. 127.0.0.1:8787")


@contextlib.contextmanager
def _executor(args):
    """The executor the options name, closed on the way out (Ctrl-C included)."""
    from .sweep.executors import DaskExecutor, LocalExecutor, SerialExecutor

    if args.dashboard is not None and args.dask_local is None:
        raise UsageError("--dashboard: only with --dask-local (a scheduler started by hand has its own)")
    if args.scheduler is not None or args.dask_local is not None:
        executor = DaskExecutor(args.scheduler, args.dask_local, args.dashboard)
    elif args.jobs == 1:
        executor = SerialExecutor()
    else:
        executor = LocalExecutor(args.jobs or DEFAULT_JOBS)
    _stderr(f"running on {executor.describe()}")
    try:
        yield executor
    finally:
        executor.close()


def _sweep(args, cells) -> int:
    from .sweep import run_sweep, summary_table

    _stderr(f"{len(cells)} plan(s) in the grid; results in {args.out}")
    with _executor(args) as executor:
        _, summaries, stats, written = run_sweep(cells, args.out, executor)
    print(summary_table(summaries))
    print(stats.line())
    for path in written:
        print(f"wrote {path}")
    return 0


def _show_progress() -> None:
    """The progress lines of the review, the trials and the plan files (INFO on their
    loggers) on stderr; the search's own lines are switched by ``plan(progress=...)``."""
    logging.basicConfig(format="%(message)s", stream=sys.stderr)
    for name in ("planner.view", "planner.trial", "planner.plan", "planner.sweep"):
        logging.getLogger(name).setLevel(logging.INFO)


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _plan_names(paths) -> list[str]:
    """Labels of plan files: their names, told apart when two share one."""
    names = [Path(p).stem for p in paths]
    if len(set(names)) < len(names):  # same file name in two folders: say which is which
        names = [f"{n} ({'ab'[k]})" for k, n in enumerate(names)]
    return names


def _view(args) -> int:
    import tempfile

    from . import view
    from .plan import Plan, robot_of
    from .view import browser

    paths = [p for p in [args.plan, args.compare] if p is not None]
    plans = [Plan.load(p) for p in paths]  # file errors before the robot loads
    for path, p in zip(paths, plans, strict=True):
        if not p.states:
            raise UsageError(f"{path}: the plan has no states to show ({p.status}: {p.reason})")
    n = len(plans[0].states)
    if not 0 <= args.state < n:
        raise UsageError(f"--state must be in [0, {n - 1}] for {args.plan} ({n} states), got {args.state}")
    robot = robot_of(plans, paths)
    names = _plan_names(paths)
    options = view.ViewOptions(camera=args.camera, show_robot=not args.hide_robot)
    if args.panel is not None:
        from .measures import recomputed
        from .view.panel import panel_png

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


if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
