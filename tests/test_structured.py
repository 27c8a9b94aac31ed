"""The structured battery (``structured.py``) at the suite's quick size, every registered method.

Zero wrong verdicts beyond 0.5 N of reference margin, zero wrong polygon vertices, no
exception; the full size is ``python tests/structured.py`` (README, "Correctness").
"""

import functools

import pytest
from structured import Reference, compare_with, stances

import equilibrium as eq


@functools.cache
def battery():
    return [(s, Reference(s)) for s in stances(seed=0, draws=1, quick=True)]


@pytest.mark.parametrize("method", eq.available_methods())
def test_structured_battery(method):
    tallies = {}
    for stance, ref in battery():
        compare_with(stance, ref, (method,), method in eq.base.POLYGON_METHODS, tallies)
    checked = sum(t.verdicts for t in tallies.values())
    assert checked > 1000
    bad = {k: t.examples[:5] for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors}
    assert not bad, bad
