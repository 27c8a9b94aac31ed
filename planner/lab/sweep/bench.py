"""Throughput of the sweep executors, side by side on one grid (run by hand, prints a table).

``python -m planner.lab.sweep.bench --scenario rubble --seeds 0-19`` plans the same grid
(the scenario at e_max 0 and at its own e_max) from scratch on one and two local
processes and on a one- and a two-worker Dask LocalCluster (when Dask is installed), one
after the other, and prints per executor: wall time, plans per minute, the plans' own time, and
the overhead per plan, i.e. the slot time not spent planning
(``wall x slots / plans - mean plan time``: start-up, transfers, writing, the idle tail).
It also checks that every executor gave the same rows (times aside).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from . import OWN, make_grid, parse_seeds, run_sweep
from .cell import TIME_COLUMNS
from .executors import DaskExecutor, LocalExecutor
from .store import _encode


def _executors(dask: bool):
    yield "1 local process", 1, lambda: LocalExecutor(1)
    yield "2 local processes", 2, lambda: LocalExecutor(2)
    if dask:
        yield "Dask LocalCluster, 1 worker", 1, lambda: DaskExecutor(local_workers=1)
        yield "Dask LocalCluster, 2 workers", 2, lambda: DaskExecutor(local_workers=2)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m planner.lab.sweep.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="rubble")
    parser.add_argument("--seeds", default="0-19", help="seeds (default 0-19: 40 plans)")
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args(argv)
    cells = make_grid([args.scenario], parse_seeds(args.seeds), e_max=(0.0, OWN))
    results = []
    for label, workers, make in _executors(dask=not args.no_dask):
        with tempfile.TemporaryDirectory() as tmp:
            executor = make()
            try:
                records, _, stats, _ = run_sweep(cells, Path(tmp), executor, figures=False)
            finally:
                executor.close()
        # as the store writes them: NaN (no value, e.g. no trial) equal to itself
        rows = [{k: _encode(v) for k, v in r["row"].items() if k not in TIME_COLUMNS} for r in records]
        results.append((label, workers, stats, rows))
        print(stats.line(), flush=True)
    print(f"\n{len(cells)} plans ({args.scenario}, seeds {args.seeds}, e_max 0 and the scenario's)")
    print(f"{'executor':30s} {'wall s':>7s} {'plans/min':>9s} {'mean plan s':>11s} {'overhead/plan s':>15s} {'%':>6s}")
    for label, _, stats, _ in results:
        mean = stats.busy_seconds / stats.ran
        overhead = stats.wall_seconds * stats.slots / stats.ran - mean
        print(
            f"{label:30s} {stats.wall_seconds:7.1f} {stats.plans_per_minute:9.1f} {mean:11.2f} "
            f"{overhead:15.3f} {100 * overhead / mean:5.1f}%"
        )
    local = {w: st for label, w, st, _ in results if not label.startswith("Dask")}
    for label, workers, dask, _ in results:
        if label.startswith("Dask"):  # against the same number of plain processes
            base = local[workers]
            extra = (dask.wall_seconds - base.wall_seconds) * workers / dask.ran
            mean = base.busy_seconds / base.ran
            print(
                f"Dask's cost per plan, {workers} worker(s) against {workers} local process(es): "
                f"{extra:.3f} s ({100 * extra / mean:.1f} % of a plan); the plans' own time "
                f"{dask.busy_seconds:.1f} s against {base.busy_seconds:.1f} s"
            )
    same = all(rows == results[0][3] for _, _, _, rows in results)
    print(f"same rows on every executor (times aside): {same}")
    first_label, first = results[0][0], {r["key"]: r for r in results[0][3]}
    for label, _, _, rows in results[1:]:  # where they differ: the cell, the columns, both values
        for row in rows:
            ref = first.get(row["key"], {})
            diff = {k: (ref.get(k), v) for k, v in row.items() if ref.get(k) != v}
            if diff:
                print(f"  {row['key']}: {label} differs from {first_label}: {diff}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
