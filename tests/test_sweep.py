"""Sweeps (``planner sweep``, ``test3``, ``survey``): grids refused before any work, the same
rows on every executor, crashes as rows, a killed worker or Ctrl-C loses only the plans in
flight, and a resumed sweep gives the uninterrupted one's table."""

import json
import logging
import math
import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import default_sigint

from planner.errors import SweepError, SweepFileError
from planner.lab.presets.survey import survey_row
from planner.lab.stats import bootstrap_median, bootstrap_ratio, wilson
from planner.lab.sweep import (
    Cell,
    Store,
    execute,
    group_records,
    make_grid,
    parse_seeds,
    parse_values,
    read_table,
    run_sweep,
)
from planner.lab.sweep.cell import COLUMNS, TIME_COLUMNS, run_cell
from planner.lab.sweep.executors import (
    QUIET_WORKERS,
    WORKER_THREADS,
    DaskExecutor,
    LocalExecutor,
    SerialExecutor,
    noisy,
)

#: A 2 x 2 grid of quick plans: the turn scenario, two seeds, nominal and robust.
GRID = dict(scenario_names=["turn"], seeds=(0, 1), e_max=(0.0, 10.0))


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "planner", *args], capture_output=True, text=True, timeout=timeout)


def untimed(rows):
    """Rows without their measured times; NaN (no value) as a string, so that rows compare."""
    return [
        {k: "nan" if isinstance(v, float) and math.isnan(v) else v for k, v in r.items() if k not in TIME_COLUMNS}
        for r in rows
    ]


# -- the grid ----------------------------------------------------------------------------------
def test_parse_seeds_and_values():
    assert parse_seeds("0-3") == (0, 1, 2, 3)
    assert parse_seeds("5, 0-1,1") == (5, 0, 1)
    assert parse_values("0,4,scenario,4", "--e-max", positive=False) == (0.0, 4.0, "scenario")
    for text in ("3-1", "-1", "a", ""):
        with pytest.raises(SweepError, match="--seeds"):
            parse_seeds(text)
    with pytest.raises(SweepError, match="--mu"):
        parse_values("0", "--mu", positive=True)
    with pytest.raises(SweepError, match="--e-max"):
        parse_values("-1", "--e-max", positive=False)


def test_grid_order_keys_and_own_values():
    cells = make_grid(["turn", "rubble"], (0, 1), e_max=(0.0, "scenario"), mu=("scenario", 0.4))
    assert len(cells) == 2 * 2 * 2 * 2 and len({c.key for c in cells}) == len(cells)
    assert cells[0].scenario == "turn" and cells[-1].scenario == "rubble"
    rubble_e = {c.e_max for c in cells if c.scenario == "rubble"}
    assert rubble_e == {0.0, 12.0}  # the rubble's own e_max
    assert {c.mu for c in cells} == {None, 0.4}
    scenario = next(c for c in cells if c.mu == 0.4 and c.scenario == "turn").load_scenario()
    assert all(s.mu == 0.4 for s in scenario.surfaces)


def test_a_cell_plans_for_its_robot():
    """The robot is a setting of the cell: in its key (unless it is the default, so the keys
    of earlier sweeps stand), in its row, and the worker plans for it."""
    (default,) = make_grid(["turn"], (0,), e_max=(0.0,))
    (g1,) = make_grid(["turn"], (0,), e_max=(0.0,), robots=("unitree-g1",))
    assert default.key == "turn_s0_e0_muscenario_sv" and default.settings()["robot"] == "hrp2-like-talos"
    assert g1.key == "turn_s0_e0_muscenario_sv_runitree-g1" and g1.settings()["robot"] == "unitree-g1"
    record = run_cell(g1)
    assert record["row"]["status"] == "success", record["row"]["reason"]
    assert record["row"]["robot"] == "unitree-g1" and record["plan"]["robot"]["name"] == "unitree-g1"
    assert set(record["row"]) == set(COLUMNS)


def test_the_robot_is_a_grid_axis():
    # robots outermost, each its own group (the default's label unchanged), and a
    # quadruped's cell plans and checks
    cells = make_grid(["turn"], (0, 1), e_max=(0.0,), robots=("hrp2-like-talos", "hyq"))
    assert [(c.robot, c.seed) for c in cells] == [
        ("hrp2-like-talos", 0),
        ("hrp2-like-talos", 1),
        ("hyq", 0),
        ("hyq", 1),
    ]
    assert len({c.key for c in cells}) == 4
    rows = [{"row": {**c.settings(), "scenario": c.scenario}} for c in cells]
    assert list(group_records(rows)) == [("turn", "scenario", "sv", 0.0), ("turn [hyq]", "scenario", "sv", 0.0)]
    record = run_cell(cells[2])
    assert record["row"]["status"] == "success" and record["row"]["checked"], record["row"]["reason"]
    with pytest.raises(SweepError, match="unknown robot 'nobody'"):
        make_grid(["turn"], (0,), robots=("hyq", "nobody"))
    with pytest.raises(SweepError, match="tuple of robot names"):
        make_grid(["turn"], (0,), robots="hyq")


def test_a_scenario_file_travels_in_the_cell(tmp_path):
    import scenarios

    path = scenarios.load("turn").save(tmp_path / "my turn.json")
    (cell,) = make_grid([str(path)], (0,), e_max=(0.0,))
    assert cell.scenario.startswith("my_turn-") and cell.source == str(path)
    path.unlink()  # a worker elsewhere has no copy of the file
    assert cell.load_scenario().to_dict() == scenarios.load("turn").to_dict()


@pytest.mark.parametrize(
    "args, words",
    [
        (["sweep", "nowhere", "--seeds", "0-1"], ["unknown scenario", "nowhere"]),
        (["sweep", "turn", "--e-max", "0,-4"], ["--e-max", "-4"]),
        (["sweep", "turn", "--seeds", "5-2"], ["--seeds", "empty"]),
        (["sweep", "turn", "--mu", "0"], ["--mu", "> 0"]),
        (["sweep", "turn", "--methods", "sv,nope"], ["--methods", "nope", "available"]),
        (["sweep", "turn", "--robot", "nobody"], ["--robot", "nobody", "available", "unitree-g1"]),
        (["test3", "--seeds", "x"], ["--seeds", "expected integers"]),
        (["sweep", "turn", "--jobs", "2", "--dask-local", "2"], ["not allowed with"]),
    ],
)
def test_a_bad_grid_is_refused_before_any_work(tmp_path, args, words):
    out = cli(*args, "--out", str(tmp_path / "out"))
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2 and len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert all(w in lines[0] for w in words), lines[0]
    assert not (tmp_path / "out" / "rows").exists()


# -- executors ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def local_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    executor = LocalExecutor(2)
    try:
        records, _, stats, _ = run_sweep(make_grid(**GRID), out, executor, progress=False, figures=False)
    finally:
        executor.close()
    assert stats.ran == 4 and stats.crashed == 0
    return out, [r["row"] for r in records]


def test_the_rows_are_whole_and_every_plan_is_a_file(local_rows):
    out, rows = local_rows
    assert [set(r) for r in rows] == [set(COLUMNS)] * 4
    assert all(r["status"] == "success" and r["checked"] for r in rows)
    assert all(r["robustness_min"] >= 10.0 for r in rows if r["e_max"] == 10.0)
    table = read_table(out / "runs.csv")
    assert [r["key"] for r in table] == [c.key for c in make_grid(**GRID)]
    pq = pytest.importorskip("pyarrow.parquet")
    parquet = pq.read_table(out / "runs.parquet").to_pylist()
    assert [r["key"] for r in parquet] == [r["key"] for r in table]
    assert [r["states"] for r in parquet] == [r["states"] for r in rows]
    from planner.plan import Plan

    plan = Plan.load(out / "plans" / f"{rows[0]['key']}.json")
    assert len(plan.states) == rows[0]["states"]


@pytest.mark.slow  # a LocalCluster's start and the remote checks: 10-20 s of the quick suite
def test_dask_local_cluster_gives_the_local_rows(local_rows, tmp_path):
    pytest.importorskip("distributed")
    _, rows = local_rows
    executor = DaskExecutor(local_workers=2)
    try:
        assert executor.cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        records, _, stats, _ = run_sweep(make_grid(**GRID), tmp_path, executor, progress=False, figures=False)
        crashed = execute(
            (Cell("turn", 0, 0.0, None, "no_such_method"),), executor, Store(tmp_path / "bad"), progress=False
        )
        # the same workers through --scheduler: quiet, no warning; with Dask's profiler
        # switched on in them, one warning per worker, naming it and the setting
        address = executor.cluster.scheduler_address
        remote = DaskExecutor(scheduler=address)
        remote.close()
        assert remote.warnings == ()
        executor.client.run(_profiler_on)
        remote = DaskExecutor(scheduler=address)
        remote.close()
        workers = sorted(executor.client.nthreads())
        assert len(remote.warnings) == len(workers) == 2
        for worker, line in zip(workers, remote.warnings, strict=True):
            assert worker in line and "distributed.worker.profile.enabled" in line
    finally:
        executor.close()
    assert stats.ran == 4 and stats.slots == 2
    assert untimed([r["row"] for r in records]) == untimed(rows)
    assert crashed.crashed == 1
    (row,) = read_rows(tmp_path / "bad")
    assert row["status"] == "crashed" and "no_such_method" in row["reason"]


def _profiler_on() -> None:
    """(Run on a Dask worker.) Dask's statistical profiler on, as its defaults have it."""
    import dask

    dask.config.set({"distributed.worker.profile.enabled": True})


def test_local_workers_run_one_blas_thread_and_keep_a_users_setting(monkeypatch):
    """The spawned workers see WORKER_THREADS (a value the user set wins); this process's
    environment is as it was once the executor is closed."""
    for name in WORKER_THREADS:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("MKL_NUM_THREADS", "3")
    executor = LocalExecutor(1)
    try:
        seen = {name: executor.submit(os.getenv, name).result(timeout=120) for name in WORKER_THREADS}
    finally:
        executor.close()
    assert seen == {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "3"}
    assert "OMP_NUM_THREADS" not in os.environ and os.environ["MKL_NUM_THREADS"] == "3"


def test_noisy_names_the_diagnostics_that_cost_plan_time():
    assert noisy(dict(QUIET_WORKERS)) == []
    assert noisy({}) == ["the statistical profiler on (distributed.worker.profile.enabled)"]
    loud = {**QUIET_WORKERS, "distributed.worker.profile.enabled": True, "distributed.admin.tick.interval": "20ms"}
    loud = noisy(loud)
    assert len(loud) == 2 and "20ms" in loud[1]
    assert noisy({**QUIET_WORKERS, "distributed.worker.profile.enabled": "False"}) == []


def read_rows(folder):
    return [json.loads(p.read_text())["row"] for p in sorted((folder / "rows").glob("*.json"))]


def test_a_task_that_raises_is_a_crashed_row_and_the_sweep_goes_on(tmp_path, local_rows, caplog):
    _, rows = local_rows
    cells = (Cell("turn", 0, 0.0, None, "no_such_method"), *make_grid(**GRID)[:1])
    with caplog.at_level(logging.INFO, logger="planner.lab.sweep"):
        stats = execute(cells, SerialExecutor(), Store(tmp_path), progress=True)
    assert (stats.ran, stats.crashed) == (2, 1)
    err = [r.getMessage() for r in caplog.records if r.name.startswith("planner.lab.sweep")]  # not a terminal: lines
    assert any(line.startswith(f"{cells[0].key}: crashed:") and "no_such_method" in line for line in err), err
    assert err[-1].startswith("sweep: 2/2 done, 0 running, 1 failed"), err
    store = Store(tmp_path)
    bad, good = store.read(cells[0])["row"], store.read(cells[1])["row"]
    assert bad["status"] == "crashed" and "no_such_method" in bad["reason"] and bad["states"] == 0
    assert untimed([good]) == untimed(rows[:1])
    assert survey_row([store.read(cells[0])])["success"] == 0
    # a crashed cell is not done: the next run tries it again, and only it
    again = execute(cells, SerialExecutor(), store, progress=False)
    assert (again.skipped, again.ran, again.crashed) == (1, 1, 1)


def _exit_on_seed_1(cell):
    """A task whose worker process dies (seed 1) or plans normally."""
    if cell.seed == 1:
        os._exit(3)
    return run_cell(cell)


@pytest.mark.slow
def test_a_killed_local_worker_loses_only_the_plans_in_flight(tmp_path, local_rows):
    _, rows = local_rows
    cells = make_grid(**GRID)  # seed 1 is cells 1 and 3
    executor = LocalExecutor(1)  # one process: the plan in flight is the one that dies
    try:
        stats = execute(cells, executor, Store(tmp_path), fn=_exit_on_seed_1, progress=False)
    finally:
        executor.close()
    store = Store(tmp_path)
    status = [store.read(c)["row"]["status"] for c in cells]
    assert status == ["success", "crashed", "success", "crashed"] and stats.crashed == 2
    assert "BrokenProcessPool" in store.read(cells[1])["row"]["reason"]
    assert untimed([store.read(cells[k])["row"] for k in (0, 2)]) == untimed([rows[0], rows[2]])


# -- files ---------------------------------------------------------------------------------
def test_a_row_file_is_read_back_with_validation(tmp_path, local_rows):
    out, _ = local_rows
    cells = make_grid(**GRID)
    store = Store(out)
    path = store.row_path(cells[0])
    other = tmp_path / "rows" / path.name
    other.parent.mkdir()
    doc = json.loads(path.read_text())
    doc["row"]["seed"] = 7
    other.write_text(json.dumps(doc))
    with pytest.raises(SweepFileError, match="another cell"):
        Store(tmp_path).read(cells[0])
    other.write_text("{")
    with pytest.raises(SweepFileError, match=str(other.name)):
        Store(tmp_path).read(cells[0])
    # a row written before the robot was a setting reads back as the default robot's
    doc["row"]["seed"] = cells[0].seed
    del doc["row"]["robot"]
    other.write_text(json.dumps(doc))
    plan = Store(tmp_path).plan_path(cells[0])
    plan.parent.mkdir(parents=True, exist_ok=True)
    if store.plan_path(cells[0]).exists():  # a success row needs its plan beside it
        plan.write_bytes(store.plan_path(cells[0]).read_bytes())
    assert Store(tmp_path).read(cells[0])["row"]["robot"] == "hrp2-like-talos"
    del doc["row"]["status"]
    other.write_text(json.dumps(doc))
    with pytest.raises(SweepFileError, match="columns"):
        Store(tmp_path).read(cells[0])


@pytest.mark.slow
def test_an_interrupted_sweep_resumed_gives_the_uninterrupted_table(tmp_path):
    args = ["sweep", "turn", "--seeds", "0-3", "--e-max", "0", "--jobs", "1"]
    whole = cli(*args, "--out", str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr
    cut = tmp_path / "cut"
    proc = subprocess.Popen(
        [sys.executable, "-m", "planner", *args, "--out", str(cut)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 240
    while not list((cut / "rows").glob("*.json")) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err.decode()
    assert "interrupted" in err.decode()
    finished = len(list((cut / "rows").glob("*.json")))
    assert 1 <= finished < 4 and not (cut / "runs.csv").exists()
    assert not list(cut.rglob("*.tmp"))  # nothing half-written
    resumed = cli(*args, "--out", str(cut))
    assert resumed.returncode == 0, resumed.stderr
    assert f"{finished} already done" in resumed.stdout
    assert untimed(read_table(cut / "runs.csv")) == untimed(read_table(tmp_path / "whole" / "runs.csv"))


# -- intervals -------------------------------------------------------------------------------------
def test_wilson_matches_published_values():
    # Brown, Cai & DasGupta (2001), and Newcombe (1998) table I: 95 % Wilson intervals
    p, lo, hi = wilson(5, 10)
    assert (round(lo, 4), round(hi, 4)) == (0.2366, 0.7634)
    p, lo, hi = wilson(0, 10)
    assert lo == 0.0 and round(hi, 4) == 0.2775
    p, lo, hi = wilson(81, 263)  # Newcombe's example: 0.2553 to 0.3662
    assert (round(lo, 4), round(hi, 4)) == (0.2553, 0.3662)
    assert all(math.isnan(x) for x in wilson(0, 0))


def test_bootstrap_intervals_are_seeded_and_hold_the_estimate():
    values = [1.0, 2.0, 2.5, 3.0, 10.0, 4.0, 2.2]
    a, b = bootstrap_median(values), bootstrap_median(values)
    assert a == b and a[1] <= a[0] <= a[2] and a[0] == 2.5
    r = bootstrap_ratio([0, 1, 0, 2], [4, 4, 5, 4])
    assert r[0] == pytest.approx(3 / 17) and r[1] <= r[0] <= r[2]
    assert math.isnan(bootstrap_ratio([0, 0], [0, 0])[0])


# -- simulated trials in the table -------------------------------------------------------------
@pytest.mark.slow
def test_a_sweep_with_trials_fills_the_trial_columns(tmp_path, local_rows):
    from planner.lab.sweep.cell import TRIAL_COLUMNS
    from planner.lab.trial import results

    cells = make_grid(["turn"], (0,), e_max=(0.0,), trials=1)
    assert cells[0].key == "turn_s0_e0_muscenario_sv_t1" and cells[0].settings()["trials"] == 1
    records, summaries, _, _ = run_sweep(cells, tmp_path, SerialExecutor(), progress=False, figures=False)
    row = records[0]["row"]
    assert row["status"] == "success" and row["trials"] == 1 and row["trial_e_ref"] == 10.0
    for f in ("0", "0.5", "1", "1.5"):
        assert 0.0 <= row[f"trial_plan_x{f}"] <= row[f"trial_mean_x{f}"] <= 1.0
    assert row["trial_mean_x0"] == 1.0  # every state of a successful plan holds without errors
    (res,) = results.load(Store(tmp_path).trials_path(cells[0]))
    assert len(res.states) == row["states"] and res.levels == (0.0, 5.0, 10.0, 15.0)
    assert float(res.plan_survival()[2]) == row["trial_plan_x1"]
    (summary,) = summaries.values()
    assert summary["trial_plans_x1"] == 1 and summary["trial_plan_survival_x1"] == row["trial_plan_x1"]
    with pytest.raises(SweepError, match="--trials"):
        make_grid(["turn"], (0,), trials=-1)
    # a row written before the trial columns existed reads back with them empty
    out, _ = local_rows
    cell = make_grid(**GRID)[0]
    doc = json.loads(Store(out).row_path(cell).read_text())
    for k in ("trials", *TRIAL_COLUMNS):
        del doc["row"][k]
    old = Store(tmp_path / "old")
    old.rows.mkdir(parents=True)
    old.row_path(cell).write_text(json.dumps(doc))
    old.plan_path(cell).parent.mkdir()
    old.plan_path(cell).write_text("{}")
    back = old.read(cell)["row"]
    assert back["trials"] == 0 and all(math.isnan(back[k]) for k in TRIAL_COLUMNS)
