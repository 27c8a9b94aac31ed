"""The folder of a sweep: one row file and one plan file per finished cell, then the table.

Layout of ``out/``::

    plans/<key>.json   the plan (a plan file: ``planner check``/``view`` read it)
    rows/<key>.json    the row and the per-state values; written after the plan, so a
                       row file means the cell is done
    runs.csv           the table, one row per cell of the grid, in grid order
    runs.parquet       the same table (when pyarrow is installed)

Every file is written atomically (temporary file, then rename): an interrupted sweep
leaves finished cells whole and nothing half-written. A row file is read back with
validation; one that does not belong to its cell raises :class:`SweepFileError` naming
the file, never a silent rerun or a silent reuse.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

from robots import DEFAULT_ROBOT
from scenarios.files import read_json, write_text_atomic

from ...errors import SweepFileError
from .cell import COLUMNS, TRIAL_COLUMNS
from .grid import Cell

FORMAT = "robust-equilibrium/sweep-row"
VERSION = 1


def _encode(value):
    """JSON has no NaN or infinity: they are written as strings."""
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def _decode(value):
    return float(value) if value in ("nan", "inf", "-inf") else value


class Store:
    """The result files of a sweep under ``root``."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.rows = self.root / "rows"
        self.plans = self.root / "plans"

    def row_path(self, cell: Cell) -> Path:
        return self.rows / f"{cell.key}.json"

    def plan_path(self, cell: Cell) -> Path:
        return self.plans / f"{cell.key}.json"

    def trials_path(self, cell: Cell) -> Path:
        return self.root / "trials" / f"{cell.key}.json"

    def write(self, cell: Cell, record: dict) -> None:
        """Write a finished cell: its plan file (if any), then its row file."""
        if record["plan"] is not None:
            write_text_atomic(self.plan_path(cell), json.dumps(record["plan"]) + "\n")
        if record.get("trials") is not None:
            write_text_atomic(self.trials_path(cell), json.dumps(record["trials"]) + "\n")
        doc = {
            "format": FORMAT,
            "version": VERSION,
            "row": {k: _encode(v) for k, v in record["row"].items()},
            "per_state": {k: [_encode(float(x)) for x in v] for k, v in record["per_state"].items()},
        }
        write_text_atomic(self.row_path(cell), json.dumps(doc) + "\n")

    def read(self, cell: Cell) -> dict | None:
        """The record of ``cell`` (row and per-state values), or None when it is not done."""
        path = self.row_path(cell)
        if not path.exists():
            return None
        doc = read_json(path, SweepFileError)
        if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != VERSION:
            raise SweepFileError(f"{path}: not a sweep row file (format {FORMAT!r}, version {VERSION}); delete it")
        row, per_state = doc.get("row"), doc.get("per_state")
        if (
            isinstance(row, dict)
            and "robot" not in row
            and set(COLUMNS) - set(row) <= {"robot", "trials", *TRIAL_COLUMNS}
        ):
            row = {"robot": DEFAULT_ROBOT, **row}  # written before the robot was a setting: the default's
        if isinstance(row, dict) and set(row) == set(COLUMNS) - {"trials", *TRIAL_COLUMNS}:
            row = {**row, "trials": 0, **dict.fromkeys(TRIAL_COLUMNS, "nan")}  # written before trials existed
        if not isinstance(row, dict) or set(row) != set(COLUMNS):
            raise SweepFileError(f"{path}: row: expected the columns {list(COLUMNS)}; delete it to rerun the cell")
        if not isinstance(per_state, dict) or not all(isinstance(v, list) for v in per_state.values()):
            raise SweepFileError(f"{path}: per_state: expected lists of numbers; delete it to rerun the cell")
        row = {k: _decode(v) for k, v in row.items()}
        expected = cell.settings()
        wrong = [k for k, v in expected.items() if row[k] != v]
        if wrong:
            raise SweepFileError(
                f"{path}: belongs to another cell ({', '.join(f'{k} {row[k]!r} != {expected[k]!r}' for k in wrong)})"
            )
        if row["status"] == "success" and not self.plan_path(cell).exists():
            raise SweepFileError(f"{path}: its plan {self.plan_path(cell)} is missing; delete the row to rerun")
        return {"row": row, "per_state": {k: [float(_decode(x)) for x in v] for k, v in per_state.items()}}

    def done(self, cells: tuple[Cell, ...] | list[Cell]) -> dict[str, dict]:
        """Records of the finished cells among ``cells`` (by key); crashed cells are not done."""
        out = {}
        for cell in cells:
            record = self.read(cell)
            if record is not None and record["row"]["status"] != "crashed":
                out[cell.key] = record
        return out

    def write_table(self, rows: list[dict]) -> list[Path]:
        """``runs.csv`` (and ``runs.parquet`` with pyarrow) of ``rows``; the paths written."""
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=list(COLUMNS), lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _csv(row[k]) for k in COLUMNS})
        paths = [write_text_atomic(self.root / "runs.csv", buffer.getvalue())]
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            return paths
        from scenarios.files import write_atomic

        columns = {k: [row[k] for row in rows] for k in COLUMNS}
        columns["mu"] = [str(v) for v in columns["mu"]]  # a number or "scenario"
        table = pa.table(columns)
        paths.append(write_atomic(self.root / "runs.parquet", lambda tmp: pq.write_table(table, tmp)))
        return paths


def _csv(value):
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("nan" if math.isnan(value) else str(value))
    return value


def read_table(path: str | Path) -> list[dict]:
    """The rows of a ``runs.csv`` (numbers parsed back), for tests and notebooks."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for row in rows:
        parsed = {}
        for k, v in row.items():
            if v in ("True", "False"):
                parsed[k] = v == "True"
                continue
            try:
                parsed[k] = int(v)
            except ValueError:
                try:
                    parsed[k] = float(v)
                except ValueError:
                    parsed[k] = v
        out.append(parsed)
    return out
