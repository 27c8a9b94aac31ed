"""Run the cells of a grid on an executor, writing each finished cell as it completes."""

from __future__ import annotations

import logging
import math
import sys
import time
from collections import deque
from dataclasses import dataclass

from .cell import crashed_record, run_cell
from .grid import Cell
from .store import Store

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunStats:
    """What a run did: cells in the grid, already done, run now, crashed; wall seconds;
    the sum of the cells' own seconds, plan and trials (utilisation = busy / (wall x slots))."""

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
            f"plans/min; the cells' own time {self.busy_seconds:.1f} s, utilisation {self.utilisation:.1%} of "
            f"{self.slots} slot(s)); {self.skipped} already done, {self.crashed} crashed"
        )


class Progress:
    """Done / running / failed over the grid, with an ETA: a tqdm bar on a terminal's
    stderr, otherwise a line every ``LOG_SECONDS`` at INFO on the ``planner.lab.sweep.run``
    logger (a log file stays readable; the command line shows them on stderr)."""

    LOG_SECONDS = 15.0

    def __init__(self, total: int, done: int) -> None:
        self.total, self.done, self.running, self.failed = total, done, 0, 0
        self.start_done, self.t0, self.last = done, time.perf_counter(), 0.0
        self.bar = None
        if sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=done, desc="sweep", unit="plan", file=sys.stderr, dynamic_ncols=True)

    def update(self, finished: int, running: int, failed: int) -> None:
        self.done += finished
        self.running, self.failed = running, failed
        if self.bar is not None:
            self.bar.set_postfix_str(f"running {running}, failed {failed}", refresh=False)
            self.bar.update(finished)
            return
        now = time.perf_counter() - self.t0
        if now - self.last >= self.LOG_SECONDS or self.done == self.total:
            self.last = now
            rate = (self.done - self.start_done) / now if now > 0 else 0.0
            eta = f"{(self.total - self.done) / rate:.0f} s" if rate > 0 else "?"
            log.info(
                "sweep: %d/%d done, %d running, %d failed; elapsed %.0f s, ETA %s",
                *(self.done, self.total, running, failed, now, eta),
            )

    def say(self, message: str) -> None:
        if self.bar is not None:
            self.bar.write(message, file=sys.stderr)
        else:
            log.info(message)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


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
    bar = Progress(len(cells), skipped) if progress else None
    try:
        finished = 0
        while todo or inflight:
            while todo and len(inflight) < executor.window:
                cell = todo.popleft()
                inflight[executor.submit(fn, cell)] = cell
            if bar is not None:
                bar.update(finished, min(len(inflight), executor.slots), failed)
            finished = 0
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
                if row["status"] != "crashed":  # a cell's own time: its plan and its trials
                    trial = row.get("trial_seconds", math.nan)
                    busy += float(row["seconds"]) + (float(trial) if math.isfinite(trial) else 0.0)
                if row["status"] != "success":
                    failed += 1
                    crashed += row["status"] == "crashed"
                    if bar is not None:
                        bar.say(f"{cell.key}: {row['status']}: {row['reason'][:200]}")
                finished += 1
        if bar is not None:
            bar.update(finished, 0, failed)
    finally:
        if bar is not None:
            bar.close()
    return RunStats(
        len(cells), skipped, ran, crashed, time.perf_counter() - t0, busy, executor.slots, executor.describe()
    )
