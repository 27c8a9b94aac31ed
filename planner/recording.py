"""The equilibrium tests a plan made, as a file: contact sets, CoMs, verdicts and settings.

Written by ``planner plan --dump-tests FILE`` and replayed through every method against
the independent reference by ``tests/structured.py --planner FILE``. Tests are grouped
by contact set (a set tested at several CoMs is stored once); arrays are world frame,
metres, the tangents are each point's first tangent ``t1``.
"""

from __future__ import annotations

import json
import os

import numpy as np

from scenarios.files import write_text_atomic

FORMAT = "planner-equilibrium-tests"


def dump_tests(path: str | os.PathLike, records: list, scenario: str, settings: dict) -> None:
    """Write ``records`` (``(ContactSet, com, verdict)`` from ``plan(..., tests=...)``) atomically."""
    groups: dict[bytes, dict] = {}
    for contacts, com, verdict in records:
        key = b"".join(
            np.ascontiguousarray(a).tobytes() for a in (contacts.points, contacts.normals, contacts.t1, contacts.mu)
        )
        row = groups.get(key)
        if row is None:
            row = groups[key] = {
                "scenario": scenario,
                "method": settings["method"],
                "e_max": float(settings["e_max"]),
                "generators": int(settings["generators"]),
                "points": contacts.points.tolist(),
                "normals": contacts.normals.tolist(),
                "tangents": contacts.t1.tolist(),
                "mu": contacts.mu.tolist(),
                "coms": [],
                "verdicts": [],
            }
        row["coms"].append(np.asarray(com, float).tolist())
        row["verdicts"].append(bool(verdict))
    doc = {"format": FORMAT, "version": 1, "tests": list(groups.values())}
    write_text_atomic(path, json.dumps(doc))
