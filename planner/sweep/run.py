"""Run the cells of a grid on an executor, writing each finished cell as it completes."""

from __future__ import annotations

import sys
import time
from collections import deque
from dataclasses import dataclass

from .cell import crashed_record, run_cell
from .grid import Cell
from .store import Store


@dataclass(frozen=True)
class RunStats:
    """What a run did: cells in the grid, already done, run now, crashed; wall seconds;
    the sum of the plans' own seconds (utilisation = busy / (wall x slots))."""

    cells: int
    skipped: int
    ran: int
    crashed: int
    wall_seconds: float
    busy_seconds: float
    slots: int
    executor: str

    @property
    def plans_per_minute(self) -> float:
        return 60.0 * self.ran / self.wall_seconds if self.wall_seconds > 0 else float("nan")

    @property
    def utilisation(self) -> float:
        return self.busy_seconds / (self.wall_seconds * self.slots) if self.wall_seconds > 0 else float("nan")

    def line(self) -> str:
        return (
            f"{self.ran} plan(s) run on {self.executor} in {self.wall_seconds:.1f} s ({self.plans_per_minute:.1f} "
            f"plans/min; the plans' own time {self.busy_seconds:.1f} s, utilisation {self.utilisation:.1%} of "
            f"{self.slots} slot(s)); {self.skipped} already done, {self.crashed} crashed"
        )


def _bar(total: int, done: int):
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=done,
        desc="sweep",
        unit="plan",
        file=sys.stderr,
        dynamic_ncols=True,
        mininterval=0.5 if sys.stderr.isatty() else 15.0,  # a log line every 15 s when not a terminal
    )


def execute(cells: tuple[Cell, ...], executor, store: Store, fn=run_cell, progress: bool = True) -> RunStats:
    """Run every cell of ``cells`` not yet in ``store`` on ``executor``.

    Each finished cell is written to ``store`` at once (its plan, then its row), so that
    Ctrl-C or a dead worker loses at most the cells in flight; a cell whose task raises
    becomes a "crashed" row carrying the exception's message. A progress bar on stderr
    counts done / running / failed with an ETA; failures and crashes are named as they come.
    The caller closes the executor (which cancels the cells in flight after Ctrl-C).
    """
    t0 = time.perf_counter()
    done = store.done(cells)
    todo = deque(c for c in cells if c.key not in done)
    skipped = len(cells) - len(todo)
    inflight: dict = {}
    ran = crashed = failed = 0
    busy = 0.0
    bar = _bar(len(cells), skipped) if progress else None
    try:
        while todo or inflight:
            while todo and len(inflight) < executor.window:
                cell = todo.popleft()
                inflight[executor.submit(fn, cell)] = cell
            if bar is not None:
                bar.set_postfix_str(f"running {min(len(inflight), executor.slots)}, failed {failed}", refresh=False)
            for future in executor.wait(inflight, timeout=1.0):
                cell = inflight.pop(future)
                try:
                    record = future.result()
                except Exception as exc:  # noqa: BLE001 (a task's failure is a row, not the end of the sweep)
                    executor.restart_if_broken(exc)
                    record = crashed_record(cell, exc)
                store.write(cell, record)
                row = record["row"]
                ran += 1
                busy += 0.0 if row["status"] == "crashed" else float(row["seconds"])
                if row["status"] != "success":
                    failed += 1
                    crashed += row["status"] == "crashed"
                    if bar is not None:
                        bar.write(f"{cell.key}: {row['status']}: {row['reason'][:200]}", file=sys.stderr)
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return RunStats(
        len(cells), skipped, ran, crashed, time.perf_counter() - t0, busy, executor.slots, executor.describe()
    )
