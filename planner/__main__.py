"""``python -m planner plan | check | view | report | sweep | test3 | survey | trial`` (:mod:`planner.cli`)."""

from equilibrium.cli import run

from .cli import PROG, main

__all__ = ["PROG", "main", "run"]

if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
