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
import math
import os
from pathlib import Path

import numpy as np

from scenarios.rules import Choice, Document, Field, Invalid, ListOf, Nullable, Number, Object, Raw, String

from ...errors import TrialError
from ...plan import _num
from .options import TrialOptions
from .run import PlanTrials, StateTrials
from .simulate import OUTCOMES, TrialOutcome

FORMAT = "robust-equilibrium-trials"
VERSION = 1


def to_dict(results: list[PlanTrials]) -> dict:
    return {
        **TRIALS_FORMAT.header(),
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
    return TRIALS_FORMAT.write(path, to_dict(results))


def load(path: str | os.PathLike) -> list[PlanTrials]:
    """Read and validate a results file (``TrialError`` names the file and field)."""
    return _build(TRIALS_FORMAT.read(path), str(path))


def from_dict(doc, src: str = "<trials>") -> list[PlanTrials]:
    """Validate a parsed results document."""
    return _build(TRIALS_FORMAT.check(doc, src), src)


def _held_iff_no_time(o: dict) -> None:
    if (o["outcome"] == "held") != (o["time"] is None):
        raise Invalid("time", "expected null exactly when the trial held")


def _shapes(p: dict) -> None:
    """One row of outcomes per error level, one outcome per trial."""
    for k, s in enumerate(p["states"]):
        if len(s["outcomes"]) != len(p["levels"]):
            raise Invalid(f"states[{k}].outcomes", f"expected a list of {len(p['levels'])} items")
        for j, row in enumerate(s["outcomes"]):
            if len(row) != p["trials"]:
                raise Invalid(f"states[{k}].outcomes[{j}]", f"expected a list of {p['trials']} items")


_OUTCOME = Object(
    {
        "outcome": Field(Choice(OUTCOMES)),
        "time": Field(Nullable(Number(lo=0.0), description="when the first event happened, s (null when held)")),
        "limb": Field(Nullable(String(), description="the limb of the first slipping or lifting point")),
        "slip": Field(Number(lo=0.0, description="largest tangential motion of a contact point, m")),
        "lift": Field(Number(description="largest motion of a contact point away from its surface, m")),
        "drop": Field(Number(description="largest CoM drop, m")),
        "tracking": Field(Number(lo=0.0, description="measured minus planned contact force when the errors start, N")),
    },
    checks=(_held_iff_no_time,),
)
_STATE = Object(
    {
        "index": Field(Number(lo=0, integer=True)),
        "kind": Field(String()),
        "moving": Field(Nullable(String())),
        "limbs": Field(ListOf(String(), noun="limb names")),
        "robustness": Field(Number(infinite=True, description="the plan's robustness of the state, N")),
        "margin": Field(Number(infinite=True, description="robustness margin of the controller's planned forces, N")),
        "tracking": Field(Number(lo=0.0)),
        "seconds": Field(Number(lo=0.0)),
        "outcomes": Field(ListOf(ListOf(_OUTCOME, noun="outcomes"), noun="rows of outcomes (one per level)")),
    }
)
_PLAN = Object(
    {
        "plan": Field(String()),
        "method": Field(String()),
        "e_max": Field(Number(lo=0.0)),
        "levels": Field(ListOf(Number(lo=0.0), noun="error levels (N)")),
        "trials": Field(Number(lo=1, integer=True)),
        "seed": Field(Number(lo=0, integer=True)),
        # (torque_limits came later: a file without it was made with unlimited motors)
        "options": Field(
            Object({f.name: Field(Raw(), required=f.name != "torque_limits") for f in dataclasses.fields(TrialOptions)})
        ),
        "states": Field(ListOf(_STATE, noun="states")),
    },
    checks=(_shapes,),
)
#: The trial results format, declared once (:mod:`scenarios.rules`).
TRIALS_FORMAT = Document(
    FORMAT,
    VERSION,
    Object({"plans": Field(ListOf(_PLAN, noun="plans"))}),
    TrialError,
    description="simulated trials of plans' states under contact-force errors (MuJoCo)",
)


def _build(doc: dict, src: str) -> list[PlanTrials]:
    """The results of a document checked by :data:`TRIALS_FORMAT`."""
    out = []
    for i, p in enumerate(doc["plans"]):
        try:
            options = TrialOptions(**p["options"])
        except (TrialError, TypeError) as exc:
            raise TrialError(f"{src}: plans[{i}].options: {exc}") from None
        levels = tuple(p["levels"])
        states = tuple(
            StateTrials(
                s["index"],
                s["kind"],
                s["moving"],
                tuple(s["limbs"]),
                s["robustness"],
                s["margin"],
                s["tracking"],
                levels,
                tuple(tuple(TrialOutcome(**o) for o in row) for row in s["outcomes"]),
                s["seconds"],
            )
            for s in p["states"]
        )
        out.append(PlanTrials(p["plan"], p["method"], p["e_max"], levels, p["trials"], p["seed"], options, states))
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
