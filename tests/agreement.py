"""Verdicts of every backend against the independent reference LP on seeded random cases.

Run by hand for the table quoted in the issue notes::

    .venv/bin/python tests/agreement.py [--per-group 60] [--seed 1]
"""

from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from cases import battery  # noqa: E402
from reference import near_boundary, reference_stable  # noqa: E402
from structured import ONESHOT  # noqa: E402

import equilibrium as eq  # noqa: E402

GENERATORS = (4, 8)
E_MAX = (0.0, 8.0)  # newtons
#: A disagreement is tolerated only when the reference verdict changes within this (m).
BOUNDARY_DELTA = 1e-6


@functools.cache
def cases(seed: int, per_group: int):
    return battery(seed, per_group)


@functools.cache
def reference(seed: int, per_group: int, index: int, m: int, e: float) -> np.ndarray:
    _, case = cases(seed, per_group)[index]
    return np.array([reference_stable(*case.arrays(), case.mass, m, e, c) for c in case.coms])


def compare(method: str, seed: int = 1, per_group: int = 60) -> dict:
    """Counts for one method: verdicts, mismatches, mismatches near the boundary, skipped."""
    out = {"verdicts": 0, "mismatches": 0, "near_boundary": 0, "skipped_cases": 0, "far_mismatch_examples": []}
    for index, (_, case) in enumerate(cases(seed, per_group)):
        for m in GENERATORS:
            for e in E_MAX:
                if method == ONESHOT:  # the lean path, from the raw arrays
                    got = eq.are_stable(
                        case.points,
                        case.normals,
                        case.mu,
                        case.coms,
                        mass=case.mass,
                        generators=m,
                        e_max=e,
                        tangents=case.t1,
                    )
                else:
                    try:
                        test = eq.make_test(method, case.contacts(), mass=case.mass, generators=m, e_max=e)
                    except eq.NotQuasiFlatError:
                        out["skipped_cases"] += 1
                        continue
                    got = test.are_stable(case.coms)
                ref = reference(seed, per_group, index, m, e)
                if method == "socp":  # exact cones: must accept what the inscribed pyramid accepts
                    wrong = ref & ~got
                elif method == "qf":  # sufficient condition: must never accept what the LP rejects
                    wrong = got & ~ref
                else:
                    wrong = got != ref
                out["verdicts"] += len(got)
                for j in np.flatnonzero(wrong):
                    out["mismatches"] += 1
                    if near_boundary(case, m, e, case.coms[j], BOUNDARY_DELTA):
                        out["near_boundary"] += 1
                    else:
                        out["far_mismatch_examples"].append((index, m, e, j))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--per-group", type=int, default=60)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    print(f"{'method':8s} {'verdicts':>9s} {'mismatch':>9s} {'near bd':>8s} {'far':>5s} {'skipped':>8s}")
    for method in (*eq.available_methods(), ONESHOT):
        r = compare(method, args.seed, args.per_group)
        far = r["mismatches"] - r["near_boundary"]
        print(
            f"{method:8s} {r['verdicts']:9d} {r['mismatches']:9d} {r['near_boundary']:8d} {far:5d} "
            f"{r['skipped_cases']:8d}"
        )


if __name__ == "__main__":
    main()
