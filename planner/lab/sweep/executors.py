"""Where the cells of a sweep run: in this process, in local processes, or on Dask.

Every executor has the same small interface, used by :func:`planner.lab.sweep.run.execute`:
``slots`` (cells that run at once), ``window`` (cells kept submitted), ``submit(fn, cell)``
(a future), ``wait(futures, timeout)`` (the finished ones), ``restart_if_broken(exc)``
and ``close()``. Scheduling is the executor's own (``concurrent.futures`` or Dask
distributed); nothing here is a scheduler or a queue of its own.

- :class:`SerialExecutor`: in the calling process (``--jobs 1``), for debugging.
- :class:`LocalExecutor`: a ``concurrent.futures.ProcessPoolExecutor`` of fresh (spawned)
  processes. A killed worker breaks the pool: its cells in flight become "crashed" rows
  (retried when the sweep is run again) and a new pool runs the rest.
- :class:`DaskExecutor`: a Dask distributed ``Client``, on an existing scheduler
  (``--scheduler tcp://host:8786``) or on a ``LocalCluster`` of N worker processes with
  one thread each (``--dask-local N``), bound to 127.0.0.1. A worker process loads the
  robot once (``robots.load_robot`` is cached per process), not once per task. A
  worker that dies is replaced by Dask, which reruns its task elsewhere; a task whose
  workers keep dying becomes a "crashed" row (``KilledWorker``) once Dask has retried it
  ``allowed-failures`` times (3 by default).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
from collections.abc import Callable

from ...errors import SweepError

DASK_HINT = "install Dask distributed: pip install -e '.[sweep]' (or pip install 'dask[distributed]')"

#: Dask worker diagnostics that cost a plan time: the statistical profiler (every 10 ms) and
#: the event-loop tick (20 ms) take the GIL from the planning thread. Measured here, one
#: worker with a core to spare, 14 rubble plans twice: the plans' own time 22-24 s with
#: Dask's defaults, 18.5-19.0 s with these, 18-19 s in a plain process. Set for the
#: LocalCluster's workers; for ``dask worker`` see docs/test3.md (environment variables).
QUIET_WORKERS = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "5s",
}


def _worker_diagnostics() -> dict:
    """(Run on a Dask worker.) The settings of :data:`QUIET_WORKERS` as that worker has them."""
    import dask

    return {name: dask.config.get(name, None) for name in QUIET_WORKERS}


def noisy(settings: dict) -> list[str]:
    """The diagnostics of a worker's ``settings`` (:func:`_worker_diagnostics`) that cost
    its plans time: the statistical profiler on, or an event-loop tick under 1 s."""
    out = []
    if settings.get("distributed.worker.profile.enabled", True) not in (False, "False", "false", 0):
        out.append("the statistical profiler on (distributed.worker.profile.enabled)")
    tick = settings.get("distributed.admin.tick.interval")
    if tick is not None:
        import dask.utils

        if dask.utils.parse_timedelta(tick) < 1.0:
            out.append(f"an event-loop tick of {tick} (distributed.admin.tick.interval)")
    return out


class SerialExecutor:
    """Runs each cell in this process when it is submitted."""

    name = "serial"
    slots = 1
    window = 1
    warnings: tuple[str, ...] = ()

    def submit(self, fn: Callable, cell) -> cf.Future:
        future: cf.Future = cf.Future()
        try:
            future.set_result(fn(cell))
        except Exception as exc:  # noqa: BLE001 (the driver makes it a crashed row)
            future.set_exception(exc)
        return future

    def wait(self, futures, timeout: float) -> set:
        return set(futures)

    def restart_if_broken(self, exc: BaseException) -> bool:
        return False

    def close(self) -> None:
        pass

    def describe(self) -> str:
        return "this process"


#: The BLAS and OpenMP thread pools of a worker process: one thread each, as Dask's nanny
#: sets them (a plan is single-threaded Python over small matrices; two workers on two
#: cores with an OpenBLAS pool of two threads each oversubscribe them), so that local and
#: Dask workers run alike. Its effect on throughput is not measured: 40 stones plans on
#: 2 local processes gave 53.5-94.1 plans/min over six runs in one hour either way (the
#: machine's speed varied 2x). A value the user set is kept.
WORKER_THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


class LocalExecutor:
    """``workers`` spawned processes (``concurrent.futures``), their BLAS pools one thread
    each (:data:`WORKER_THREADS`: the spawned processes take this process's environment,
    which the executor sets while it lives)."""

    name = "local"
    warnings: tuple[str, ...] = ()

    def __init__(self, workers: int) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise SweepError(f"--jobs: expected an integer >= 1, got {workers!r}")
        self.slots = self.window = workers
        self._set = {k: v for k, v in WORKER_THREADS.items() if k not in os.environ}
        os.environ.update(self._set)
        self._pool = self._new_pool()

    def _new_pool(self) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=self.slots, mp_context=multiprocessing.get_context("spawn"))

    def submit(self, fn: Callable, cell) -> cf.Future:
        return self._pool.submit(fn, cell)

    def wait(self, futures, timeout: float) -> set:
        done, _ = cf.wait(list(futures), timeout=timeout, return_when=cf.FIRST_COMPLETED)
        return done

    def restart_if_broken(self, exc: BaseException) -> bool:
        """After a worker process died (``BrokenProcessPool``), start a new pool."""
        if not isinstance(exc, cf.process.BrokenProcessPool):
            return False
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()
        return True

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
        for name in self._set:
            os.environ.pop(name, None)
        self._set = {}

    def describe(self) -> str:
        return f"{self.slots} local process(es)"


class DaskExecutor:
    """A Dask distributed client: an existing scheduler, or a LocalCluster of N processes.

    Args:
        scheduler: the scheduler's address (``tcp://host:8786``), or None.
        local_workers: start a LocalCluster of this many worker processes (one thread
            each: a plan is single-threaded Python), or None.
        dashboard: the LocalCluster's dashboard address (``127.0.0.1:8787``); None (the
            default) starts none. It binds where it is told: keep 127.0.0.1 unless the
            machine is yours.
    """

    name = "dask"

    def __init__(self, scheduler: str | None = None, local_workers: int | None = None, dashboard: str | None = None):
        if (scheduler is None) == (local_workers is None):
            raise SweepError("Dask: give either a scheduler address or a number of local workers")
        try:
            import distributed
        except ImportError:
            raise SweepError(f"Dask distributed is not installed: {DASK_HINT}") from None
        self._distributed = distributed
        self.cluster = None
        #: what the user should know about the workers (a remote worker's noisy diagnostics)
        self.warnings: tuple[str, ...] = ()
        if local_workers is not None:
            if isinstance(local_workers, bool) or not isinstance(local_workers, int) or local_workers < 1:
                raise SweepError(f"--dask-local: expected an integer >= 1, got {local_workers!r}")
            import dask

            with dask.config.set(QUIET_WORKERS):  # the workers take the configuration at their start
                self.cluster = distributed.LocalCluster(
                    n_workers=local_workers,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=dashboard,
                )
            self.client = distributed.Client(self.cluster)
        else:
            try:
                self.client = distributed.Client(scheduler, timeout="15s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise SweepError(f"--scheduler {scheduler}: cannot reach the Dask scheduler ({exc})") from None
            try:
                self.client.wait_for_workers(1, timeout=60)
            except TimeoutError:
                self.client.close()
                raise SweepError(f"--scheduler {scheduler}: no worker joined within 60 s") from None
            self.warnings = self._check_workers()

    def _check_workers(self) -> tuple[str, ...]:
        """One line per worker of the scheduler whose diagnostics cost plans time (:func:`noisy`:
        with Dask's defaults, plans ran 19-27 % slower than in plain processes here)."""
        out = []
        for address, settings in sorted(self.client.run(_worker_diagnostics).items()):
            costly = noisy(settings)
            if costly:
                out.append(
                    f"Dask worker {address} runs with {' and '.join(costly)}: plans take up to a quarter "
                    "longer; start the workers with DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False "
                    "DASK_DISTRIBUTED__ADMIN__TICK__INTERVAL=1s (docs/test3.md)"
                )
        return tuple(out)

    @property
    def slots(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    @property
    def window(self) -> int:
        return 2 * self.slots  # a queued cell per thread hides the scheduler's round trip

    def submit(self, fn: Callable, cell):
        return self.client.submit(fn, cell, key=f"{fn.__name__}-{cell.key}", pure=False, retries=0)

    def wait(self, futures, timeout: float) -> set:
        try:
            done, _ = self._distributed.wait(list(futures), timeout=timeout, return_when="FIRST_COMPLETED")
        except TimeoutError:
            return set()
        return set(done)

    def restart_if_broken(self, exc: BaseException) -> bool:
        return False  # Dask replaces dead workers itself

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def describe(self) -> str:
        where = "a LocalCluster" if self.cluster is not None else f"the scheduler {self.client.scheduler.address}"
        return f"Dask, {self.slots} worker thread(s) on {where}"
