"""``python -m planner sweep SCENARIO...``: plans over a grid (resumable, local or on Dask)."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import SEEDS_HELP, at_least
from robots import DEFAULT_ROBOT

from ..lab.sweep.grid import OWN
from ..settings import DEFAULT_METHOD
from .common import TRIALS_HELP, executor, executor_options, stderr


def add_parser(sub) -> None:
    w = sub.add_parser("sweep", help="plans over a grid: scenarios x seeds x e_max x mu x methods (resumable)")
    w.add_argument("scenarios", nargs="+", help="built-in names or scenario files")
    w.add_argument("--seeds", default="0-9", help=SEEDS_HELP.format(default="0-9"))
    w.add_argument("--e-max", default=OWN, help=f"e_max values, N, e.g. 0,4,8 ({OWN!r}: the scenario's; default)")
    w.add_argument("--mu", default=OWN, help=f"friction on every surface, e.g. 0.4,0.7 ({OWN!r}: the scenario's)")
    w.add_argument("--methods", default=DEFAULT_METHOD, help=f"equilibrium methods (default {DEFAULT_METHOD})")
    w.add_argument("--out", type=Path, default=Path("out/sweep"), help="result folder, resumable (default out/sweep)")
    w.add_argument("--trials", type=at_least(0), default=0, help=TRIALS_HELP)
    w.add_argument(
        "--robot",
        default=DEFAULT_ROBOT,
        help=f"robots, a grid axis: names, e.g. hrp2-like-talos,hyq (default {DEFAULT_ROBOT})",
    )
    executor_options(w)


def run(args) -> int:
    from ..lab.sweep import make_grid, parse_values, run_sweep, summary_table

    cells = make_grid(  # the whole grid is checked before any work
        args.scenarios,
        args.seeds,  # parsed by planner.cli.main
        e_max=parse_values(args.e_max, "--e-max", positive=False),
        mu=parse_values(args.mu, "--mu", positive=True),
        methods=tuple(x.strip() for x in args.methods.split(",") if x.strip()),
        trials=args.trials,
        robots=tuple(x.strip() for x in args.robot.split(",") if x.strip()),
    )
    stderr(f"{len(cells)} plan(s) in the grid; results in {args.out}")
    with executor(args) as chosen:
        _, summaries, stats, written = run_sweep(cells, args.out, chosen)
    print(summary_table(summaries))
    print(stats.line())
    for path in written:
        print(f"wrote {path}")
    return 0
