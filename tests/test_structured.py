"""The structured battery (``structured.py``) at the suite's quick size, every registered method.

Zero wrong verdicts beyond 0.5 N of reference margin, zero wrong polygon vertices, no
exception; the full size is ``python tests/structured.py`` (README, "Correctness").
"""

import functools

import pytest
from structured import ONESHOT, Reference, compare_with, stances

import equilibrium as eq


@functools.cache
def battery():
    return [(s, Reference(s)) for s in stances(seed=0, draws=1, quick=True)]


@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_structured_battery(method):
    tallies = {}
    for stance, ref in battery():
        compare_with(stance, ref, (method,), method in eq.available_methods(supports="support_polygon"), tallies)
    checked = sum(t.verdicts for t in tallies.values())
    assert checked > 1000
    bad = {k: t.examples[:5] for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors}
    assert not bad, bad


@functools.cache
def planner_battery():
    """Every 4th contact set the planner tested on the built-in scenarios (``tests/data``)."""
    from pathlib import Path

    from structured import planner_stances

    states = planner_stances(Path(__file__).parent / "data" / "planner_tests.json")
    return [(s, Reference(s)) for s in states[::4]]


@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_planner_states_replayed(method):
    tallies = {}
    for stance, ref in planner_battery():
        compare_with(stance, ref, (method,), method in eq.available_methods(supports="support_polygon"), tallies)
    assert sum(t.verdicts for t in tallies.values()) > 100
    bad = {k: t.examples[:5] for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors}
    assert not bad, bad
