"""What the planner's commands share: option texts, the sweep executors, progress lines."""

from __future__ import annotations

import contextlib
import logging
import sys
from pathlib import Path

from equilibrium.cli import at_least
from equilibrium.errors import UsageError

TRIALS_HELP = (
    "also simulate every plan in MuJoCo: trials per state at 0, 0.5, 1, 1.5 x the scenario's e_max (default 0: none)"
)
PLAN_HELP = "plan file (written by planner plan)"
#: Local worker processes of a sweep when none are asked for (this machine has 2 cores).
DEFAULT_JOBS = 2


def executor_options(p) -> None:
    """Where the plans of a sweep run: local processes (default), this process, or Dask."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--jobs", type=at_least(1), default=None, help="local worker processes (default 2; 1: this process)")
    g.add_argument("--dask-local", type=at_least(1), default=None, help="a Dask LocalCluster of N worker processes")
    g.add_argument("--scheduler", default=None, help="a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--dashboard", default=None, help="with --dask-local: its dashboard address, e.g. 127.0.0.1:8787")


@contextlib.contextmanager
def executor(args):
    """The executor the options name, closed on the way out (Ctrl-C included)."""
    from ..lab.sweep.executors import DaskExecutor, LocalExecutor, SerialExecutor

    if args.dashboard is not None and args.dask_local is None:
        raise UsageError("--dashboard: only with --dask-local (a scheduler started by hand has its own)")
    if args.scheduler is not None or args.dask_local is not None:
        chosen = DaskExecutor(args.scheduler, args.dask_local, args.dashboard)
    elif args.jobs == 1:
        chosen = SerialExecutor()
    else:
        chosen = LocalExecutor(args.jobs or DEFAULT_JOBS)
    stderr(f"running on {chosen.describe()}")
    for line in chosen.warnings:
        stderr(f"warning: {line}")
    try:
        yield chosen
    finally:
        chosen.close()


def show_progress() -> None:
    """The progress lines of the review, the trials and the plan files (INFO on their
    loggers) on stderr; the search's own lines are switched by ``plan(progress=...)``."""
    logging.basicConfig(format="%(message)s", stream=sys.stderr)
    for name in ("planner.view", "planner.lab.trial", "planner.plan", "planner.lab.sweep"):
        logging.getLogger(name).setLevel(logging.INFO)


def stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def plan_names(paths) -> list[str]:
    """Labels of plan files: their names, told apart when two share one."""
    names = [Path(p).stem for p in paths]
    if len(set(names)) < len(names):  # same file name in two folders: say which is which
        names = [f"{n} ({'ab'[k]})" for k, n in enumerate(names)]
    return names
