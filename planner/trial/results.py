"""Trial results as a versioned JSON file (atomic write, validated read) and as a table.

File (``format = "robust-equilibrium-trials"``, ``version = 1``)::

    {"format": ..., "version": 1,
     "plans": [{"plan": name, "method": "sv", "e_max": 12.0, "levels": [0, 6, 12, 18],
                "trials": 50, "seed": 0, "options": {<TrialOptions fields>},
                "states": [{"index": 3, "kind": "place", "moving": "left_leg",
                            "limbs": [...], "robustness": N, "margin": N, "tracking": N, "seconds": s,
                            "outcomes": [[{"outcome": "held", "time": null, "limb": null,
                                           "slip": m, "lift": m, "drop": m, "tracking": N}, ...]
                                         per level]}]}]}
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path

import numpy as np

from scenarios.files import read_json, write_text_atomic

from ..errors import TrialError
from ..plan import _num
from .options import TrialOptions
from .run import PlanTrials, StateTrials
from .simulate import OUTCOMES, TrialOutcome

FORMAT = "robust-equilibrium-trials"
VERSION = 1


def to_dict(results: list[PlanTrials]) -> dict:
    return {
        "format": FORMAT,
        "version": VERSION,
        "plans": [
            {
                "plan": r.plan,
                "method": r.method,
                "e_max": r.e_max,
                "levels": list(r.levels),
                "trials": r.trials,
                "seed": r.seed,
                "options": dataclasses.asdict(r.options),
                "states": [
                    {
                        "index": s.index,
                        "kind": s.kind,
                        "moving": s.moving,
                        "limbs": list(s.limbs),
                        "robustness": _num(s.robustness),
                        "margin": _num(s.margin),
                        "tracking": s.tracking,
                        "seconds": s.seconds,
                        "outcomes": [[o.to_dict() for o in row] for row in s.outcomes],
                    }
                    for s in r.states
                ],
            }
            for r in results
        ],
    }


def save(results: list[PlanTrials], path: str | os.PathLike) -> Path:
    """Write the results atomically (temporary file, then rename)."""
    return write_text_atomic(path, json.dumps(to_dict(results)) + "\n")


def load(path: str | os.PathLike) -> list[PlanTrials]:
    """Read and validate a results file (``TrialError`` names the file and field)."""
    return from_dict(read_json(path, TrialError), str(path))


class _Reader:
    def __init__(self, src: str) -> None:
        self.src = src

    def fail(self, where: str, what: str):
        raise TrialError(f"{self.src}: {where}: {what}")

    def obj(self, value, where: str, keys: set[str]) -> dict:
        if not isinstance(value, dict):
            self.fail(where, "expected an object")
        if value.keys() != keys:
            missing, unknown = sorted(keys - value.keys()), sorted(value.keys() - keys)
            self.fail(where, f"missing field(s) {missing}, unknown field(s) {unknown}")
        return value

    def list(self, value, where: str, n: int | None = None) -> list:
        if not isinstance(value, list) or (n is not None and len(value) != n):
            self.fail(where, "expected a list" + (f" of {n} items" if n is not None else ""))
        return value

    def number(self, value, where: str, lo: float = -math.inf) -> float:
        if value in ("inf", "-inf"):
            return float(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) or value < lo:
            self.fail(where, f"expected a number >= {lo}, got {value!r}")
        return float(value)

    def integer(self, value, where: str, lo: int = 0) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            self.fail(where, f"expected an integer >= {lo}, got {value!r}")
        return value

    def name(self, value, where: str, allow_none: bool = False) -> str | None:
        if value is None and allow_none:
            return None
        if not isinstance(value, str) or not value:
            self.fail(where, f"expected a name, got {value!r}")
        return value


_OUTCOME_KEYS = {f.name for f in dataclasses.fields(TrialOutcome)}
_STATE_KEYS = {"index", "kind", "moving", "limbs", "robustness", "margin", "tracking", "seconds", "outcomes"}
_PLAN_KEYS = {"plan", "method", "e_max", "levels", "trials", "seed", "options", "states"}


def from_dict(doc, src: str = "<trials>") -> list[PlanTrials]:
    """Validate a parsed results document."""
    r = _Reader(src)
    top = r.obj(doc, "top level", {"format", "version", "plans"})
    if top["format"] != FORMAT or top["version"] != VERSION:
        r.fail("format/version", f"expected {FORMAT!r} version {VERSION}, got {top['format']!r} {top['version']!r}")
    out = []
    for i, p in enumerate(r.list(top["plans"], "plans")):
        w = f"plans[{i}]"
        r.obj(p, w, _PLAN_KEYS)
        levels = tuple(r.number(x, f"{w}.levels[{j}]", 0.0) for j, x in enumerate(r.list(p["levels"], f"{w}.levels")))
        trials = r.integer(p["trials"], f"{w}.trials", 1)
        try:
            options = TrialOptions(
                **r.obj(p["options"], f"{w}.options", {f.name for f in dataclasses.fields(TrialOptions)})
            )
        except TypeError as exc:
            r.fail(f"{w}.options", str(exc))
        states = []
        for k, s in enumerate(r.list(p["states"], f"{w}.states")):
            sw = f"{w}.states[{k}]"
            r.obj(s, sw, _STATE_KEYS)
            rows = []
            for j, row in enumerate(r.list(s["outcomes"], f"{sw}.outcomes", len(levels))):
                outs = []
                for t, o in enumerate(r.list(row, f"{sw}.outcomes[{j}]", trials)):
                    ow = f"{sw}.outcomes[{j}][{t}]"
                    r.obj(o, ow, _OUTCOME_KEYS)
                    if o["outcome"] not in OUTCOMES:
                        r.fail(f"{ow}.outcome", f"expected one of {OUTCOMES}, got {o['outcome']!r}")
                    held = o["outcome"] == "held"
                    if held != (o["time"] is None):
                        r.fail(f"{ow}.time", "expected null exactly when the trial held")
                    outs.append(
                        TrialOutcome(
                            o["outcome"],
                            None if held else r.number(o["time"], f"{ow}.time", 0.0),
                            r.name(o["limb"], f"{ow}.limb", allow_none=True),
                            r.number(o["slip"], f"{ow}.slip", 0.0),
                            r.number(o["lift"], f"{ow}.lift"),
                            r.number(o["drop"], f"{ow}.drop"),
                            r.number(o["tracking"], f"{ow}.tracking", 0.0),
                        )
                    )
                rows.append(tuple(outs))
            states.append(
                StateTrials(
                    r.integer(s["index"], f"{sw}.index"),
                    r.name(s["kind"], f"{sw}.kind"),
                    r.name(s["moving"], f"{sw}.moving", allow_none=True),
                    tuple(r.name(x, f"{sw}.limbs") for x in r.list(s["limbs"], f"{sw}.limbs")),
                    r.number(s["robustness"], f"{sw}.robustness"),
                    r.number(s["margin"], f"{sw}.margin"),
                    r.number(s["tracking"], f"{sw}.tracking", 0.0),
                    levels,
                    tuple(rows),
                    r.number(s["seconds"], f"{sw}.seconds", 0.0),
                )
            )
        out.append(
            PlanTrials(
                r.name(p["plan"], f"{w}.plan"),
                r.name(p["method"], f"{w}.method"),
                r.number(p["e_max"], f"{w}.e_max", 0.0),
                levels,
                trials,
                r.integer(p["seed"], f"{w}.seed"),
                options,
                tuple(states),
            )
        )
    return out


def table(results: list[PlanTrials]) -> str:
    """Survival per error level: per plan (min over states), mean over states, and the
    weakest states, as plain text."""
    lines = []
    for r in results:
        surv = r.survival()
        head = " ".join(f"{x:>7g}" for x in r.levels)
        lines.append(
            f"{r.plan}: method {r.method}, e_max {r.e_max:g} N, {len(r.states)} states x {r.trials} trials, "
            f"seed {r.seed}, {r.trial_seconds() * 1000:.0f} ms per trial, "
            f"{np.median([s.seconds for s in r.states]) if r.states else math.nan:.1f} s per state (median)"
        )
        lines.append(f"  {'error level (N)':<28}{head}")
        lines.append(f"  {'plan survival (min states)':<28}" + " ".join(f"{x:>7.2f}" for x in r.plan_survival()))
        lines.append(f"  {'mean state survival':<28}" + " ".join(f"{x:>7.2f}" for x in r.mean_survival()))
        tracking = [s.tracking for s in r.states]
        if tracking:
            lines.append(
                f"  controller's own force error before errors (per limb): median {np.median(tracking):.1f} N, "
                f"max {np.max(tracking):.1f} N"
            )
        order = sorted(range(len(r.states)), key=lambda i: (tuple(surv[i]), r.states[i].index))
        for i in order[:5]:
            s = r.states[i]
            label = f"state {s.index} {s.kind} ({s.robustness:.1f} N)"
            lines.append(f"  {label:<28}" + " ".join(f"{x:>7.2f}" for x in surv[i]))
    return "\n".join(lines)
