"""The structured battery (``structured.py``), every registered method.

Zero wrong verdicts beyond 0.5 N of reference margin, zero wrong polygon vertices, no
exception. The quick suite checks every fourth stance of every family (every eighth for ``ip``) (exact and with
round-off); ``pytest -m slow`` checks all of them; the largest size is
``python tests/structured.py`` (docs/correctness.md).
"""

import functools

import pytest
from structured import ONESHOT, Reference, compare_with, stances

import equilibrium as eq


@functools.cache
def battery():
    return [(s, Reference(s)) for s in stances(seed=0, draws=1, quick=True)]


def _check(method: str, entries, at_least: int) -> None:
    tallies = {}
    for stance, ref in entries:
        compare_with(stance, ref, (method,), method in eq.available_methods(supports="support_polygon"), tallies)
    assert sum(t.verdicts for t in tallies.values()) > at_least
    assert {s.family for s, _ in entries} == {s.family for s, _ in battery()}  # every family
    bad = {k: t.examples[:5] for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors}
    assert not bad, bad


def _quick(step: int):
    """Every ``step``-th stance of each family, its first (exact) one included."""
    seen: dict[str, int] = {}
    out = []
    for stance, ref in battery():
        k = seen[stance.family] = seen.get(stance.family, -1) + 1
        if k % step == 0:
            out.append((stance, ref))
    return out


@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_structured_battery(method):
    # ip solves many LPs per polygon: every eighth stance of its families, every fourth for the others
    step = 8 if method == "ip" else 4
    _check(method, _quick(step), 100 if method == "ip" else 200)


@pytest.mark.slow
@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_structured_battery_whole(method):
    _check(method, battery(), 1000)


@functools.cache
def planner_battery():
    """Every 4th contact set the planner tested on the built-in scenarios (``tests/data``)."""
    from pathlib import Path

    from structured import planner_stances

    states = planner_stances(Path(__file__).parent / "data" / "planner_tests.json")
    return [(s, Reference(s)) for s in states[::4]]


@pytest.mark.slow
@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_planner_states_replayed(method):
    tallies = {}
    for stance, ref in planner_battery():
        compare_with(stance, ref, (method,), method in eq.available_methods(supports="support_polygon"), tallies)
    assert sum(t.verdicts for t in tallies.values()) > 100
    bad = {k: t.examples[:5] for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors}
    assert not bad, bad
