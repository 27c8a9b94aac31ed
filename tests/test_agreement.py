"""Every registered backend against the independent face-form LP (tests/reference.py)."""

import pytest
from agreement import BOUNDARY_DELTA, compare
from structured import ONESHOT

import equilibrium as eq

PER_GROUP = 60  # random 2-contact and 4-contact configurations each; x 2 generator counts x 2 e_max
QUICK_PER_GROUP = 10  # the quick suite's size (pytest -m slow: PER_GROUP)


@pytest.mark.parametrize(
    "per_group", [QUICK_PER_GROUP, pytest.param(PER_GROUP, marks=pytest.mark.slow)], ids=["quick", "whole"]
)
@pytest.mark.parametrize("method", (*eq.available_methods(), ONESHOT))
def test_verdicts_agree_with_reference_lp(method, per_group):
    r = compare(method, seed=1, per_group=per_group)
    assert r["verdicts"] > 0
    assert r["far_mismatch_examples"] == [], (
        f"{method}: {len(r['far_mismatch_examples'])} verdicts differ from the reference LP farther than "
        f"{BOUNDARY_DELTA} m from the boundary, e.g. (case, m, e_max, com) {r['far_mismatch_examples'][:5]}"
    )
    print(f"{method}: {r}")


@pytest.mark.slow
def test_battery_is_not_trivial():
    """The random cases hold at least 50 stable and 50 unstable CoMs in every group."""
    from agreement import E_MAX, GENERATORS, cases, reference

    for e in E_MAX:
        for m in GENERATORS:
            verdicts = [reference(1, PER_GROUP, i, m, e) for i in range(len(cases(1, PER_GROUP)))]
            stable = sum(int(v.sum()) for v in verdicts)
            total = sum(len(v) for v in verdicts)
            assert stable >= 50 and total - stable >= 50, (m, e, stable, total)
