"""``planner sweep``: Test 3 as statistics over a grid of scenarios, seeds, e_max, mu, methods.

Stages, one module each: :mod:`.grid` (the cells, validated before any work),
:mod:`.cell` (plan one cell in a worker, its row), :mod:`.executors` (this process, local
processes, Dask), :mod:`.run` (submit, collect, write each cell as it finishes),
:mod:`.store` (the files, resumable), :mod:`.stats` (intervals, group summaries) and
:mod:`.figures` (PNG).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

from robots import DEFAULT_ROBOT
from scenarios.files import write_text_atomic

from .grid import OWN, Cell, make_grid, parse_seeds, parse_values
from .run import RunStats, execute
from .stats import summarise
from .store import Store, read_table

__all__ = [
    "OWN",
    "Cell",
    "RunStats",
    "Store",
    "execute",
    "group_label",
    "group_records",
    "make_grid",
    "parse_seeds",
    "parse_values",
    "read_table",
    "run_sweep",
    "summarise",
    "summary_table",
]


def group_label(scenario: str, robot: str) -> str:
    """A group's scenario column: the scenario, with the robot in brackets when it is not
    the default (``rubble [hyq]``)."""
    return scenario if robot == DEFAULT_ROBOT else f"{scenario} [{robot}]"


def group_key(row: dict) -> tuple:
    """(scenario and robot, mu, method, e_max) of a row: the cells that differ only by seed."""
    return group_label(row["scenario"], row.get("robot", DEFAULT_ROBOT)), row["mu"], row["method"], row["e_max"]


def group_records(records: list[dict]) -> dict[tuple, list[dict]]:
    """Records by :func:`group_key`, in grid order."""
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        groups.setdefault(group_key(r["row"]), []).append(r)
    return groups


def _ci(value: float, ci, fmt: str) -> str:
    if not math.isfinite(value):
        return "-"
    return f"{fmt.format(value)} [{fmt.format(ci[0])}, {fmt.format(ci[1])}]"


def summary_table(summaries: dict[tuple, dict]) -> str:
    """One line per group: success rate, red contacts, plan time (with 95 % intervals), margins."""
    head = (
        f"{'scenario':14s} {'mu':>8s} {'method':>6s} {'e_max':>5s} {'plans':>5s} {'success [95% CI]':>20s} "
        f"{'red contacts [95% CI]':>23s} {'median s [95% CI]':>20s} {'rob min':>7s} {'border min':>10s} "
        f"{'crashed':>7s}"
    )
    lines = [head]
    for (name, mu, method, e), s in summaries.items():
        lines.append(
            f"{name:14s} {str(mu):>8s} {method:>6s} {e:5g} {s['plans']:5d} "
            f"{_ci(s['success_rate'], s['success_rate_ci'], '{:.2f}'):>20s} "
            f"{_ci(s['red_foot_contact_fraction'], s['red_foot_contact_fraction_ci'], '{:.3f}'):>23s} "
            f"{_ci(s['plan_seconds_median'], s['plan_seconds_median_ci'], '{:.1f}'):>20s} "
            f"{s['robustness_min']:7.2f} {s['border_min']:10.4f} {s['crashed']:7d}"
        )
    with_trials = {k: s for k, s in summaries.items() if s.get("trial_plans_x0", 0)}
    if with_trials:
        from .cell import TRIAL_FACTORS

        lines.append("simulated trials (MuJoCo): plan survival (min over states) at f x the scenario's e_max;")
        lines.append("  'all held': plans that held every trial of every state, with 95 % Wilson interval")
        lines.append(
            f"{'scenario':14s} {'mu':>8s} {'method':>6s} {'e_max':>5s} {'plans':>5s} "
            + " ".join(f"{'f=' + format(f, 'g'):>6s}" for f in TRIAL_FACTORS)
            + f" {'all held at 1 e_max':>20s} {'all held at 1.5 e_max':>22s}"
        )
        for (name, mu, method, e), s in with_trials.items():
            lines.append(
                f"{name:14s} {str(mu):>8s} {method:>6s} {e:5g} {s['trial_plans_x0']:5d} "
                + " ".join(f"{s.get(f'trial_plan_survival_x{f:g}', math.nan):6.2f}" for f in TRIAL_FACTORS)
                + f" {_ci(s['trial_all_held_x1'], s['trial_all_held_x1_ci'], '{:.2f}'):>20s}"
                + f" {_ci(s['trial_all_held_x1.5'], s['trial_all_held_x1.5_ci'], '{:.2f}'):>22s}"
            )
    return "\n".join(lines)


def run_sweep(cells: tuple[Cell, ...], out: Path, executor, progress: bool = True, figures: bool = True):
    """Run (or finish) the sweep of ``cells`` into ``out``; write the table, summary and figures.

    Returns ``(records in grid order, summaries by group, RunStats, paths written)``. Cells
    already in ``out`` are not run again (crashed ones are); the table covers the whole grid.
    """
    from .figures import plot_curves, plot_margins

    out = Path(out)
    store = Store(out)
    write_text_atomic(out / "grid.json", json.dumps([c.settings() for c in cells], indent=0) + "\n")
    stats = execute(cells, executor, store, progress=progress)
    records = [store.read(c) for c in cells]
    missing = [c.key for c, r in zip(cells, records, strict=True) if r is None]
    if missing:  # execute writes every cell it runs; a gap is a bug, not a result
        raise RuntimeError(f"sweep: no row for {len(missing)} cell(s), e.g. {missing[0]}")
    written = store.write_table([r["row"] for r in records])
    groups = group_records(records)
    summaries = {k: summarise(v) for k, v in groups.items()}
    doc = {
        "groups": [{"scenario": k[0], "mu": k[1], "method": k[2], "e_max": k[3], **s} for k, s in summaries.items()],
        "run": dataclasses.asdict(stats),
    }
    written.append(write_text_atomic(out / "summary.json", json.dumps(_strict(doc), indent=1) + "\n"))
    if figures:
        written.append(plot_curves(summaries, out / "curves.png"))
        written.append(plot_margins(groups, out / "margins.png"))
    return records, summaries, stats, written


def _strict(value):
    """``value`` as strict JSON: tuples as lists, NaN and infinities as null."""
    if isinstance(value, dict):
        return {str(k): _strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if hasattr(value, "item"):  # numpy scalars
        return _strict(value.item())
    return value
